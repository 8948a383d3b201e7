//! The thrust bound at depth for a scenario: `vtol_formation::certify` on its graph,
//! weights (30) and gains, with the attitude-error bound of Lemma 4 from the initial
//! `V_R(0)` (`certify::attitude_bound_from_lyapunov`), and the inherited-thrust floor
//! when the scenario flies one (`Certificate::with_thrust_floor`). `validate` warns with
//! its numbers when it does not certify every follower; the summary reports it beside the
//! observed margin.

use vtol_formation::certify::{CertifyConfig, attitude_bound_from_lyapunov};
use vtol_formation::{Certificate, certify, gamma_weights, lambda_weights};

use crate::error::ScenarioError;
use crate::row_diagnostics::RecordedDiagnostics;
use crate::scenario::Scenario;

/// The certificate of `s` with its formation `formation` at `t0` (for `V_R(0)`). The
/// attitude bound `θ_E` is Lemma 4's, from the largest `V_R(0)`: exact for `Exact`
/// kinematics, where `V_R` does not increase; an estimate for `Paper` kinematics.
///
/// # Errors
/// A [`ScenarioError`] naming the graph, the followers or the gains when the certificate
/// cannot be computed.
pub fn certificate<F: RecordedDiagnostics>(
    s: &Scenario,
    formation: &F,
) -> Result<Certificate, ScenarioError> {
    let (graph, lambda) = s.graph()?;
    let gamma = gamma_weights(
        &lambda_weights(&graph, &lambda)
            .map_err(|e| ScenarioError::invalid("graph", &e.to_string()))?,
    );
    let mut v_r0 = 0.0_f64;
    for i in 1..=graph.followers() {
        if let Some(d) = formation.row_diagnostics(i) {
            let d = d.map_err(|e| ScenarioError::invalid("followers", &e.to_string()))?;
            v_r0 = v_r0.max(d.v_r);
        }
    }
    let g = &s.gains;
    let f0 = s.leader.inputs.thrust(&s.vehicle);
    let config = CertifyConfig {
        mass: s.vehicle.mass_kg,
        leader_thrust: (f0, f0),
        attitude_error: attitude_bound_from_lyapunov(v_r0, g.alpha1).min(3.1),
        gain_sum: vec![g.k1 + g.k2; 2],
    };
    let cert = certify(&graph, &gamma, &config)
        .map_err(|e| ScenarioError::invalid("gains", &e.to_string()))?;
    let floor = s
        .simulation
        .thrust_floor
        .floor(s.vehicle.mass_kg, g.k1 + g.k2, g.f_min_n)?;
    Ok(match floor {
        Some(fl) => cert.with_thrust_floor(fl.lower),
        None => cert,
    })
}
