//! The quadrotor actuation of Section II-A: rotor thrusts `f_i = c_ω ϖ_i²` and
//! `f = f₁ + f₂ + f₃ + f₄`, `τ₁ = d(f₂ − f₄)`, `τ₂ = d(f₁ − f₃)`,
//! `τ₃ = c_τ(f₁ − f₂ + f₃ − f₄)`; its inverse (allocation) with optional per-rotor limits.
//!
//! Rotors are numbered 1–4 as in the paper; array index `i` holds rotor `i + 1`.

use nalgebra::{RealField, Vector3};
use vtol_so3::to_f64;

use crate::allocation::{Allocation, Allocator};
use crate::error::DynamicsError;
use crate::model::Inputs;

/// Quadrotor geometry and rotor constants (Section II-A), validated.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct QuadMixer<T: RealField + Copy> {
    arm_length: T,
    torque_coefficient: T,
    thrust_coefficient: T,
    thrust_limits: Option<(T, T)>,
}

/// Rotor commands that realise (or, when saturated, approximate) the requested inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct RotorCommand<T: RealField + Copy> {
    /// Rotor thrusts `f_i`, N (after clamping to the limits, if any).
    pub thrusts: [T; 4],
    /// Rotor speeds `ϖ_i = sqrt(f_i / c_ω)`, rad/s.
    pub speeds: [T; 4],
    /// True when any rotor was clamped to its limits.
    pub saturated: bool,
    /// Which rotors were clamped.
    pub saturated_rotors: [bool; 4],
    /// The inputs the clamped thrusts actually produce, `mix(thrusts)`.
    pub applied: Inputs<T>,
}

fn positive<T: RealField + Copy>(field: &'static str, value: T) -> Result<T, DynamicsError> {
    if value.is_finite() && value > T::zero() {
        Ok(value)
    } else {
        Err(DynamicsError::InvalidParameter {
            field,
            reason: "must be finite and > 0",
            value: to_f64(value),
        })
    }
}

impl<T: RealField + Copy> QuadMixer<T> {
    /// Arm length `d` (m), force-to-moment factor `c_τ` (m) and thrust coefficient
    /// `c_ω` (N·s²/rad²), all finite and > 0; no thrust limits.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] naming a value that is not finite and `> 0`.
    pub fn new(
        arm_length: T,
        torque_coefficient: T,
        thrust_coefficient: T,
    ) -> Result<Self, DynamicsError> {
        Ok(Self {
            arm_length: positive("arm_length", arm_length)?,
            torque_coefficient: positive("torque_coefficient", torque_coefficient)?,
            thrust_coefficient: positive("thrust_coefficient", thrust_coefficient)?,
            thrust_limits: None,
        })
    }

    /// The same mixer with per-rotor thrust limits `0 ≤ min < max` (N, finite):
    /// [`QuadMixer::allocate`] then clamps instead of failing.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] unless `0 ≤ min < max` (finite).
    pub fn with_thrust_limits(self, min: T, max: T) -> Result<Self, DynamicsError> {
        crate::allocation::check_thrust_limits(min, max)?;
        Ok(Self {
            thrust_limits: Some((min, max)),
            ..self
        })
    }

    /// `d`, m.
    pub fn arm_length(&self) -> T {
        self.arm_length
    }
    /// `c_τ`, m.
    pub fn torque_coefficient(&self) -> T {
        self.torque_coefficient
    }
    /// `c_ω`, N·s²/rad².
    pub fn thrust_coefficient(&self) -> T {
        self.thrust_coefficient
    }
    /// Per-rotor thrust limits `(min, max)`, N, if any.
    pub fn thrust_limits(&self) -> Option<(T, T)> {
        self.thrust_limits
    }

    /// The general [`Allocator`] of this mixer ("+" layout, the same limits): its
    /// [`Allocator::mix`] equals [`QuadMixer::mix`].
    ///
    /// # Errors
    /// What [`Allocator::quad_plus`] and [`Allocator::with_thrust_limits`] report (not for a
    /// mixer that [`QuadMixer::new`] accepted).
    pub fn allocator(&self) -> Result<Allocator<T>, DynamicsError> {
        let a = Allocator::quad_plus(
            self.arm_length,
            self.thrust_coefficient,
            self.torque_coefficient * self.thrust_coefficient,
        )?;
        match self.thrust_limits {
            Some((lo, hi)) => a.with_thrust_limits(lo, hi),
            None => Ok(a),
        }
    }

