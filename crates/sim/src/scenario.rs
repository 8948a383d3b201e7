//! The TOML scenario format: everything one run of Section V needs, with units in the keys.
//!
//! Parsing ([`Scenario::from_toml_str`]) is strict: every table denies unknown fields, a
//! missing or unknown field is reported with its path (`followers[2].offset_m`), malformed
//! TOML with its line and column, and a parsed scenario is then validated
//! ([`Scenario::validate`]) against the paper's assumptions: Theorem 1's
//! `f_min − m(k1 + k2) > 0`, Assumption 1's `f_d > f_min`, Assumption 2's acyclic graph
//! with the λ's of eq. (28), initial attitudes inside `D = {tr E > −1}` (Lemma 4), and
//! finite numbers everywhere. [`Scenario::to_toml_string`] writes a scenario back; parsing
//! that text gives an identical scenario.

use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};
use vtol_dynamics::{VehicleParams, VehicleState};
use vtol_formation::{Graph, GraphError, LambdaConfig, lambda_weights};

use crate::error::ScenarioError;
pub use crate::faults::FaultsSpec;
pub use crate::sweep::spec::SweepSpec;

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
    /// `k1 > 0`, position gain (11), 1/s².
    pub k1: f64,
    /// `k2 > 0`, velocity gain (11), 1/s².
    pub k2: f64,
    /// `α1 > 0`, attitude gain (16).
    pub alpha1: f64,
    /// `α2 > 0`, angular-rate gain (16).
    pub alpha2: f64,
    /// `f_min`, N: a known lower bound of the leader's thrust, `f_d > f_min` (Assumption 1);
    /// Theorem 1 needs `f_min − m(k1 + k2) > 0`.
    pub f_min_n: f64,
}

/// The leader's initial state and input schedule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Leader {
    /// `p0(0)`, m.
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
    /// The leader's thrust and torque over time.
    pub inputs: LeaderInputsSpec,
}

/// The leader's input schedule `(f0(t), τ0(t))`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum LeaderInputsSpec {
    /// Hover: `f0 = m g`, `τ0 = 0` (Section V-A).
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
    /// How the virtual leader's rates are formed (reading notes, erratum 4).
    #[serde(default)]
    pub kinematics: Kinematics,
    /// Log rate, Hz; its period must be a whole number of integrator steps.
    pub log_rate_hz: f64,
}

/// Integrator method and step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Integrator {
    /// `rk4` (RKMK4 on SO(3)) or `lie_euler`.
    pub method: IntegratorMethod,
    /// Fixed step, s.
    pub step_s: f64,
}

/// Integrator methods of `vtol-dynamics`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorMethod {
    /// Runge–Kutta–Munthe-Kaas, order 4.
    Rk4,
    /// Lie–Euler, order 1.
    LieEuler,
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

