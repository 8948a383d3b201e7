//! The thrust-bound certification (`vtol_formation::certify`): the deviation inequality
//! checked against the control law's own formulas ((11), (5), (33)) with random
//! saturations and attitude errors on random layered DAGs, the paper's gains not certified
//! beyond level 1, per-level gains that certify every follower at depths 2–10, and the
//! certificate against a simulated formation.

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::Vector3;
use proptest::prelude::*;
use vtol_control::{Controller, Gains};
use vtol_dynamics::VehicleState;
use vtol_formation::certify::{
    CertifyConfig, chord, design_level_gains, follower_gains, propagate, published_deviation,
    thrust_axis_error,
};
use vtol_formation::{
    Formation, LambdaConfig, certify, flying_leader, gamma_weights, lambda_weights, layered,
};
use vtol_so3::exp;

mod common;
use common::{grid_offsets, random_lambda};

const M: f64 = 4.34;
static SIMULATED: AtomicUsize = AtomicUsize::new(0);
const SIM_CASES: u32 = 6;

fn config(theta_e: f64, gain_sum: f64) -> CertifyConfig {
    CertifyConfig {
        mass: M,
        leader_thrust: (43.3, 43.3),
        attitude_error: theta_e,
        gain_sum: vec![gain_sum, gain_sum],
    }
}

/// A unit vector at angle `angle` from `e3`, azimuth `az`.
fn tilted(angle: f64, az: f64) -> Vector3<f64> {
    Vector3::new(angle.sin() * az.cos(), angle.sin() * az.sin(), angle.cos())
}

