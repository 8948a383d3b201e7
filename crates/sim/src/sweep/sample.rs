//! One sample of a sweep: its random generator, its initial conditions (and optionally
//! gains, λ and graph) drawn around the scenario, and its run reduced to a
//! [`SampleOutcome`].
//!
//! Sample `i` of a sweep with seed `S` draws from its own generator, a PCG64
//! (`rand_pcg::Pcg64`, a portable, fixed algorithm) seeded by `rand_core`'s
//! `seed_from_u64(S ⊕ (i · 0x9E3779B97F4A7C15))` (the multiplication by an odd constant
//! is a bijection of `u64`, so the samples of one sweep never share a key). A sample is a
//! pure function of `(scenario, spec, S, i)`: results do not depend on the thread count,
//! the shard, or the order samples run in.

use std::f64::consts::PI;

use nalgebra::{Quaternion, Rotation3, UnitQuaternion, Vector3};
use rand_core::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};
use vtol_control::{ControlOutput, HeadingMode, HybridHeading};
use vtol_dynamics::VehicleState;
use vtol_formation::{Formation, FormationError, layered};

use crate::runner::Run;
use crate::scenario::sweep::{AttitudeSampling, SweepSpec};
use crate::scenario::{Edge, Scenario};
use crate::setup;

/// The random generator of one sample (see the module documentation).
#[derive(Debug, Clone)]
pub struct SampleRng(Pcg64);

impl SampleRng {
    /// The generator of sample `index` of a sweep seeded with `seed`.
    pub fn new(seed: u64, index: u64) -> Self {
        Self(Pcg64::seed_from_u64(
            seed ^ index.wrapping_mul(0x9E37_79B9_7F4A_7C15),
        ))
    }

    /// 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in `[0, 1)` (53 random bits).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `[lo, hi)`.
    pub fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// Uniform in `[−half, half)`.
    pub fn symmetric(&mut self, half: f64) -> f64 {
        self.between(-half, half)
    }

    /// A rotation uniform in the Haar measure of SO(3) (Shoemake's uniform unit quaternion).
    pub fn rotation(&mut self) -> Rotation3<f64> {
        let (u1, u2, u3) = (self.uniform(), self.uniform(), self.uniform());
        let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
        let (t2, t3) = (2.0 * PI * u2, 2.0 * PI * u3);
        let q = Quaternion::new(b * t3.cos(), a * t2.sin(), a * t2.cos(), b * t3.sin());
        UnitQuaternion::from_quaternion(q).to_rotation_matrix()
    }
}

/// What one sample of a sweep gave. Figures over followers are the worst follower's
/// (largest time and errors, smallest margin); `None` where the sample failed before
/// the figure existed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SampleOutcome {
    /// The sample's index in `0..samples`.
    pub sample: usize,
    /// Every follower met the convergence criterion (‖e_p‖ < 0.1 m and attitude error
    /// < 1° from some logged time to the end).
    pub converged: bool,
    /// The last follower's convergence time, s (`None` unless converged).
    pub convergence_time_s: Option<f64>,
    /// `max_i ∠E_i(0)`, degrees, with `E_i(0) = R_c,i(0)ᵀ R_i(0)` (17) the attitude error
    /// the controller starts from.
    pub initial_attitude_error_deg: Option<f64>,
    /// `max_i ‖p_i(0) − p_0(0) − d_i0‖`, m.
    pub initial_position_error_m: Option<f64>,
    /// `max_{i,t} ‖e_p‖` over the log, m.
    pub peak_position_error_m: Option<f64>,
    /// `max_{i,t} ∠(R_0, R_i)` over the log, degrees.
    pub peak_attitude_error_deg: Option<f64>,
    /// `max_i ‖e_p‖` at the end, m.
    pub final_position_error_m: Option<f64>,
    /// `max_i ∠(R_0, R_i)` at the end, degrees.
    pub final_attitude_error_deg: Option<f64>,
    /// `min_{i,t} f − (f_d − m(k1 + k2))`, N: the slack of the lower thrust bound (21).
    pub min_thrust_margin_n: Option<f64>,
    /// `max_{i,t} ‖τ_i‖`, N·m.
    pub peak_torque_n_m: Option<f64>,
    /// Remark 4's heading fallback was used by some follower at some step.
    pub heading_fallback: bool,
    /// Attitude draws made (all followers, accepted and rejected).
    pub attitude_draws: usize,
    /// Followers left without a parent by a parent-loss fault (they held their last
    /// reference), in index order.
    pub orphaned: Vec<usize>,
    /// Why the sample failed (drawing, building or running), if it did.
    pub error: Option<String>,
}

