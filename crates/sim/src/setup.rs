//! From a (validated) [`Scenario`] to the [`Formation`] it describes, built once per run:
//! the formation's configuration (Algorithm 1's inputs), the leader's input schedule, and
//! the checks that need the built formation — Theorem 1's gains (by
//! `vtol_control::Controller::new`, mapped back to the `gains` fields) and Lemma 4's
//! domain `D` for every initial attitude error. With `simulation.level_gains = "certified"`
//! each follower flies its level's gains ([`formation_with_gains`]).

use crate::scenario::check::check_first_rotation;
use nalgebra::Vector3;
use vtol_control::{ControlError, Controller, Gains, HeadingMode};
use vtol_dynamics::{ConstantSchedule, InputSchedule, SinusoidalTorque, VehicleState};
use vtol_formation::{ControlMode, Formation, FormationConfig, FormationError};

use crate::error::ScenarioError;
use crate::scenario::faults::FaultsSpec;
use crate::scenario::{self, Follower, LeaderInputsSpec, Scenario};

/// Smallest accepted `1 + tr E(0)`: closer to the boundary of `D` than this, `e_E` (17)
/// and Ψ (19) are ~1e6 times their value at a quarter turn and the run is meaningless.
pub const DOMAIN_MARGIN: f64 = 1e-6;

/// The leader's input schedule of the scenario.
fn schedule(s: &Scenario) -> Box<dyn InputSchedule<f64> + Send> {
    match &s.leader.inputs {
        LeaderInputsSpec::Hover => Box::new(ConstantSchedule::new(
            s.vehicle.mass_kg * s.vehicle.gravity_m_s2,
            Vector3::zeros(),
        )),
        LeaderInputsSpec::Constant {
            thrust_n,
            torque_n_m,
        } => Box::new(ConstantSchedule::new(
            *thrust_n,
            Vector3::new(torque_n_m[0], torque_n_m[1], torque_n_m[2]),
        )),
        LeaderInputsSpec::SinusoidalTorque {
            thrust_n,
            amplitude_n_m,
            angular_frequency_rad_s,
        } => Box::new(SinusoidalTorque {
            thrust: *thrust_n,
            amplitude: *amplitude_n_m,
            frequency: *angular_frequency_rad_s,
        }),
    }
}

/// Maps a formation error at construction (t = t0) to the scenario field it comes from.
pub(crate) fn build_error(e: FormationError) -> ScenarioError {
    let follower_path = |i: usize| format!("followers[{}]", i.saturating_sub(1));
    match &e {
        FormationError::OutsideDomain { follower, trace } => ScenarioError::invalid(
            &follower_path(*follower),
            &format!(
                "initial attitude error E(0) = R_cᵀR has tr E = {trace}: outside \
                 D = {{tr E > -1}} of Lemma 4"
            ),
        ),
        // Theorem 1 is the controller's to check (`Controller::new`): a gain by its name,
        // the condition `f_min − m(k1 + k2) > 0` as the gains table.
        FormationError::Controller(ControlError::InvalidGain { name, .. }) => {
            ScenarioError::invalid(&format!("gains.{name}"), &e.to_string())
        }
        FormationError::Controller(ControlError::InvalidThrustBound { .. }) => {
            ScenarioError::invalid("gains.f_min_n", &e.to_string())
        }
        FormationError::Controller(_) => ScenarioError::invalid("gains", &e.to_string()),
        FormationError::Weights(_) => ScenarioError::invalid("graph", &e.to_string()),
        FormationError::Faults(f) => crate::scenario::faults::fault_error(f),
        FormationError::VanishingVirtualControl { follower, .. }
        | FormationError::VirtualLeader { follower, .. }
        | FormationError::Control { follower, .. } => {
            ScenarioError::invalid(&follower_path(*follower), &e.to_string())
        }
        FormationError::Dynamics {
            vehicle: Some(0), ..
        } => ScenarioError::invalid("leader", &e.to_string()),
        FormationError::Dynamics {
            vehicle: Some(i), ..
        } => ScenarioError::invalid(&follower_path(*i), &e.to_string()),
        FormationError::LeaderInputs { .. } => {
            ScenarioError::invalid("leader.inputs", &e.to_string())
        }
        FormationError::LeaderTrajectory { .. } => {
            ScenarioError::invalid("leader.trajectory", &e.to_string())
        }
        FormationError::InvalidTimeStep { .. } => {
            ScenarioError::invalid("simulation.integrator.step_s", &e.to_string())
        }
        // Not the scenario's name: the file as a whole ("scenario").
        _ => ScenarioError::invalid("", &e.to_string()),
    }
}