/// `u` rotated by `angle` towards the direction of azimuth `az` about it.
fn turned(u: &Vector3<f64>, angle: f64, az: f64) -> Vector3<f64> {
    let helper = if u.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let a = u.cross(&helper).normalize();
    let b = u.cross(&a);
    u * angle.cos() + (a * az.cos() + b * az.sin()) * angle.sin()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Soundness of the deviation inequality on every follower of a random layered DAG:
    /// each follower commands `F = a_ff + k1 σ_p + k2 σ_v` with random `‖σ‖ < 1` (biased
    /// towards 1, the worst case), thrust `m‖F‖` along an axis within a random
    /// `θ ≤ θ_E` of `F/‖F‖`, and its children sum what it applies with `γ` (33); the
    /// leader's thrust vector has any direction. Then `‖m a_ff − T_0‖ ≤ Δ`,
    /// `m‖a_ff‖ ∈ [f_lo, f_hi]` and the angle from the leader's axis is at most `ψ`
    /// (relative 1e-12: sums of a few dozen O(10) terms).
    #[test]
    fn deviation_bound_holds(
        followers in 2usize..30,
        width in 1usize..4,
        seed in any::<u64>(),
        lambdas in prop::collection::vec(0.05..0.95f64, 16),
        theta_e in 0.0..0.3f64,
        gain_sums in prop::collection::vec(0.05..8.0f64, 12),
        leader_axis in (0.0..3.2f64, 0.0..6.3f64),
        draws in prop::collection::vec(
            ((0.0..1.0f64, 0.0..3.2f64, 0.0..6.3f64), (0.0..1.0f64, 0.0..3.2f64, 0.0..6.3f64), (0.0..1.0f64, 0.0..6.3f64)),
            30,
        ),
    ) {
        let graph = layered(followers, width, 3, seed).unwrap();
        let gamma = gamma_weights(&lambda_weights(&graph, &random_lambda(&graph, &lambdas)).unwrap());
        let mut cfg = config(theta_e, 1.0);
        cfg.gain_sum = gain_sums.clone();
        let cert = certify(&graph, &gamma, &cfg).unwrap();
        prop_assert_eq!(cert.followers.len(), followers);
        let t0 = tilted(leader_axis.0, leader_axis.1) * 43.3;
        let mut applied = vec![Vector3::zeros(); followers + 1];
        applied[0] = t0;
        let mut checked = 0;
        for &i in graph.topological_order() {
            if i == 0 {
                continue;
            }
            let c = &cert.followers[i - 1];
            let a_ff: Vector3<f64> = graph
                .parents(i)
                .iter()
                .zip(gamma.row(i))
                .map(|(&j, &g)| applied[j] * (g / M))
                .sum();
            let ma = a_ff * M;
            let tol = 1e-12 * (1.0 + c.thrust_upper);
            prop_assert!((ma - t0).norm() <= c.deviation + tol, "follower {i}: {} > {}", (ma - t0).norm(), c.deviation);
            prop_assert!(ma.norm() >= c.thrust_lower - tol && ma.norm() <= c.thrust_upper + tol);
            if c.deviation < 43.3 {
                // atan2, not acos: acos(1 − ε) ≈ √(2ε) would read round-off as 1.5e-8 rad.
                let angle = ma.cross(&t0).norm().atan2(ma.dot(&t0));
                prop_assert!(angle <= c.feedforward_tilt + 1e-9, "{angle} > {}", c.feedforward_tilt);
            }
            // (11) with saturations of norm 1 − u³ (close to 1 mostly), k1 : k2 = 5 : 3.
            let s = c.bound / M;
            let ((u1, a1, z1), (u2, a2, z2), (v, az)) = draws[(i - 1) % draws.len()];
            let sigma_p = tilted(a1, z1) * (1.0 - u1 * u1 * u1);
            let sigma_v = tilted(a2, z2) * (1.0 - u2 * u2 * u2);
            let f = a_ff + sigma_p * (0.625 * s) + sigma_v * (0.375 * s);
            let thrust = M * f.norm();
            let axis = turned(&f.normalize(), theta_e * (1.0 - v * v), az);
            applied[i] = axis * thrust;
            checked += 1;
        }
        prop_assert_eq!(checked, followers);
    }

    /// The per-depth certified margin: on random layered DAGs of depth 2–10 and width
    /// 2–3 with random λ, `θ_E ≤ 2°` and `κ ∈ [0.2, 0.8]`, `design_level_gains` always
    /// finds gains (no case is skipped) that certify every follower with margin at least
    /// `κ f_lo > 0`, never exceed the paper's, keep `k1 : k2` and `α1, α2`, and cannot be
    /// raised: 0.1 % more on the deepest level below the paper's loses `κ` somewhere.
    #[test]
    fn designed_gains_certify_every_depth(
        depth in 2usize..=10,
        width in 2usize..=3,
        seed in any::<u64>(),
        lambdas in prop::collection::vec(0.2..0.8f64, 16),
        theta_deg in 0.0..2.0f64,
        keep in 0.2..0.8f64,
    ) {
        let graph = layered(depth * width, width, 3, seed).unwrap();
        prop_assert_eq!(graph.level_count() - 1, depth);
        let gamma = gamma_weights(&lambda_weights(&graph, &random_lambda(&graph, &lambdas)).unwrap());
        let base = Gains::paper();
        let mut cfg = config(theta_deg.to_radians(), base.k1 + base.k2);
        let gains = design_level_gains(&graph, &gamma, &cfg, &base, keep).unwrap();
        prop_assert_eq!(gains.len(), depth + 1);
        for g in &gains {
            prop_assert!(g.k1 <= base.k1 && g.k2 <= base.k2 && g.k1 > 0.0);
            prop_assert!((g.k1 / g.k2 - base.k1 / base.k2).abs() < 1e-12);
            prop_assert_eq!((g.alpha1, g.alpha2), (base.alpha1, base.alpha2));
        }
        cfg.gain_sum = gains.iter().map(|g| g.k1 + g.k2).collect();
        let cert = certify(&graph, &gamma, &cfg).unwrap();
        prop_assert_eq!(cert.followers.iter().map(|c| c.level).max(), Some(depth));
        for c in &cert.followers {
            prop_assert!(c.margin >= keep * c.thrust_lower * (1.0 - 1e-12) && c.margin > 0.0,
                "follower {} level {}: margin {} of {}", c.node, c.level, c.margin, c.thrust_lower);
        }
        prop_assert!(cert.certified() && cert.warnings().is_empty());
        if cfg.gain_sum[depth] < 0.999 * (base.k1 + base.k2) {
            cfg.gain_sum[depth] *= 1.001;
            let raised = certify(&graph, &gamma, &cfg).unwrap();
            prop_assert!(raised.followers.iter().any(|c| c.margin < keep * c.thrust_lower));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(SIM_CASES))]

    /// The certificate against the simulated formation (Section V-B's leader, exact
    /// kinematics, RK4 at 1 ms, 0.5 s): depth 2–3, width 2–3, followers starting 1 m and
    /// at most 2° from their slots at rest, each flying its level's designed gains
    /// (`θ_E` = 20°, `κ` = 0.5). At every step at which every follower's thrust-axis
    /// error `∠(R e3, b3c)` has stayed within `θ_E` so far (the certificate's hypothesis),
    /// every reference thrust is at least the certified `f_lo`. Round-off 1e-9 N: norms of
    /// sums of O(10) N. Run (once) by `simulated_runs_kept_enough_cases`, which counts.
    fn certificate_holds_in_simulation(
        depth in 2usize..=3,
        width in 2usize..=3,
        seed in any::<u64>(),
        lambdas in prop::collection::vec(0.2..0.8f64, 16),
        errors in prop::collection::vec(((-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)), 9),
    ) {
        let n = depth * width;
        let graph = layered(n, width, 3, seed).unwrap();
        let lambda = random_lambda(&graph, &lambdas);
        let gamma = gamma_weights(&lambda_weights(&graph, &lambda).unwrap());
        let theta_e = 20f64.to_radians();
        let base = Gains::paper();
        let mut cfg = config(theta_e, 8.0);
        let levels = design_level_gains(&graph, &gamma, &cfg, &base, 0.5).unwrap();
        cfg.gain_sum = levels.iter().map(|g| g.k1 + g.k2).collect();
        let cert = certify(&graph, &gamma, &cfg).unwrap();
        prop_assert!(cert.certified());
        let offsets = grid_offsets(n, width);
        let states = offsets
            .iter()
            .zip(&errors)
            .map(|(d, (dp, axis))| {
                let dp = Vector3::new(dp.0, dp.1, dp.2);
                let axis = Vector3::new(axis.0, axis.1, axis.2);
                let rot = exp(&(axis.normalize() * (axis.norm().min(1.0) * 2f64.to_radians())));
                VehicleState::at_rest(d + dp.normalize(), rot)
            })
            .collect();
        let mut config = flying_leader(graph.clone(), states, offsets);
        config.lambda = lambda;
        config.kinematics = vtol_formation::KinematicsMode::Exact;
        let laws = follower_gains(&graph, &levels)
            .into_iter()
            .map(|g| Controller::new(config.params, g, config.f_min).unwrap())
            .collect();
        let mut f = Formation::with_follower_laws(config, laws, None).unwrap();
        let mut within = true;
        let mut held = 0;
        for _ in 0..500 {
            for i in 1..=n {
                let out = f.output(i).unwrap().unwrap();
                within &= thrust_axis_error(&out.diagnostics.attitude_error) <= theta_e;
            }
            if !within {
                break;
            }
            for (c, vl) in cert.followers.iter().zip(f.virtual_leaders()) {
                prop_assert!(M * vl.feedforward.norm() >= c.thrust_lower - 1e-9,
                    "follower {}: {} < {}", c.node, M * vl.feedforward.norm(), c.thrust_lower);
            }
            held += 1;
            f.step(1e-3).unwrap();
        }
        if held == 500 {
            SIMULATED.fetch_add(1, Ordering::Relaxed);
        }
    }
}

