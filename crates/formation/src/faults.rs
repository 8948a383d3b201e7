//! Faults and disturbances for robustness studies, each off by default.
//!
//! - [`SensorNoise`]: Gaussian noise on the `p, v, R, ω` a follower's controller sees
//!   (`R̃ = R exp(σ_R n)` with `vtol_so3::exp`); the plant integrates the true state. A
//!   follower also publishes what it measures (the message is its own estimate). The
//!   leader measures and publishes its true state.
//! - [`RotorLimits`]: a follower's commanded `(f, τ)` goes through
//!   `vtol_dynamics::QuadMixer::allocate` with per-rotor thrust limits; the plant gets the
//!   `applied` inputs, saturation is counted per follower ([`FollowerStatus`]). Messages
//!   keep the commanded `f, ḟ, f̈, τ`.
//! - [`Wind`]: an inertial force, a constant plus seeded gusts (a sum of sinusoids, a
//!   smooth function of time so Runge–Kutta stages stay consistent), on the translational
//!   dynamics of every follower and optionally the leader (`vtol_dynamics::rhs_with_force`).
//! - `delay_periods = k`: children receive what a parent published `k` control periods
//!   earlier (continuous control: one period is one integrator step).
//! - [`ParentLoss`]: from a given time a parent stops publishing; each child drops it,
//!   re-applies eq. (28) over the remaining parents (the smallest remaining index gets
//!   `λ = 1`, the others keep their configured `λ`) and recomputes `γ` (30). A follower
//!   left without parents is *orphaned* ([`FollowerStatus::orphaned_at`],
//!   [`FaultEvent::Orphaned`]) and hovers at its last reference (Section III-C set point
//!   at the last `p_vt + d_i0`, yaw of the last `b1d`) — never a panic or an error.
//!
//! Every random draw is a pure function of `(seed, vehicle, control period, channel)`
//! (counter-based SplitMix64), so runs are bit-reproducible whatever the evaluation
//! order or thread count. Noise is drawn once per control period (held over the stages
//! of an integrator step); a loss takes effect at the first period starting at or after
//! its time.

use nalgebra::{RealField, Rotation3, Vector3};
use serde::{Deserialize, Serialize};
use vtol_dynamics::{Allocator, DynamicsError, QuadMixer, VehicleState};
use vtol_so3::exp;

use crate::actuation::Actuator;
pub use crate::actuation::{Airframe, RotorAllocation};
use crate::graph::Graph;
use crate::rng::SplitMix64;

/// Which faults are injected; [`FaultConfig::default`] injects none (bit-identical to a
/// fault-free formation).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FaultConfig {
    /// Seed of every random draw (noise, gust phases and frequencies).
    pub seed: u64,
    /// Sensor noise on the followers' measurements.
    pub sensor_noise: Option<SensorNoise>,
    /// Per-rotor thrust limits of the followers.
    pub rotor_limits: Option<RotorLimits>,
    /// A wind force.
    pub wind: Option<Wind>,
    /// Delay `k` of every message, in control periods (0: none).
    pub delay_periods: usize,
    /// Parents that stop publishing.
    pub parent_loss: Vec<ParentLoss>,
}

/// Standard deviations of zero-mean Gaussian sensor noise, per axis (0: none).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorNoise {
    /// Position, m.
    pub position: f64,
    /// Velocity, m/s.
    pub velocity: f64,
    /// Attitude, rad: `R̃ = R exp(σ n)`, `n ~ N(0, I₃)`.
    pub attitude: f64,
    /// Body rate, rad/s.
    pub angular_velocity: f64,
}

/// A quadrotor mixer with per-rotor thrust limits (Section II-A), for every follower.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorLimits {
    /// Arm length `d`, m.
    pub arm_length: f64,
    /// Force-to-moment factor `c_τ`, m.
    pub torque_coefficient: f64,
    /// Thrust coefficient `c_ω`, N·s²/rad².
    pub thrust_coefficient: f64,
    /// Minimum rotor thrust, N (`≥ 0`).
    #[serde(default)]
    pub min_thrust: f64,
    /// Maximum rotor thrust, N (`> min_thrust`).
    pub max_thrust: f64,
    /// The rotor layout (default "+").
    #[serde(default)]
    pub layout: Airframe,
    /// How commands beyond the limits are cut (default prioritised).
    #[serde(default)]
    pub allocation: RotorAllocation,
}

