//! The rotor-limit fault's actuator: a follower's commanded `(f, τ)` through the rotors of
//! its airframe ([`Airframe`]: "+" or "X") and their thrust limits, either with the
//! prioritised saturation of `vtol_dynamics::Allocator::allocate` (collective thrust
//! first, then roll/pitch, then yaw: the default) or by clamping each rotor
//! ([`RotorAllocation::Clamp`], the earlier behaviour).

use nalgebra::{RealField, Vector4};
use serde::{Deserialize, Serialize};
use vtol_dynamics::{Allocator, DynamicsError, Inputs};

/// The rotor layout of every follower.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Airframe {
    /// The paper's "+" (Section II-A, `vtol_dynamics::Allocator::quad_plus`).
    #[default]
    Plus,
    /// "X", numbered as PX4 (`vtol_dynamics::Allocator::quad_x`).
    X,
}

/// How commands beyond the rotor limits are cut.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RotorAllocation {
    /// Keep the collective thrust whenever feasible, then scale roll/pitch, then yaw.
    #[default]
    Prioritized,
    /// Solve exactly, then clamp each rotor to its limits (thrust and moments both change).
    Clamp,
}

/// A follower's actuator: the airframe's allocator (with limits) and how it saturates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Actuator<T: RealField + Copy> {
    pub(crate) allocator: Allocator<T>,
    pub(crate) mode: RotorAllocation,
}

impl<T: RealField + Copy> Actuator<T> {
    /// What the rotors apply of `inputs`, and whether anything was cut.
    #[inline]
    pub(crate) fn apply(&self, inputs: &Inputs<T>) -> Result<(Inputs<T>, bool), DynamicsError> {
        match self.mode {
            RotorAllocation::Prioritized => {
                let a = self.allocator.allocate(inputs)?;
                Ok((a.applied, a.saturation.any()))
            }
            RotorAllocation::Clamp => {
                if !(inputs.thrust.is_finite() && inputs.torque.iter().all(|x| x.is_finite())) {
                    return Err(DynamicsError::NonFinite {
                        what: "rotor command",
                    });
                }
                let w = Vector4::new(
                    inputs.thrust,
                    inputs.torque.x,
                    inputs.torque.y,
                    inputs.torque.z,
                );
                let f = self.allocator.inverse() * w;
                let (lo, hi) = self
                    .allocator
                    .thrust_limits()
                    .unwrap_or((T::zero(), T::max_value().unwrap_or(T::one())));
                let mut clamped = [T::zero(); 4];
                let mut cut = false;
                for (c, &x) in clamped.iter_mut().zip(f.iter()) {
                    *c = x.max(lo).min(hi);
                    cut |= *c != x;
                }
                Ok((self.allocator.mix(&clamped), cut))
            }
        }
    }
}
