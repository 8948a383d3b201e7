//! `simulation.heading` and the optional `[simulation.hybrid_heading]` table: how the
//! heading of (6) is chosen near the Remark 4 singularity `b1d ∥ b3c`
//! (`vtol_control::heading`).
//!
//! ```toml
//! [simulation]
//! heading = "hybrid"   # the default; "blend" is the continuous fallback of Remark 4
//!
//! [simulation.hybrid_heading]   # optional; these are the defaults
//! switch_below = 0.3    # leave the active heading when ‖b3c × h‖ < this
//! admit_above = 0.5     # jump only to a heading with ‖b3c × h‖ ≥ this (≤ 1/√2)
//! hysteresis = 0.1      # a voluntary jump must lower the cost by more than this
//! return_weight = 2.0   # weight of the rotation back to b1d (> 1 + 2 hysteresis)
//! synergy_above_deg = 150.0  # above this attitude error, jump to the reference with the
//!                            # smallest V_R (120 < it <= 180; 180: never)
//! synergy_gap = 0.25    # ... if that lowers V_R/alpha1 by more than this
//! ```
//!
//! The hybrid heading is bit for bit the blend wherever `‖b3c × b1d‖ ≥ 0.3` (and the
//! primary is active), so the paper's Section V runs are unchanged by the default.

use serde::{Deserialize, Serialize};
use vtol_control::{ControlError, HeadingMode, HybridHeading};

use crate::error::ScenarioError;

/// `simulation.heading`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HeadingKey {
    /// Six heading candidates with hysteretic selection (bounded `ω_c`, `ω̇_c`).
    #[default]
    Hybrid,
    /// The continuous blend of Remark 4 (unbounded `ω_c` near one point).
    Blend,
}

impl HeadingKey {
    /// True for the default (not written back).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// `[simulation.hybrid_heading]`: the hybrid heading's thresholds (each optional, the
/// `vtol_control::heading` defaults otherwise).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HybridHeadingSpec {
    /// `s_lo`: the active heading is left when its margin `‖b3c × h‖` drops below it.
    #[serde(default = "default_switch_below")]
    pub switch_below: f64,
    /// `s_hi`: a jump target needs a margin of at least this (`≤ 1/√2`).
    #[serde(default = "default_admit_above")]
    pub admit_above: f64,
    /// `δ`: a voluntary jump must lower the cost by more than this.
    #[serde(default = "default_hysteresis")]
    pub hysteresis: f64,
    /// `w`: the weight of the rotation separating a heading from `b1d` (`> 1 + 2δ`).
    #[serde(default = "default_return_weight")]
    pub return_weight: f64,
    /// `θ_s`, degrees: the synergistic jump is considered above this attitude error of
    /// the active heading (`(120, 180]`, 180: never).
    #[serde(default = "default_synergy_above_deg")]
    pub synergy_above_deg: f64,
    /// `κ`: a synergistic jump must lower `V_R/ᾱ1` (19) by more than this.
    #[serde(default = "default_synergy_gap")]
    pub synergy_gap: f64,
}

fn default_switch_below() -> f64 {
    vtol_control::heading::DEFAULT_SWITCH_BELOW
}
fn default_admit_above() -> f64 {
    vtol_control::heading::DEFAULT_ADMIT_ABOVE
}
fn default_hysteresis() -> f64 {
    vtol_control::heading::DEFAULT_HYSTERESIS
}
fn default_return_weight() -> f64 {
    vtol_control::heading::DEFAULT_RETURN_WEIGHT
}
fn default_synergy_above_deg() -> f64 {
    vtol_control::heading::DEFAULT_SYNERGY_ABOVE.to_degrees()
}
fn default_synergy_gap() -> f64 {
    vtol_control::heading::DEFAULT_SYNERGY_GAP
}

impl Default for HybridHeadingSpec {
    fn default() -> Self {
        Self {
            switch_below: default_switch_below(),
            admit_above: default_admit_above(),
            hysteresis: default_hysteresis(),
            return_weight: default_return_weight(),
            synergy_above_deg: default_synergy_above_deg(),
            synergy_gap: default_synergy_gap(),
        }
    }
}

/// The heading mode of `simulation.heading` with `hybrid` (the table's thresholds, or the
/// defaults). Refuses a `[simulation.hybrid_heading]` table with `heading = "blend"`, and
/// thresholds `vtol_control::HybridHeading::validate` refuses, naming the field.
pub fn heading_mode(
    key: HeadingKey,
    table: Option<&HybridHeadingSpec>,
) -> Result<HeadingMode<f64>, ScenarioError> {
    match (key, table) {
        (HeadingKey::Blend, None) => Ok(HeadingMode::Blend),
        (HeadingKey::Blend, Some(_)) => Err(ScenarioError::invalid(
            "simulation.hybrid_heading",
            "is given but simulation.heading = \"blend\": the thresholds are the hybrid \
             heading's (set heading = \"hybrid\" or remove the table)",
        )),
        (HeadingKey::Hybrid, t) => {
            let t = t.copied().unwrap_or_default();
            let hybrid = HybridHeading {
                switch_below: t.switch_below,
                admit_above: t.admit_above,
                hysteresis: t.hysteresis,
                return_weight: t.return_weight,
                synergy_above: t.synergy_above_deg.to_radians(),
                synergy_gap: t.synergy_gap,
            };
            hybrid.validate().map_err(|e| match e {
                ControlError::InvalidHeadingMode {
                    field: "synergy_above",
                    reason,
                    ..
                } => ScenarioError::invalid(
                    "simulation.hybrid_heading.synergy_above_deg",
                    &format!("is {}: {reason}", t.synergy_above_deg),
                ),
                ControlError::InvalidHeadingMode {
                    field,
                    value,
                    reason,
                } => ScenarioError::invalid(
                    &format!("simulation.hybrid_heading.{field}"),
                    &format!("is {value}: {reason}"),
                ),
                other => ScenarioError::invalid("simulation.hybrid_heading", &other.to_string()),
            })?;
            Ok(HeadingMode::Hybrid(hybrid))
        }
    }
}
