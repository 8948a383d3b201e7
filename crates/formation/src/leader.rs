//! Where the leader's motion comes from: its open-loop inputs integrated with the
//! followers (eq. (2), the paper's leader), or a trajectory flown exactly.
//!
//! A trajectory leader is the flat leader of a `vtol_control::trajectory` source: at
//! every evaluation time — every integrator stage in continuous mode, every sample in
//! zero-order hold — its state `(p, v, R, ω)` and inputs `(f, ḟ, f̈, τ)` are the closed
//! form of the trajectory's flat outputs (`FlatOutputs::leader`), not an integrated
//! approximation of them; its children read exactly that state. The integrator still
//! advances a leader state (driven by the closed-form inputs), which the formation
//! replaces by the exact one at the end of every step, so `Formation::leader` and the
//! logs show the trajectory itself. It is a reference, not a vehicle: wind does not move
//! it. The open-loop leader is the default and unchanged, bit for bit.

use nalgebra::RealField;
use vtol_control::Trajectory;
use vtol_dynamics::{InputSchedule, LeaderInputs, VehicleParams, VehicleState};
use vtol_so3::to_f64;

use crate::error::FormationError;

/// The leader's source: open-loop inputs (2) or a trajectory.
pub(crate) enum LeaderSource<T: RealField + Copy> {
    /// `(f_d(t), τ_d(t))` integrated with the formation (eq. (2)).
    OpenLoop(Box<dyn InputSchedule<T> + Send>),
    /// The flat leader of a trajectory, for the vehicle `params`.
    Flat {
        trajectory: Box<dyn Trajectory<T> + Send>,
        params: VehicleParams<T>,
    },
}

impl<T: RealField + Copy> LeaderSource<T> {
    /// The trajectory's flat leader if there is one, else the open-loop `schedule`.
    pub(crate) fn new(
        schedule: Box<dyn InputSchedule<T> + Send>,
        trajectory: Option<Box<dyn Trajectory<T> + Send>>,
        params: VehicleParams<T>,
    ) -> Self {
        match trajectory {
            Some(trajectory) => Self::Flat { trajectory, params },
            None => Self::OpenLoop(schedule),
        }
    }

    /// True for a trajectory leader (its children then read its state from its message).
    pub(crate) fn is_flat(&self) -> bool {
        matches!(self, Self::Flat { .. })
    }

    /// The leader's inputs and, for a trajectory, its exact state at `t`; non-finite
    /// inputs are refused ([`FormationError::LeaderInputs`]).
    #[inline]
    pub(crate) fn at(
        &self,
        t: T,
    ) -> Result<(LeaderInputs<T>, Option<VehicleState<T>>), FormationError> {
        let (li, state) = match self {
            Self::OpenLoop(schedule) => (schedule.inputs(t), None),
            Self::Flat { trajectory, params } => {
                let (state, li) = trajectory.sample(t).leader(params).map_err(|source| {
                    FormationError::LeaderTrajectory {
                        t: to_f64(t),
                        source,
                    }
                })?;
                (li, Some(state))
            }
        };
        if !li.is_finite() {
            return Err(FormationError::LeaderInputs { t: to_f64(t) });
        }
        Ok((li, state))
    }

    /// The leader's inputs at `t` (non-finite when a trajectory has no flat leader there,
    /// which the callers refuse as [`FormationError::LeaderInputs`]).
    #[inline]
    pub(crate) fn inputs(&self, t: T) -> LeaderInputs<T> {
        match self {
            Self::OpenLoop(schedule) => schedule.inputs(t),
            Self::Flat { .. } => self.at(t).map_or_else(
                |_| {
                    let nan = T::zero() / T::zero();
                    LeaderInputs {
                        thrust: nan,
                        thrust_dot: nan,
                        thrust_ddot: nan,
                        torque: nalgebra::Vector3::repeat(nan),
                    }
                },
                |(li, _)| li,
            ),
        }
    }

    /// A trajectory leader's exact state at `t` (`None` for an open-loop leader).
    pub(crate) fn state(&self, t: T) -> Result<Option<VehicleState<T>>, FormationError> {
        match self {
            Self::OpenLoop(_) => Ok(None),
            Self::Flat { .. } => self.at(t).map(|(_, s)| s),
        }
    }
}
