//! The saturated-feedback variant of the Lee 2010 law (`LeeFeedback::Saturated`, see
//! `vtol_control::lee`, "Saturated feedback"): its translational Lyapunov function
//! `V_x = kx (√(1 + e_xᵀe_x) − 1) + ½ m e_vᵀe_v` and the decrease bound
//! `V̇_x ≤ −kv e_v·σ(e_v) + ‖e_v‖ ‖X‖ s(Ψ)`, the bound on `‖X‖`, the match with the linear
//! law at small errors, its closed-form rates, and convergence from large position errors.
mod lee_common;

use lee_common::*;
use nalgebra::Vector3;
use proptest::prelude::*;
use vtol_control::{LeeController, LeeFeedback, LeeOutput, TrackingReference};
use vtol_dynamics::VehicleState;

fn saturated() -> LeeController<f64> {
    lee_controller().with_feedback(LeeFeedback::Saturated)
}

/// `σ(x) = x/√(1 + xᵀx)`, written out here (not the crate's staged `Saturation`).
fn sigma(x: &Vector3<f64>) -> Vector3<f64> {
    x / (1.0 + x.norm_squared()).sqrt()
}

fn state(p: [f64; 3], v: [f64; 3], u: [f64; 3], w: [f64; 3]) -> VehicleState<f64> {
    VehicleState {
        position: Vector3::from(p),
        velocity: Vector3::from(v),
        attitude: vtol_so3::exp(&Vector3::from(u)),
        angular_velocity: Vector3::from(w),
    }
}

/// `V_x` of the module documentation.
fn v_x(law: &LeeController<f64>, s: &VehicleState<f64>, r: &TrackingReference<f64>) -> f64 {
    let g = law.gains();
    let e_x = s.position - r.position;
    let e_v = s.velocity - r.velocity;
    g.kx * ((1.0 + e_x.norm_squared()).sqrt() - 1.0)
        + 0.5 * law.params().mass() * e_v.norm_squared()
}

