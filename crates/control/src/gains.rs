//! The gains of the thrust law (11) and the torque law (16).

use nalgebra::RealField;
use vtol_so3::to_f64;

use crate::error::ControlError;

/// `k1, k2` of the virtual control (11) and `α1, α2` of the torque (16). All must be finite
/// and positive; [`crate::Controller::new`] also checks Theorem 1's `f_min − m(k1+k2) > 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Gains<T: RealField + Copy> {
    /// `k1`, position gain of (11), m/s².
    pub k1: T,
    /// `k2`, velocity gain of (11), m/s².
    pub k2: T,
    /// `α1`, attitude gain of (16), N·m.
    pub alpha1: T,
    /// `α2`, angular-rate gain of (16), N·m·s.
    pub alpha2: T,
}

impl<T: RealField + Copy> Gains<T> {
    /// The paper's Section V gains: `k1 = 5, k2 = 3, α1 = α2 = 0.5`.
    pub fn paper() -> Self {
        let c = |x: f64| nalgebra::convert::<f64, T>(x);
        Self {
            k1: c(5.0),
            k2: c(3.0),
            alpha1: c(0.5),
            alpha2: c(0.5),
        }
    }

    /// Checks that every gain is finite and `> 0`, naming the first that is not.
    pub fn validate(&self) -> Result<(), ControlError> {
        for (name, value) in [
            ("k1", self.k1),
            ("k2", self.k2),
            ("alpha1", self.alpha1),
            ("alpha2", self.alpha2),
        ] {
            if !(value.is_finite() && value > T::zero()) {
                return Err(ControlError::InvalidGain {
                    name,
                    value: to_f64(value),
                });
            }
        }
        Ok(())
    }
}