/// The virtual leader's kinematics (reading notes, erratum 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Kinematics {
    /// `R_vt` from (27), `ω_vt` from (30): the paper's choice.
    #[default]
    Paper,
    /// `ω_vt` the exact body rate of (27).
    Exact,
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
            attitude: attitude_from(self.euler_rad, self.euler_deg, "leader")?,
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
fn whole_multiple(a: f64, b: f64) -> Option<usize> {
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
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Io {
            path: path.display().to_string(),
            reason: e.to_string(),
        })?;
        Self::from_toml_str(&text)
    }

    /// The scenario as TOML text; [`Scenario::from_toml_str`] of it gives `self` back.
    pub fn to_toml_string(&self) -> Result<String, ScenarioError> {
        toml::to_string_pretty(self).map_err(|e| ScenarioError::invalid("", &e.to_string()))
    }

    /// Number of followers `n`.
    pub fn follower_count(&self) -> usize {
        self.followers.len()
    }

    /// Checks everything serde cannot: ranges, the paper's assumptions, the graph.
    /// Finiteness is checked first, so the range checks below see no NaN.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        check_finite(self)?;
        if self.name.is_empty()
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(ScenarioError::invalid(
                "name",
                &format!(
                    "{:?}: use ASCII letters, digits, `_` and `-` (it names the output folder)",
                    self.name
                ),
            ));
        }
        let params = self.vehicle.params()?;
        self.validate_gains(&params)?;
        self.leader.initial_state()?;
        if self.followers.is_empty() {
            return Err(ScenarioError::invalid(
                "followers",
                "at least one follower is needed",
            ));
        }
        for (k, f) in self.followers.iter().enumerate() {
            let path = format!("followers[{k}]");
            if f.id != k + 1 {
                return Err(ScenarioError::invalid(
                    &format!("{path}.id"),
                    &format!(
                        "is {}, expected {} (followers are listed in order 1…n)",
                        f.id,
                        k + 1
                    ),
                ));
            }
            f.initial_state(k)?;
        }
        let (graph, _) = self.graph()?;
        if let Some(faults) = &self.faults {
            faults.validate(&graph)?;
        }
        self.validate_simulation()?;
        if let Some(sweep) = &self.sweep {
            sweep.validate()?;
        }
        // Lemma 4: E(0) = R_c(0)ᵀ R(0) must lie in D = {tr E > −1}. R_c(0) depends on the
        // whole initial configuration, so build the formation (one evaluation at t = 0).
        crate::runner::build(self)?;
        Ok(())
    }

    fn validate_gains(&self, params: &VehicleParams<f64>) -> Result<(), ScenarioError> {
        let g = &self.gains;
        for (name, value) in [
            ("k1", g.k1),
            ("k2", g.k2),
            ("alpha1", g.alpha1),
            ("alpha2", g.alpha2),
        ] {
            if value <= 0.0 {
                return Err(ScenarioError::invalid(
                    &format!("gains.{name}"),
                    &format!("is {value}, must be > 0"),
                ));
            }
        }
        let margin = g.f_min_n - params.mass() * (g.k1 + g.k2);
        if margin <= 0.0 {
            return Err(ScenarioError::invalid(
                "gains",
                &format!(
                    "f_min − m(k1 + k2) = {} − {}·({} + {}) = {margin:.4} N ≤ 0: \
                     Theorem 1 / Assumption 1 need it > 0",
                    g.f_min_n,
                    params.mass(),
                    g.k1,
                    g.k2
                ),
            ));
        }
        let f0 = self.leader.inputs.thrust(&self.vehicle);
        if f0 <= g.f_min_n {
            return Err(ScenarioError::invalid(
                "leader.inputs",
                &format!(
                    "leader thrust f0 = {f0} N is not above gains.f_min_n = {} N (Assumption 1)",
                    g.f_min_n
                ),
            ));
        }
        Ok(())
    }

    /// The validated [`Graph`] (Assumption 2) and λ configuration (eq. (28)).
    ///
    /// An explicit `lambda = 1` on the edge to a follower's smallest-index parent only
    /// restates eq. (28) and is accepted; any other value there is refused.
    pub fn graph(&self) -> Result<(Graph, LambdaConfig), ScenarioError> {
        let n = self.followers.len();
        let edges: Vec<vtol_formation::Edge> = self
            .graph
            .edges
            .iter()
            .map(|e| vtol_formation::Edge::new(e.child, e.parent))
            .collect();
        let graph = Graph::new(n, &edges).map_err(|e| {
            let at = |child: usize, parent: usize| {
                self.graph
                    .edges
                    .iter()
                    .position(|x| x.child == child && x.parent == parent)
                    .map_or("graph.edges".to_string(), |k| format!("graph.edges[{k}]"))
            };
            let path = match &e {
                GraphError::NodeOutOfRange { child, parent, .. }
                | GraphError::InvalidWeight { child, parent, .. }
                | GraphError::DuplicateEdge { child, parent } => at(*child, *parent),
                GraphError::SelfLoop { node } => at(*node, *node),
                GraphError::LeaderHasParent { parent } => at(0, *parent),
                _ => "graph.edges".to_string(),
            };
            let reason = match &e {
                GraphError::Cycle { .. } => {
                    format!("{e}: the graph must be acyclic (Assumption 2)")
                }
                _ => e.to_string(),
            };
            ScenarioError::invalid(&path, &reason)
        })?;
        let mut config = LambdaConfig::new(self.graph.default_lambda)
            .map_err(|e| ScenarioError::invalid("graph.default_lambda", &e.to_string()))?;
        for (k, e) in self.graph.edges.iter().enumerate() {
            let Some(lambda) = e.lambda else { continue };
            let first = graph.parents(e.child).first() == Some(&e.parent);
            if first && lambda == 1.0 {
                continue;
            }
            let path = format!("graph.edges[{k}].lambda");
            if first {
                return Err(ScenarioError::invalid(
                    &path,
                    &format!(
                        "is {lambda}: {} is the smallest-index parent of {}, whose λ is 1 by \
                         eq. (28)",
                        e.parent, e.child
                    ),
                ));
            }
            config = config
                .with_override(e.child, e.parent, lambda)
                .map_err(|err| ScenarioError::invalid(&path, &err.to_string()))?;
        }
        lambda_weights(&graph, &config)
            .map_err(|err| ScenarioError::invalid("graph.edges", &err.to_string()))?;
        Ok((graph, config))
    }

    fn validate_simulation(&self) -> Result<(), ScenarioError> {
        let s = &self.simulation;
        if s.duration_s <= 0.0 {
            return Err(ScenarioError::invalid(
                "simulation.duration_s",
                &format!("is {}, must be > 0", s.duration_s),
            ));
        }
        let h = s.integrator.step_s;
        if h <= 0.0 || whole_multiple(s.duration_s, h).is_none() {
            return Err(ScenarioError::invalid(
                "simulation.integrator.step_s",
                &format!(
                    "is {h}, must be > 0 and divide duration_s = {} into whole steps",
                    s.duration_s
                ),
            ));
        }
        if s.log_rate_hz <= 0.0 || whole_multiple(1.0 / s.log_rate_hz, h).is_none() {
            return Err(ScenarioError::invalid(
                "simulation.log_rate_hz",
                &format!(
                    "is {}, its period must be a whole number (≥ 1) of integrator steps ({h} s)",
                    s.log_rate_hz
                ),
            ));
        }
        if let ControlMode::ZeroOrderHold { rate_hz } = s.control
            && (rate_hz <= 0.0 || whole_multiple(1.0 / rate_hz, h).is_none())
        {
            return Err(ScenarioError::invalid(
                "simulation.control.zero_order_hold.rate_hz",
                &format!(
                    "is {rate_hz}, its period must be a whole number (≥ 1) of integrator \
                     steps ({h} s)"
                ),
            ));
        }
        Ok(())
    }
}