/// A wind force `F(t) = constant + gust(t)` (inertial frame, N). Each axis of each
/// vehicle's gust is `(A/K) Σ_k sin(2π φ_k t + θ_k)` over `K` components with seeded
/// frequencies `φ_k` uniform in `gust_frequency` and phases `θ_k` uniform in `[0, 2π)`,
/// so `|gust_a(t)| ≤ A` for every axis `a`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Wind {
    /// The constant force, N.
    pub constant: [f64; 3],
    /// The gust bound `A` per axis, N (0: no gusts).
    pub gust_amplitude: f64,
    /// The number `K` of sinusoids per axis.
    pub gust_components: usize,
    /// The range `[min, max]` of gust frequencies, Hz.
    pub gust_frequency: [f64; 2],
    /// Whether the leader feels the wind too (its schedule (2) is open loop, so wind
    /// then bends the leader's trajectory, which the followers track).
    pub leader: bool,
}

impl Default for Wind {
    fn default() -> Self {
        Self {
            constant: [0.0; 3],
            gust_amplitude: 0.0,
            gust_components: 3,
            gust_frequency: [0.05, 0.5],
            leader: false,
        }
    }
}

/// From `time` on, node `parent` stops publishing to `child` (or to all its children).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParentLoss {
    /// The node that falls silent (0 the leader).
    pub parent: usize,
    /// The time, s.
    pub time: f64,
    /// Only this child loses it (default: all children of `parent`).
    #[serde(default)]
    pub child: Option<usize>,
}

/// Why a [`FaultConfig`] was refused; `field` names the entry.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FaultError {
    /// A number out of range.
    #[error("faults `{field}` = {value}: {reason}")]
    InvalidValue {
        /// The field (`sensor_noise.position`, `wind.gust_frequency`, …).
        field: &'static str,
        /// Why it was refused.
        reason: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A parent loss names a node outside the graph or a pair that is not an edge.
    #[error("faults `parent_loss[{index}]`: {child:?} ← {parent} is not an edge of the graph")]
    NotAnEdge {
        /// The entry.
        index: usize,
        /// The entry's child, if given.
        child: Option<usize>,
        /// The entry's parent.
        parent: usize,
    },
    /// The rotor limits were refused by the mixer.
    #[error("faults `rotor_limits`: {0}")]
    Mixer(DynamicsError),
}

fn check(
    field: &'static str,
    value: f64,
    ok: bool,
    reason: &'static str,
) -> Result<(), FaultError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(FaultError::InvalidValue {
            field,
            reason,
            value,
        })
    }
}

impl FaultConfig {
    /// True when no fault is injected.
    #[must_use]
    pub fn is_off(&self) -> bool {
        self.sensor_noise.is_none()
            && self.rotor_limits.is_none()
            && self.wind.is_none()
            && self.delay_periods == 0
            && self.parent_loss.is_empty()
    }

