//! Per-follower figures of merit of a run (the JSON summary and the printed table).

use serde::{Deserialize, Serialize};

use crate::log::Log;

/// Convergence thresholds: position error below 0.1 m and attitude error below 1°.
pub const POSITION_TOLERANCE_M: f64 = 0.1;
/// See [`POSITION_TOLERANCE_M`].
pub const ATTITUDE_TOLERANCE_DEG: f64 = 1.0;

/// The figures of one follower.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FollowerSummary {
    /// Follower index `i`.
    pub id: usize,
    /// Its parents `N_i`.
    pub parents: Vec<usize>,
    /// First logged time after which `‖e_p‖ < 0.1 m` and the attitude error `< 1°` hold
    /// until the end; `None` if they do not hold at the end.
    pub convergence_time_s: Option<f64>,
    /// `‖p_i − (p_0 + d_i0)‖` at the end, m.
    pub final_position_error_m: f64,
    /// `∠(R_0, R_i)` at the end, degrees.
    pub final_attitude_error_deg: f64,
    /// `‖v_i − v_0‖` at the end, m/s.
    pub final_velocity_error_m_s: f64,
    /// `‖ω_i − E_iᵀ ω_0‖` at the end, rad/s.
    pub final_rate_error_rad_s: f64,
    /// Largest thrust, N.
    pub peak_thrust_n: f64,
    /// Smallest thrust, N.
    pub min_thrust_n: f64,
    /// Largest `‖τ‖`, N·m.
    pub peak_torque_n_m: f64,
    /// Whether Remark 4's heading fallback was used at any integrator step.
    pub heading_fallback_used: bool,
    /// At how many integrator steps it was used.
    pub heading_fallback_steps: usize,
    /// `min_t f − (f_d − m(k1 + k2))` over the run, N, with `f_d` the leader's thrust:
    /// the slack of the lower bound (21) (negative: the bound was crossed).
    pub min_thrust_margin_n: f64,
    /// `min_t (f_d + m(k1 + k2)) − f` over the run, N: the slack of the upper bound (22).
    pub min_upper_thrust_margin_n: f64,
    /// The last time either bound (21) or (22) was crossed, s; `None` if never.
    pub last_thrust_bound_violation_s: Option<f64>,
    /// When the follower lost its last parent (a parent-loss fault), s; it then held its
    /// last reference. `None`: never orphaned.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orphaned_at_s: Option<f64>,
    /// Control periods in which a rotor saturated (rotor-limit fault).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub rotor_saturated_periods: u64,
    /// RMS position error over the logged instants, m ([`crate::metrics`]).
    #[serde(default)]
    pub rms_position_error_m: f64,
    /// RMS position error over the second half of the run, m.
    #[serde(default)]
    pub rms_position_error_second_half_m: f64,
    /// Largest logged position error, m.
    #[serde(default)]
    pub max_position_error_m: f64,
    /// Largest logged position error over the second half, m.
    #[serde(default)]
    pub max_position_error_second_half_m: f64,
    /// RMS attitude error, degrees.
    #[serde(default)]
    pub rms_attitude_error_deg: f64,
    /// RMS attitude error over the second half, degrees.
    #[serde(default)]
    pub rms_attitude_error_second_half_deg: f64,
    /// The certified margin of Assumption 1 at this follower's depth, N: the guaranteed
    /// reference thrust minus `m(k1 + k2)` (`crate::certificate`; `None` if it could
    /// not be computed). Positive: certified.
    #[serde(default)]
    pub certified_thrust_margin_n: Option<f64>,
    /// The observed one, N: `min_t m‖a_ff‖ − m(k1 + k2)` over the integrator steps, with
    /// `a_ff` the follower's (floored, if so configured) inherited feed-forward (33).
    #[serde(default)]
    pub observed_thrust_margin_n: Option<f64>,
    /// `m(k1 + k2)` of the gains this follower flies, N: the band of (21)–(22) that its
    /// margins above are measured against. It is the run's `thrust_band_n` unless
    /// `simulation.level_gains` gives the follower its level's gains. `None` in summaries
    /// written before the field existed.
    #[serde(default)]
    pub thrust_band_n: Option<f64>,
}

