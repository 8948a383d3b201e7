//! `simulation.level_gains`: the followers' gains shared (`[gains]` for everyone, the
//! paper's scheme and the default) or certified per hierarchy level
//! (`vtol_formation::certify::design_level_gains`), so that every follower's reference
//! thrust provably stays above its own Theorem 1 bound `m(k1 + k2)` (Assumption 1 at every
//! depth, docs/errata.md "The thrust bound at depth").
//!
//! ```toml
//! [simulation]
//! level_gains = "certified"   # κ = 0.5, θ_E = 1°
//! # level_gains = "shared"    # the default: every follower flies [gains]
//! # level_gains = { keep = 0.5, attitude_error_deg = 1.0 }   # certified, parameters given
//! ```
//!
//! Certified: `k1, k2` of `[gains]` are scaled per level (the ratio `k1 : k2` and `α1, α2`
//! kept) so that every follower keeps a fraction `keep` (κ, in `(0, 1)`) of its guaranteed
//! reference thrust, `f_lo − m(k1 + k2) ≥ κ f_lo`, as long as every follower's thrust axis
//! stays within `attitude_error_deg` (θ_E, in `[0, 180)`) of its command `b3c`. The
//! guarantee `f_lo` is computed from the leader's thrust (`leader.inputs`); `[gains]` are
//! the largest gains any level flies. Refused, naming the field: no positive gains
//! certify (`attitude_error_deg` too large for the depth, or `keep`), a leader flying a
//! `trajectory` (its thrust range is not known here), `[compensation]` (the bound is for
//! (11) without a compensation term) and Lee 2010 followers (the design is for the paper's
//! law).
//!
//! With certified gains `simulation.thrust_floor = "auto"` stays on, with its band from the
//! largest level gains: the certificate holds only while every thrust axis is within θ_E
//! of its command, which a transient from large initial errors violates (for the first
//! 15–17 s in the depth study); the floor bounds the inherited thrust whatever the
//! attitudes, and above the certified gains' bands its `lower` leaves every follower a
//! wider `‖F‖` margin (≥ 7.2 N in the study) than with the paper's gains (2.07 N). Set
//! `thrust_floor = "off"` to fly (33) as printed on the certificate alone.
//!
//! The price is speed: the certified `k1 + k2` are 2.5–8 times smaller than the paper's,
//! so a follower that drifted during the attitude transient (its thrust misdirected)
//! returns at most `k1 + k2` m/s² strong; in the depth study the certified runs converge
//! within 180 s at depths 2–4 only (not depth 3, width 3) and within 185–351 s at every
//! depth (docs/errata.md, "The thrust bound at depth").

use serde::{Deserialize, Serialize};
use vtol_control::Gains;
use vtol_formation::certify::{CertifyConfig, CertifyError, design_level_gains, follower_gains};

use super::Scenario;
use super::law::LawName;
use crate::error::ScenarioError;

/// Default `keep` (κ): half of every follower's guaranteed thrust kept as margin.
pub const DEFAULT_KEEP: f64 = 0.5;
/// Default `attitude_error_deg` (θ_E), degrees: at 1° the attitude losses (`c_E` of a
/// parent's thrust, 0.76 N a level) of ten levels take 7 N of the leader's 43.3 N; the
/// design then gives `k1 + k2` = 3.25 at depth 2 and 1.05–1.40 at depth 10 on the depth
/// study's graphs (the paper's 8). At 5° a chain of ten is not certifiable.
pub const DEFAULT_ATTITUDE_ERROR_DEG: f64 = 1.0;

/// `simulation.level_gains`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum LevelGainsSpec {
    /// `"shared"` or `"certified"` (with the default parameters).
    Named(LevelGainsName),
    /// `{ keep, attitude_error_deg }`: certified, with these parameters.
    Certified(CertifiedGainsSpec),
}

/// The named settings of `simulation.level_gains`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LevelGainsName {
    /// Every follower flies `[gains]` (the paper's scheme).
    #[default]
    Shared,
    /// Per-level gains certified with [`DEFAULT_KEEP`] and [`DEFAULT_ATTITUDE_ERROR_DEG`].
    Certified,
}

/// The parameters of certified per-level gains (each optional).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CertifiedGainsSpec {
    /// κ in `(0, 1)`: the fraction of its guaranteed reference thrust every follower keeps
    /// above `m(k1 + k2)` (default [`DEFAULT_KEEP`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub keep: Option<f64>,
    /// θ_E in `[0, 180)`, degrees: the attitude error `∠(R e3, b3c)` the certificate
    /// assumes (default [`DEFAULT_ATTITUDE_ERROR_DEG`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attitude_error_deg: Option<f64>,
}

impl Default for LevelGainsSpec {
    fn default() -> Self {
        Self::Named(LevelGainsName::Shared)
    }
}

impl LevelGainsSpec {
    /// True for the default `"shared"` (not written back).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// `(κ, θ_E in rad)` when certified, `None` when shared; ranges checked, naming the
    /// field.
    pub fn certified(&self) -> Result<Option<(f64, f64)>, ScenarioError> {
        let spec = match *self {
            Self::Named(LevelGainsName::Shared) => return Ok(None),
            Self::Named(LevelGainsName::Certified) => CertifiedGainsSpec::default(),
            Self::Certified(spec) => spec,
        };
        let keep = spec.keep.unwrap_or(DEFAULT_KEEP);
        if !(keep.is_finite() && keep > 0.0 && keep < 1.0) {
            return Err(ScenarioError::invalid(
                "simulation.level_gains.keep",
                &format!("is {keep}: the kept fraction κ must be in (0, 1)"),
            ));
        }
        let deg = spec
            .attitude_error_deg
            .unwrap_or(DEFAULT_ATTITUDE_ERROR_DEG);
        if !(deg.is_finite() && (0.0..180.0).contains(&deg)) {
            return Err(ScenarioError::invalid(
                "simulation.level_gains.attitude_error_deg",
                &format!("is {deg}: θ_E must be in [0, 180) degrees"),
            ));
        }
        Ok(Some((keep, deg.to_radians())))
    }
}