    /// Checks every entry against `graph`.
    ///
    /// # Errors
    /// [`FaultError::InvalidValue`] naming the field of an entry out of range,
    /// [`FaultError::NotAnEdge`] for a parent loss on an edge `graph` does not have.
    pub fn validate(&self, graph: &Graph) -> Result<(), FaultError> {
        if let Some(n) = &self.sensor_noise {
            let nn = "must be finite and ≥ 0";
            check("sensor_noise.position", n.position, n.position >= 0.0, nn)?;
            check("sensor_noise.velocity", n.velocity, n.velocity >= 0.0, nn)?;
            check("sensor_noise.attitude", n.attitude, n.attitude >= 0.0, nn)?;
            check(
                "sensor_noise.angular_velocity",
                n.angular_velocity,
                n.angular_velocity >= 0.0,
                nn,
            )?;
        }
        if let Some(r) = &self.rotor_limits {
            r.actuator::<f64>()?;
        }
        if let Some(w) = &self.wind {
            for c in w.constant {
                check("wind.constant", c, true, "must be finite")?;
            }
            check(
                "wind.gust_amplitude",
                w.gust_amplitude,
                w.gust_amplitude >= 0.0,
                "must be finite and ≥ 0",
            )?;
            let [lo, hi] = w.gust_frequency;
            check(
                "wind.gust_frequency",
                lo,
                lo >= 0.0,
                "min must be finite and ≥ 0",
            )?;
            check(
                "wind.gust_frequency",
                hi,
                hi >= lo,
                "max must be finite and ≥ min",
            )?;
            if w.gust_amplitude > 0.0 && w.gust_components == 0 {
                return Err(FaultError::InvalidValue {
                    field: "wind.gust_components",
                    reason: "must be ≥ 1 when gust_amplitude > 0",
                    value: 0.0,
                });
            }
        }
        for (index, l) in self.parent_loss.iter().enumerate() {
            check("parent_loss.time", l.time, true, "must be finite")?;
            let ok = match l.child {
                Some(c) => graph.weight(c, l.parent).is_some(),
                None => l.parent < graph.nodes() && !graph.children(l.parent).is_empty(),
            };
            if !ok {
                return Err(FaultError::NotAnEdge {
                    index,
                    child: l.child,
                    parent: l.parent,
                });
            }
        }
        Ok(())
    }
}

impl RotorLimits {
    /// The actuator of these limits: the layout's allocator (`c_q = c_τ c_ω`) with the
    /// thrust limits, and the saturation mode.
    pub(crate) fn actuator<T: RealField + Copy>(&self) -> Result<Actuator<T>, FaultError> {
        let c = nalgebra::convert::<f64, T>;
        let (d, cf, cq) = (
            c(self.arm_length),
            c(self.thrust_coefficient),
            c(self.torque_coefficient * self.thrust_coefficient),
        );
        match self.layout {
            Airframe::Plus => Allocator::quad_plus(d, cf, cq),
            Airframe::X => Allocator::quad_x(d, cf, cq),
        }
        .and_then(|a| a.with_thrust_limits(c(self.min_thrust), c(self.max_thrust)))
        .map(|allocator| Actuator {
            allocator,
            mode: self.allocation,
        })
        .map_err(FaultError::Mixer)
    }

    /// The mixer with these limits.
    ///
    /// # Errors
    /// [`FaultError::Mixer`] when [`vtol_dynamics::QuadMixer::new`] or its thrust limits refuse
    /// the values.
    pub fn mixer<T: RealField + Copy>(&self) -> Result<QuadMixer<T>, FaultError> {
        let c = nalgebra::convert::<f64, T>;
        QuadMixer::new(
            c(self.arm_length),
            c(self.torque_coefficient),
            c(self.thrust_coefficient),
        )
        .and_then(|m| m.with_thrust_limits(c(self.min_thrust), c(self.max_thrust)))
        .map_err(FaultError::Mixer)
    }
}

/// What happened to a follower's fault state, in order of occurrence.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FaultEvent {
    /// `child` dropped `parent` at `time` (eq. (28) re-applied over the rest).
    ParentDropped {
        /// The time, s (the start of the control period).
        time: f64,
        /// The follower.
        child: usize,
        /// The silent parent.
        parent: usize,
    },
    /// `follower` lost its last parent at `time` and now hovers at its last reference.
    Orphaned {
        /// The time, s.
        time: f64,
        /// The follower.
        follower: usize,
    },
}

/// A follower's fault state, queryable from the formation.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct FollowerStatus {
    /// Parents still publishing to it.
    pub active_parents: usize,
    /// When it lost its last parent, if it did, s.
    pub orphaned_at: Option<f64>,
    /// Whether its last control period's command saturated a rotor.
    pub saturated: bool,
    /// Control periods whose command saturated a rotor (counted at each period's first
    /// evaluation).
    pub saturated_periods: u64,
}

/// Independent key streams of [`SplitMix64::keyed`].
const STREAM_NOISE: u64 = 1;
const STREAM_GUST: u64 = 2;