fn is_zero(x: &u64) -> bool {
    *x == 0
}

/// Extremes of one follower's inputs, tracked at every integrator step by the runner
/// (finer than the log).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct StepExtrema {
    /// Largest thrust, N.
    pub peak_thrust: f64,
    /// Smallest thrust, N.
    pub min_thrust: f64,
    /// Largest `‖τ‖`, N·m.
    pub peak_torque: f64,
    /// Smallest `f − (f_d − m(k1 + k2))`, N.
    pub min_lower_margin: f64,
    /// Smallest `(f_d + m(k1 + k2)) − f`, N.
    pub min_upper_margin: f64,
    /// Steps at which Remark 4's fallback was active.
    pub fallback_steps: usize,
    /// Last time a thrust bound was crossed, s.
    pub last_violation: Option<f64>,
    /// Smallest `m‖a_ff‖ − m(k1 + k2)` of the follower's reference, N.
    pub min_reference_margin: f64,
}

impl Default for StepExtrema {
    fn default() -> Self {
        Self {
            peak_thrust: f64::NEG_INFINITY,
            min_thrust: f64::INFINITY,
            peak_torque: 0.0,
            min_lower_margin: f64::INFINITY,
            min_upper_margin: f64::INFINITY,
            fallback_steps: 0,
            last_violation: None,
            min_reference_margin: f64::INFINITY,
        }
    }
}

impl StepExtrema {
    /// Accounts for one evaluation at time `t`: thrust `f`, torque norm, fallback flag,
    /// leader thrust `f_d` and band `m(k1 + k2)`.
    #[inline]
    pub fn update(&mut self, t: f64, f: f64, torque: f64, fallback: bool, f_d: f64, band: f64) {
        self.peak_thrust = self.peak_thrust.max(f);
        self.min_thrust = self.min_thrust.min(f);
        self.peak_torque = self.peak_torque.max(torque);
        let lower = f - (f_d - band);
        let upper = (f_d + band) - f;
        self.min_lower_margin = self.min_lower_margin.min(lower);
        self.min_upper_margin = self.min_upper_margin.min(upper);
        if lower < 0.0 || upper < 0.0 {
            self.last_violation = Some(t);
        }
        if fallback {
            self.fallback_steps += 1;
        }
    }
}

/// The summary of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Scenario description.
    pub description: String,
    /// Simulated horizon, s.
    pub duration_s: f64,
    /// Integrator step, s.
    pub step_s: f64,
    /// Integrator steps taken.
    pub steps: usize,
    /// Logged instants.
    pub log_instants: usize,
    /// The leader's thrust `f_d` at `t0`, N: the constant thrust of an `inputs` leader;
    /// for a `trajectory` leader the thrust its flat outputs give at `t0` (it varies along
    /// the path: see `leader_thrust_range_n`).
    pub leader_thrust_n: f64,
    /// `[min, max]` of the leader's thrust `f_d` over the run's integrator steps, N: the
    /// `f_d` of each step is what the bounds (21)–(22) and the margins use. Both equal
    /// `leader_thrust_n` for an `inputs` leader.
    pub leader_thrust_range_n: [f64; 2],
    /// `m(k1 + k2)` of the scenario's `[gains]`, N. Followers flying their level's gains
    /// (`simulation.level_gains`) have their own band: `followers[i].thrust_band_n`.
    pub thrust_band_n: f64,
    /// Wall-clock time of the simulation (not of writing outputs), s.
    pub wall_time_s: f64,
    /// Per follower, in index order.
    pub followers: Vec<FollowerSummary>,
    /// Fault events in order (parents dropped, followers orphaned).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub fault_events: Vec<vtol_formation::FaultEvent>,
    /// Problems of the run that did not stop it (an orphaned follower), one line each.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub errors: Vec<String>,
}