/// Every number in the scenario must be finite (TOML allows `nan` and `inf`).
fn check_finite(s: &Scenario) -> Result<(), ScenarioError> {
    let mut bad: Option<(String, f64)> = None;
    let mut check = |path: &str, x: f64| {
        if bad.is_none() && !x.is_finite() {
            bad = Some((path.to_string(), x));
        }
    };
    let check3 = |path: &str, a: &[f64; 3], check: &mut dyn FnMut(&str, f64)| {
        for (k, &x) in a.iter().enumerate() {
            check(&format!("{path}[{k}]"), x);
        }
    };
    check("vehicle.mass_kg", s.vehicle.mass_kg);
    check("vehicle.gravity_m_s2", s.vehicle.gravity_m_s2);
    match &s.vehicle.inertia_kg_m2 {
        Inertia::Diagonal(d) => check3("vehicle.inertia_kg_m2.diagonal", d, &mut check),
        Inertia::Full(rows) => {
            for (r, row) in rows.iter().enumerate() {
                check3(&format!("vehicle.inertia_kg_m2.full[{r}]"), row, &mut check);
            }
        }
    }
    let g = &s.gains;
    check("gains.k1", g.k1);
    check("gains.k2", g.k2);
    check("gains.alpha1", g.alpha1);
    check("gains.alpha2", g.alpha2);
    check("gains.f_min_n", g.f_min_n);
    let l = &s.leader;
    check3("leader.position_m", &l.position_m, &mut check);
    check3("leader.velocity_m_s", &l.velocity_m_s, &mut check);
    if let Some(a) = &l.euler_rad {
        check3("leader.euler_rad", a, &mut check);
    }
    if let Some(a) = &l.euler_deg {
        check3("leader.euler_deg", a, &mut check);
    }
    check3(
        "leader.angular_velocity_rad_s",
        &l.angular_velocity_rad_s,
        &mut check,
    );
    match &l.inputs {
        LeaderInputsSpec::Hover => {}
        LeaderInputsSpec::Constant {
            thrust_n,
            torque_n_m,
        } => {
            check("leader.inputs.constant.thrust_n", *thrust_n);
            check3("leader.inputs.constant.torque_n_m", torque_n_m, &mut check);
        }
        LeaderInputsSpec::SinusoidalTorque {
            thrust_n,
            amplitude_n_m,
            angular_frequency_rad_s,
        } => {
            check("leader.inputs.sinusoidal_torque.thrust_n", *thrust_n);
            check(
                "leader.inputs.sinusoidal_torque.amplitude_n_m",
                *amplitude_n_m,
            );
            check(
                "leader.inputs.sinusoidal_torque.angular_frequency_rad_s",
                *angular_frequency_rad_s,
            );
        }
    }
    check("graph.default_lambda", s.graph.default_lambda);
    for (k, e) in s.graph.edges.iter().enumerate() {
        if let Some(l) = e.lambda {
            check(&format!("graph.edges[{k}].lambda"), l);
        }
    }
    for (k, f) in s.followers.iter().enumerate() {
        let p = format!("followers[{k}]");
        check3(&format!("{p}.position_m"), &f.position_m, &mut check);
        check3(&format!("{p}.velocity_m_s"), &f.velocity_m_s, &mut check);
        if let Some(a) = &f.euler_rad {
            check3(&format!("{p}.euler_rad"), a, &mut check);
        }
        if let Some(a) = &f.euler_deg {
            check3(&format!("{p}.euler_deg"), a, &mut check);
        }
        check3(
            &format!("{p}.angular_velocity_rad_s"),
            &f.angular_velocity_rad_s,
            &mut check,
        );
        check3(&format!("{p}.offset_m"), &f.offset_m, &mut check);
    }
    let sim = &s.simulation;
    check("simulation.duration_s", sim.duration_s);
    check("simulation.integrator.step_s", sim.integrator.step_s);
    check("simulation.log_rate_hz", sim.log_rate_hz);
    if let ControlMode::ZeroOrderHold { rate_hz } = sim.control {
        check("simulation.control.zero_order_hold.rate_hz", rate_hz);
    }
    match bad {
        Some((path, x)) => Err(ScenarioError::invalid(
            &path,
            &format!("is {x}: numbers must be finite"),
        )),
        None => Ok(()),
    }
}
