//! The gains of the thrust law (11) and the torque law (16), scalar or per axis.

use nalgebra::{RealField, Vector3};
use vtol_dynamics::VehicleParams;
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
    ///
    /// # Example
    /// ```
    /// use vtol_control::Gains;
    ///
    /// let g = Gains::<f64>::paper();
    /// assert_eq!((g.k1, g.k2, g.alpha1, g.alpha2), (5.0, 3.0, 0.5, 0.5));
    /// assert!(g.validate().is_ok());
    /// ```
    #[must_use]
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
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] naming the first gain (`k1`, `k2`, `alpha1`, `alpha2`)
    /// that is not finite and `> 0`.
    ///
    /// # Example
    /// ```
    /// use vtol_control::{ControlError, Gains};
    ///
    /// let g = Gains { k2: -1.0, ..Gains::<f64>::paper() };
    /// assert!(matches!(g.validate(), Err(ControlError::InvalidGain { name: "k2", .. })));
    /// ```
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

/// Per-axis attitude gains of the torque (16): `τ = −A1 e_E − A2 e_ω − …` with
/// `A1 = diag(alpha1)`, `A2 = diag(alpha2)` (body axes), all entries finite and `> 0`.
///
/// # Lyapunov argument (per-axis (19), (20))
/// Under (16) the attitude error dynamics (18) become `J ė_ω = −A1 e_E − A2 e_ω`, and
/// `Ψ̇ = e_Eᵀ e_ω` as in the paper. Take
/// `V_R = ᾱ1 (Ψ + ½ e_ωᵀ A1⁻¹ J e_ω)`, `ᾱ1 = min_i α1,i > 0`. When `A1⁻¹J` is symmetric
/// (i.e. `A1` commutes with `J`: always for a diagonal `J`; for products of inertia
/// `J_ij ≠ 0` it needs `α1,i = α1,j`, checked by [`AttitudeGains::validate_for`]) it is
/// positive definite, and
/// `V̇_R = ᾱ1 (e_Eᵀe_ω + e_ωᵀ A1⁻¹ J ė_ω) = ᾱ1 (e_Eᵀe_ω − e_ωᵀ e_E − e_ωᵀ A1⁻¹A2 e_ω)
///      = −ᾱ1 Σ_i (α2,i/α1,i) e_ω,i² ≤ 0`.
/// The rest of the paper's proof (boundedness, Barbalat, `V_R → ∞` at the undesired
/// equilibria since `Ψ → ∞` there) carries over unchanged. With equal entries
/// `V_R = α1 Ψ + ½ e_ωᵀ J e_ω` and `V̇_R = −α2 ‖e_ω‖²`: exactly (19), (20).
/// `tests/axis_gains.rs` checks `V̇_R` by finite differences along the closed loop.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct AttitudeGains<T: RealField + Copy> {
    /// `diag(A1)`, N·m (per unit of `e_E`, which is `≈ θ/4` for a small rotation `θ`).
    pub alpha1: Vector3<T>,
    /// `diag(A2)`, N·m·s.
    pub alpha2: Vector3<T>,
}

impl<T: RealField + Copy> AttitudeGains<T> {
    /// Equal gains on every axis (the paper's scalar `α1`, `α2`).
    ///
    /// # Example
    /// ```
    /// use vtol_control::AttitudeGains;
    /// use vtol_so3::Vector3;
    ///
    /// let a = AttitudeGains::isotropic(0.5, 0.25);
    /// assert_eq!((a.alpha1, a.alpha2), (Vector3::repeat(0.5), Vector3::repeat(0.25)));
    /// assert_eq!(a.alpha1_min(), 0.5);
    /// ```
    pub fn isotropic(alpha1: T, alpha2: T) -> Self {
        Self {
            alpha1: Vector3::repeat(alpha1),
            alpha2: Vector3::repeat(alpha2),
        }
    }

    /// Checks that every entry is finite and `> 0` (naming `alpha1[i]`/`alpha2[i]` as
    /// `alpha1`/`alpha2`) and that `A1` commutes with the inertia `J`, as the Lyapunov
    /// argument needs ([`ControlError::NonCommutingAttitudeGains`] otherwise).
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] for an entry that is not finite and `> 0`,
    /// [`ControlError::NonCommutingAttitudeGains`] when `A1` does not commute with `J`.
    ///
    /// # Example
    /// ```
    /// use vtol_control::AttitudeGains;
    /// use vtol_dynamics::VehicleParams;
    /// use vtol_so3::{Matrix3, Vector3};
    ///
    /// let diagonal = VehicleParams::<f64>::paper();
    /// let a = AttitudeGains { alpha1: Vector3::new(0.5, 1.0, 1.0), alpha2: Vector3::repeat(0.5) };
    /// assert!(a.validate_for(&diagonal).is_ok());
    /// // A product of inertia J_xy couples x and y: their α1 must then be equal.
    /// let j = Matrix3::new(0.1, 0.01, 0.0, 0.01, 0.2, 0.0, 0.0, 0.0, 0.3);
    /// let coupled = VehicleParams::new(4.34, j, 10.0).unwrap();
    /// assert!(a.validate_for(&coupled).is_err());
    /// ```
    pub fn validate_for(&self, params: &VehicleParams<T>) -> Result<(), ControlError> {
        for (name, v) in [("alpha1", &self.alpha1), ("alpha2", &self.alpha2)] {
            for value in v.iter() {
                if !(value.is_finite() && *value > T::zero()) {
                    return Err(ControlError::InvalidGain {
                        name,
                        value: to_f64(*value),
                    });
                }
            }
        }
        let j = params.inertia();
        for (r, c) in [(0, 1), (0, 2), (1, 2)] {
            if j[(r, c)] != T::zero() && self.alpha1[r] != self.alpha1[c] {
                return Err(ControlError::NonCommutingAttitudeGains {
                    axes: (r, c),
                    product_of_inertia: to_f64(j[(r, c)]),
                });
            }
        }
        Ok(())
    }

    /// `ᾱ1 = min_i α1,i`, the scale of `V_R`.
    pub fn alpha1_min(&self) -> T {
        self.alpha1.min()
    }
}
