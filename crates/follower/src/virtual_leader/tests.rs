//! Bit-identity of the fast paths and Lemma 5 (single parent).

use std::vec::Vec;

use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use vtol_dynamics::{VehicleParams, VehicleState};
use vtol_so3::exp;

use super::build::{several_parents, single_parent};
use super::*;
use crate::message::Message;

fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-r..r).prop_map(Vector3::from)
}

fn message() -> impl Strategy<Value = Message<f64>> {
    (
        vec3(50.0),
        vec3(5.0),
        vec3(1.5),
        vec3(2.0),
        vec3(30.0),
        (0.0..80.0f64, -20.0..20.0f64, -20.0..20.0f64),
        vec3(1.0),
    )
        .prop_map(|(p, v, u, w, d, (f, fd, fdd), tau)| Message {
            state: VehicleState {
                position: p,
                velocity: v,
                attitude: exp(&u),
                angular_velocity: w,
            },
            offset: d,
            thrust: f,
            thrust_dot: fd,
            thrust_ddot: fdd,
            torque: tau,
        })
}

fn bits(vl: &VirtualLeader<f64>) -> Vec<u64> {
    [
        vl.attitude.matrix().as_slice(),
        vl.angular_velocity.as_slice(),
        vl.angular_acceleration.as_slice(),
        vl.torque.as_slice(),
        vl.position.as_slice(),
        vl.velocity.as_slice(),
        vl.feedforward.as_slice(),
        vl.feedforward_dot.as_slice(),
        vl.feedforward_ddot.as_slice(),
    ]
    .concat()
    .iter()
    .map(|x| x.to_bits())
    .collect()
}

proptest! {
    /// The straight-line single-parent path is the general loop's one pass, bit for
    /// bit (signs of zero included), in both kinematics modes; and it is Lemma 5's
    /// virtual leader: the parent's own attitude, rates, leader estimate `p_j − d_j0`,
    /// velocity and feed-forward `(f_j/m) R_j e₃` (exactly, as `γ = 1`).
    #[test]
    fn single_parent_is_the_loop_and_lemma_5(m in message()) {
        let params = VehicleParams::paper();
        for mode in [KinematicsMode::Paper, KinematicsMode::Exact] {
            let fast = single_parent(&params, &&m, 1.0, mode).unwrap();
            let slow = several_parents(&params, [&m].into_iter(), &[1.0], &[1.0], mode)
                .unwrap();
            prop_assert_eq!(bits(&fast), bits(&slow));
            let public = virtual_leader(&params, &[m], &[1.0], &[1.0], mode).unwrap();
            prop_assert_eq!(bits(&public), bits(&fast));
            let s = &m.state;
            let inv_m = 1.0 / params.mass();
            prop_assert_eq!(fast.attitude, s.attitude);
            prop_assert_eq!(fast.angular_velocity, s.angular_velocity);
            prop_assert_eq!(
                fast.angular_acceleration,
                params.angular_acceleration(&s.angular_velocity, &m.torque)
            );
            prop_assert_eq!(fast.position, s.position - m.offset);
            prop_assert_eq!(fast.velocity, s.velocity);
            prop_assert_eq!(fast.torque, m.torque);
            prop_assert_eq!(
                fast.feedforward,
                s.attitude.matrix().column(2) * m.thrust * inv_m
            );
        }
    }

    /// With several parents, the published (precomputed) terms and the terms computed
    /// from the messages give the same virtual leader, bit for bit.
    #[test]
    fn published_terms_equal_computed(a in message(), b in message(), l in 0.05..0.95f64) {
        let params = VehicleParams::paper();
        let (lambda, gamma) = ([1.0, l], [1.0 - l, l]);
        let terms = [ParentTerms::new(&params, &a), ParentTerms::new(&params, &b)];
        let msgs = [a, b];
        for mode in [KinematicsMode::Paper, KinematicsMode::Exact] {
            let views = msgs.iter().zip(&terms).map(|(m, t)| Published {
                message: m,
                state: &m.state,
                terms: t,
                finite: m.is_finite(),
            });
            let fast = virtual_leader_from(&params, views, &lambda, &gamma, mode).unwrap();
            let slow = virtual_leader(&params, &msgs, &lambda, &gamma, mode).unwrap();
            prop_assert_eq!(bits(&fast), bits(&slow));
        }
    }
}

/// A non-finite parent is reported with its index on both paths.
#[test]
fn non_finite_parent_is_named() {
    let params = VehicleParams::paper();
    let mut m = Message {
        state: VehicleState::at_rest(Vector3::zeros(), Rotation3::identity()),
        offset: Vector3::zeros(),
        thrust: 43.4,
        thrust_dot: 0.0,
        thrust_ddot: 0.0,
        torque: Vector3::zeros(),
    };
    m.thrust_ddot = f64::NAN;
    let ok = Message {
        thrust_ddot: 0.0,
        ..m
    };
    let one = virtual_leader(&params, &[m], &[1.0], &[1.0], KinematicsMode::Paper);
    assert_eq!(one, Err(VirtualLeaderError::NonFiniteMessage { index: 0 }));
    let two = virtual_leader(
        &params,
        &[ok, m],
        &[1.0, 0.5],
        &[0.5, 0.5],
        KinematicsMode::Exact,
    );
    assert_eq!(two, Err(VirtualLeaderError::NonFiniteMessage { index: 1 }));
}
