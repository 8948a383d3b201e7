//! The checks at the integrators' boundary: finite states and inputs, rotations, time and
//! step. Each reports the field at fault; the common passing case is one inlined test.

use nalgebra::RealField;
use vtol_so3::{all_finite, to_f64};

use crate::error::DynamicsError;
use crate::model::{Inputs, VehicleState};

#[cfg(feature = "alloc")]
use super::{STATE_AFTER_STEP, Weights, combine};
use super::{Tangent, theta_fits, theta_of};

/// `Err` with the first non-finite field of `state`. The common all-finite case is one
/// branch-free test ([`VehicleState::is_finite`]), inlined; the field is searched only on
/// failure.
#[inline(always)]
pub(crate) fn check_state<T: RealField + Copy>(
    state: &VehicleState<T>,
) -> Result<(), &'static str> {
    if state.is_finite() {
        Ok(())
    } else {
        Err(non_finite_state_field(state))
    }
}

/// The first non-finite field of a state known to have one.
#[cold]
#[inline(never)]
fn non_finite_state_field<T: RealField + Copy>(state: &VehicleState<T>) -> &'static str {
    if !all_finite(&state.position) {
        "state.position"
    } else if !all_finite(&state.velocity) {
        "state.velocity"
    } else if !all_finite(state.attitude.matrix()) {
        "state.attitude"
    } else {
        "state.angular_velocity"
    }
}

/// [`DynamicsError::NotRotation`] unless the attitude of `state` passes
/// [`vtol_so3::check_rotation`] with [`vtol_so3::rotation_tolerance`] (a non-finite
/// attitude passes here and is reported by [`check_state`]). For the public steps, whose
/// state comes from outside; about 30 multiplications, against thousands in a step.
#[inline(always)]
pub(crate) fn check_attitude<T: RealField + Copy>(
    state: &VehicleState<T>,
    what: &'static str,
) -> Result<(), DynamicsError> {
    let m = state.attitude.matrix();
    match vtol_so3::check_rotation(m, vtol_so3::rotation_tolerance()) {
        Ok(()) | Err(vtol_so3::So3Error::NonFinite { .. }) => Ok(()),
        Err(_) => Err(not_rotation(m, what)),
    }
}

/// The error of a failed [`check_attitude`].
#[cold]
#[inline(never)]
fn not_rotation<T: RealField + Copy>(
    m: &nalgebra::Matrix3<T>,
    what: &'static str,
) -> DynamicsError {
    DynamicsError::NotRotation {
        what,
        deviation: to_f64((m.transpose() * m - nalgebra::Matrix3::identity()).amax()),
        tolerance: to_f64(vtol_so3::rotation_tolerance::<T>()),
        det: to_f64(m.determinant()),
    }
}

/// `Err` with the first non-finite field of `inputs` (fast path as [`check_state`]).
#[inline(always)]
pub(crate) fn check_inputs<T: RealField + Copy>(inputs: &Inputs<T>) -> Result<(), &'static str> {
    if inputs.is_finite() {
        Ok(())
    } else if !inputs.thrust.is_finite() {
        Err("inputs.thrust")
    } else {
        Err("inputs.torque")
    }
}

/// `dt` finite and > 0.
pub(crate) fn check_dt<T: RealField + Copy>(dt: T) -> Result<(), DynamicsError> {
    if dt.is_finite() && dt > T::zero() {
        Ok(())
    } else {
        Err(DynamicsError::InvalidTimeStep { dt: to_f64(dt) })
    }
}

/// `t` finite.
pub(crate) fn check_t<T: RealField + Copy>(t: T) -> Result<(), DynamicsError> {
    if t.is_finite() {
        Ok(())
    } else {
        Err(DynamicsError::InvalidTime { t: to_f64(t) })
    }
}

/// [`DynamicsError::StepTooLarge`] for `vehicle` with `‖Θ‖² = theta_sq`.
#[cold]
#[inline(never)]
pub(super) fn step_too_large<T: RealField + Copy>(
    vehicle: usize,
    theta_sq: T,
    dt: T,
) -> DynamicsError {
    DynamicsError::StepTooLarge {
        vehicle,
        angle_rad: to_f64(theta_sq.sqrt()),
        dt: to_f64(dt),
    }
}

/// The first vehicle whose stage-`s` `Θ` (kept in `ks[i][s]` by [`stage_state`](super::stage_state)) does not
/// fit: the lowest index, whichever path built the stage states.
#[cold]
#[inline(never)]
pub(super) fn stage_too_large<T: RealField + Copy, const W: usize>(
    ks: &[[Tangent<T>; W]],
    s: usize,
    dt: T,
) -> Result<(), DynamicsError> {
    for (vehicle, ki) in ks.iter().enumerate() {
        let theta_sq = theta_of(&ki[s]).norm_squared();
        if !theta_fits(theta_sq) {
            return Err(step_too_large(vehicle, theta_sq, dt));
        }
    }
    Ok(())
}

#[cfg(feature = "alloc")]
/// The error of the first vehicle whose end state ([`finish`](super::finish)) is not acceptable, in
/// vehicle order, `Θ` checked before finiteness: the same error for the sequential and
/// the parallel path. `next[i]` holds vehicle `i`'s end state.
#[cold]
#[inline(never)]
pub(super) fn first_bad_end<T: RealField + Copy, const W: usize>(
    hb: &Weights<T, W>,
    next: &[VehicleState<T>],
    ks: &[[Tangent<T>; W]],
    dt: T,
) -> Result<(), DynamicsError> {
    for (vehicle, (x, ki)) in next.iter().zip(ks).enumerate() {
        let theta_sq = theta_of(&combine(hb, ki)).norm_squared();
        if !theta_fits(theta_sq) {
            return Err(step_too_large(vehicle, theta_sq, dt));
        }
        check_state(x).map_err(|_| DynamicsError::VehicleNonFinite {
            vehicle,
            what: STATE_AFTER_STEP,
        })?;
    }
    Ok(())
}
