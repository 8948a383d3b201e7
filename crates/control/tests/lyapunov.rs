//! Lyapunov functions (14), (19) along the closed loop: (20) `V̇_R = −α2‖e_ω‖²`, the error
//! dynamics (18), (15) `V_p` non-increasing when `R ≡ R_c`, and `V_R` non-increasing along
//! full closed-loop runs.
mod common;

use common::*;
use nalgebra::Vector3;
use proptest::prelude::*;
use vtol_control::TrackingReference;

/// Central-difference step. The truncation error is `O(h²)` and dominated by the fast
/// rates of `ω_c` in transients (measured worst relative error over the cases: 3e-5 at
/// h = 1e-4, 2e-6 at 2.5e-5, 4e-7 at 1e-5); round-off `~ε V/h ≈ 1e-11 V`. Tolerance 1e-5
/// (25× the worst measured case; mutation check: dropping `J ê_ω Eᵀω_c` from (16) gives
/// mismatches of 1e-2 relative and a rising `V_R`).
const H: f64 = 1e-5;

/// Lemma 4 needs `E(0)` in `D = {tr E > −1}`; the properties are sampled with a margin,
/// `1 + tr E ≥ 0.05` (attitude error below ~167°). At the boundary `Ψ` and `e_E` grow like
/// `1/(1 + tr E)`, so the finite-difference truncation error (∝ h²/(1 + tr E)³) and the
/// RK4 error both blow up: a draw with `1 + tr E = 1.2e-7` gave a 6e-4 relative mismatch
/// that is the difference quotient's, not the law's.
const DOMAIN_MARGIN: f64 = 0.05;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// (20) and (18) at random states: `V_R` and `e_ω` differentiated by central differences
    /// (step 1e-4, truncation O(h²)) along the true closed-loop dynamics (4b) under (16).
    #[test]
    fn v_r_dot_is_minus_alpha2_e_omega_squared(
        follower in state(30.0, 5.0, 2.0),
        leader_rate in vec3(0.5),
    ) {
        let c = controller();
        let p = params();
        let mut leader = leader_vb();
        leader.angular_velocity = leader_rate;
        let mut outs = Vec::new();
        let r = run(&c, &paper_leader(), leader, follower, H, 2, |s| outs.push(s.out));
        prop_assume!(r.is_ok());
        let (a, b, d) = (outs[0].diagnostics, outs[1].diagnostics, outs[2].diagnostics);
        prop_assume!(1.0 + a.attitude_error.matrix().trace() >= DOMAIN_MARGIN);
        let alpha2 = c.gains().alpha2;
        let fd = (d.v_r - a.v_r) / (2.0 * H);
        let expected = -alpha2 * b.e_omega.norm_squared();
        prop_assert!((fd - expected).abs() <= 1e-5 * (1.0 + expected.abs() + b.v_r),
            "V_R' = {fd:e}, -alpha2 |e_w|^2 = {expected:e}");
        // (18): J ė_ω = −α1 e_E − α2 e_ω.
        let j_e_omega_dot = p.inertia() * (d.e_omega - a.e_omega) / (2.0 * H);
        let rhs18 = -b.e_e * c.gains().alpha1 - b.e_omega * alpha2;
        prop_assert!((j_e_omega_dot - rhs18).norm() <= 1e-5 * (1.0 + rhs18.norm()),
            "J e_w' = {j_e_omega_dot:?}, (18) = {rhs18:?}");
    }

    /// (15): with `R ≡ R_c` (Δ = 0) the translational errors follow (9) with `F` applied
    /// along `b3c`, i.e. `v̇ = g e3 − F`; `V_p` (14) must never increase (RK4 at 5 ms, 20 s).
    #[test]
    fn v_p_never_increases_without_perturbation(
        p0 in vec3(100.0),
        v0 in vec3(10.0),
        amplitude in 0.0f64..2.0,
    ) {
        let c = controller();
        let g = params().gravity();
        let k1 = c.gains().k1;
        let reference = |t: f64| sway(amplitude, 0.5, g, t);
        let field = |t: f64, x: &[Vector3<f64>; 2]| {
            let f = c.virtual_control(&x[0], &x[1], &reference(t));
            [x[1], Vector3::z() * g - f]
        };
        let v_p = |t: f64, x: &[Vector3<f64>; 2]| {
            let r: TrackingReference<f64> = reference(t);
            let (ep, ev) = (x[0] - r.position, x[1] - r.velocity);
            k1 * ((1.0 + ep.norm_squared()).sqrt() - 1.0) + 0.5 * ev.norm_squared()
        };
        let dt = 0.005;
        let mut x = [p0, v0];
        let v_start = v_p(0.0, &x);
        let mut prev = v_start;
        let mut worst_rise = 0.0f64;
        for k in 0..4000 {
            let t = k as f64 * dt;
            let add = |x: &[Vector3<f64>; 2], k: &[Vector3<f64>; 2], s: f64| [x[0] + k[0] * s, x[1] + k[1] * s];
            let k1_ = field(t, &x);
            let k2_ = field(t + dt / 2.0, &add(&x, &k1_, dt / 2.0));
            let k3_ = field(t + dt / 2.0, &add(&x, &k2_, dt / 2.0));
            let k4_ = field(t + dt, &add(&x, &k3_, dt));
            for i in 0..2 {
                x[i] += (k1_[i] + k2_[i] * 2.0 + k3_[i] * 2.0 + k4_[i]) * (dt / 6.0);
            }
            let now = v_p(t + dt, &x);
            worst_rise = worst_rise.max(now - prev);
            prev = now;
        }
        prop_assert!(worst_rise <= 1e-9 * (1.0 + v_start), "V_p rose by {worst_rise:e}");
        prop_assert!(prev < v_start, "V_p must decrease overall");
    }

    /// `V_R` (19) never increases along full closed-loop runs (leader V-B, RK4 at 5 ms,
    /// 10 s) beyond the integrator's error.
    #[test]
    fn v_r_never_increases_along_closed_loop(
        follower in state(100.0, 5.0, 1.0),
    ) {
        let c = controller();
        let mut prev: Option<f64> = None;
        let mut start = 0.0;
        let mut worst_rise = 0.0f64;
        let mut start_trace = 3.0;
        let r = run(&c, &paper_leader(), leader_vb(), follower, 0.005, 2000, |s| {
            let v = s.out.diagnostics.v_r;
            match prev {
                Some(p) => worst_rise = worst_rise.max(v - p),
                None => {
                    start = v;
                    start_trace = s.out.diagnostics.attitude_error.matrix().trace();
                }
            }
            prev = Some(v);
        });
        prop_assume!(r.is_ok());
        prop_assume!(1.0 + start_trace >= DOMAIN_MARGIN);
        prop_assert!(worst_rise <= 1e-9 * (1.0 + start), "V_R rose by {worst_rise:e}");
    }
}