impl Summary {
    /// The followers left without a parent (orphaned), in index order.
    pub fn orphans(&self) -> Vec<usize> {
        self.followers
            .iter()
            .filter(|f| f.orphaned_at_s.is_some())
            .map(|f| f.id)
            .collect()
    }

    /// True when every follower met the convergence criterion.
    pub fn all_converged(&self) -> bool {
        self.followers
            .iter()
            .all(|f| f.convergence_time_s.is_some())
    }

    /// The summary as a fixed-width text table (one line per follower).
    pub fn table(&self) -> String {
        use std::fmt::Write;
        let mut out = String::new();
        let _ = writeln!(
            out,
            "{}: {} s simulated, step {} s, {} log instants, wall {:.3} s",
            self.scenario, self.duration_s, self.step_s, self.log_instants, self.wall_time_s
        );
        let [lo, hi] = self.leader_thrust_range_n;
        let _ = if lo == hi {
            writeln!(out, "leader thrust f_d {lo:.3} N")
        } else {
            writeln!(out, "leader thrust f_d {lo:.3} to {hi:.3} N")
        };
        let _ = writeln!(
            out,
            "{:>3} {:>9} {:>10} {:>11} {:>11} {:>10} {:>10} {:>10} {:>10} {:>8}",
            "UAV",
            "parents",
            "t_conv/s",
            "|e_p|/m",
            "e_att/deg",
            "f_max/N",
            "f_min/N",
            "|tau|max",
            "margin/N",
            "fallback"
        );
        for f in &self.followers {
            let parents: Vec<String> = f.parents.iter().map(|p| p.to_string()).collect();
            let conv = f
                .convergence_time_s
                .map_or_else(|| "never".to_string(), |t| format!("{t:.2}"));
            let _ = writeln!(
                out,
                "{:>3} {:>9} {:>10} {:>11.3e} {:>11.3e} {:>10.2} {:>10.2} {:>10.2} {:>10.2} {:>8}",
                f.id,
                parents.join(","),
                conv,
                f.final_position_error_m,
                f.final_attitude_error_deg,
                f.peak_thrust_n,
                f.min_thrust_n,
                f.peak_torque_n_m,
                f.min_thrust_margin_n,
                if f.heading_fallback_used { "yes" } else { "no" }
            );
        }
        for e in &self.errors {
            let _ = writeln!(out, "error: {e}");
        }
        out
    }
}

/// Inputs of [`summarise`] that are not in the log.
#[derive(Debug, Clone)]
pub(crate) struct SummaryContext<'a> {
    /// Scenario name.
    pub scenario: &'a str,
    /// Scenario description.
    pub description: &'a str,
    /// Horizon, s.
    pub duration_s: f64,
    /// Step, s.
    pub step_s: f64,
    /// Steps taken.
    pub steps: usize,
    /// Each follower's parents, `parents[i - 1]`.
    pub parents: &'a [Vec<usize>],
    /// Leader thrust `f_d` at `t0`, N.
    pub leader_thrust_n: f64,
    /// `[min, max]` of the leader's thrust over the steps, N.
    pub leader_thrust_range_n: [f64; 2],
    /// `m(k1 + k2)` of `[gains]`, N.
    pub thrust_band_n: f64,
    /// Each follower's own `m(k1 + k2)`, N, `follower_bands_n[i − 1]` (empty: every
    /// follower flies `[gains]`).
    pub follower_bands_n: &'a [f64],
    /// Wall time, s.
    pub wall_time_s: f64,
}