/// A failure of the first integrator step (t = 0 → dt), blamed as [`build_error`] does.
pub(crate) fn first_step_error(e: FormationError) -> ScenarioError {
    match build_error(e) {
        ScenarioError::Invalid { path, reason } => ScenarioError::Invalid {
            path,
            reason: format!("the first step (t = 0) fails: {reason}"),
        },
        other => other,
    }
}

/// The initial states of the scenario's followers, in index order.
pub(crate) fn follower_states(s: &Scenario) -> Result<Vec<VehicleState<f64>>, ScenarioError> {
    s.followers
        .iter()
        .enumerate()
        .map(|(k, f)| f.initial_state(k))
        .collect()
}

/// The formation configuration (Algorithm 1's inputs) of a scenario whose followers start
/// from `followers` instead of the scenario's own initial states (a sweep sample).
pub(crate) fn config_with(
    s: &Scenario,
    followers: Vec<VehicleState<f64>>,
) -> Result<FormationConfig<f64>, ScenarioError> {
    let params = s.vehicle.params()?;
    let (graph, lambda) = s.graph()?;
    let leader = s.leader.initial_state()?;
    let offsets = s.followers.iter().map(Follower::offset).collect();
    let mut config = FormationConfig::new(
        params,
        s.gains.gains(),
        s.gains.f_min_n,
        (leader, schedule(s)),
        graph,
        followers,
        offsets,
    );
    config.lambda = lambda;
    config.kinematics = s.simulation.kinematics;
    config.method = s.simulation.integrator.method;
    config.control = match s.simulation.control {
        scenario::ControlMode::Continuous => ControlMode::Continuous,
        scenario::ControlMode::ZeroOrderHold { rate_hz } => ControlMode::ZeroOrderHold {
            period: 1.0 / rate_hz,
        },
    };
    config.faults = s
        .faults
        .as_ref()
        .map(FaultsSpec::config)
        .unwrap_or_default();
    scenario::trajectory::apply(s, &mut config)?;
    // The floor's band is the largest any follower flies (`[gains]` unless certified).
    config.thrust_floor = s.thrust_floor()?;
    Ok(config)
}

/// The heading mode of the scenario's `simulation.heading` (and its optional
/// `[simulation.hybrid_heading]` thresholds), checked.
pub fn heading_mode(s: &Scenario) -> Result<HeadingMode<f64>, ScenarioError> {
    scenario::heading::heading_mode(s.simulation.heading, s.simulation.hybrid_heading.as_ref())
}

/// The followers' law: the paper's controller (Theorem 1 checked by `Controller::new`)
/// with the heading `mode` (`Controller::with_heading`).
pub fn make_law(
    config: &FormationConfig<f64>,
    mode: HeadingMode<f64>,
) -> Result<Controller<f64>, FormationError> {
    Controller::new(config.params, config.gains, config.f_min)
        .and_then(|c| c.with_heading(mode))
        .map_err(FormationError::Controller)
}

/// The formation of `config` with every follower flying [`make_law`]'s controller.
pub fn formation(
    config: FormationConfig<f64>,
    mode: HeadingMode<f64>,
) -> Result<Formation<f64>, FormationError> {
    let law = make_law(&config, mode)?;
    Formation::with_law(config, law, None)
}

