//! Runs a [`Scenario`]: steps the [`Formation`] built from it ([`crate::setup::build`],
//! Algorithm 1) over the horizon and records every agent at the log rate into a [`Log`]
//! sized before the run, plus per-step extremes of each follower's inputs
//! (`StepExtrema`).
//!
//! The stepping loop does not allocate: the log, the state snapshot and the extremes are
//! allocated once before it.

use std::time::Instant;

use nalgebra::Vector3;
use vtol_control::{HeadingReference, TrackingLaw};
use vtol_dynamics::VehicleState;
use vtol_formation::Formation;

use crate::error::RunError;
use crate::log::{Log, LogRow, quaternion_of_euler, quaternion_of_rotation};
use crate::row_diagnostics::RecordedDiagnostics;
use crate::scenario::Scenario;
use crate::setup::build;
use crate::summary::{StepExtrema, Summary, SummaryContext, first_non_finite, summarise};

/// A finished run: the log and its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Every agent at every log instant.
    pub log: Log,
    /// Per-follower figures.
    pub summary: Summary,
}

/// Where a run is, for progress reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Simulated time reached, s.
    pub time_s: f64,
    /// Horizon, s.
    pub duration_s: f64,
    /// Steps done.
    pub steps_done: usize,
    /// Steps in all.
    pub steps_total: usize,
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// One log row per agent at the formation's current time, from the state snapshot taken
/// at that time and the control outputs evaluated there. The diagnostics columns (`R_c`,
/// `e_E`, `V_p`, `V_R`, heading state) are the recorded evaluation's
/// ([`crate::row_diagnostics`]); the margin of (21) is `f − (f_d − band)`, with
/// `band = m(k1 + k2)` of the follower's own gains (`bands[i − 1]`, `band` for the
/// leader's row). Allocation-free. Fails only where the recorded output does.
fn record<L: TrackingLaw<f64> + Sync>(
    log: &mut Log,
    formation: &Formation<f64, L>,
    states: &[VehicleState<f64>],
    t: f64,
    (band, bands): (f64, &[f64]),
) -> Result<(), RunError>
where
    Formation<f64, L>: RecordedDiagnostics,
{
    let Some(leader) = states.first() else {
        return Ok(());
    };
    let li = formation.leader_inputs();
    let f_d = li.thrust;
    let euler = arr(&vtol_so3::to_euler(&leader.attitude));
    log.push(LogRow {
        t,
        agent: 0,
        p: arr(&leader.position),
        v: arr(&leader.velocity),
        euler,
        omega: arr(&leader.angular_velocity),
        thrust: li.thrust,
        torque: arr(&li.torque),
        // The leader flies its own reference: R_c = R_0, the same numbers as `q_*`.
        commanded_attitude: quaternion_of_euler(&euler),
        thrust_margin: li.thrust - (f_d - band),
        ..LogRow::default()
    });
    let offsets = formation.offsets();
    for (i, (state, out)) in states
        .iter()
        .skip(1)
        .zip(formation.law_outputs())
        .enumerate()
    {
        let agent = i + 1;
        let d = offsets.get(agent).copied().unwrap_or_else(Vector3::zeros);
        let diag = match formation.row_diagnostics(agent) {
            Some(Ok(d)) => d,
            Some(Err(e)) => {
                return Err(RunError::Step {
                    time_s: t,
                    reason: e.to_string(),
                });
            }
            None => {
                return Err(RunError::Step {
                    time_s: t,
                    reason: format!("follower {agent} has no recorded evaluation"),
                });
            }
        };
        let heading_reference = HeadingReference::ALL
            .iter()
            .position(|h| *h == diag.heading.active)
            .and_then(|k| u8::try_from(k).ok())
            .unwrap_or(0);
        // E = R_0ᵀ R_i; e_ω = ω_i − Eᵀ ω_0 (body-frame rate error, as in (4b)).
        let e = leader.attitude.inverse() * state.attitude;
        log.push(LogRow {
            t,
            agent,
            p: arr(&state.position),
            v: arr(&state.velocity),
            euler: arr(&vtol_so3::to_euler(&state.attitude)),
            omega: arr(&state.angular_velocity),
            thrust: out.inputs.thrust,
            torque: arr(&out.inputs.torque),
            position_error: arr(&(state.position - leader.position - d)),
            attitude_error_deg: vtol_so3::angle(&e).to_degrees(),
            velocity_error: arr(&(state.velocity - leader.velocity)),
            rate_error: arr(&(state.angular_velocity - e.inverse() * leader.angular_velocity)),
            heading_fallback: out.heading_fallback,
            commanded_attitude: quaternion_of_rotation(&diag.commanded),
            e_e: arr(&diag.e_e),
            v_p: diag.v_p,
            v_r: diag.v_r,
            thrust_margin: out.inputs.thrust - (f_d - bands.get(i).copied().unwrap_or(band)),
            heading_reference,
            heading_switches: diag.heading.switches,
        });
    }
    Ok(())
}

/// Copies the formation's fault state into the summary: each follower's orphan time and
/// rotor saturation count, the fault events, and one error line per orphaned follower.
fn report_faults<L: TrackingLaw<f64> + Sync>(formation: &Formation<f64, L>, summary: &mut Summary) {
    summary.fault_events = formation.events().to_vec();
    for f in &mut summary.followers {
        let Some(status) = formation.status(f.id) else {
            continue;
        };
        f.orphaned_at_s = status.orphaned_at;
        f.rotor_saturated_periods = status.saturated_periods;
        if let Some(t) = status.orphaned_at {
            summary.errors.push(format!(
                "follower {} orphaned at t = {t} s: every parent stopped publishing; it held \
                 its last reference from then on",
                f.id
            ));
        }
    }
}