impl SampleOutcome {
    /// A sample that failed with `error` before it produced figures.
    pub fn failed(sample: usize, attitude_draws: usize, error: String) -> Self {
        Self {
            sample,
            converged: false,
            convergence_time_s: None,
            initial_attitude_error_deg: None,
            initial_position_error_m: None,
            peak_position_error_m: None,
            peak_attitude_error_deg: None,
            final_position_error_m: None,
            final_attitude_error_deg: None,
            min_thrust_margin_n: None,
            peak_torque_n_m: None,
            heading_fallback: false,
            attitude_draws,
            orphaned: Vec::new(),
            error: Some(error),
        }
    }
}

/// A drawn sample, built and ready to run.
pub struct Drawn {
    /// The scenario of the sample: the base scenario with the drawn gains and graph.
    pub scenario: Scenario,
    /// The formation at `t0`, from the drawn initial states, every follower on the paper's
    /// law (the draw's; [`super::laws::fly`] flies the scenario's own laws from its states).
    pub formation: Formation<f64>,
    /// `max_i ∠E_i(0)`, rad.
    pub initial_attitude_error: f64,
    /// Attitude draws made.
    pub attitude_draws: usize,
}

/// A drawing failure and the attitude draws made until then.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawError {
    /// Why.
    pub reason: String,
    /// Attitude draws made.
    pub attitude_draws: usize,
}

fn max_attitude_error(outputs: &[ControlOutput<f64>]) -> f64 {
    outputs
        .iter()
        .map(|o| vtol_so3::angle(&o.diagnostics.attitude_error))
        .fold(0.0, f64::max)
}

