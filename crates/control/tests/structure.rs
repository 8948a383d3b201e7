//! Lemma 1, the thrust bounds (21)–(22), the shape of `R_c`, the diagnostics, the leader
//! reference's derivatives and the rotor-level output.
mod common;

use common::*;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use vtol_control::{Controller, Gains, TrackingReference};
use vtol_dynamics::{LeaderInputs, Method, QuadMixer, VehicleState};

fn leader_inputs(f: f64, fd: f64, fdd: f64, tau: Vector3<f64>) -> LeaderInputs<f64> {
    LeaderInputs {
        thrust: f,
        thrust_dot: fd,
        thrust_ddot: fdd,
        torque: tau,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Lemma 1: errors along `b3d` keep `F ∥ b3d`, so `b3c = b3d` and then `R_c = R_d`.
    #[test]
    fn lemma1_b3c_equal_b3d_gives_rc_equal_rd(
        leader in state(50.0, 5.0, 1.0),
        a in -100.0f64..100.0,
        b in -10.0f64..10.0,
        f_d in 43.3f64..80.0,
    ) {
        let p = params();
        let c = controller();
        let reference = TrackingReference::from_leader(&p, &leader, &leader_inputs(f_d, 0.0, 0.0, Vector3::zeros()));
        let b3d = leader.attitude * Vector3::z();
        let follower = VehicleState {
            position: leader.position + b3d * a,
            velocity: leader.velocity + b3d * b,
            attitude: leader.attitude,
            angular_velocity: leader.angular_velocity,
        };
        let out = c.evaluate(&follower, &reference).unwrap();
        let d = out.diagnostics;
        prop_assert!((d.virtual_control.normalize() - b3d).norm() < 1e-12);
        // R_c = R_d to round-off (a few ulps of unit vectors).
        let diff = (d.intermediate_attitude.matrix() - leader.attitude.matrix()).amax();
        prop_assert!(diff < 1e-12, "|R_c - R_d| = {diff:e}");
    }

    /// (21)–(22): `f_d − m(k1+k2) ≤ f ≤ f_d + m(k1+k2)`; and `R_c` is a rotation whose
    /// third column is `F/‖F‖` (5); `E`, `V_p` (14) are consistent with their definitions;
    /// for a real leader the Remark 4 fallback is never needed
    /// (`‖b3c × b1d‖ ≥ √(1 − (m(k1+k2)/f_d)²)`).
    #[test]
    fn thrust_bounds_and_diagnostics(
        leader in state(50.0, 5.0, 1.0),
        follower in state(200.0, 50.0, 3.0),
        f_d in 43.3f64..100.0,
        f_dot in -5.0f64..5.0,
        tau in vec3(1.0),
    ) {
        let p = params();
        let c = controller();
        let reference = TrackingReference::from_leader(&p, &leader, &leader_inputs(f_d, f_dot, 0.0, tau));
        let out = match c.evaluate(&follower, &reference) {
            Ok(o) => o,
            Err(vtol_control::ControlError::OutsideDomain { .. }) => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        let bound = p.mass() * (c.gains().k1 + c.gains().k2);
        let f = out.inputs.thrust;
        // 1e-12 relative slack for round-off in ‖F‖.
        prop_assert!(f >= (f_d - bound) * (1.0 - 1e-12) && f <= (f_d + bound) * (1.0 + 1e-12), "f = {f}");
        let d = out.diagnostics;
        let rc = d.intermediate_attitude.matrix();
        prop_assert!((rc.transpose() * rc - Matrix3::identity()).amax() < 1e-12);
        prop_assert!((rc.determinant() - 1.0).abs() < 1e-12);
        prop_assert!((rc.column(2) - d.virtual_control / d.virtual_control.norm()).norm() < 1e-12);
        prop_assert!((f - p.mass() * d.virtual_control.norm()).abs() < 1e-12 * f);
        let e = rc.transpose() * follower.attitude.matrix();
        prop_assert!((d.attitude_error.matrix() - e).amax() < 1e-12);
        let ep = follower.position - leader.position;
        let ev = follower.velocity - leader.velocity;
        let v_p = c.gains().k1 * ((1.0 + ep.norm_squared()).sqrt() - 1.0) + 0.5 * ev.norm_squared();
        prop_assert!((d.v_p - v_p).abs() <= 1e-12 * (1.0 + v_p));
        let s_min = (1.0 - (bound / f_d).powi(2)).sqrt();
        let cross = rc.column(2).cross(&(leader.attitude * Vector3::x())).norm();
        prop_assert!(cross >= s_min - 1e-12, "|b3c x b1d| = {cross} < {s_min}");
        prop_assert!(!d.heading_fallback);
    }

    /// `from_leader`'s analytic `ȧ_ff, ä_ff, ḃ1d, b̈1d` against central differences along
    /// the leader's own motion (2) (RK4, h = 1e-4: O(h²) ≈ 1e-8 relative truncation).
    #[test]
    fn from_leader_derivatives_match_finite_differences(
        leader in state(10.0, 5.0, 1.5),
        f0 in 20.0f64..80.0,
        f1 in -5.0f64..5.0,
        f2 in -5.0f64..5.0,
        tau in vec3(1.0),
    ) {
        let p = params();
        let h = 1e-4;
        // f(t) = f0 + f1 t + f2 t²/2, constant torque.
        let inputs = |t: f64| leader_inputs(f0 + f1 * t + 0.5 * f2 * t * t, f1 + f2 * t, f2, tau);
        let mut s = leader;
        let mut refs = Vec::new();
        for k in 0..3 {
            let t = k as f64 * h;
            refs.push(TrackingReference::from_leader(&p, &s, &inputs(t)));
            s = vtol_dynamics::step(Method::Rk4, &p, &s, t, h, |t, _| {
                Ok::<_, core::convert::Infallible>(inputs(t).inputs())
            }).unwrap();
        }
        let (a, b, c) = (&refs[0], &refs[1], &refs[2]);
        let close = |fd: Vector3<f64>, exact: Vector3<f64>| (fd - exact).norm() <= 1e-6 * (1.0 + exact.norm());
        prop_assert!(close((c.feedforward - a.feedforward) / (2.0 * h), b.feedforward_dot));
        prop_assert!(close((c.feedforward_dot - a.feedforward_dot) / (2.0 * h), b.feedforward_ddot));
        prop_assert!(close((c.heading - a.heading) / (2.0 * h), b.heading_dot));
        prop_assert!(close((c.heading_dot - a.heading_dot) / (2.0 * h), b.heading_ddot));
        // v̇_d = g e3 − a_ff (2a).
        prop_assert!(close((c.velocity - a.velocity) / (2.0 * h), Vector3::z() * p.gravity() - b.feedforward));
    }
}

#[test]
fn set_point_reference_and_controller() {
    let p = params();
    let rd = vtol_so3::from_euler(0.0, 0.0, 1.2);
    let pd = Vector3::new(1.0, 2.0, -3.0);
    let r = TrackingReference::set_point(&p, pd, rd).unwrap();
    assert_eq!(r.position, pd);
    assert_eq!(r.velocity, Vector3::zeros());
    assert_eq!(r.feedforward, Vector3::new(0.0, 0.0, 10.0));
    assert!((r.heading - Vector3::new(1.2f64.cos(), 1.2f64.sin(), 0.0)).norm() < 1e-15);
    assert_eq!(
        r.feedforward_dot + r.feedforward_ddot + r.heading_dot + r.heading_ddot,
        Vector3::zeros()
    );
    let c = Controller::set_point(p, Gains::paper()).unwrap();
    assert_eq!(c.f_min(), p.mass() * p.gravity());
    // At the set point with R = R_d: hover thrust m g, zero torque, R_c = R_d.
    let out = c.evaluate(&VehicleState::at_rest(pd, rd), &r).unwrap();
    assert!((out.inputs.thrust - 43.4).abs() < 1e-12);
    assert!(out.inputs.torque.norm() < 1e-12);
    assert!((out.diagnostics.intermediate_attitude.matrix() - rd.matrix()).amax() < 1e-12);
    assert_eq!(out.thrust_dot, 0.0);
}

#[test]
fn rotor_command_realises_the_inputs() {
    let c = controller();
    let p = params();
    let reference = TrackingReference::from_leader(&p, &leader_vb(), &paper_leader_inputs());
    let follower = VehicleState::at_rest(
        Vector3::new(1.0, -1.0, 0.5),
        vtol_so3::from_euler(0.1, 0.0, 0.9),
    );
    let out = c.evaluate(&follower, &reference).unwrap();
    let mixer = QuadMixer::new(0.25, 0.02, 1e-5).unwrap();
    let cmd = out.rotor_command(&mixer).unwrap();
    assert!(!cmd.saturated);
    let back = mixer.mix(&cmd.thrusts);
    assert!((back.thrust - out.inputs.thrust).abs() < 1e-12 * out.inputs.thrust);
    assert!((back.torque - out.inputs.torque).norm() < 1e-12 * (1.0 + out.inputs.torque.norm()));
}

fn paper_leader_inputs() -> LeaderInputs<f64> {
    use vtol_dynamics::InputSchedule;
    paper_leader().inputs(0.0)
}