/// `V̇_x` along the dynamics (`m ė_v = m a_ff − f R e3`) with the law's `f`.
fn v_x_dot(
    law: &LeeController<f64>,
    s: &VehicleState<f64>,
    r: &TrackingReference<f64>,
    f: f64,
) -> f64 {
    let g = law.gains();
    let m = law.params().mass();
    let e_x = s.position - r.position;
    let e_v = s.velocity - r.velocity;
    let e_v_dot = r.feedforward - s.attitude.matrix().column(2) * (f / m);
    g.kx * sigma(&e_x).dot(&e_v) + m * e_v.dot(&e_v_dot)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// At any state (errors up to 300 m and 40 m/s, any attitude, any rate) and time on
    /// Lee's helix: `X = kx σ(e_x) + kv σ(e_v) + m a_ff`, `‖X‖ < kx + kv + m‖a_ff‖`,
    /// `f ≤ ‖X‖`, `V̇_x = −kv e_v·σ(e_v) + e_v·Δ` and `V̇_x ≤ −kv e_v·σ(e_v) + ‖e_v‖‖X‖s(Ψ)`.
    #[test]
    fn lyapunov_decrease_bound_holds_everywhere(
        p in prop::array::uniform3(-300.0f64..300.0),
        v in prop::array::uniform3(-40.0f64..40.0),
        u in prop::array::uniform3(-1.8f64..1.8),
        w in prop::array::uniform3(-10.0f64..10.0),
        t in 0.0f64..4.0,
    ) {
        let law = saturated();
        let g = *law.gains();
        let m = law.params().mass();
        let r = case1_reference(t);
        let s = state(p, v, u, w);
        let out = law.evaluate(&s, &r).unwrap();
        let e_x = s.position - r.position;
        let e_v = s.velocity - r.velocity;
        let x = out.diagnostics.thrust_vector;
        let expected = sigma(&e_x) * g.kx + sigma(&e_v) * g.kv + r.feedforward * m;
        // Round-off of a sum of three O(100 N) terms: 1e-12 relative.
        prop_assert!((x - expected).norm() <= 1e-12 * (1.0 + x.norm()));
        let x_bar = g.kx + g.kv + m * r.feedforward.norm();
        prop_assert!(x.norm() < x_bar);
        prop_assert!(x.norm() > m * r.feedforward.norm() - g.kx - g.kv);
        prop_assert!(out.inputs.thrust <= x.norm() * (1.0 + 1e-15));
        let b3 = s.attitude.matrix().column(2).into_owned();
        let delta = x - b3 * x.dot(&b3);
        let dissipation = -g.kv * e_v.dot(&sigma(&e_v));
        let vdot = v_x_dot(&law, &s, &r, out.inputs.thrust);
        // Both sides are O(‖e_v‖ X̄) ≈ 1e4; round-off 1e-12 relative to that scale.
        let scale = 1.0 + e_v.norm() * x_bar;
        prop_assert!((vdot - (dissipation + e_v.dot(&delta))).abs() <= 1e-12 * scale);
        let psi = out.diagnostics.psi;
        let s_psi = if psi <= 1.0 { (psi * (2.0 - psi)).max(0.0).sqrt() } else { 1.0 };
        prop_assert!(delta.norm() <= x.norm() * s_psi + 1e-12 * scale);
        prop_assert!(vdot <= dissipation + e_v.norm() * x.norm() * s_psi + 1e-12 * scale);
    }

    /// Small errors: `‖X_sat − X_lin‖ ≤ (kx‖e_x‖³ + kv‖e_v‖³)/2` (`‖σ(x) − x‖ ≤ ‖x‖³/2`), so
    /// both laws share their linearisation (the gain matching of the comparison relies on it).
    #[test]
    fn matches_the_linear_law_to_third_order(
        p in prop::array::uniform3(-1e-2f64..1e-2),
        v in prop::array::uniform3(-1e-2f64..1e-2),
        u in prop::array::uniform3(-0.5f64..0.5),
        t in 0.0f64..4.0,
    ) {
        let r = case1_reference(t);
        let mut s = state(p, v, u, [0.0; 3]);
        s.position += r.position;
        s.velocity += r.velocity;
        let lin = lee_controller().evaluate(&s, &r).unwrap();
        let sat = saturated().evaluate(&s, &r).unwrap();
        let g = *lee_controller().gains();
        let (ex, ev) = (Vector3::from(p).norm(), Vector3::from(v).norm());
        let bound = 0.5 * (g.kx * ex.powi(3) + g.kv * ev.powi(3));
        let dx = (lin.diagnostics.thrust_vector - sat.diagnostics.thrust_vector).norm();
        // The O(100 N) feed-forward adds 1e-13 N of round-off to each.
        prop_assert!(dx <= bound + 1e-12, "{dx:e} > {bound:e}");
        prop_assert!((lin.inputs.thrust - sat.inputs.thrust).abs() <= bound + 1e-12);
    }

    /// `Ω_d`, `Ω̇_d`, `ḟ`, `f̈` of the saturated law against finite differences along flown
    /// trajectories, with errors large enough (up to 30 m) that `σ` is far from linear.
    /// Tolerance and step as in `lee_rates.rs` (measured worst errors printed on failure).
    #[test]
    fn rates_match_finite_differences(
        p in prop::array::uniform3(-30.0f64..30.0),
        v in prop::array::uniform3(-5.0f64..5.0),
        u in prop::array::uniform3(-1.8f64..1.8),
        w in prop::array::uniform3(-3.0f64..3.0),
        t0 in 0.0f64..4.0,
    ) {
        const H: f64 = 2.5e-5;
        let mut outs: Vec<LeeOutput<f64>> = Vec::new();
        fly(&saturated(), |t| case1_reference(t0 + t), state(p, v, u, w), H, 12, |_, _, o| outs.push(*o)).unwrap();
        let e = fd_errors(&outs, H);
        for (name, e) in ["Omega_d", "Omega_d_dot", "f_dot", "f_ddot"].iter().zip(e) {
            prop_assert!(e < 1e-6, "{name} error {e:e}");
        }
    }
}