/// The scenario field a design error comes from.
fn design_error(e: &CertifyError) -> ScenarioError {
    let path = match e {
        CertifyError::InvalidParameter { field, .. } => match *field {
            "keep" => "simulation.level_gains.keep",
            "attitude_error" => "simulation.level_gains.attitude_error_deg",
            "mass" => "vehicle.mass_kg",
            "leader_thrust.min" | "leader_thrust.max" => "leader.inputs",
            "gain_sum" => "gains",
            _ => "simulation.level_gains",
        },
        CertifyError::WeightMismatch { .. } => "graph",
    };
    ScenarioError::invalid(path, &format!("{e} (simulation.level_gains = certified)"))
}

impl Scenario {
    /// The certification settings of certified level gains: the fleet's mass, the
    /// leader's thrust `f_0` (both ends of its range), θ_E and `[gains]`' `k1 + k2`.
    /// `None` when the gains are shared.
    pub fn level_certify_config(&self) -> Result<Option<(CertifyConfig, f64)>, ScenarioError> {
        let Some((keep, theta_e)) = self.simulation.level_gains.certified()? else {
            return Ok(None);
        };
        let refuse = |reason: &str| {
            Err(ScenarioError::invalid(
                "simulation.level_gains",
                &format!("certified per-level gains {reason}"),
            ))
        };
        if self.leader.trajectory.is_some() {
            return refuse(
                "need the leader's thrust range: a `leader.trajectory` leader's is not known here",
            );
        }
        if self.compensation.is_some() {
            return refuse(
                "bound (11) without a compensation term: remove `[compensation]` or use \"shared\"",
            );
        }
        if let Some(k) = self
            .follower_laws()
            .iter()
            .position(|l| *l == LawName::Lee2010)
        {
            return refuse(&format!(
                "are designed for the paper's law; followers[{k}] flies lee2010"
            ));
        }
        let f0 = self.leader.inputs.thrust(&self.vehicle);
        let g = &self.gains;
        Ok(Some((
            CertifyConfig {
                mass: self.vehicle.mass_kg,
                leader_thrust: (f0, f0),
                attitude_error: theta_e,
                gain_sum: vec![g.k1 + g.k2; 2],
            },
            keep,
        )))
    }

    /// The gains by hierarchy level (index `ℓ` = level `ℓ`, index 0 the leader's, unused)
    /// when `simulation.level_gains` is certified, designed by
    /// `vtol_formation::certify::design_level_gains` from `[gains]`; `None` when shared.
    ///
    /// # Errors
    /// A [`ScenarioError`] naming the field when no positive gains certify every follower
    /// (`simulation.level_gains.attitude_error_deg` or `.keep`) or the combination is not
    /// supported (see the [module docs](self)).
    pub fn level_gains(&self) -> Result<Option<Vec<Gains<f64>>>, ScenarioError> {
        let Some((config, keep)) = self.level_certify_config()? else {
            return Ok(None);
        };
        let (graph, gamma) = self.gamma()?;
        design_level_gains(&graph, &gamma, &config, &self.gains.gains(), keep)
            .map(Some)
            .map_err(|e| design_error(&e))
    }

    /// Each follower's gains, follower `i` at index `i − 1`: its level's when certified,
    /// `[gains]` otherwise.
    pub fn follower_gains(&self) -> Result<Vec<Gains<f64>>, ScenarioError> {
        match self.level_gains()? {
            Some(levels) => {
                let (graph, _) = self.graph()?;
                Ok(follower_gains(&graph, &levels))
            }
            None => Ok(vec![self.gains.gains(); self.followers.len()]),
        }
    }

    /// Each follower's Theorem 1 band `m(k1 + k2)` of its own gains, N (follower `i` at
    /// index `i − 1`).
    pub fn follower_bands(&self) -> Result<Vec<f64>, ScenarioError> {
        Ok(self
            .follower_gains()?
            .iter()
            .map(|g| self.vehicle.mass_kg * (g.k1 + g.k2))
            .collect())
    }

    /// The largest `k1 + k2` any follower flies (`[gains]`' when shared), for the
    /// inherited-thrust floor's band.
    pub fn largest_gain_sum(&self) -> Result<f64, ScenarioError> {
        Ok(self
            .follower_gains()?
            .iter()
            .map(|g| g.k1 + g.k2)
            .fold(0.0, f64::max))
    }

    /// The inherited-thrust floor of the scenario (`simulation.thrust_floor`), its band
    /// from the largest gains any follower flies; `None` for `"off"`.
    pub fn thrust_floor(&self) -> Result<Option<vtol_formation::ThrustFloor<f64>>, ScenarioError> {
        self.simulation.thrust_floor.floor(
            self.vehicle.mass_kg,
            self.largest_gain_sum()?,
            self.gains.f_min_n,
        )
    }
}