/// The formation of `config` with follower `i` flying the paper's controller with gains
/// `gains[i − 1]` (the scenario's [`Scenario::follower_gains`]) and the heading `mode`:
/// [`formation`] itself when every follower flies `config.gains` (shared gains, the
/// paper's scheme), else `Formation::with_follower_laws` (certified per-level gains, each
/// checked against Theorem 1 with `config.f_min` by `Controller::new`).
pub fn formation_with_gains(
    config: FormationConfig<f64>,
    mode: HeadingMode<f64>,
    gains: &[Gains<f64>],
) -> Result<Formation<f64>, FormationError> {
    if gains.iter().all(|g| *g == config.gains) {
        return formation(config, mode);
    }
    let laws = gains
        .iter()
        .map(|&g| {
            Controller::new(config.params, g, config.f_min)
                .and_then(|c| c.with_heading(mode))
                .map_err(FormationError::Controller)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Formation::with_follower_laws(config, laws, None)
}

/// Builds the formation of a (validated) scenario and checks the initial attitude errors
/// against Lemma 4's domain `D` (with the margin [`DOMAIN_MARGIN`]).
pub fn build(s: &Scenario) -> Result<Formation<f64>, ScenarioError> {
    build_with(s, follower_states(s)?)
}

/// As [`build`], with the followers starting from `followers`.
pub fn build_with(
    s: &Scenario,
    followers: Vec<VehicleState<f64>>,
) -> Result<Formation<f64>, ScenarioError> {
    let gains = s.follower_gains()?;
    let formation = formation_with_gains(config_with(s, followers)?, heading_mode(s)?, &gains)
        .map_err(build_error)?;
    check_domain(&formation)?;
    check_first_step(s, &formation)?;
    Ok(formation)
}

/// Everything `run` would refuse before or at its first step, for `vtol-sim validate` and
/// a sweep's nominal scenario: [`build`], then the first integrator step (t = 0 → dt) on
/// that formation, which is then dropped (a run builds its own: a step cannot be undone).
pub fn check_runnable(s: &Scenario) -> Result<(), ScenarioError> {
    build(s)?
        .step(s.simulation.integrator.step_s)
        .map_err(first_step_error)
}

/// Checks what the first integrator step would refuse: every agent's rotation over one
/// step, `|ω(0)|·dt`, below π ([`crate::scenario::check::check_first_rotation`]; the
/// scenario's own states are checked by `validate`, a sweep's drawn states here).
pub(crate) fn check_first_step<L: vtol_control::TrackingLaw<f64> + Sync>(
    s: &Scenario,
    formation: &Formation<f64, L>,
) -> Result<(), ScenarioError> {
    let dt = s.simulation.integrator.step_s;
    for (a, state) in formation.states().iter().enumerate() {
        let path = if a == 0 {
            "leader.angular_velocity_rad_s".to_string()
        } else {
            format!("followers[{}].angular_velocity_rad_s", a - 1)
        };
        check_first_rotation(&path, &state.angular_velocity, dt)?;
    }
    Ok(())
}

/// Checks every follower's `E(0) = R_c(0)ᵀR(0)` against Lemma 4's `D = {tr E > −1}` with
/// the margin [`DOMAIN_MARGIN`] (the formation has evaluated its control law at `t0`).
pub(crate) fn check_domain(formation: &Formation<f64>) -> Result<(), ScenarioError> {
    let outputs = formation
        .outputs()
        .map_err(|e| ScenarioError::invalid("followers", &e.to_string()))?;
    for (k, out) in outputs.iter().enumerate() {
        let trace = out.diagnostics.attitude_error.matrix().trace();
        if !trace.is_finite() || 1.0 + trace <= DOMAIN_MARGIN {
            return Err(ScenarioError::invalid(
                &format!("followers[{k}]"),
                &format!(
                    "initial attitude error E(0) = R_cᵀR has tr E = {trace:.9} (a rotation of \
                     {:.4}°): at the boundary of D = {{tr E > -1}} of Lemma 4",
                    vtol_so3::angle(&out.diagnostics.attitude_error).to_degrees()
                ),
            ));
        }
    }
    Ok(())
}