/// Validates `s`, builds its formation (once) and runs it to the end.
pub fn run(s: &Scenario) -> Result<Run, RunError> {
    run_with_progress(s, &mut |_| true)
}

/// Validates `s`, builds its formation (once) and runs it, calling `progress` about a
/// hundred times along the way; the run stops with [`RunError::Cancelled`] when it
/// returns `false`.
pub fn run_with_progress(
    s: &Scenario,
    progress: &mut dyn FnMut(Progress) -> bool,
) -> Result<Run, RunError> {
    s.validate()?;
    if s.uses_lee() {
        return simulate(s, crate::law_setup::build(s)?, progress);
    }
    simulate(s, build(s)?, progress)
}

/// Runs a formation built from `s` (by [`build`] or [`crate::setup::build_with`]) over
/// the scenario's horizon, as [`run_with_progress`] does, without validating `s` again.
pub fn simulate<L: TrackingLaw<f64> + Sync>(
    s: &Scenario,
    mut formation: Formation<f64, L>,
    progress: &mut dyn FnMut(Progress) -> bool,
) -> Result<Run, RunError>
where
    Formation<f64, L>: RecordedDiagnostics,
{
    let sim = &s.simulation;
    let dt = sim.integrator.step_s;
    let steps = sim.steps();
    let log_every = sim.log_every().max(1);
    let agents = formation.states().len();
    let mut log = Log::with_capacity(agents, steps / log_every + 1);
    let mut snapshot: Vec<VehicleState<f64>> = formation.states().to_vec();
    let mut extrema = vec![StepExtrema::default(); formation.followers()];
    let band = s.vehicle.mass_kg * (s.gains.k1 + s.gains.k2);
    // Each follower's own band (its level's gains when `simulation.level_gains` is certified).
    let bands = s.follower_bands()?;
    let report_every = (steps / 100).max(1);
    // The certified thrust margin at every depth, from the formation at t0.
    let certificate = crate::certificate::certificate(s, &formation).ok();
    let started = Instant::now();
    // The leader's thrust f_d at t0 and its extremes over the steps (it varies along a
    // trajectory); the scenario's nominal thrust if no step evaluates it.
    let mut leader_thrust = None;
    let mut leader_range = [f64::INFINITY, f64::NEG_INFINITY];

    // Step k goes from t_k = k·dt to t_{k+1}; its first evaluation (recorded by the
    // formation) is at t_k with the states at t_k, which is what row k pairs. The final
    // instant t_N needs one more evaluation: an extra step whose result is discarded.
    for k in 0..=steps {
        let t = k as f64 * dt;
        let log_now = k % log_every == 0;
        if log_now {
            snapshot.copy_from_slice(formation.states());
        }
        if let Err(e) = formation.step(dt) {
            if k == steps {
                // The states at t_N are final; keep the last recorded outputs for row N.
                if log_now {
                    record(&mut log, &formation, &snapshot, t, (band, &bands))?;
                }
                break;
            }
            return Err(RunError::Step {
                time_s: t,
                reason: e.to_string(),
            });
        }
        let f_d = formation.leader_inputs().thrust;
        leader_thrust.get_or_insert(f_d);
        leader_range = [leader_range[0].min(f_d), leader_range[1].max(f_d)];
        for ((x, out), &band) in extrema.iter_mut().zip(formation.law_outputs()).zip(&bands) {
            x.update(
                t,
                out.inputs.thrust,
                out.inputs.torque.norm(),
                out.heading_fallback,
                f_d,
                band,
            );
        }
        for ((x, vl), &band) in extrema
            .iter_mut()
            .zip(formation.virtual_leaders())
            .zip(&bands)
        {
            let margin = s.vehicle.mass_kg * vl.feedforward.norm() - band;
            x.min_reference_margin = x.min_reference_margin.min(margin);
        }
        if log_now {
            record(&mut log, &formation, &snapshot, t, (band, &bands))?;
        }
        if k % report_every == 0 {
            let p = Progress {
                time_s: t,
                duration_s: sim.duration_s,
                steps_done: k,
                steps_total: steps,
            };
            if !progress(p) {
                return Err(RunError::Cancelled { time_s: t });
            }
        }
    }
    let wall = started.elapsed().as_secs_f64();
    let nominal_thrust = s.leader.inputs.thrust(&s.vehicle);
    let parents: Vec<Vec<usize>> = (1..agents)
        .map(|i| formation.graph().parents(i).to_vec())
        .collect();
    let ctx = SummaryContext {
        scenario: &s.name,
        description: &s.description,
        duration_s: sim.duration_s,
        step_s: dt,
        steps,
        parents: &parents,
        leader_thrust_n: leader_thrust.unwrap_or(nominal_thrust),
        leader_thrust_range_n: if leader_range[0] <= leader_range[1] {
            leader_range
        } else {
            [nominal_thrust; 2]
        },
        thrust_band_n: band,
        follower_bands_n: &bands,
        wall_time_s: wall,
    };
    let mut summary = summarise(&log, &ctx, &extrema);
    if let Some(cert) = &certificate {
        for c in &cert.followers {
            if let Some(f) = summary.followers.get_mut(c.node - 1) {
                f.certified_thrust_margin_n = Some(c.margin);
            }
        }
    }
    report_faults(&formation, &mut summary);
    if let Some((vehicle, quantity, value, time_s)) = first_non_finite(&log, &summary) {
        return Err(RunError::NonFinite {
            vehicle,
            quantity,
            value,
            time_s,
        });
    }
    Ok(Run { log, summary })
}