/// `V̇_x` of the formula against a finite difference of `V_x` along a flown trajectory from
/// a far start (so the law saturates): the formula is the derivative, not just algebra.
#[test]
fn lyapunov_derivative_matches_finite_differences() {
    let law = saturated();
    let s0 = state(
        [80.0, -60.0, 40.0],
        [3.0, 1.0, -2.0],
        [0.4, -0.3, 0.2],
        [0.5, 0.2, -0.1],
    );
    let h = 1e-4;
    let mut samples = Vec::new();
    fly(&law, case1_reference, s0, h, 200, |t, s, o| {
        let r = case1_reference(t);
        samples.push((v_x(&law, s, &r), v_x_dot(&law, s, &r, o.inputs.thrust)));
    })
    .unwrap();
    let mut worst = 0.0f64;
    for w in samples.windows(3) {
        let fd = (w[2].0 - w[0].0) / (2.0 * h);
        worst = worst.max((fd - w[1].1).abs() / (1.0 + w[1].1.abs()));
    }
    // Central difference: O(h²) ≈ 1e-8 truncation, ε V/h ≈ 1e-9 round-off (V ≈ 2e3).
    assert!(worst < 1e-5, "worst relative error {worst:e}");
}

/// From random initial conditions with position errors up to 150 m (where Lee's linear law
/// commands kilonewtons) and the attitude in Proposition 1's region, the saturated law with
/// `kx + kv < m‖a_ff‖` (here `kx = 5m`, `kv = 3m` against `g = 9.81`: `X` never vanishes)
/// returns to hover within 90 s, with `m‖a_ff‖ − kx − kv ≤ ‖X‖ < kx + kv + m‖a_ff‖`.
#[test]
fn converges_from_large_position_errors() {
    let p = lee_params();
    let m = p.mass();
    let mut g = vtol_control::LeeGains::lee2010(m);
    (g.kx, g.kv) = (5.0 * m, 3.0 * m);
    let law = LeeController::new(p, g)
        .unwrap()
        .with_feedback(LeeFeedback::Saturated);
    let mg = m * p.gravity();
    let mut rng = Rng(0x5EED_1EE5);
    let (mut kept, mut converged) = (0, 0);
    let (mut x_min, mut x_max) = (f64::INFINITY, 0.0f64);
    for _ in 0..40 {
        let r0 = case2_reference(0.0);
        let attitude = vtol_so3::exp(&(rng.unit() * rng.range(0.0, 2.5)));
        let mut s =
            VehicleState::at_rest(r0.position + rng.unit() * rng.range(50.0, 150.0), attitude);
        s.velocity = rng.vec3(5.0);
        s.angular_velocity = rng.vec3(1.0);
        let d = law.evaluate(&s, &r0).unwrap().diagnostics;
        if !vtol_control::lee::in_attraction_region(&p, &g, d.psi, &d.e_omega) {
            continue;
        }
        kept += 1;
        let mut last = f64::INFINITY;
        let end = fly(&law, case2_reference, s, 0.01, 9000, |t, s, o| {
            let x = o.diagnostics.thrust_vector.norm();
            (x_min, x_max) = (x_min.min(x), x_max.max(x));
            last = (s.position - case2_reference(t).position).norm();
        });
        if end.is_ok() && last < 1e-2 {
            converged += 1;
        }
    }
    println!("kept {kept} of 40, converged {converged}, ‖X‖ in [{x_min:.2}, {x_max:.2}] N");
    assert!(kept >= 20, "only {kept} initial conditions in the region");
    assert_eq!(converged, kept);
    assert!(x_min >= mg - g.kx - g.kv && x_max < mg + g.kx + g.kv);
}
