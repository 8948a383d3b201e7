//! The `[faults]` table of a scenario: faults and disturbances (beyond the paper:
//! docs/errata.md, "Faults and disturbances"), each off by default, with units in the
//! keys, mapped onto `vtol_formation::FaultConfig` (whose documentation gives the models).
//!
//! ```toml
//! [faults]
//! seed = 7             # every random draw (noise, gusts); default 0
//! delay_periods = 2    # messages arrive 2 control periods late; default 0
//!
//! [faults.sensor_noise]          # σ per axis of the Gaussian noise the controllers see
//! position_m = 0.01
//! velocity_m_s = 0.01
//! attitude_rad = 0.002           # R̃ = R exp(σ n)
//! angular_velocity_rad_s = 0.002
//!
//! [faults.rotor_limits]          # commands go through the quadrotor mixer (Section II-A)
//! arm_length_m = 0.25
//! torque_coefficient_m = 0.02
//! thrust_coefficient_n_s2_rad2 = 1.0e-5
//! min_thrust_n = 0.0
//! max_thrust_n = 20.0
//!
//! [faults.wind]                  # inertial force: constant + seeded gusts
//! constant_n = [1.0, 0.0, 0.0]
//! gust_amplitude_n = 0.5         # per-axis bound of the gusts
//! gust_components = 3
//! gust_frequency_hz = [0.05, 0.5]
//! leader = false                 # the leader feels it too
//!
//! [[faults.parent_loss]]         # from time_s, parent stops publishing (to child only)
//! parent = 2
//! time_s = 10.0
//! child = 3
//! ```

use serde::{Deserialize, Serialize};
use vtol_formation::{FaultConfig, FaultError, Graph, ParentLoss, RotorLimits, SensorNoise, Wind};

use crate::error::ScenarioError;

/// Largest accepted `faults.delay_periods` (each follower buffers that many messages).
pub const MAX_DELAY_PERIODS: usize = 10_000;
/// Largest accepted `faults.wind.gust_components` (sinusoids per gust axis).
pub const MAX_GUST_COMPONENTS: usize = 1_000;
/// Largest accepted number of buffered messages, vehicles × (`faults.delay_periods` + 1)
/// (each vehicle keeps a ring of its last messages, about 216 bytes each).
pub const MAX_DELAY_SLOTS: usize = 2_000_000;
/// Largest accepted number of gust sinusoids, vehicles × 3 axes ×
/// `faults.wind.gust_components` (16 bytes each, all summed at every evaluation).
pub const MAX_GUST_TERMS: usize = 3_000_000;

/// The `[faults]` table.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultsSpec {
    /// Seed of every random draw. Default 0.
    #[serde(default)]
    pub seed: u64,
    /// Delay of every message, in control periods (one integrator step under continuous
    /// control). Default 0.
    #[serde(default)]
    pub delay_periods: usize,
    /// Sensor noise on the followers' `p, v, R, ω`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensor_noise: Option<SensorNoiseSpec>,
    /// Per-rotor thrust limits through the mixer.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotor_limits: Option<RotorLimitsSpec>,
    /// A wind force.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<WindSpec>,
    /// Parents that stop publishing.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub parent_loss: Vec<ParentLossSpec>,
}

/// Standard deviations of the sensor noise, per axis (0: none on that channel).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorNoiseSpec {
    /// Position, m.
    #[serde(default)]
    pub position_m: f64,
    /// Velocity, m/s.
    #[serde(default)]
    pub velocity_m_s: f64,
    /// Attitude, rad.
    #[serde(default)]
    pub attitude_rad: f64,
    /// Body rate, rad/s.
    #[serde(default)]
    pub angular_velocity_rad_s: f64,
}

/// The mixer of every follower and its rotor thrust limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorLimitsSpec {
    /// Arm length `d`, m.
    pub arm_length_m: f64,
    /// Force-to-moment factor `c_τ`, m.
    pub torque_coefficient_m: f64,
    /// Thrust coefficient `c_ω`, N·s²/rad².
    pub thrust_coefficient_n_s2_rad2: f64,
    /// Smallest rotor thrust, N. Default 0.
    #[serde(default)]
    pub min_thrust_n: f64,
    /// Largest rotor thrust, N.
    pub max_thrust_n: f64,
    /// `"plus"` (default, the paper's "+") or `"x"`.
    #[serde(default)]
    pub layout: vtol_formation::faults::Airframe,
    /// `"prioritized"` (default: collective thrust first, then roll/pitch, then yaw) or
    /// `"clamp"` (each rotor clamped).
    #[serde(default)]
    pub allocation: vtol_formation::faults::RotorAllocation,
}

/// Wind: a constant force plus seeded gusts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindSpec {
    /// The constant force, N (inertial, z down). Default 0.
    #[serde(default)]
    pub constant_n: [f64; 3],
    /// Bound of each gust axis, N. Default 0 (no gusts).
    #[serde(default)]
    pub gust_amplitude_n: f64,
    /// Sinusoids per gust axis. Default 3.
    #[serde(default = "default_components")]
    pub gust_components: usize,
    /// Range of gust frequencies, Hz. Default `[0.05, 0.5]`.
    #[serde(default = "default_frequencies")]
    pub gust_frequency_hz: [f64; 2],
    /// Whether the leader feels the wind. Default false.
    #[serde(default)]
    pub leader: bool,
}

fn default_components() -> usize {
    Wind::default().gust_components
}

fn default_frequencies() -> [f64; 2] {
    Wind::default().gust_frequency
}