/// Computes every follower's figures from the log and the per-step extrema
/// (`extrema[i - 1]` for follower i).
pub(crate) fn summarise(log: &Log, ctx: &SummaryContext<'_>, extrema: &[StepExtrema]) -> Summary {
    let followers = (1..log.agents())
        .map(|i| {
            let mut convergence = None;
            let mut last = None;
            for r in log.agent(i) {
                last = Some(*r);
                let ok = r.position_error_norm() < POSITION_TOLERANCE_M
                    && r.attitude_error_deg < ATTITUDE_TOLERANCE_DEG;
                match (ok, convergence) {
                    (true, None) => convergence = Some(r.t),
                    (false, _) => convergence = None,
                    _ => {}
                }
            }
            let last = last.unwrap_or_default();
            let x = extrema.get(i - 1).copied().unwrap_or_default();
            let m = crate::metrics::error_metrics(log, i, ctx.duration_s);
            FollowerSummary {
                id: i,
                parents: ctx.parents.get(i - 1).cloned().unwrap_or_default(),
                convergence_time_s: convergence,
                final_position_error_m: last.position_error_norm(),
                final_attitude_error_deg: last.attitude_error_deg,
                final_velocity_error_m_s: last.velocity_error_norm(),
                final_rate_error_rad_s: last.rate_error_norm(),
                peak_thrust_n: x.peak_thrust,
                min_thrust_n: x.min_thrust,
                peak_torque_n_m: x.peak_torque,
                heading_fallback_used: x.fallback_steps > 0,
                heading_fallback_steps: x.fallback_steps,
                min_thrust_margin_n: x.min_lower_margin,
                min_upper_thrust_margin_n: x.min_upper_margin,
                last_thrust_bound_violation_s: x.last_violation,
                orphaned_at_s: None,
                rotor_saturated_periods: 0,
                rms_position_error_m: m.rms_position_error_m,
                rms_position_error_second_half_m: m.rms_position_error_second_half_m,
                max_position_error_m: m.max_position_error_m,
                max_position_error_second_half_m: m.max_position_error_second_half_m,
                rms_attitude_error_deg: m.rms_attitude_error_deg,
                rms_attitude_error_second_half_deg: m.rms_attitude_error_second_half_deg,
                certified_thrust_margin_n: None,
                observed_thrust_margin_n: Some(x.min_reference_margin).filter(|m| m.is_finite()),
                thrust_band_n: Some(
                    ctx.follower_bands_n
                        .get(i - 1)
                        .copied()
                        .unwrap_or(ctx.thrust_band_n),
                ),
            }
        })
        .collect();
    Summary {
        scenario: ctx.scenario.to_string(),
        description: ctx.description.to_string(),
        duration_s: ctx.duration_s,
        step_s: ctx.step_s,
        steps: ctx.steps,
        log_instants: log.instants(),
        leader_thrust_n: ctx.leader_thrust_n,
        leader_thrust_range_n: ctx.leader_thrust_range_n,
        thrust_band_n: ctx.thrust_band_n,
        wall_time_s: ctx.wall_time_s,
        followers,
        fault_events: Vec::new(),
        errors: Vec::new(),
    }
}