/// Draws sample `index` of a sweep of `base` (validated) with ranges `spec` and `seed`.
/// The draws do not depend on the followers' laws (`controller`): a sweep of `base` under
/// Lee's law starts every sample where the paper's sweep starts it ([`super::laws`]).
///
/// Order of the draws (fixed, part of the reproducibility contract): every follower's
/// position offset (x, y, z), then velocities, then rates, then the gain factors
/// (k1, k2, α1, α2), then the graph seed, then the fault seed (xor-ed into
/// `faults.seed`), then the λ of each non-first edge, then the
/// attitudes. Positions, velocities and rates are the scenario's plus a uniform offset.
///
/// Attitudes (`uniform`) are drawn level by level of the graph's hierarchy: `R_c,i(0)`
/// (5)–(7) depends on follower i's position and velocity and on its parents' states but
/// not on `R_i(0)`, so once the lower levels are fixed each follower of the level is
/// redrawn until `∠E_i(0) ≤ 180° − margin`. By the invariance of the Haar measure, this
/// is rejection sampling from the uniform distribution restricted to that set.
pub fn draw(
    base: &Scenario,
    spec: &SweepSpec,
    seed: u64,
    index: usize,
) -> Result<Drawn, DrawError> {
    let fail = |reason: String, attitude_draws: usize| DrawError {
        reason,
        attitude_draws,
    };
    let mut rng = SampleRng::new(seed, index as u64);
    let mut s = base.clone();
    let mut states = setup::follower_states(base).map_err(|e| fail(e.to_string(), 0))?;
    let n = states.len();
    for x in &mut states {
        let d = Vector3::from_fn(|k, _| rng.symmetric(spec.position_box_m[k]));
        x.position += d;
    }
    for x in &mut states {
        x.velocity += Vector3::from_fn(|_, _| rng.symmetric(spec.velocity_range_m_s));
    }
    for x in &mut states {
        x.angular_velocity +=
            Vector3::from_fn(|_, _| rng.symmetric(spec.angular_velocity_range_rad_s));
    }
    let g = spec.gain_scale_range;
    let gains = &mut s.gains;
    for k in [
        &mut gains.k1,
        &mut gains.k2,
        &mut gains.alpha1,
        &mut gains.alpha2,
    ] {
        *k *= 1.0 + rng.symmetric(g);
    }
    let graph_seed = rng.next_u64();
    let fault_seed = rng.next_u64();
    if let Some(f) = &mut s.faults {
        // Each sample sees its own noise and gusts, still keyed by the scenario's seed.
        f.seed ^= fault_seed;
    }
    if let Some(l) = spec.layered_graph {
        let graph = layered(n, l.width, l.max_parents, graph_seed)
            .map_err(|e| fail(format!("sweep.layered_graph: {e}"), 0))?;
        s.graph.edges = graph
            .edges()
            .iter()
            .map(|e| Edge {
                child: e.child,
                parent: e.parent,
                lambda: None,
            })
            .collect();
    }
    if let Some([lo, hi]) = spec.lambda_range {
        let (graph, _) = s.graph().map_err(|e| fail(e.to_string(), 0))?;
        for e in &mut s.graph.edges {
            let first = graph.parents(e.child).first() == Some(&e.parent);
            e.lambda = if first {
                None
            } else {
                Some(rng.between(lo, hi))
            };
        }
    }
    let (graph, _) = s.graph().map_err(|e| fail(e.to_string(), 0))?;
    let heading = setup::heading_mode(&s).map_err(|e| fail(e.to_string(), 0))?;
    let gains = s.follower_gains().map_err(|e| fail(e.to_string(), 0))?;
    // The draws are accepted on the error to the R_c of the margin rules alone: the
    // synergistic jump (vtol_control::heading) may change the reference at t = 0, and the
    // sample set must not depend on it.
    let accept_heading = match heading {
        HeadingMode::Hybrid(h) => HeadingMode::Hybrid(HybridHeading {
            synergy_above: PI,
            ..h
        }),
        blend => blend,
    };
    let build_with = |heading, states: &[VehicleState<f64>]| {
        let config = setup::config_with(&s, states.to_vec()).map_err(|e| e.to_string())?;
        Ok::<_, String>(setup::formation_with_gains(config, heading, &gains))
    };
    let build = |states: &[VehicleState<f64>]| build_with(accept_heading, states);

    let mut draws = vec![0usize; n];
    let total = |d: &[usize]| d.iter().sum::<usize>();
    let formation = match spec.attitude {
        AttitudeSampling::Nominal => {
            let f = build_with(heading, &states)
                .map_err(|e| fail(e, 0))?
                .map_err(|e| fail(e.to_string(), 0))?;
            setup::check_domain(&f).map_err(|e| fail(e.to_string(), 0))?;
            f
        }
        AttitudeSampling::Uniform => {
            let limit = PI - spec.attitude_margin_deg.to_radians();
            for (x, d) in states.iter_mut().zip(&mut draws) {
                x.attitude = rng.rotation();
                *d = 1;
            }
            let mut accepted = None;
            for level in graph.hierarchy().iter().skip(1) {
                accepted = None;
                while accepted.is_none() {
                    let failing: Vec<usize> = match build(&states)
                        .map_err(|e| fail(e, total(&draws)))?
                    {
                        Ok(f) => {
                            let bad: Vec<usize> = level
                                .iter()
                                .copied()
                                .filter(|&i| {
                                    f.output(i).is_none_or(|o| match o {
                                        Ok(o) => {
                                            vtol_so3::angle(&o.diagnostics.attitude_error) > limit
                                        }
                                        Err(_) => true,
                                    })
                                })
                                .collect();
                            if bad.is_empty() {
                                accepted = Some(f);
                            }
                            bad
                        }
                        // Exactly at the boundary tr E = −1 the formation refuses to build.
                        Err(FormationError::OutsideDomain { follower, .. }) => vec![follower],
                        Err(e) => return Err(fail(e.to_string(), total(&draws))),
                    };
                    for i in failing {
                        let k = i.wrapping_sub(1);
                        let (Some(x), Some(d)) = (states.get_mut(k), draws.get_mut(k)) else {
                            return Err(fail(format!("follower {i} out of range"), total(&draws)));
                        };
                        if *d >= spec.max_attitude_draws {
                            return Err(fail(
                                format!(
                                    "follower {i}: no attitude with ∠E(0) ≤ {}° in {} draws \
                                     (sweep.max_attitude_draws)",
                                    180.0 - spec.attitude_margin_deg,
                                    spec.max_attitude_draws
                                ),
                                total(&draws),
                            ));
                        }
                        x.attitude = rng.rotation();
                        *d += 1;
                    }
                }
            }
            accepted.ok_or_else(|| fail("the graph has no follower".into(), total(&draws)))?;
            build_with(heading, &states)
                .map_err(|e| fail(e, total(&draws)))?
                .map_err(|e| fail(e.to_string(), total(&draws)))?
        }
    };
    let outputs = formation
        .outputs()
        .map_err(|e| fail(e.to_string(), total(&draws)))?;
    Ok(Drawn {
        initial_attitude_error: max_attitude_error(&outputs),
        scenario: s,
        formation,
        attitude_draws: total(&draws),
    })
}

