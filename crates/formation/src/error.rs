//! Why a formation could not be built or stepped.

use vtol_control::ControlError;
use vtol_dynamics::{DynamicsError, StepError};

use crate::faults::FaultError;
use crate::virtual_leader::VirtualLeaderError;
use crate::weights::WeightError;

/// Why a formation could not be built or stepped. Followers are numbered `1..=n` as in
/// the graph; vehicle 0 is the leader.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormationError {
    /// A configuration entry is invalid; `field` names it.
    #[error("invalid formation config `{field}`: {reason} (value {value})")]
    InvalidConfig {
        /// The field (`followers`, `offsets`, `leader`, `control.period`, `t0`, ...).
        field: &'static str,
        /// Why it was refused.
        reason: &'static str,
        /// The offending value (a count, an index or a number).
        value: f64,
    },
    /// The gains or `f_min` were refused by the controller (Theorem 1).
    #[error("invalid gains or f_min: {0}")]
    Controller(ControlError),
    /// The `λ` configuration was refused.
    #[error("invalid λ configuration: {0}")]
    Weights(#[from] WeightError),
    /// The fault configuration was refused.
    #[error("invalid fault configuration: {0}")]
    Faults(#[from] FaultError),
    /// The time step is not finite and positive.
    #[error("invalid time step dt = {dt}")]
    InvalidTimeStep {
        /// The offending step, s.
        dt: f64,
    },
    /// The leader's schedule returned non-finite inputs.
    #[error("leader schedule is not finite at t = {t}")]
    LeaderInputs {
        /// The time, s.
        t: f64,
    },
    /// A follower's virtual leader could not be built.
    #[error("follower {follower}: virtual leader: {source}")]
    VirtualLeader {
        /// The follower.
        follower: usize,
        /// Why.
        source: VirtualLeaderError,
    },
    /// A follower's virtual control `F_i` (33) vanished (erratum 9: the feed-forward of a
    /// follower of followers has no lower bound during transients).
    #[error("follower {follower}: virtual control F vanished, ||F|| = {norm} m/s^2")]
    VanishingVirtualControl {
        /// The follower.
        follower: usize,
        /// `‖F_i‖`, m/s².
        norm: f64,
    },
    /// A follower's attitude error `E_i = R_c^{iT} R_i` left Lemma 4's domain
    /// `D = {tr E > −1}`.
    #[error("follower {follower}: attitude error outside D, tr E = {trace}")]
    OutsideDomain {
        /// The follower.
        follower: usize,
        /// `tr E_i`.
        trace: f64,
    },
    /// Any other failure of a follower's control law.
    #[error("follower {follower}: control: {source}")]
    Control {
        /// The follower.
        follower: usize,
        /// The controller's error.
        source: ControlError,
    },
    /// The integrator failed for `vehicle` (0 = leader), or for the whole step
    /// (`vehicle = None`, e.g. a bad step size).
    #[error("dynamics (vehicle {vehicle:?}): {source}")]
    Dynamics {
        /// The vehicle, if one is named.
        vehicle: Option<usize>,
        /// The integrator's error.
        source: DynamicsError,
    },
    /// The leader's trajectory has no flat leader (2) at `t`: free fall or a yaw
    /// direction along the thrust axis (`FlatOutputs::leader`).
    #[error("leader trajectory at t = {t}: {source}")]
    LeaderTrajectory {
        /// The time, s.
        t: f64,
        /// Why.
        source: ControlError,
    },
}

impl FormationError {
    pub(crate) fn control(follower: usize, e: ControlError) -> Self {
        match e {
            ControlError::VanishingVirtualControl { norm } => {
                Self::VanishingVirtualControl { follower, norm }
            }
            ControlError::OutsideDomain { trace } => Self::OutsideDomain { follower, trace },
            source => Self::Control { follower, source },
        }
    }

    pub(crate) fn dynamics(e: DynamicsError) -> Self {
        Self::Dynamics {
            vehicle: e.vehicle(),
            source: e,
        }
    }
}

/// The formation's error inside a step's error.
pub(crate) fn unwrap_step(e: StepError<FormationError>) -> FormationError {
    match e {
        StepError::Control(e) => e,
        StepError::Dynamics(e) => FormationError::dynamics(e),
    }
}

/// [`unwrap_step`] for the single-vehicle step of vehicle `node` (depth-first stepping):
/// its errors name no vehicle, or vehicle 0.
pub(crate) fn unwrap_vehicle_step(node: usize, e: StepError<FormationError>) -> FormationError {
    unwrap_step(match e {
        StepError::Dynamics(DynamicsError::NonFinite { what }) => {
            StepError::Dynamics(DynamicsError::VehicleNonFinite {
                vehicle: node,
                what,
            })
        }
        StepError::Dynamics(DynamicsError::StepTooLarge { angle_rad, dt, .. }) => {
            StepError::Dynamics(DynamicsError::StepTooLarge {
                vehicle: node,
                angle_rad,
                dt,
            })
        }
        other => other,
    })
}