/// From `time_s` on, `parent` stops publishing (to `child` only, or to all its children).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParentLossSpec {
    /// The node that falls silent (0 the leader).
    pub parent: usize,
    /// When, s.
    pub time_s: f64,
    /// Only this child loses it (default: every child of `parent`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub child: Option<usize>,
}

/// The scenario key of a `FaultConfig` field named in a [`FaultError`].
fn key_of(field: &str) -> &'static str {
    match field {
        "sensor_noise.position" => "faults.sensor_noise.position_m",
        "sensor_noise.velocity" => "faults.sensor_noise.velocity_m_s",
        "sensor_noise.attitude" => "faults.sensor_noise.attitude_rad",
        "sensor_noise.angular_velocity" => "faults.sensor_noise.angular_velocity_rad_s",
        "wind.constant" => "faults.wind.constant_n",
        "wind.gust_amplitude" => "faults.wind.gust_amplitude_n",
        "wind.gust_components" => "faults.wind.gust_components",
        "wind.gust_frequency" => "faults.wind.gust_frequency_hz",
        "parent_loss.time" => "faults.parent_loss.time_s",
        _ => "faults",
    }
}

/// A [`FaultError`] as a scenario error at the `faults.` key it comes from.
pub fn fault_error(e: &FaultError) -> ScenarioError {
    match e {
        FaultError::InvalidValue {
            field,
            reason,
            value,
        } => ScenarioError::invalid(key_of(field), &format!("is {value}: {reason}")),
        FaultError::NotAnEdge {
            index,
            child,
            parent,
        } => {
            let what = child.map_or_else(
                || format!("node {parent} has no children"),
                |c| format!("{c} ← {parent} is not an edge of the graph"),
            );
            ScenarioError::invalid(&format!("faults.parent_loss[{index}]"), &what)
        }
        FaultError::Mixer(m) => ScenarioError::invalid("faults.rotor_limits", &m.to_string()),
    }
}

impl FaultsSpec {
    /// The library's configuration.
    pub fn config(&self) -> FaultConfig {
        FaultConfig {
            seed: self.seed,
            sensor_noise: self.sensor_noise.map(|n| SensorNoise {
                position: n.position_m,
                velocity: n.velocity_m_s,
                attitude: n.attitude_rad,
                angular_velocity: n.angular_velocity_rad_s,
            }),
            rotor_limits: self.rotor_limits.map(|r| RotorLimits {
                arm_length: r.arm_length_m,
                torque_coefficient: r.torque_coefficient_m,
                thrust_coefficient: r.thrust_coefficient_n_s2_rad2,
                min_thrust: r.min_thrust_n,
                max_thrust: r.max_thrust_n,
                layout: r.layout,
                allocation: r.allocation,
            }),
            wind: self.wind.map(|w| Wind {
                constant: w.constant_n,
                gust_amplitude: w.gust_amplitude_n,
                gust_components: w.gust_components,
                gust_frequency: w.gust_frequency_hz,
                leader: w.leader,
            }),
            delay_periods: self.delay_periods,
            parent_loss: self
                .parent_loss
                .iter()
                .map(|l| ParentLoss {
                    parent: l.parent,
                    time: l.time_s,
                    child: l.child,
                })
                .collect(),
        }
    }

    /// Checks every entry against `graph` (finite, in range, losses on edges) and the
    /// counts against [`MAX_DELAY_PERIODS`] and [`MAX_GUST_COMPONENTS`] (they size
    /// buffers).
    pub fn validate(&self, graph: &Graph) -> Result<(), ScenarioError> {
        if self.delay_periods > MAX_DELAY_PERIODS {
            return Err(ScenarioError::invalid(
                "faults.delay_periods",
                &format!(
                    "is {}, must be at most MAX_DELAY_PERIODS = {MAX_DELAY_PERIODS}",
                    self.delay_periods
                ),
            ));
        }
        if let Some(w) = &self.wind
            && w.gust_components > MAX_GUST_COMPONENTS
        {
            return Err(ScenarioError::invalid(
                "faults.wind.gust_components",
                &format!(
                    "is {}, must be at most MAX_GUST_COMPONENTS = {MAX_GUST_COMPONENTS}",
                    w.gust_components
                ),
            ));
        }
        // The buffers they size are per vehicle: bound the products too.
        let nodes = graph.nodes();
        let slots = nodes.checked_mul(self.delay_periods + 1);
        if self.delay_periods > 0 && slots.is_none_or(|n| n > MAX_DELAY_SLOTS) {
            return Err(ScenarioError::invalid(
                "faults.delay_periods",
                &format!(
                    "is {}: {nodes} vehicles × {} buffered messages exceed \
                     MAX_DELAY_SLOTS = {MAX_DELAY_SLOTS}",
                    self.delay_periods,
                    self.delay_periods + 1
                ),
            ));
        }
        if let Some(w) = &self.wind
            && w.gust_amplitude_n > 0.0
        {
            let terms = nodes.checked_mul(3 * w.gust_components);
            if terms.is_none_or(|n| n > MAX_GUST_TERMS) {
                return Err(ScenarioError::invalid(
                    "faults.wind.gust_components",
                    &format!(
                        "is {}: {nodes} vehicles × 3 axes × {} sinusoids exceed \
                         MAX_GUST_TERMS = {MAX_GUST_TERMS}",
                        w.gust_components, w.gust_components
                    ),
                ));
            }
        }
        self.config().validate(graph).map_err(|e| fault_error(&e))
    }
}
