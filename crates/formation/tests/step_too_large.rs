//! A follower spinning far too fast for the step makes `Formation::step` fail with the
//! integrator's `StepTooLarge` naming that follower, instead of running on with absurd
//! (finite) numbers; the formation is left as it was.

use nalgebra::Vector3;
use vtol_dynamics::DynamicsError;
use vtol_formation::{Formation, FormationError, layered_swarm};

/// The 13-follower, 6-level swarm of the reported blow-up (layers of width 3), with
/// follower `fast` given `‖ω‖ = 1000 rad/s`: at dt = 10 ms its first RK4 stage increment
/// is already `‖Θ‖ = (dt/2) ‖ω‖ = 5 rad > π`, while every other follower starts at rest.
fn swarm_with_fast(fast: usize) -> Formation<f64> {
    let mut cfg = layered_swarm(13, 3, 4, 7).unwrap();
    assert_eq!(cfg.graph.level_count(), 6, "the reported 6-level DAG");
    cfg.followers[fast - 1].angular_velocity = Vector3::new(600.0, 0.0, 800.0);
    Formation::new(cfg).unwrap()
}

/// `(FormationError::Dynamics.vehicle, the source's vehicle, ‖Θ‖)`.
fn step_error(f: &mut Formation<f64>) -> (Option<usize>, usize, f64) {
    match f.step(0.01) {
        Err(FormationError::Dynamics {
            vehicle,
            source:
                DynamicsError::StepTooLarge {
                    vehicle: v,
                    angle_rad,
                    dt,
                },
        }) => {
            assert_eq!(dt, 0.01);
            (vehicle, v, angle_rad)
        }
        other => panic!("expected Dynamics(StepTooLarge), got {other:?}"),
    }
}

#[test]
fn absurd_follower_spin_names_the_follower() {
    for fast in [1, 7, 13] {
        let mut f = swarm_with_fast(fast);
        let (states, t) = (f.states().to_vec(), f.time());
        let (_, vehicle, angle) = step_error(&mut f);
        // The stepper's index is the formation's vehicle number (leader 0, follower i at i).
        assert_eq!(vehicle, fast);
        // Stage 1: Θ = (dt/2) ω exactly (Θ = 0 at stage 0, J_r⁻¹(0) = I), 5 rad.
        assert!((angle - 5.0).abs() < 1e-12, "|Θ| = {angle}");
        assert_eq!(f.states(), &states[..], "states must be left unchanged");
        assert_eq!(f.time(), t);
    }
    // The same swarm without the spin steps on.
    let mut f = Formation::new(layered_swarm(13, 3, 4, 7).unwrap()).unwrap();
    f.step(0.01).unwrap();
}

/// `FormationError::Dynamics { vehicle }` names the follower too (not only its `source`).
#[test]
fn absurd_follower_spin_sets_the_error_vehicle() {
    for fast in [1, 7, 13] {
        let (vehicle, _, _) = step_error(&mut swarm_with_fast(fast));
        assert_eq!(vehicle, Some(fast));
    }
}
