//! The TOML scenario format: everything one run of Section V needs, with units in the keys.
//! Plain data: this module and its children never build a formation or run anything.
//!
//! - this file: the [`Scenario`], parsing and writing back;
//! - its tables, each with the conversion to its domain value: [`vehicle`], [`gains`],
//!   [`agents`] (leader and followers), [`graph_spec`], [`simulation`] (with
//!   [`heading`], [`thrust_floor`], [`level_gains`]), [`output`], [`law`], [`trajectory`];
//! - [`check`]: [`Scenario::validate`], everything serde cannot check;
//! - [`faults`]: the `[faults]` table; [`sweep`]: the `[sweep]` table.
//!
//! Parsing ([`Scenario::from_toml_str`]) is strict: every table denies unknown fields, a
//! missing or unknown field is reported with its path (`followers[2].offset_m`), malformed
//! TOML with its line and column, and a parsed scenario is then validated
//! ([`Scenario::validate`]): Assumption 1's `f_d > f_min`, Assumption 2's acyclic graph
//! with the λ's of eq. (28), whole numbers of steps, and finite numbers everywhere. What
//! needs the formation itself — Theorem 1's `f_min − m(k1 + k2) > 0` (checked by
//! `vtol_control::Controller::new`) and initial attitudes inside `D = {tr E > −1}`
//! (Lemma 4) — is checked when the formation is built, once, by [`crate::setup::build`].
//! [`Scenario::to_toml_string`] writes a scenario back; parsing that text gives an
//! identical scenario.
//!
//! Mirror types: a table has its own type here only where the file differs from the
//! domain type (units in the keys, `rate_hz` instead of a period, `lambda` on an edge);
//! the integrator method is `vtol_dynamics::Method` and the kinematics
//! `vtol_formation::KinematicsMode` themselves.

pub mod agents;
pub mod check;
pub mod faults;
pub mod gains;
pub mod graph_spec;
pub mod heading;
pub mod law;
pub mod level_gains;
pub mod output;
pub mod simulation;
pub mod step_check;
pub mod sweep;
pub mod thrust_floor;
pub mod trajectory;
pub mod vehicle;

use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;
use faults::FaultsSpec;
use law::{LawName, LeeGainsSpec};
use sweep::SweepSpec;
use trajectory::CompensationSpec;

pub use agents::{Follower, Leader, LeaderInputsSpec};
pub use gains::GainsSpec;
pub use graph_spec::{Edge, GraphSpec};
pub use output::{FigureKind, ImageFormat, Output};
pub use simulation::{ControlMode, Integrator, Simulation};
pub use vehicle::{Inertia, Vehicle};

/// A complete simulation scenario (one TOML file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Short name, used for the output folder `out/<name>/`: ASCII letters, digits, `_`, `-`.
    pub name: String,
    /// Free text shown in summaries.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The vehicle model shared by every agent (eq. (1)).
    pub vehicle: Vehicle,
    /// Controller gains and the thrust bound `f_min` of Assumption 1.
    pub gains: GainsSpec,
    /// The leader, agent 0 (eq. (2)).
    pub leader: Leader,
    /// The communication graph (Assumption 2) and its weights λ (eq. (28)).
    pub graph: GraphSpec,
    /// Followers 1…n, in order.
    pub followers: Vec<Follower>,
    /// Horizon, integrator, control and kinematics modes, log rate.
    pub simulation: Simulation,
    /// Which files and figures a run writes.
    #[serde(default)]
    pub output: Output,
    /// Ranges of a Monte Carlo sweep (`vtol-sim sweep`); ignored by `vtol-sim run`.
    /// Absent: [`SweepSpec::default`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSpec>,
    /// Faults and disturbances (sensor noise, rotor limits, wind, message delay, parent
    /// loss), each off by default. Absent: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub faults: Option<FaultsSpec>,
    /// How the followers compensate external forces (drag feed-forward, integral
    /// action; [`trajectory`]). Absent: none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub compensation: Option<CompensationSpec>,
    /// The followers' tracking law (see [`law`]): `"peng2018"` (default) or `"lee2010"`.
    #[serde(default, skip_serializing_if = "LawName::is_default")]
    pub controller: LawName,
    /// The Lee 2010 gains (`[lee_gains]`, see [`law`]); absent: matched to `[gains]`.
    #[serde(default, rename = "lee_gains", skip_serializing_if = "Option::is_none")]
    pub lee_gains_table: Option<LeeGainsSpec>,
}

/// `a / b` when it is a whole number ≥ 1 (to 1e-6 relative), else `None`.
pub(crate) fn whole_multiple(a: f64, b: f64) -> Option<usize> {
    let q = a / b;
    let r = q.round();
    if r >= 1.0 && (q - r).abs() <= 1e-6 * r && r < usize::MAX as f64 {
        // `r` is a whole, positive, in-range float: the cast is exact.
        Some(r as usize)
    } else {
        None
    }
}

impl Scenario {
    /// Parses and validates a scenario from TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, ScenarioError> {
        let limit = check::MAX_SCENARIO_BYTES;
        if text.len() as u64 > limit {
            return Err(ScenarioError::invalid(
                "",
                &format!(
                    "the text is {} bytes, more than MAX_SCENARIO_BYTES = {limit}",
                    text.len()
                ),
            ));
        }
        let de = toml::Deserializer::parse(text).map_err(|e| ScenarioError::from_toml(text, &e))?;
        let scenario: Scenario = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            ScenarioError::from_toml_at(text, &path, e.inner())
        })?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Reads, parses and validates a scenario file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ScenarioError> {
        use std::io::Read;
        let limit = check::MAX_SCENARIO_BYTES;
        let io = |reason: String| ScenarioError::Io {
            path: path.display().to_string(),
            reason,
        };
        // At most `limit` + 1 bytes are read (an endless file such as /dev/zero included).
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| f.take(limit + 1).read_to_end(&mut bytes))
            .map_err(|e| io(e.to_string()))?;
        if bytes.len() as u64 > limit {
            return Err(io(format!(
                "holds more than MAX_SCENARIO_BYTES = {limit} bytes"
            )));
        }
        let text = String::from_utf8(bytes).map_err(|e| io(e.to_string()))?;
        let mut s = Self::from_toml_str(&text)?;
        if let Some(base) = path.parent() {
            trajectory::resolve_paths(&mut s, base);
        }
        Ok(s)
    }

    /// The scenario as TOML text; [`Scenario::from_toml_str`] of it gives `self` back.
    pub fn to_toml_string(&self) -> Result<String, ScenarioError> {
        toml::to_string_pretty(self).map_err(|e| ScenarioError::invalid("", &e.to_string()))
    }

    /// Number of followers `n`.
    pub fn follower_count(&self) -> usize {
        self.followers.len()
    }
}
