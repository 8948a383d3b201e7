//! `[leader]` and `[[followers]]`: the agents' initial states, the leader's input
//! schedule and the followers' offsets, with their conversions to domain values.

use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};
use vtol_dynamics::VehicleState;

use super::law::LawName;
use super::trajectory::TrajectorySpec;
use super::vehicle::Vehicle;
use crate::error::ScenarioError;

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
    /// ([`trajectory`](super::trajectory)).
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
    /// This follower's law, overriding the scenario's `controller` (see [`law`](super::law)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<LawName>,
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

pub(crate) fn v3(a: [f64; 3]) -> Vector3<f64> {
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
