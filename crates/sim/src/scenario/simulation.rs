//! `[simulation]`: horizon, integrator, control and kinematics modes, log rate, heading,
//! the inherited-thrust floor and the per-level gains.

use serde::{Deserialize, Serialize};
use vtol_dynamics::Method;
use vtol_formation::KinematicsMode;

use super::{heading, level_gains, thrust_floor, whole_multiple};

/// Integration and logging settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Simulation {
    /// Simulated horizon, s.
    pub duration_s: f64,
    /// The fixed-step integrator.
    pub integrator: Integrator,
    /// Continuous-time control (evaluated at every integrator stage) or a zero-order hold.
    #[serde(default)]
    pub control: ControlMode,
    /// How the virtual leader's rates are formed (docs/errata.md, erratum 4): `paper`
    /// (the default) or `exact`.
    #[serde(default, with = "kinematics_key")]
    pub kinematics: KinematicsMode,
    /// Log rate, Hz; its period must be a whole number of integrator steps.
    pub log_rate_hz: f64,
    /// The heading near the Remark 4 singularity: `hybrid` (the default) or `blend`
    /// ([`heading`]).
    #[serde(default, skip_serializing_if = "heading::HeadingKey::is_default")]
    pub heading: heading::HeadingKey,
    /// The hybrid heading's thresholds (optional; only with `heading = "hybrid"`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hybrid_heading: Option<heading::HybridHeadingSpec>,
    /// The lower bound on the inherited thrust: `"auto"` (the default), `"off"` or
    /// `{ lower_n, upper_n }` ([`thrust_floor`]).
    #[serde(
        default,
        skip_serializing_if = "thrust_floor::ThrustFloorSpec::is_default"
    )]
    pub thrust_floor: thrust_floor::ThrustFloorSpec,
    /// The followers' gains: `"shared"` (the default, `[gains]` for everyone) or
    /// `"certified"` per hierarchy level ([`level_gains`]).
    #[serde(
        default,
        skip_serializing_if = "level_gains::LevelGainsSpec::is_default"
    )]
    pub level_gains: level_gains::LevelGainsSpec,
}

/// Integrator method and step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Integrator {
    /// `rk4` (RKMK4 on SO(3)) or `lie_euler`.
    pub method: Method,
    /// Fixed step, s.
    pub step_s: f64,
}

/// When the control law is evaluated.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum ControlMode {
    /// At every integrator stage (continuous-time law).
    #[default]
    Continuous,
    /// Sampled at `rate_hz` and held in between; the period must be a whole number of
    /// integrator steps.
    ZeroOrderHold {
        /// Sample rate, Hz.
        rate_hz: f64,
    },
}

/// `simulation.kinematics` as the file spells it (`paper`, `exact`): the domain enum
/// `KinematicsMode` serializes its variants by their Rust names.
mod kinematics_key {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};
    use vtol_formation::KinematicsMode;

    #[derive(Serialize, Deserialize)]
    #[serde(rename_all = "snake_case")]
    enum Key {
        Paper,
        Exact,
    }

    pub fn serialize<S: Serializer>(mode: &KinematicsMode, s: S) -> Result<S::Ok, S::Error> {
        match mode {
            KinematicsMode::Paper => Key::Paper,
            KinematicsMode::Exact => Key::Exact,
        }
        .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<KinematicsMode, D::Error> {
        Ok(match Key::deserialize(d)? {
            Key::Paper => KinematicsMode::Paper,
            Key::Exact => KinematicsMode::Exact,
        })
    }
}

impl Simulation {
    /// Number of integrator steps in the horizon (`duration / step`, rounded).
    pub fn steps(&self) -> usize {
        whole_multiple(self.duration_s, self.integrator.step_s).unwrap_or(0)
    }

    /// Integrator steps between two log rows.
    pub fn log_every(&self) -> usize {
        whole_multiple(1.0 / self.log_rate_hz, self.integrator.step_s).unwrap_or(1)
    }

    /// Integrator steps between two control samples (1 for continuous control).
    pub fn hold_every(&self) -> usize {
        match self.control {
            ControlMode::Continuous => 1,
            ControlMode::ZeroOrderHold { rate_hz } => {
                whole_multiple(1.0 / rate_hz, self.integrator.step_s).unwrap_or(1)
            }
        }
    }
}