    /// Like [`QuadMixer::allocate`], but with prioritised saturation (collective thrust,
    /// then roll/pitch, then yaw; see [`Allocator::allocate`]) instead of per-rotor
    /// clamping, and the cut axes reported. Builds the allocator (a 4×4 inverse) on every
    /// call: a loop should keep [`QuadMixer::allocator`] instead.
    ///
    /// # Errors
    /// As [`Allocator::allocate`] with limits, and what [`QuadMixer::allocator`] reports.
    pub fn allocate_prioritized(&self, inputs: &Inputs<T>) -> Result<Allocation<T>, DynamicsError> {
        self.allocator()?.allocate(inputs)
    }

    /// Collective thrust and torque from rotor thrusts (Section II-A).
    pub fn mix(&self, f: &[T; 4]) -> Inputs<T> {
        let [f1, f2, f3, f4] = *f;
        Inputs {
            thrust: f1 + f2 + f3 + f4,
            torque: Vector3::new(
                self.arm_length * (f2 - f4),
                self.arm_length * (f1 - f3),
                self.torque_coefficient * (f1 - f2 + f3 - f4),
            ),
        }
    }

    /// Rotor thrust `f_i = c_ω ϖ_i²` from a speed (rad/s).
    pub fn thrust_from_speed(&self, speed: T) -> T {
        self.thrust_coefficient * speed * speed
    }

    /// The inverse of [`QuadMixer::mix`]: with `s₁ = f₁ + f₃ = (f + τ₃/c_τ)/2` and
    /// `s₂ = f₂ + f₄ = (f − τ₃/c_τ)/2`, `f₁,₃ = (s₁ ± τ₂/d)/2`, `f₂,₄ = (s₂ ± τ₁/d)/2`.
    ///
    /// Without limits, a rotor thrust below `−8 ε · (|f| + |τ₁|/d + |τ₂|/d + |τ₃|/c_τ)`
    /// (beyond round-off) is an error naming the rotor; round-off negatives become 0.
    /// With limits, each rotor is clamped and the command reports saturation; `applied`
    /// is then what the clamped thrusts produce. Non-finite inputs are an error.
    ///
    /// # Errors
    /// [`DynamicsError::NonFinite`] for non-finite inputs; without limits,
    /// [`DynamicsError::NegativeRotorThrust`] naming the rotor.
    pub fn allocate(&self, inputs: &Inputs<T>) -> Result<RotorCommand<T>, DynamicsError> {
        if !inputs.thrust.is_finite() {
            return Err(DynamicsError::NonFinite {
                what: "inputs.thrust",
            });
        }
        if !vtol_so3::all_finite(&inputs.torque) {
            return Err(DynamicsError::NonFinite {
                what: "inputs.torque",
            });
        }
        let two = T::one() + T::one();
        let (d, ct) = (self.arm_length, self.torque_coefficient);
        let (t1, t2, t3) = (
            inputs.torque.x / d,
            inputs.torque.y / d,
            inputs.torque.z / ct,
        );
        let s1 = (inputs.thrust + t3) / two;
        let s2 = (inputs.thrust - t3) / two;
        let exact = [
            (s1 + t2) / two,
            (s2 + t1) / two,
            (s1 - t2) / two,
            (s2 - t1) / two,
        ];
        if exact.iter().any(|x| !x.is_finite()) {
            return Err(DynamicsError::NonFinite {
                what: "rotor thrusts (inputs too large)",
            });
        }
        let mut thrusts = exact;
        let mut saturated_rotors = [false; 4];
        match self.thrust_limits {
            Some((lo, hi)) => {
                for (f, sat) in thrusts.iter_mut().zip(saturated_rotors.iter_mut()) {
                    if *f < lo {
                        *f = lo;
                        *sat = true;
                    } else if *f > hi {
                        *f = hi;
                        *sat = true;
                    }
                }
            }
            None => {
                let scale = inputs.thrust.abs() + t1.abs() + t2.abs() + t3.abs();
                let tol = scale * T::default_epsilon() * nalgebra::convert::<f64, T>(8.0);
                for (i, f) in thrusts.iter_mut().enumerate() {
                    if *f < -tol {
                        return Err(DynamicsError::NegativeRotorThrust {
                            rotor: i + 1,
                            value: to_f64(*f),
                        });
                    }
                    if *f < T::zero() {
                        *f = T::zero();
                    }
                }
            }
        }
        let speeds = thrusts.map(|f| (f / self.thrust_coefficient).sqrt());
        Ok(RotorCommand {
            thrusts,
            speeds,
            saturated: saturated_rotors.iter().any(|&s| s),
            saturated_rotors,
            applied: self.mix(&thrusts),
        })
    }
}