/// Reduces a finished run to the sample's figures.
fn outcome_of(index: usize, drawn_error: f64, draws: usize, run: &Run) -> SampleOutcome {
    let followers = &run.summary.followers;
    let converged = !followers.is_empty() && run.summary.all_converged();
    let max = |it: &mut dyn Iterator<Item = f64>| {
        it.fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))))
    };
    let min = |it: &mut dyn Iterator<Item = f64>| {
        it.fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.min(x))))
    };
    let rows = || run.log.rows().iter().filter(|r| r.agent > 0);
    let t0 = run.log.rows().first().map_or(0.0, |r| r.t);
    SampleOutcome {
        sample: index,
        converged,
        convergence_time_s: if converged {
            max(&mut followers.iter().filter_map(|f| f.convergence_time_s))
        } else {
            None
        },
        initial_attitude_error_deg: Some(drawn_error.to_degrees()),
        initial_position_error_m: max(&mut rows()
            .filter(|r| r.t == t0)
            .map(crate::log::LogRow::position_error_norm)),
        peak_position_error_m: max(&mut rows().map(crate::log::LogRow::position_error_norm)),
        peak_attitude_error_deg: max(&mut rows().map(|r| r.attitude_error_deg)),
        final_position_error_m: max(&mut followers.iter().map(|f| f.final_position_error_m)),
        final_attitude_error_deg: max(&mut followers.iter().map(|f| f.final_attitude_error_deg)),
        min_thrust_margin_n: min(&mut followers.iter().map(|f| f.min_thrust_margin_n)),
        peak_torque_n_m: max(&mut followers.iter().map(|f| f.peak_torque_n_m)),
        heading_fallback: followers.iter().any(|f| f.heading_fallback_used),
        attitude_draws: draws,
        orphaned: run.summary.orphans(),
        error: None,
    }
}

