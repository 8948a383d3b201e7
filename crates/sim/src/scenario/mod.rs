//! The TOML scenario format: everything one run of Section V needs, with units in the keys.
//! Plain data: this module and its children never build a formation or run anything.
//!
//! - this file: the [`Scenario`] and its tables, parsing and writing back, and the
//!   conversions of a table to its domain value (`VehicleParams`, initial states, …);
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

pub mod check;
pub mod faults;
pub mod heading;
pub mod law;
pub mod step_check;
pub mod sweep;
pub mod thrust_floor;
pub mod trajectory;

use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};
use vtol_dynamics::{Method, VehicleParams, VehicleState};
use vtol_formation::KinematicsMode;

use crate::error::ScenarioError;
use faults::FaultsSpec;
use law::{LawName, LeeGainsSpec};
use sweep::SweepSpec;
use trajectory::{CompensationSpec, TrajectorySpec};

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

/// Mass, inertia and gravity (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// `m`, kg.
    pub mass_kg: f64,
    /// `J`, kg·m², body frame.
    pub inertia_kg_m2: Inertia,
    /// `g`, m/s² (along +e3, the inertial z axis points down).
    pub gravity_m_s2: f64,
    /// Linear rotor drag `F = −R D Rᵀ v` on the followers, `D = diag(…)` in N·s/m
    /// (absent: none; the leader (2) is drag-free).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag_n_s_m: Option<[f64; 3]>,
}

/// The inertia matrix, either by its diagonal or in full (row-major, must be symmetric).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum Inertia {
    /// `J = diag(Jxx, Jyy, Jzz)`.
    Diagonal([f64; 3]),
    /// The full symmetric matrix, rows first.
    Full([[f64; 3]; 3]),
}

/// Gains of the control law (11)–(16) and `f_min` of Assumption 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainsSpec {
    /// `k1 > 0`, position gain of (11), m/s² (the saturation `σ` is dimensionless).
    pub k1: f64,
    /// `k2 > 0`, velocity gain of (11), m/s².
    pub k2: f64,
    /// `α1 > 0`, attitude gain of (16), N·m.
    pub alpha1: f64,
    /// `α2 > 0`, angular-rate gain of (16), N·m·s.
    pub alpha2: f64,
    /// `f_min`, N: a known lower bound of the leader's thrust, `f_d > f_min` (Assumption 1);
    /// Theorem 1 needs `f_min − m(k1 + k2) > 0`.
    pub f_min_n: f64,
}

/// The leader's initial state and input schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Leader {
    /// `p0(0)`, m (default the origin).
    #[serde(default)]
    pub position_m: [f64; 3],
    /// `v0(0)`, m/s.
    #[serde(default)]
    pub velocity_m_s: [f64; 3],
    /// `Θ0(0) = [φ, θ, ψ]` in radians (give this or `euler_deg`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub euler_rad: Option<[f64; 3]>,
    /// `Θ0(0) = [φ, θ, ψ]` in degrees (give this or `euler_rad`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub euler_deg: Option<[f64; 3]>,
    /// `ω0(0)`, rad/s, body frame.
    #[serde(default)]
    pub angular_velocity_rad_s: [f64; 3],
    /// The leader's thrust and torque over time (default `hover`).
    #[serde(default)]
    pub inputs: LeaderInputsSpec,
    /// A trajectory the leader flies exactly, instead of its initial state and `inputs`
    /// ([`trajectory`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<TrajectorySpec>,
}

/// The leader's input schedule `(f0(t), τ0(t))`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum LeaderInputsSpec {
    /// Hover: `f0 = m g`, `τ0 = 0` (Section V-A).
    #[default]
    Hover,
    /// Constant thrust and torque.
    Constant {
        /// `f0`, N.
        thrust_n: f64,
        /// `τ0`, N·m, body frame.
        torque_n_m: [f64; 3],
    },
    /// Section V-B: constant thrust, `τ0 = [a sin(w t), 0, a cos(w t)]`.
    SinusoidalTorque {
        /// `f0`, N.
        thrust_n: f64,
        /// `a`, N·m.
        amplitude_n_m: f64,
        /// `w`, rad/s.
        angular_frequency_rad_s: f64,
    },
}