#[test]
fn simulated_runs_kept_enough_cases() {
    certificate_holds_in_simulation();
    let kept = SIMULATED.load(Ordering::Relaxed);
    println!("hypothesis held over the whole window in {kept} of {SIM_CASES}");
    // Starting 1 m and 2° from the slot, the thrust axes stay well inside 20° of their
    // commands over 0.5 s; a case counts only when the hypothesis held at every step (the
    // file's saved regression seeds run too). At least half must.
    assert!(
        kept >= SIM_CASES as usize / 2,
        "hypothesis held over the whole window in {kept} of {SIM_CASES}"
    );
}

/// With the paper's gains (`m(k1+k2) = 34.72 N`, `f0 = 43.3 N`) level 1 is certified
/// (margin `43.3 − 34.72 = 8.58 N`, the leader's thrust is the reference), level 2 is not:
/// its parents' thrust vectors may stray `34.72 N` from the leader's, leaving `8.58 N`.
/// The warnings name the followers.
#[test]
fn paper_gains_certify_level_one_only() {
    let graph = layered(6, 2, 1, 1).unwrap();
    let gamma = gamma_weights(&lambda_weights(&graph, &LambdaConfig::default()).unwrap());
    let cert = certify(&graph, &gamma, &config(0.0, 8.0)).unwrap();
    for c in &cert.followers {
        if c.level == 1 {
            assert!((c.margin - (43.3 - 34.72)).abs() < 1e-9, "{c:?}");
        } else {
            assert!(
                c.thrust_lower <= 43.3 - 34.72 + 1e-9 && c.margin < 0.0,
                "{c:?}"
            );
        }
    }
    let deep = cert.followers.iter().filter(|c| c.level >= 2).count();
    assert!(deep >= 2);
    let warnings = cert.warnings();
    assert_eq!(warnings.len(), deep);
    assert!(warnings[0].contains("not certified") && warnings[0].contains("34.720"));
}

