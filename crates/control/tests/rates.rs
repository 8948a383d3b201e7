//! `ω_c`, `ω̇_c` (closed form) against central finite differences of `R_c` and `ω_c` along
//! short closed-loop trajectories — the strongest check of the closed form.
mod common;

use common::*;
use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use vtol_control::ControlOutput;
use vtol_dynamics::VehicleState;

/// Step of the central differences. Plain central differences have an `O(h²)` truncation
/// error, which the fast rates of `ω_c` in transients and in the blending zone (where
/// `ω_c ~ 1/‖b3c × b1d‖`) make large (measured: up to 3e-5 relative at h = 1e-4). Richardson
/// extrapolation of the steps h and 2h, `(4 D_h − D_2h)/3`, cancels the `h²` term, leaving
/// `O(h⁴)`; round-off is `~ε‖ω_c‖/h ≈ 1e-10` relative. Worst `ω̇_c` error measured over
/// 3000 cases of both properties: 6.4e-6 at h = 1e-4 (rare fast transients; two such cases
/// are kept in `rates.proptest-regressions`), 3.6e-7 at 5e-5, 1.5e-8 at 2.5e-5 (the `h⁴`
/// scaling), hence h = 2.5e-5 and the tolerance 1e-6.
/// Mutation check: dropping `(f/m) R ω̂ e3` from `ë_v` in the law makes both property tests
/// fail with `ω̇_c` errors ≥ 5e-5 even on the shrunk minimal cases.
const H: f64 = 2.5e-5;

/// Max relative errors (scaled by `1 + ‖·‖` of the analytic value) over the samples of one
/// run of `ω_c` against the extrapolated central differences of
/// `log(R_c(t−h)ᵀ R_c(t+h))/(2h)` and of `ω̇_c` against those of `ω_c`.
fn fd_errors(outs: &[ControlOutput<f64>]) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for w in outs.windows(5) {
        let d: Vec<_> = w.iter().map(|o| o.diagnostics).collect();
        let rot = |a: usize, b: usize, k: f64| {
            let ra: Rotation3<f64> = d[a].intermediate_attitude;
            vtol_so3::log(&(ra.transpose() * d[b].intermediate_attitude)) / (2.0 * k * H)
        };
        let rate = |a: usize, b: usize, k: f64| (d[b].omega_c - d[a].omega_c) / (2.0 * k * H);
        let fd_omega = (rot(1, 3, 1.0) * 4.0 - rot(0, 4, 2.0)) / 3.0;
        let fd_omega_dot = (rate(1, 3, 1.0) * 4.0 - rate(0, 4, 2.0)) / 3.0;
        let mid = &d[2];
        worst.0 = worst
            .0
            .max((fd_omega - mid.omega_c).norm() / (1.0 + mid.omega_c.norm()));
        worst.1 = worst
            .1
            .max((fd_omega_dot - mid.omega_c_dot).norm() / (1.0 + mid.omega_c_dot.norm()));
    }
    worst
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Following the V-B leader (reference from the leader's stage state, from_leader).
    #[test]
    fn omega_c_matches_finite_differences_leader(
        follower in state(20.0, 5.0, 2.0),
        leader_rate in vec3(0.5),
    ) {
        let c = controller();
        let mut leader = leader_vb();
        leader.angular_velocity = leader_rate;
        let mut outs = Vec::new();
        let r = run(&c, &paper_leader(), leader, follower, H, 12, |s| outs.push(s.out));
        prop_assume!(r.is_ok()); // states outside D are rejected (tested elsewhere)
        let (e1, e2) = fd_errors(&outs);
        prop_assert!(e1 < 1e-6, "omega_c error {e1:e}");
        prop_assert!(e2 < 1e-6, "omega_c_dot error {e2:e}");
    }

    /// In the Remark 4 blending zone (heading 0.02..0.06 rad from e3, b3c within ~0.03 of e3): the blended
    /// R_c is C², and ω_c, ω̇_c must still be its exact rates.
    #[test]
    fn omega_c_matches_finite_differences_in_blending_zone(
        dp in vec3(0.02),
        dv in vec3(0.02),
        tilt in vec3(0.05),
        rate in vec3(0.5),
        beta in 0.02f64..0.06,
        t0 in 0.0f64..6.0,
    ) {
        let c = controller();
        let g = params().gravity();
        let reference = |t: f64| sway(0.2, beta, g, t0 + t);
        let r0 = reference(0.0);
        let follower = VehicleState {
            position: r0.position + dp,
            velocity: r0.velocity + dv,
            attitude: vtol_so3::exp(&tilt),
            angular_velocity: rate,
        };
        let mut outs = Vec::new();
        let mut fallback = true;
        run_analytic(&c, reference, follower, H, 12, |_, _, o| {
            fallback &= o.diagnostics.heading_fallback;
            outs.push(*o);
        }).unwrap();
        prop_assert!(fallback, "the run must stay in the blending zone");
        let (e1, e2) = fd_errors(&outs);
        prop_assert!(e1 < 1e-6, "omega_c error {e1:e}");
        prop_assert!(e2 < 1e-6, "omega_c_dot error {e2:e}");
    }
}

/// Outside the blending zone the same analytic reference must not flag the fallback.
#[test]
fn no_fallback_away_from_parallel() {
    let c = controller();
    let g = params().gravity();
    let s = VehicleState::at_rest(Vector3::zeros(), Rotation3::identity());
    for beta in [0.2, 0.5, 1.0, 1.5] {
        let o = c.evaluate(&s, &sway(0.2, beta, g, 0.3)).unwrap();
        assert!(!o.diagnostics.heading_fallback, "beta = {beta}");
    }
}