impl LeaderInputsSpec {
    /// The leader's (constant) thrust `f0`, N.
    pub fn thrust(&self, vehicle: &Vehicle) -> f64 {
        match self {
            Self::Hover => vehicle.mass_kg * vehicle.gravity_m_s2,
            Self::Constant { thrust_n, .. } | Self::SinusoidalTorque { thrust_n, .. } => *thrust_n,
        }
    }
}

/// The DAG (Assumption 2): edges `child ← parent` with weights λ (eq. (28)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraphSpec {
    /// λ for every edge to a non-first parent without its own `lambda`; `0 < λ < 1`.
    #[serde(default = "default_lambda")]
    pub default_lambda: f64,
    /// `child ← parent` edges; node 0 is the leader.
    pub edges: Vec<Edge>,
}

fn default_lambda() -> f64 {
    0.5
}

/// One edge `child ← parent` (the child receives the parent's [`Message`]s).
///
/// [`Message`]: vtol_formation::Message
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Edge {
    /// The follower that listens, `1…n`.
    pub child: usize,
    /// The agent it listens to, `0…n` (0 is the leader).
    pub parent: usize,
    /// λ of this edge, overriding the default. By eq. (28) the edge to the child's
    /// smallest-index parent has λ = 1; the others `0 < λ < 1`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lambda: Option<f64>,
}

/// One follower: its initial state and its desired offset `d_i0` from the leader.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Follower {
    /// Its index `i` in `1…n`; followers are listed in order.
    pub id: usize,
    /// `p_i(0)`, m.
    pub position_m: [f64; 3],
    /// `v_i(0)`, m/s.
    #[serde(default)]
    pub velocity_m_s: [f64; 3],
    /// `Θ_i(0)` in radians (give this or `euler_deg`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub euler_rad: Option<[f64; 3]>,
    /// `Θ_i(0)` in degrees (give this or `euler_rad`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub euler_deg: Option<[f64; 3]>,
    /// `ω_i(0)`, rad/s, body frame.
    #[serde(default)]
    pub angular_velocity_rad_s: [f64; 3],
    /// `d_i0`, m: the goal is `p_i → p_0 + d_i0` (Theorem 2).
    pub offset_m: [f64; 3],
    /// This follower's law, overriding the scenario's `controller` (see [`law`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<LawName>,
}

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

/// Which outputs a run writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// `log.csv`: every agent's state, inputs and errors at the log rate.
    #[serde(default = "yes")]
    pub csv: bool,
    /// `summary.json`: per-follower convergence figures.
    #[serde(default = "yes")]
    pub summary: bool,
    /// Figures to draw (empty: none).
    #[serde(default = "all_figures")]
    pub figures: Vec<FigureKind>,
    /// Image formats for each figure.
    #[serde(default = "all_formats")]
    pub formats: Vec<ImageFormat>,
}

impl Default for Output {
    fn default() -> Self {
        Self {
            csv: true,
            summary: true,
            figures: all_figures(),
            formats: all_formats(),
        }
    }
}

fn yes() -> bool {
    true
}

fn all_figures() -> Vec<FigureKind> {
    FigureKind::ALL.to_vec()
}

fn all_formats() -> Vec<ImageFormat> {
    vec![ImageFormat::Png, ImageFormat::Svg]
}

/// The figures of Section V (Figs. 5–8 and 9–12).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FigureKind {
    /// Euler angles and positions per agent (Figs. 5 and 9).
    AnglesPositions,
    /// Linear and angular velocities (Figs. 6 and 10).
    Velocities,
    /// Thrust and torques (Figs. 7 and 11).
    Inputs,
    /// 3D trajectories (Figs. 8 and 12).
    #[serde(rename = "trajectories_3d")]
    Trajectories3d,
    /// Position and attitude errors to the formation goal, log scale (not in the paper).
    Errors,
}

