//! The right-hand side of eq. (1).

mod common;

use common::{asymmetric, tumbling};
use nalgebra::Vector3;
use vtol_dynamics::{Inputs, VehicleState, rhs, rhs_with_force};

#[test]
fn rhs_matches_eq_1_by_hand() {
    let p = asymmetric();
    let x = tumbling();
    let u = Inputs {
        thrust: 12.0,
        torque: Vector3::new(0.1, -0.05, 0.02),
    };
    let d = rhs(&p, &x, &u);
    let j = *p.inertia();
    let w = x.angular_velocity;
    // Independent evaluation: ṗ = v, v̇ = g e3 − (f/m) R e3, J ω̇ = Jω × ω + τ.
    assert_eq!(d.position_dot, x.velocity);
    let v_dot = Vector3::new(0.0, 0.0, 9.81) - x.attitude.matrix().column(2) * (12.0 / 1.7);
    assert!((d.velocity_dot - v_dot).norm() < 1e-13);
    let residual = j * d.angular_acceleration - ((j * w).cross(&w) + u.torque);
    assert!(residual.norm() < 1e-14, "{residual}");
    assert_eq!(d.body_rate, w);
}

#[test]
fn external_force_adds_force_over_mass() {
    let p = asymmetric();
    let x = tumbling();
    let u = Inputs {
        thrust: 5.0,
        torque: Vector3::zeros(),
    };
    let f = Vector3::new(1.7, -3.4, 0.85);
    let a = rhs(&p, &x, &u);
    let b = rhs_with_force(&p, &x, &u, &f);
    assert!((b.velocity_dot - a.velocity_dot - f / 1.7).norm() < 1e-14);
    assert_eq!(
        (a.position_dot, a.angular_acceleration),
        (b.position_dot, b.angular_acceleration)
    );
}

/// `VehicleState::is_finite` (the integrators' fast path for non-finite states): every one
/// of the 18 entries set to NaN, +∞ or −∞ must be caught, and huge finite entries must not
/// be.
#[test]
fn state_is_finite_checks_every_entry() {
    fn entries(x: &mut VehicleState<f64>) -> Vec<&mut f64> {
        let mut v: Vec<&mut f64> = Vec::new();
        v.extend(x.position.iter_mut());
        v.extend(x.velocity.iter_mut());
        v.extend(x.angular_velocity.iter_mut());
        v.extend(x.attitude.matrix_mut_unchecked().iter_mut());
        v
    }
    let x0 = tumbling();
    assert!(x0.is_finite());
    let n = entries(&mut x0.clone()).len();
    assert_eq!(n, 18);
    for i in 0..n {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut x = x0;
            *entries(&mut x).remove(i) = bad;
            assert!(!x.is_finite(), "entry {i} = {bad} not caught");
        }
    }
    let mut huge = x0;
    for e in entries(&mut huge) {
        *e = f64::MAX;
    }
    assert!(huge.is_finite());
}
