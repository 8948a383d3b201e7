//! `simulation.thrust_floor`: the lower bound on the thrust a follower inherits
//! (`vtol_follower::thrust_floor`), which keeps `‖F‖` of (11) away from 0 when the
//! parents' commanded thrust dips or their thrust axes spread.
//!
//! ```toml
//! [simulation]
//! thrust_floor = "auto"    # the default: lower = m(k1 + k2) + (f_min − m(k1 + k2))/4,
//!                          # upper = f_min
//! # thrust_floor = "off"   # (33) as printed (the paper's runs)
//! # thrust_floor = { lower_n = 38.0, upper_n = 43.0 }
//! ```
//!
//! `lower_n` must exceed `m(k1 + k2)` (then `‖F‖ ≥ (lower − m(k1 + k2))/m > 0`) and
//! `upper_n` exceed `lower_n`. Where the inherited thrust along the virtual leader's axis is
//! at least `upper_n` the law is (33) as printed.

use serde::{Deserialize, Serialize};
use vtol_formation::ThrustFloor;

use crate::error::ScenarioError;

/// `simulation.thrust_floor`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ThrustFloorSpec {
    /// `"auto"` or `"off"`.
    Named(FloorName),
    /// `{ lower_n, upper_n }`, N.
    Explicit {
        /// The guaranteed inherited thrust, N.
        lower_n: f64,
        /// The inherited thrust above which nothing changes, N.
        upper_n: f64,
    },
}

/// The named settings of `simulation.thrust_floor`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FloorName {
    /// `lower = m(k1 + k2) + (f_min − m(k1 + k2))/4`, `upper = f_min`: the floor acts only
    /// where Assumption 1 fails (`f_min < f_0`), and its ramp is three quarters of the
    /// slack `f_min − m(k1 + k2)` wide (the ramp's curvature `ψ''` enters `ä_ff` as
    /// `ψ'' ṡ²`: a wider ramp, smaller torque spikes), keeping `‖F‖ ≥ (f_min − m(k1 + k2))/(4m)`.
    #[default]
    Auto,
    /// No floor.
    Off,
}

impl ThrustFloorSpec {
    /// True for the default `"auto"` (not written back).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// The floor for a fleet of mass `mass_kg`, gains `k1 + k2 = k_sum` and Assumption 1's
    /// `f_min_n`; `None` for `"off"`. Refuses, naming the field, a floor that does not
    /// keep `‖F‖ > 0` (`lower_n ≤ m(k1 + k2)`) or is not increasing.
    pub fn floor(
        &self,
        mass_kg: f64,
        k_sum: f64,
        f_min_n: f64,
    ) -> Result<Option<ThrustFloor<f64>>, ScenarioError> {
        let bound = mass_kg * k_sum;
        let (lower, upper) = match *self {
            Self::Named(FloorName::Off) => return Ok(None),
            Self::Named(FloorName::Auto) => (bound + 0.25 * (f_min_n - bound), f_min_n),
            Self::Explicit { lower_n, upper_n } => (lower_n, upper_n),
        };
        let explicit = matches!(self, Self::Explicit { .. });
        let field = |name: &str| {
            if explicit {
                format!("simulation.thrust_floor.{name}")
            } else {
                "simulation.thrust_floor".to_string()
            }
        };
        if !(lower.is_finite() && lower > bound) {
            return Err(ScenarioError::invalid(
                &field("lower_n"),
                &format!(
                    "lower bound {lower} N must be finite and exceed m(k1 + k2) = {bound} N \
                     (then ‖F‖ of (11) stays > 0)"
                ),
            ));
        }
        if !(upper.is_finite() && upper > lower) {
            return Err(ScenarioError::invalid(
                &field("upper_n"),
                &format!("upper {upper} N must be finite and exceed lower_n = {lower} N"),
            ));
        }
        Ok(Some(ThrustFloor { lower, upper }))
    }
}

impl Default for ThrustFloorSpec {
    fn default() -> Self {
        Self::Named(FloorName::Auto)
    }
}
