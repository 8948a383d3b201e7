//! The gains of the Lee 2010 law: `kx`, `kv` (scalars) of the thrust vector and the
//! per-axis `kR`, `kΩ` of the moment.

use nalgebra::{RealField, Vector3};
use vtol_so3::to_f64;

use crate::error::ControlError;

/// `kx`, `kv` of `A = −kx e_x − kv e_v − m g e3 + m ẍ_d` and the per-axis (diagonal)
/// `K_R = diag(k_r)`, `K_Ω = diag(k_omega)` of `M = −K_R e_R − K_Ω e_Ω + …`
/// (Lee, Leok & McClamroch 2010, eqs. (15)–(16)). All entries must be finite and `> 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LeeGains<T: RealField + Copy> {
    /// `kx`, position gain, N/m.
    pub kx: T,
    /// `kv`, velocity gain, N·s/m.
    pub kv: T,
    /// Diagonal of `K_R`, attitude gains, N·m.
    pub k_r: Vector3<T>,
    /// Diagonal of `K_Ω`, angular-rate gains, N·m·s.
    pub k_omega: Vector3<T>,
}

impl<T: RealField + Copy> LeeGains<T> {
    /// Scalar `kR`, `kΩ` on every axis (the paper's form).
    pub fn uniform(kx: T, kv: T, k_r: T, k_omega: T) -> Self {
        Self {
            kx,
            kv,
            k_r: Vector3::repeat(k_r),
            k_omega: Vector3::repeat(k_omega),
        }
    }

    /// The gains of Lee 2010's numerical example (Section V) for a vehicle of mass `mass`:
    /// `kx = 16 m`, `kv = 5.6 m`, `kR = 8.81`, `kΩ = 2.54`.
    ///
    /// # Example
    /// ```
    /// use vtol_control::LeeGains;
    /// use vtol_so3::Vector3;
    ///
    /// let g = LeeGains::lee2010(2.0_f64);
    /// assert_eq!((g.kx, g.kv, g.k_r, g.k_omega), (32.0, 11.2, Vector3::repeat(8.81), Vector3::repeat(2.54)));
    /// assert!(g.validate().is_ok());
    /// ```
    pub fn lee2010(mass: T) -> Self {
        let c = |x: f64| nalgebra::convert::<f64, T>(x);
        Self::uniform(c(16.0) * mass, c(5.6) * mass, c(8.81), c(2.54))
    }

    /// Checks that every gain is finite and `> 0`, naming the first that is not
    /// (`kx`, `kv`, `k_r[i]`, `k_omega[i]`).
    ///
    /// # Errors
    /// [`ControlError::LeeInvalidGain`] naming the first gain that is not finite and `> 0`.
    pub fn validate(&self) -> Result<(), ControlError> {
        const K_R: [&str; 3] = ["k_r[0]", "k_r[1]", "k_r[2]"];
        const K_W: [&str; 3] = ["k_omega[0]", "k_omega[1]", "k_omega[2]"];
        let scalars = [("kx", self.kx), ("kv", self.kv)];
        let axes = (0..3).flat_map(|i| [(K_R[i], self.k_r[i]), (K_W[i], self.k_omega[i])]);
        for (name, value) in scalars.into_iter().chain(axes) {
            if !(value.is_finite() && value > T::zero()) {
                return Err(ControlError::LeeInvalidGain {
                    name,
                    value: to_f64(value),
                });
            }
        }
        Ok(())
    }
}
