//! The formation of a scenario in which some follower flies the Lee 2010 law
//! (`controller = "lee2010"`, see [`crate::scenario::law`]): a
//! `Formation<f64, AnyLaw<f64>>` with one law per follower. A scenario whose followers all
//! fly the paper's law is built by [`crate::setup::build`] as before (the same formation
//! type and numbers).

use vtol_control::{AnyLaw, AnyOutput, Controller, LeeController};
use vtol_dynamics::VehicleState;
use vtol_formation::{Formation, FormationError};

use crate::error::ScenarioError;
use crate::scenario::Scenario;
use crate::scenario::law::LawName;
use crate::setup::{
    DOMAIN_MARGIN, build_error, check_first_step, config_with, first_step_error, follower_states,
    heading_mode,
};

/// The laws of the scenario's followers, in order (the paper's with the follower's own
/// gains, `Scenario::follower_gains`, checked against Theorem 1 by `Controller::new`, and
/// the scenario's heading, `simulation.heading`, as in [`crate::setup::build`]; errors
/// mapped to the `gains` fields as there).
pub fn follower_laws(s: &Scenario) -> Result<Vec<AnyLaw<f64>>, ScenarioError> {
    let params = s.vehicle.params()?;
    let f_min = s.gains.f_min_n;
    let mode = heading_mode(s)?;
    let (lee_gains, feedback) = s.lee_gains()?;
    s.follower_laws()
        .into_iter()
        .zip(s.follower_gains()?)
        .map(|(name, gains)| match name {
            LawName::Peng2018 => Controller::new(params, gains, f_min)
                .and_then(|c| c.with_heading(mode))
                .map(AnyLaw::Peng)
                .map_err(|e| build_error(FormationError::Controller(e))),
            LawName::Lee2010 => LeeController::new(params, lee_gains)
                .map(|c| AnyLaw::Lee(c.with_feedback(feedback)))
                .map_err(|e| ScenarioError::invalid("lee_gains", &e.to_string())),
        })
        .collect()
}

/// Builds the formation of a (validated) scenario with a law per follower, and checks the
/// paper's followers' initial attitude errors against Lemma 4's `D` and every agent's first
/// rotation (as [`crate::setup::build`]).
pub fn build(s: &Scenario) -> Result<Formation<f64, AnyLaw<f64>>, ScenarioError> {
    build_with(s, follower_states(s)?)
}

/// As [`build`], with the followers starting from `followers` (a sweep's drawn states).
pub fn build_with(
    s: &Scenario,
    followers: Vec<VehicleState<f64>>,
) -> Result<Formation<f64, AnyLaw<f64>>, ScenarioError> {
    let config = config_with(s, followers)?;
    let formation =
        Formation::with_follower_laws(config, follower_laws(s)?, None).map_err(build_error)?;
    check_domain(&formation)?;
    check_first_step(s, &formation)?;
    Ok(formation)
}

/// [`crate::setup::check_runnable`] for any scenario: with a law per follower when some
/// follower flies Lee's, else the paper's formation as before.
pub fn check_runnable(s: &Scenario) -> Result<(), ScenarioError> {
    if !s.uses_lee() {
        return crate::setup::check_runnable(s);
    }
    build(s)?
        .step(s.simulation.integrator.step_s)
        .map_err(first_step_error)
}

/// Lemma 4's domain check of `setup::check_domain` on the paper's followers (a
/// Lee follower has no `D`).
pub fn check_domain(formation: &Formation<f64, AnyLaw<f64>>) -> Result<(), ScenarioError> {
    for i in 1..=formation.followers() {
        let Some(out) = formation.any_output(i) else {
            continue;
        };
        let out = out.map_err(|e| ScenarioError::invalid("followers", &e.to_string()))?;
        let AnyOutput::Peng(out) = out else {
            continue;
        };
        let e = out.diagnostics.attitude_error;
        let trace = e.matrix().trace();
        if !trace.is_finite() || 1.0 + trace <= DOMAIN_MARGIN {
            return Err(ScenarioError::invalid(
                &format!("followers[{}]", i - 1),
                &format!(
                    "initial attitude error E(0) = R_cᵀR has tr E = {trace:.9} (a rotation of \
                     {:.4}°): at the boundary of D = {{tr E > -1}} of Lemma 4",
                    vtol_so3::angle(&e).to_degrees()
                ),
            ));
        }
    }
    Ok(())
}