/// One control period's noise draw for one vehicle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NoiseSample<T: RealField + Copy> {
    position: Vector3<T>,
    velocity: Vector3<T>,
    rotation: Rotation3<T>,
    angular_velocity: Vector3<T>,
}

impl<T: RealField + Copy> NoiseSample<T> {
    /// No noise.
    pub(crate) fn zero() -> Self {
        Self {
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            rotation: Rotation3::identity(),
            angular_velocity: Vector3::zeros(),
        }
    }

    /// The draw of `vehicle` in control period `period`: a pure function of the key.
    pub(crate) fn draw(noise: &SensorNoise, seed: u64, vehicle: usize, period: u64) -> Self {
        let mut rng = SplitMix64::keyed(&[seed, STREAM_NOISE, vehicle as u64, period]);
        let mut n = [0.0f64; 12];
        for pair in n.chunks_exact_mut(2) {
            pair.copy_from_slice(&rng.normal_pair());
        }
        let v = |k: usize, s: f64| {
            let c = nalgebra::convert::<f64, T>;
            Vector3::new(c(s * n[k]), c(s * n[k + 1]), c(s * n[k + 2]))
        };
        Self {
            position: v(0, noise.position),
            velocity: v(3, noise.velocity),
            rotation: exp(&v(6, noise.attitude)),
            angular_velocity: v(9, noise.angular_velocity),
        }
    }

    /// What the sensors report for `state`.
    pub(crate) fn measure(&self, state: &VehicleState<T>) -> VehicleState<T> {
        VehicleState {
            position: state.position + self.position,
            velocity: state.velocity + self.velocity,
            attitude: state.attitude * self.rotation,
            angular_velocity: state.angular_velocity + self.angular_velocity,
        }
    }
}

/// The seeded wind of every vehicle: `(2π φ, θ)` per vehicle, axis and component.
#[derive(Debug, Clone)]
pub(crate) struct WindField<T: RealField + Copy> {
    constant: Vector3<T>,
    /// `A / K`.
    scale: T,
    components: usize,
    /// `[vehicle][axis][component]` flattened.
    sinusoids: Vec<(T, T)>,
    leader: bool,
}

impl<T: RealField + Copy> WindField<T> {
    /// Draws the gusts of `nodes` vehicles (0 the leader).
    pub(crate) fn new(wind: &Wind, seed: u64, nodes: usize) -> Self {
        let c = nalgebra::convert::<f64, T>;
        let k = if wind.gust_amplitude > 0.0 {
            wind.gust_components
        } else {
            0
        };
        let [lo, hi] = wind.gust_frequency;
        let mut sinusoids = Vec::with_capacity(nodes * 3 * k);
        for vehicle in 0..nodes {
            let mut rng = SplitMix64::keyed(&[seed, STREAM_GUST, vehicle as u64]);
            for _ in 0..3 * k {
                let freq = lo + (hi - lo) * rng.uniform();
                let phase = core::f64::consts::TAU * rng.uniform();
                sinusoids.push((c(core::f64::consts::TAU * freq), c(phase)));
            }
        }
        Self {
            constant: Vector3::from(wind.constant.map(c)),
            scale: if k > 0 {
                c(wind.gust_amplitude / k as f64)
            } else {
                T::zero()
            },
            components: k,
            sinusoids,
            leader: wind.leader,
        }
    }

    /// The force on `vehicle` at time `t`, N.
    pub(crate) fn force(&self, t: T, vehicle: usize) -> Vector3<T> {
        if vehicle == 0 && !self.leader {
            return Vector3::zeros();
        }
        let k = self.components;
        let mut f = self.constant;
        if k == 0 {
            return f;
        }
        let base = vehicle * 3 * k;
        for axis in 0..3 {
            let mut s = T::zero();
            for &(w, phase) in self
                .sinusoids
                .get(base + axis * k..base + (axis + 1) * k)
                .unwrap_or(&[])
            {
                s += (w * t + phase).sin();
            }
            f[axis] += self.scale * s;
        }
        f
    }
}