impl FigureKind {
    /// Every figure, in the paper's order.
    pub const ALL: [FigureKind; 5] = [
        Self::AnglesPositions,
        Self::Velocities,
        Self::Inputs,
        Self::Trajectories3d,
        Self::Errors,
    ];

    /// The file stem of the figure (`angles_positions`, …).
    pub fn file_stem(self) -> &'static str {
        match self {
            Self::AnglesPositions => "angles_positions",
            Self::Velocities => "velocities",
            Self::Inputs => "inputs",
            Self::Trajectories3d => "trajectories_3d",
            Self::Errors => "errors",
        }
    }
}

/// Image formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImageFormat {
    /// Raster, 1600×… px.
    Png,
    /// Vector.
    Svg,
}

impl ImageFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Png => "png",
            Self::Svg => "svg",
        }
    }
}

/// Attitude from a `euler_rad` / `euler_deg` pair; exactly one must be given.
fn attitude_from(
    rad: Option<[f64; 3]>,
    deg: Option<[f64; 3]>,
    path: &str,
) -> Result<Rotation3<f64>, ScenarioError> {
    let angles = match (rad, deg) {
        (Some(r), None) => r,
        (None, Some(d)) => d.map(f64::to_radians),
        (Some(_), Some(_)) => {
            return Err(ScenarioError::invalid(
                path,
                "give `euler_rad` or `euler_deg`, not both",
            ));
        }
        (None, None) => {
            return Err(ScenarioError::invalid(
                path,
                "missing field `euler_rad` or `euler_deg` (the initial attitude)",
            ));
        }
    };
    Ok(vtol_so3::from_euler(angles[0], angles[1], angles[2]))
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

impl Leader {
    /// The leader's initial [`VehicleState`].
    pub fn initial_state(&self) -> Result<VehicleState<f64>, ScenarioError> {
        Ok(VehicleState {
            position: v3(self.position_m),
            velocity: v3(self.velocity_m_s),
            // A trajectory leader's state is the trajectory's (no attitude is given).
            attitude: if self.trajectory.is_some()
                && self.euler_rad.is_none()
                && self.euler_deg.is_none()
            {
                Rotation3::identity()
            } else {
                attitude_from(self.euler_rad, self.euler_deg, "leader")?
            },
            angular_velocity: v3(self.angular_velocity_rad_s),
        })
    }
}

impl Follower {
    /// The follower's initial [`VehicleState`]; `index` is its position in the list.
    pub fn initial_state(&self, index: usize) -> Result<VehicleState<f64>, ScenarioError> {
        Ok(VehicleState {
            position: v3(self.position_m),
            velocity: v3(self.velocity_m_s),
            attitude: attitude_from(
                self.euler_rad,
                self.euler_deg,
                &format!("followers[{index}]"),
            )?,
            angular_velocity: v3(self.angular_velocity_rad_s),
        })
    }

    /// `d_i0`, m.
    pub fn offset(&self) -> Vector3<f64> {
        v3(self.offset_m)
    }
}

impl Vehicle {
    /// The validated [`VehicleParams`].
    pub fn params(&self) -> Result<VehicleParams<f64>, ScenarioError> {
        let inertia = match &self.inertia_kg_m2 {
            Inertia::Diagonal(d) => Matrix3::from_diagonal(&v3(*d)),
            Inertia::Full(rows) => Matrix3::from_fn(|r, c| rows[r][c]),
        };
        VehicleParams::new(self.mass_kg, inertia, self.gravity_m_s2).map_err(|e| {
            let field = match &e {
                vtol_dynamics::DynamicsError::InvalidParameter { field, .. } => match *field {
                    "mass" => "vehicle.mass_kg",
                    "inertia" => "vehicle.inertia_kg_m2",
                    "gravity" => "vehicle.gravity_m_s2",
                    _ => "vehicle",
                },
                _ => "vehicle",
            };
            ScenarioError::invalid(field, &e.to_string())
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