/// The scenario of a drawn sample as a stand-alone scenario: its gains and graph, and its
/// followers' drawn initial states (attitudes as `euler_rad` of the drawn rotation,
/// exact to rounding away from gimbal lock `θ = ±90°`).
pub fn sample_scenario(drawn: &Drawn) -> Scenario {
    let mut s = drawn.scenario.clone();
    for (f, x) in s
        .followers
        .iter_mut()
        .zip(drawn.formation.states().iter().skip(1))
    {
        let a = |v: &Vector3<f64>| [v.x, v.y, v.z];
        f.position_m = a(&x.position);
        f.velocity_m_s = a(&x.velocity);
        f.angular_velocity_rad_s = a(&x.angular_velocity);
        f.euler_rad = Some(a(&vtol_so3::to_euler(&x.attitude)));
        f.euler_deg = None;
    }
    s
}

/// Draws and runs sample `index` alone, keeping its whole run (log and summary), e.g. to
/// look into one sample of a sweep: `(the sample's scenario, its run)`.
pub fn replay(
    base: &Scenario,
    spec: &SweepSpec,
    seed: u64,
    index: usize,
) -> Result<(Scenario, Run), String> {
    let d = draw(base, spec, seed, index).map_err(|e| e.reason)?;
    let scenario = sample_scenario(&d);
    let run = super::laws::fly(&d.scenario, d.formation)?;
    Ok((scenario, run))
}

/// Draws and runs sample `index`; every failure (drawing, building, a step, even a panic
/// of a lower crate) is recorded in the outcome, never propagated.
pub fn run_sample(base: &Scenario, spec: &SweepSpec, seed: u64, index: usize) -> SampleOutcome {
    let work = || match draw(base, spec, seed, index) {
        Err(e) => SampleOutcome::failed(index, e.attitude_draws, e.reason),
        Ok(d) => {
            let (draws, initial) = (d.attitude_draws, d.initial_attitude_error);
            match super::laws::fly(&d.scenario, d.formation) {
                Ok(run) => outcome_of(index, initial, draws, &run),
                Err(e) => {
                    let mut o = SampleOutcome::failed(index, draws, e);
                    o.initial_attitude_error_deg = Some(initial.to_degrees());
                    o
                }
            }
        }
    };
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)).unwrap_or_else(|p| {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        SampleOutcome::failed(index, 0, format!("panicked: {msg}"))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generator_depends_on_seed_and_index_only() {
        let a: Vec<u64> = (0..4).map(|_| SampleRng::new(7, 3).next_u64()).collect();
        assert!(a.iter().all(|&x| x == a[0]));
        let mut r1 = SampleRng::new(7, 3);
        let mut r2 = SampleRng::new(7, 4);
        let mut r3 = SampleRng::new(8, 3);
        let (x1, x2, x3) = (r1.next_u64(), r2.next_u64(), r3.next_u64());
        assert!(x1 != x2 && x1 != x3 && x2 != x3);
    }

    #[test]
    fn uniform_rotations_have_the_haar_angle_distribution() {
        // Under the Haar measure the rotation angle θ has CDF (θ − sin θ)/π; check it at
        // θ = π/2 and 5π/6 on 20 000 draws (standard error ≤ 0.0035, tolerance 0.015 is
        // more than 4 σ).
        let mut rng = SampleRng::new(1, 0);
        let n = 20_000;
        let angles: Vec<f64> = (0..n).map(|_| vtol_so3::angle(&rng.rotation())).collect();
        for theta in [PI / 2.0, 5.0 * PI / 6.0] {
            let frac = angles.iter().filter(|&&a| a <= theta).count() as f64 / n as f64;
            let cdf = (theta - theta.sin()) / PI;
            assert!((frac - cdf).abs() < 0.015, "θ = {theta}: {frac} vs {cdf}");
        }
        let u: Vec<f64> = (0..n).map(|_| rng.uniform()).collect();
        assert!(u.iter().all(|&x| (0.0..1.0).contains(&x)));
    }
}
