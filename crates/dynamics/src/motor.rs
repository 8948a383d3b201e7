//! A first-order motor model: each rotor's speed follows its command with the time
//! constant `T_m`, `ϖ̇ = (ϖ_c − ϖ)/T_m`.

use nalgebra::RealField;
use vtol_so3::to_f64;

use crate::error::DynamicsError;

/// First-order rotor-speed lag with time constant `T_m` (s), validated.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct MotorLag<T: RealField + Copy> {
    time_constant: T,
}

impl<T: RealField + Copy> MotorLag<T> {
    /// A lag with `T_m` finite and `> 0`.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] unless `T_m` is finite and `> 0`.
    pub fn new(time_constant: T) -> Result<Self, DynamicsError> {
        if !(time_constant.is_finite() && time_constant > T::zero()) {
            return Err(DynamicsError::InvalidParameter {
                field: "motor.time_constant",
                reason: "must be finite and > 0",
                value: to_f64(time_constant),
            });
        }
        Ok(Self { time_constant })
    }

    /// `T_m`, s.
    pub fn time_constant(&self) -> T {
        self.time_constant
    }

    /// `ϖ̇ = (ϖ_c − ϖ)/T_m` for each rotor, rad/s².
    pub fn rate(&self, speeds: &[T; 4], commanded: &[T; 4]) -> [T; 4] {
        let mut out = [T::zero(); 4];
        for ((o, w), c) in out.iter_mut().zip(speeds).zip(commanded) {
            *o = (*c - *w) / self.time_constant;
        }
        out
    }

    /// The speeds after `dt` with the command held: the exact solution
    /// `ϖ(t + dt) = ϖ_c + (ϖ(t) − ϖ_c) e^(−dt/T_m)` (stable for any `dt`).
    ///
    /// # Errors
    /// [`DynamicsError::InvalidTimeStep`] unless `dt` is finite and `> 0`;
    /// [`DynamicsError::NonFinite`] for non-finite speeds or commands.
    pub fn step(
        &self,
        speeds: &[T; 4],
        commanded: &[T; 4],
        dt: T,
    ) -> Result<[T; 4], DynamicsError> {
        if !(dt.is_finite() && dt > T::zero()) {
            return Err(DynamicsError::InvalidTimeStep { dt: to_f64(dt) });
        }
        if !(speeds.iter().all(|w| w.is_finite()) && commanded.iter().all(|c| c.is_finite())) {
            return Err(DynamicsError::NonFinite {
                what: "rotor speeds or commands",
            });
        }
        let decay = (-dt / self.time_constant).exp();
        let mut out = [T::zero(); 4];
        for ((o, w), c) in out.iter_mut().zip(speeds).zip(commanded) {
            *o = *c + (*w - *c) * decay;
        }
        Ok(out)
    }
}
