//! The thrust bound at depth for a scenario: `vtol_formation::certify` on its graph,
//! weights (30) and each follower's own gains, and the inherited-thrust floor when the
//! scenario flies one (`Certificate::with_thrust_floor`). `validate` warns with its
//! numbers when it does not certify every follower and prints the per-level gains and
//! margins ([`CertificateReport::lines`]); the summary reports it beside the observed
//! margin.
//!
//! The attitude-error bound `θ_E` the certificate assumes: with shared gains, Lemma 4's
//! from the largest initial `V_R(0)` (`certify::attitude_bound_from_lyapunov`; exact for
//! `Exact` kinematics, where `V_R` does not increase, an estimate for `Paper`); with
//! certified per-level gains, the design's `simulation.level_gains.attitude_error_deg`,
//! with a warning when Lemma 4's bound at `t0` is larger (the certificate then applies once
//! every attitude error is within `θ_E`).

use vtol_control::Gains;
use vtol_formation::certify::{CertifyConfig, attitude_bound_from_lyapunov};
use vtol_formation::{Certificate, certify};

use crate::error::ScenarioError;
use crate::row_diagnostics::RecordedDiagnostics;
use crate::scenario::Scenario;

/// A scenario's certificate with what it was computed from.
#[derive(Debug, Clone, PartialEq)]
pub struct CertificateReport {
    /// By follower, with the floor applied when the scenario flies one.
    pub certificate: Certificate,
    /// The gains by level when certified (index `ℓ` = level `ℓ`), `None` when shared.
    pub level_gains: Option<Vec<Gains<f64>>>,
    /// `θ_E` the certificate assumes, rad.
    pub attitude_error: f64,
    /// Lemma 4's bound on the attitude error from the initial `V_R(0)`, rad (`π`: none).
    pub lemma4_attitude_error: f64,
    /// The inherited-thrust floor's lower bound, N, when the scenario flies one.
    pub floor_lower: Option<f64>,
}

impl CertificateReport {
    /// The per-level gains and every follower's certified margin, one line each (for
    /// `vtol-sim validate`).
    #[must_use]
    pub fn lines(&self) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(levels) = &self.level_gains {
            for (level, g) in levels.iter().enumerate().skip(1) {
                out.push(format!(
                    "certified gains, level {level}: k1 = {:.4}, k2 = {:.4} (k1 + k2 = {:.4}), alpha1 = {}, alpha2 = {}",
                    g.k1,
                    g.k2,
                    g.k1 + g.k2,
                    g.alpha1,
                    g.alpha2
                ));
            }
        }
        out.push(format!(
            "thrust certificate with theta_E = {:.3} deg{}",
            self.attitude_error.to_degrees(),
            self.floor_lower.map_or(String::new(), |l| format!(
                " and the inherited-thrust floor (lower {l:.3} N)"
            ))
        ));
        for c in &self.certificate.followers {
            out.push(format!(
                "follower {} (level {}): guaranteed reference thrust {:.3} N, m(k1+k2) = {:.3} N, certified margin {:.3} N",
                c.node, c.level, c.thrust_lower, c.bound, c.margin
            ));
        }
        out
    }

    /// The certificate's warnings ([`Certificate::warnings`]), and with certified gains
    /// one more when Lemma 4's bound on the initial attitude errors exceeds `θ_E`.
    #[must_use]
    pub fn warnings(&self) -> Vec<String> {
        let mut out = self.certificate.warnings();
        if self.level_gains.is_some() && self.lemma4_attitude_error > self.attitude_error {
            out.push(format!(
                "simulation.level_gains: the certificate assumes attitude errors within theta_E = {:.3} deg, Lemma 4 bounds the initial ones by {:.3} deg only: it applies once every follower's attitude error is within theta_E{}",
                self.attitude_error.to_degrees(),
                self.lemma4_attitude_error.to_degrees(),
                if self.floor_lower.is_some() {
                    " (the floor covers the transient)"
                } else {
                    "; nothing bounds the transient (simulation.thrust_floor is off)"
                }
            ));
        }
        out
    }
}

/// The certificate of `s` with its formation `formation` at `t0` (for `V_R(0)`), as
/// [`report`] computes it.
///
/// # Errors
/// As [`report`].
pub fn certificate<F: RecordedDiagnostics>(
    s: &Scenario,
    formation: &F,
) -> Result<Certificate, ScenarioError> {
    report(s, formation).map(|r| r.certificate)
}

/// The certificate of `s` with its formation `formation` at `t0`: each follower's own
/// gains (its level's when `simulation.level_gains` is certified), `θ_E` as in the
/// [module docs](self), the floor when flown.
///
/// # Errors
/// A [`ScenarioError`] naming the graph, the followers or the gains when the certificate
/// cannot be computed.
pub fn report<F: RecordedDiagnostics>(
    s: &Scenario,
    formation: &F,
) -> Result<CertificateReport, ScenarioError> {
    let (graph, gamma) = s.gamma()?;
    let mut v_r0 = 0.0_f64;
    for i in 1..=graph.followers() {
        if let Some(d) = formation.row_diagnostics(i) {
            let d = d.map_err(|e| ScenarioError::invalid("followers", &e.to_string()))?;
            v_r0 = v_r0.max(d.v_r);
        }
    }
    let g = &s.gains;
    let lemma4 = attitude_bound_from_lyapunov(v_r0, g.alpha1);
    let level_gains = s.level_gains()?;
    let config = match (s.level_certify_config()?, &level_gains) {
        (Some((config, _)), Some(levels)) => CertifyConfig {
            gain_sum: levels.iter().map(|g| g.k1 + g.k2).collect(),
            ..config
        },
        _ => {
            let f0 = s.leader.inputs.thrust(&s.vehicle);
            CertifyConfig {
                mass: s.vehicle.mass_kg,
                leader_thrust: (f0, f0),
                // `certify` takes θ_E in [0, π); Lemma 4 gives π when nothing bounds the
                // error. At 3.1 rad c_E = 2 sin(θ_E/2) is within 1e-3 of its supremum 2.
                attitude_error: lemma4.min(3.1),
                gain_sum: vec![g.k1 + g.k2; 2],
            }
        }
    };
    let cert = certify(&graph, &gamma, &config)
        .map_err(|e| ScenarioError::invalid("gains", &e.to_string()))?;
    let floor = s.thrust_floor()?;
    Ok(CertificateReport {
        certificate: match floor {
            Some(fl) => cert.with_thrust_floor(fl.lower),
            None => cert,
        },
        level_gains,
        attitude_error: config.attitude_error,
        lemma4_attitude_error: lemma4,
        floor_lower: floor.map(|f| f.lower),
    })
}