/// Validation: bad parameters are refused with the field named; a `θ_E` whose losses
/// alone exhaust the leader's thrust is refused by the design, naming `attitude_error`.
#[test]
fn bad_parameters_are_named() {
    let graph = layered(3, 1, 3, 0).unwrap();
    let gamma = gamma_weights(&lambda_weights(&graph, &LambdaConfig::default()).unwrap());
    let mut cfg = config(0.0, 8.0);
    cfg.attitude_error = 4.0;
    let err = certify(&graph, &gamma, &cfg).unwrap_err().to_string();
    assert!(err.contains("attitude_error"), "{err}");
    let mut cfg = config(0.0, 8.0);
    cfg.gain_sum = vec![8.0];
    let err = certify(&graph, &gamma, &cfg).unwrap_err().to_string();
    assert!(err.contains("gain_sum"), "{err}");
    let err = design_level_gains(&graph, &gamma, &config(0.0, 8.0), &Gains::paper(), 1.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("keep"), "{err}");
    // A chain of 3 at θ_E = 90°: c_E = √2, level 2 already loses √2 · 43.3 N > 43.3 N.
    let err = design_level_gains(
        &graph,
        &gamma,
        &config(std::f64::consts::FRAC_PI_2, 8.0),
        &Gains::paper(),
        0.5,
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("attitude_error"), "{err}");
    // One step of the inequality by hand: parents within 10 N and 20 N, γ = ½ each.
    assert!((propagate(&[10.0, 20.0], &[0.5, 0.5]) - 15.0).abs() < 1e-12);
    // Δ = 5, m s = 2, f_max = 40, θ_E = 60° (chord 1): 5 + 2 + (40 + 5 + 2).
    assert!((chord(60f64.to_radians()) - 1.0).abs() < 1e-12);
    assert!((published_deviation(5.0, 2.0, 40.0, 60f64.to_radians()) - 54.0).abs() < 1e-12);
}
