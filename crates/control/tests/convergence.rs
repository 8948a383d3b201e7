//! Theorem 1 / Corollary 1: from random initial conditions in D (positions up to 100 m
//! away, any attitude with `tr E > −1 + 0.1`), the closed loop converges to the paper's
//! moving V-B leader and to a fixed set point.
mod common;

use common::*;
use nalgebra::Vector3;
use proptest::prelude::*;
use vtol_control::{Controller, Gains, TrackingReference};
use vtol_dynamics::{ConstantSchedule, VehicleState};

const DT: f64 = 0.005;
/// Horizon.
const T_END: f64 = 130.0;
/// All of ‖e_p‖ (m), ‖e_v‖ (m/s), the attitude angle to the reference (rad) and the rate
/// error (rad/s) must be below this from `T_CONVERGED` on. Measured over 48 random cases
/// (positions up to 100 m): the last violation came at 25–75 s (the paper's gains; ‖e_p‖
/// first grows to a few hundred m while `σ` saturates the correction), so 110 s leaves
/// margin while a non-converging loop fails.
const TOL: f64 = 1e-3;
const T_CONVERGED: f64 = 110.0;

/// Runs to `T_END` and returns the last time any error exceeded `TOL`.
fn last_violation(
    controller: &Controller<f64>,
    leader_schedule: &impl Leader,
    leader: VehicleState<f64>,
    follower: VehicleState<f64>,
) -> Result<f64, String> {
    let mut last = 0.0;
    run(
        controller,
        leader_schedule,
        leader,
        follower,
        DT,
        (T_END / DT) as usize,
        |s| {
            let d = &s.out.diagnostics;
            let angle = vtol_so3::distance(&s.leader.attitude, &s.follower.attitude);
            let rate = (s.follower.angular_velocity - s.leader.angular_velocity).norm();
            let worst = d
                .position_error
                .norm()
                .max(d.velocity_error.norm())
                .max(angle)
                .max(rate);
            if worst >= TOL {
                last = s.t;
            }
        },
    )
    .map_err(|e| e.to_string())?;
    Ok(last)
}

fn initial(
    p: Vector3<f64>,
    v: Vector3<f64>,
    r: nalgebra::Rotation3<f64>,
    w: Vector3<f64>,
) -> VehicleState<f64> {
    VehicleState {
        position: p,
        velocity: v,
        attitude: r,
        angular_velocity: w,
    }
}

/// An offset of length up to 100 m in any direction.
fn offset() -> impl Strategy<Value = Vector3<f64>> {
    (vec3(1.0), 1.0f64..100.0).prop_filter_map("nonzero direction", |(u, r)| {
        (u.norm() > 1e-3).then(|| u.normalize() * r)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Theorem 1 with the V-B leader (f = 43.3 N, sinusoidal torque, v0 = [0.45, 0.55, 0.5],
    /// Θ0 = [0, 0, π/3]).
    #[test]
    fn converges_to_moving_leader(
        p in offset(), v in vec3(3.0), r in rotation(), w in vec3(1.0),
    ) {
        let c = controller();
        let leader = leader_vb();
        let follower = initial(leader.position + p, v, r, w);
        // Initial condition in D with a margin (Lemma 4).
        let reference = TrackingReference::from_leader(&params(), &leader, &paper_leader_at0());
        let out = c.evaluate(&follower, &reference);
        prop_assume!(matches!(out, Ok(ref o) if o.diagnostics.attitude_error.matrix().trace() > -0.9));
        let last = last_violation(&c, &paper_leader(), leader, follower).map_err(TestCaseError::fail)?;
        prop_assert!(last < T_CONVERGED, "errors above {TOL} until t = {last} s");
    }

    /// Corollary 1 with a fixed set point (random yaw, `R_d e3 = e3`, `f_d = m g`).
    #[test]
    fn converges_to_set_point(
        p in offset(), v in vec3(3.0), r in rotation(), w in vec3(1.0),
        yaw in -3.1f64..3.1,
    ) {
        let pa = params();
        let c = Controller::set_point(pa, Gains::paper()).unwrap();
        let rd = vtol_so3::from_euler(0.0, 0.0, yaw);
        let pd = Vector3::new(0.0, 0.0, -10.0);
        let leader = VehicleState::at_rest(pd, rd);
        let hover = ConstantSchedule::hover(&pa);
        let reference = TrackingReference::set_point(&pa, pd, rd).unwrap();
        let follower = initial(pd + p, v, r, w);
        let out = c.evaluate(&follower, &reference);
        prop_assume!(matches!(out, Ok(ref o) if o.diagnostics.attitude_error.matrix().trace() > -0.9));
        // The hovering leader (2) with f = m g, τ = 0 is exactly the set point.
        let last = last_violation(&c, &hover, leader, follower).map_err(TestCaseError::fail)?;
        prop_assert!(last < T_CONVERGED, "errors above {TOL} until t = {last} s");
    }
}

fn paper_leader_at0() -> vtol_dynamics::LeaderInputs<f64> {
    use vtol_dynamics::InputSchedule;
    paper_leader().inputs(0.0)
}
