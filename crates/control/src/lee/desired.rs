//! The desired attitude `R_d` of Lee 2010 (Section III-A) from the thrust direction and the
//! heading `b1d`, with `Ω_d`, `Ω̇_d` in closed form.
//!
//! `b3d = X/‖X‖` (`X = −A`, the commanded thrust vector), `b2d = (b3d × b1d)/‖b3d × b1d‖`,
//! `R_d = [b2d × b3d, b2d, b3d]` (the projection of `b1d` onto the plane normal to `b3d`).
//! With the jets of the columns ([`Jet3::normalize`], [`Jet3::cross`]),
//! `Ω̂_d = R_dᵀṘ_d` has entries `b_iᵀḃ_j`, so
//! `Ω_d = [b3dᵀḃ2d, b1dᵀḃ3d, b2dᵀḃ1d]` and
//! `Ω̇_d = [ḃ3dᵀḃ2d + b3dᵀb̈2d, ḃ1dᵀḃ3d + b1dᵀb̈3d, ḃ2dᵀḃ1d + b2dᵀb̈1d]`
//! (here `b1d` of the formulas is the projected first column `b2d × b3d`).

use nalgebra::{Matrix3, RealField, Rotation3, Vector3};
use vtol_so3::to_f64;

use crate::error::ControlError;
use crate::intermediate::min_norm;
use crate::jet::Jet3;

/// `R_d` with its body rate and acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesiredAttitude<T: RealField + Copy> {
    /// `R_d = [b2d × b3d, b2d, b3d]`.
    pub rotation: Rotation3<T>,
    /// `Ω_d = (R_dᵀṘ_d)^∨`, rad/s.
    pub omega: Vector3<T>,
    /// `Ω̇_d`, rad/s².
    pub omega_dot: Vector3<T>,
}

impl<T: RealField + Copy> DesiredAttitude<T> {
    /// `R_d`, `Ω_d`, `Ω̇_d` from the jet of the thrust vector `X` (`b3d = X/‖X‖`) and of the
    /// heading `b1d`.
    ///
    /// [`ControlError::LeeVanishingThrustVector`] when `‖X‖ ≤ √ε` (not finite included);
    /// [`ControlError::LeeHeadingSingular`] when `‖b3d × b1d‖ ≤ √ε`: `b1d ∥ b3d`, where
    /// `R_d` is undefined (Lee 2010 assumes it never happens; no fallback is blended in).
    ///
    /// # Errors
    /// [`ControlError::LeeVanishingThrustVector`] and [`ControlError::LeeHeadingSingular`] as
    /// above.
    #[inline(always)]
    pub fn new(thrust_vector: &Jet3<T>, heading: &Jet3<T>) -> Result<Self, ControlError> {
        let b3 = thrust_vector
            .normalize(min_norm::<T>())
            .ok_or_else(|| ControlError::LeeVanishingThrustVector {
                norm: to_f64(thrust_vector.value.norm()),
            })?
            .unit;
        let y = b3.cross(heading);
        let b2 = y
            .normalize(min_norm::<T>())
            .ok_or_else(|| ControlError::LeeHeadingSingular {
                cross_norm: to_f64(y.value.norm()),
            })?
            .unit;
        let b1 = b2.cross(&b3);
        let omega = Vector3::new(
            b3.value.dot(&b2.dot),
            b1.value.dot(&b3.dot),
            b2.value.dot(&b1.dot),
        );
        let omega_dot = Vector3::new(
            b3.dot.dot(&b2.dot) + b3.value.dot(&b2.ddot),
            b1.dot.dot(&b3.dot) + b1.value.dot(&b3.ddot),
            b2.dot.dot(&b1.dot) + b2.value.dot(&b1.ddot),
        );
        let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
            b1.value, b2.value, b3.value,
        ]));
        Ok(Self {
            rotation,
            omega,
            omega_dot,
        })
    }
}