/// The first non-finite figure of a run: the vehicle (`leader`, `follower i`, `run`),
/// the quantity (a CSV column or a summary field), its value and the log time (`None`
/// for a summary figure). A run with one is refused ([`crate::RunError::NonFinite`]).
pub(crate) fn first_non_finite(
    log: &Log,
    summary: &Summary,
) -> Option<(String, String, f64, Option<f64>)> {
    let vehicle = |agent: usize| {
        if agent == 0 {
            "leader".to_string()
        } else {
            format!("follower {agent}")
        }
    };
    for row in log.rows() {
        let columns: [(&str, &[f64]); 16] = [
            ("t_s", core::slice::from_ref(&row.t)),
            ("p_m", &row.p),
            ("v_m_s", &row.v),
            ("euler_rad", &row.euler),
            ("omega_rad_s", &row.omega),
            ("f_n", core::slice::from_ref(&row.thrust)),
            ("tau_n_m", &row.torque),
            ("e_p_m", &row.position_error),
            ("e_att_deg", core::slice::from_ref(&row.attitude_error_deg)),
            ("e_v_m_s", &row.velocity_error),
            ("e_omega_rad_s", &row.rate_error),
            ("rc_q", &row.commanded_attitude),
            ("e_e", &row.e_e),
            ("lyap_v_p", core::slice::from_ref(&row.v_p)),
            ("lyap_v_r", core::slice::from_ref(&row.v_r)),
            ("f_margin_21_n", core::slice::from_ref(&row.thrust_margin)),
        ];
        for (name, xs) in columns {
            for (k, &x) in xs.iter().enumerate() {
                if !x.is_finite() {
                    let quantity = if xs.len() == 1 {
                        name.to_string()
                    } else {
                        format!("{name}[{k}]")
                    };
                    return Some((vehicle(row.agent), quantity, x, Some(row.t)));
                }
            }
        }
    }
    let run = [
        ("duration_s", summary.duration_s),
        ("step_s", summary.step_s),
        ("leader_thrust_n", summary.leader_thrust_n),
        ("leader_thrust_range_n[0]", summary.leader_thrust_range_n[0]),
        ("leader_thrust_range_n[1]", summary.leader_thrust_range_n[1]),
        ("thrust_band_n", summary.thrust_band_n),
    ];
    if let Some((q, x)) = run.into_iter().find(|(_, x)| !x.is_finite()) {
        return Some(("run".to_string(), q.to_string(), x, None));
    }
    for f in &summary.followers {
        let figures = [
            ("convergence_time_s", f.convergence_time_s.unwrap_or(0.0)),
            ("final_position_error_m", f.final_position_error_m),
            ("final_attitude_error_deg", f.final_attitude_error_deg),
            ("final_velocity_error_m_s", f.final_velocity_error_m_s),
            ("final_rate_error_rad_s", f.final_rate_error_rad_s),
            ("peak_thrust_n", f.peak_thrust_n),
            ("min_thrust_n", f.min_thrust_n),
            ("peak_torque_n_m", f.peak_torque_n_m),
            ("min_thrust_margin_n", f.min_thrust_margin_n),
            ("min_upper_thrust_margin_n", f.min_upper_thrust_margin_n),
            (
                "last_thrust_bound_violation_s",
                f.last_thrust_bound_violation_s.unwrap_or(0.0),
            ),
            ("orphaned_at_s", f.orphaned_at_s.unwrap_or(0.0)),
            ("thrust_band_n", f.thrust_band_n.unwrap_or(0.0)),
        ];
        if let Some((q, x)) = figures.into_iter().find(|(_, x)| !x.is_finite()) {
            return Some((vehicle(f.id), q.to_string(), x, None));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::LogRow;

    fn log_of(errors: &[(f64, f64)]) -> Log {
        let mut log = Log::with_capacity(2, errors.len());
        for (k, &(e_p, e_att)) in errors.iter().enumerate() {
            let t = k as f64;
            log.push(LogRow {
                t,
                ..LogRow::default()
            });
            log.push(LogRow {
                t,
                agent: 1,
                position_error: [e_p, 0.0, 0.0],
                attitude_error_deg: e_att,
                ..LogRow::default()
            });
        }
        log
    }

    fn ctx(parents: &[Vec<usize>]) -> SummaryContext<'_> {
        SummaryContext {
            scenario: "t",
            description: "",
            duration_s: 1.0,
            step_s: 1.0,
            steps: 1,
            parents,
            leader_thrust_n: 43.3,
            leader_thrust_range_n: [43.3, 43.3],
            thrust_band_n: 34.72,
            follower_bands_n: &[],
            wall_time_s: 0.0,
        }
    }

    #[test]
    fn convergence_is_the_start_of_the_final_run_of_good_rows() {
        let parents = vec![vec![0]];
        // Good at t = 1, bad again at t = 2 (attitude), good from t = 3 on.
        let log = log_of(&[
            (5.0, 10.0),
            (0.05, 0.5),
            (0.05, 1.5),
            (0.09, 0.9),
            (0.01, 0.1),
        ]);
        let s = summarise(&log, &ctx(&parents), &[StepExtrema::default()]);
        assert_eq!(s.followers[0].convergence_time_s, Some(3.0));
        assert_eq!(s.followers[0].final_position_error_m, 0.01);
        // Bad at the end: never converged.
        let log = log_of(&[(0.01, 0.1), (0.2, 0.1)]);
        let s = summarise(&log, &ctx(&parents), &[StepExtrema::default()]);
        assert_eq!(s.followers[0].convergence_time_s, None);
    }

    #[test]
    fn extrema_track_bounds_21_22() {
        let mut x = StepExtrema::default();
        // f_d = 43.3, band 34.72: the admissible thrust is [8.58, 78.02] N.
        x.update(0.0, 50.0, 1.0, false, 43.3, 34.72);
        assert_eq!(x.last_violation, None);
        x.update(1.0, 80.0, 2.0, true, 43.3, 34.72);
        x.update(2.0, 40.0, 0.5, false, 43.3, 34.72);
        assert_eq!(x.last_violation, Some(1.0));
        assert_eq!(
            (x.peak_thrust, x.min_thrust, x.peak_torque),
            (80.0, 40.0, 2.0)
        );
        assert!((x.min_upper_margin - (78.02 - 80.0)).abs() < 1e-9);
        assert!((x.min_lower_margin - (40.0 - 8.58)).abs() < 1e-9);
        assert_eq!(x.fallback_steps, 1);
    }

    #[test]
    fn a_non_finite_figure_is_found_and_named() {
        let short = include_str!("../../../scenarios/paper_formation.toml")
            .replacen("duration_s = 60.0", "duration_s = 0.5", 1)
            .replacen("step_s = 0.001", "step_s = 0.01", 1);
        let s = crate::Scenario::from_toml_str(&short).expect("parse");
        let run = crate::run(&s).expect("short paper run");
        assert_eq!(first_non_finite(&run.log, &run.summary), None);

        // A torque of follower 2 in the log at its second instant.
        let mut log = Log::with_capacity(run.log.agents(), run.log.instants());
        let target = run
            .log
            .rows()
            .iter()
            .position(|r| r.agent == 2 && r.t > 0.0)
            .expect("a row of follower 2 after t = 0");
        for (k, row) in run.log.rows().iter().enumerate() {
            let mut row = *row;
            if k == target {
                row.torque[2] = f64::INFINITY;
            }
            log.push(row);
        }
        let t = run.log.rows()[target].t;
        assert_eq!(
            first_non_finite(&log, &run.summary),
            Some((
                "follower 2".to_string(),
                "tau_n_m[2]".to_string(),
                f64::INFINITY,
                Some(t)
            ))
        );

        // A diagnostics column (V_p of follower 1 at t = 0) is checked like the others.
        let mut log = Log::with_capacity(run.log.agents(), run.log.instants());
        for row in run.log.rows() {
            let mut row = *row;
            if row.agent == 1 && row.t == 0.0 {
                row.v_p = f64::NAN;
            }
            log.push(row);
        }
        let found = first_non_finite(&log, &run.summary).expect("found");
        assert_eq!(
            (found.0.as_str(), found.1.as_str(), found.3),
            ("follower 1", "lyap_v_p", Some(0.0))
        );

        // `peak_torque_n_m = inf` in the summary (serialised as `null` before).
        let mut summary = run.summary.clone();
        summary.followers[0].peak_torque_n_m = f64::INFINITY;
        let found = first_non_finite(&run.log, &summary).expect("found");
        assert_eq!(
            (found.0.as_str(), found.1.as_str()),
            ("follower 1", "peak_torque_n_m")
        );
        let e = crate::RunError::NonFinite {
            vehicle: found.0,
            quantity: found.1,
            value: found.2,
            time_s: found.3,
        };
        assert_eq!(
            e.to_string(),
            "follower 1: peak_torque_n_m is inf in the summary: the run diverged"
        );
    }
}
