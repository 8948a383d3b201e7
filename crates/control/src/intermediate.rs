//! The intermediate attitude `R_c` (5)–(7), its body rate `ω_c` and acceleration `ω̇_c` in
//! closed form, and the continuous Remark 4 fallback heading.
//!
//! With the columns `b_ic` of `R_c` and their derivatives (from [`Jet3`]),
//! `ω̂_c = R_cᵀ Ṙ_c` has entries `b_iᵀ ḃ_j`, so `ω_c = [b3cᵀḃ2c, b1cᵀḃ3c, b2cᵀḃ1c]` and
//! `ω̇_c = [ḃ3cᵀḃ2c + b3cᵀb̈2c, ḃ1cᵀḃ3c + b1cᵀb̈3c, ḃ2cᵀḃ1c + b2cᵀb̈1c]`, equal to the
//! paper's `(R_cᵀ Ṙ_c)^∨` and `(−ω̂_c R_cᵀ Ṙ_c + R_cᵀ R̈_c)^∨` (after (7)).
//!
//! # Remark 4 fallback
//! (6) is singular when `b1d ∥ b3c`. Let `q = ‖b3c × b1d‖²` and `q0 = s0²` with
//! `s0 =` [`HEADING_FALLBACK_THRESHOLD`]. For `q ≥ q0`, (6) is used as printed. For `q < q0`
//! the heading is replaced by `h = b1d + w(q) b1s` with the secondary direction
//! `b1s = (a_ff × b1d)/‖a_ff × b1d‖` (for a leader `b1s = R_d e2`, orthogonal to `b1d`) and
//! the weight `w = 1 − S(q/q0)`, `S(t) = 6t⁵ − 15t⁴ + 10t³` (C²: `w = 1` at `q = 0`, `w = 0`
//! with zero first and second derivatives at `q = q0`). So at `b3c ∥ b1d`, `b3c × h =
//! b3c × b1s ≠ 0`, `R_c` is a C² function of the data, and `ω_c`, `ω̇_c` are still its exact
//! rates: in the blending zone they include the terms from `ẇ = w'(q) q̇` and
//! `ẅ = w''(q) q̇² + w'(q) q̈`. The diagnostics flag `heading_fallback` whenever `q < q0`.
//!
//! No continuous choice removes the singularity altogether (hairy-ball theorem: a
//! continuous unit field orthogonal to `b3c` on the whole sphere does not exist); the blend
//! moves it from `b3c ∥ b1d` to an isolated point inside the blending zone, where
//! [`ControlError::HeadingSingular`] is returned instead of NaN. For a real leader (2)
//! under Theorem 1 the zone is never reached: by (21) the angle between `b3c` and `R_d e3`
//! is at most `asin(m(k1+k2)/f_d) < 90°`, and `b1d ⊥ R_d e3`, so
//! `‖b3c × b1d‖ ≥ √(1 − (m(k1+k2)/f_d)²)` (0.6 with the paper's numbers).

use nalgebra::{Matrix3, RealField, Rotation3, Vector3};
use vtol_so3::to_f64;

use crate::error::ControlError;
use crate::jet::{Jet3, ScalarJet};

/// `s0`: below `‖b3c × b1d‖ = s0` the Remark 4 fallback heading is blended in.
pub const HEADING_FALLBACK_THRESHOLD: f64 = 0.1;

/// `R_c` (5)–(7) with its rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntermediateAttitude<T: RealField + Copy> {
    /// `R_c = [b1c, b2c, b3c]`, eq. (7).
    pub rotation: Rotation3<T>,
    /// `b1c` with derivatives.
    pub b1c: Jet3<T>,
    /// `b2c` with derivatives.
    pub b2c: Jet3<T>,
    /// `b3c = F/‖F‖` with derivatives, eq. (5).
    pub b3c: Jet3<T>,
    /// `ω_c = (R_cᵀ Ṙ_c)^∨`, rad/s.
    pub omega_c: Vector3<T>,
    /// `ω̇_c`, rad/s².
    pub omega_c_dot: Vector3<T>,
    /// True when the Remark 4 fallback heading was blended in.
    pub heading_fallback: bool,
}

/// Smallest norm that (5) and (6) normalise: `√ε` of the scalar type.
pub fn min_norm<T: RealField + Copy>() -> T {
    T::default_epsilon().sqrt()
}

/// The C² blend weight `w(q) = 1 − S(q/q0)` of the Remark 4 fallback, as a jet in time.
fn blend_weight<T: RealField + Copy>(q: &ScalarJet<T>, q0: T) -> ScalarJet<T> {
    let c = |x: f64| nalgebra::convert::<f64, T>(x);
    let one = T::one();
    let t = q.value / q0;
    // S'(t) = 30 t²(t − 1)², S''(t) = 60 t (2t − 1)(t − 1).
    let s = t * t * t * (c(10.0) + t * (c(-15.0) + t * c(6.0)));
    let s1 = c(30.0) * t * t * (t - one) * (t - one) / q0;
    let s2 = c(60.0) * t * (c(2.0) * t - one) * (t - one) / (q0 * q0);
    ScalarJet {
        value: one - s,
        dot: -s1 * q.dot,
        ddot: -(s2 * q.dot * q.dot + s1 * q.ddot),
    }
}

/// The Remark 4 fallback numerator `b3c × h`, `h = b1d + w(q) b1s`, for `q = ‖b3c × b1d‖²
/// < q0` (`c = b3c × b1d` as a jet). Out of line: a real leader never gets here.
#[cold]
#[inline(never)]
fn fallback_numerator<T: RealField + Copy>(
    b3c: &Jet3<T>,
    c: &Jet3<T>,
    heading: &Jet3<T>,
    feedforward: &Jet3<T>,
    q0: T,
) -> Result<Jet3<T>, ControlError> {
    let q = c.dot_product(c);
    let secondary = feedforward
        .cross(heading)
        .normalize(min_norm::<T>())
        .ok_or(ControlError::HeadingSingular {
            cross_norm: to_f64(q.value.sqrt()),
        })?;
    let h = *heading + secondary.unit.scale(&blend_weight(&q, q0));
    Ok(b3c.cross(&h))
}

impl<T: RealField + Copy> IntermediateAttitude<T> {
    /// Builds `R_c` from `b3c` (a unit jet, (5)), the heading `b1d` and the feed-forward
    /// `a_ff` (only used for the fallback direction).
    ///
    /// `ω̇_c`'s third entry is computed as `−(ḃ1cᵀḃ2c + b1cᵀb̈2c)`, equal to
    /// `ḃ2cᵀḃ1c + b2cᵀb̈1c` (differentiate `b1cᵀb2c ≡ 0` twice), so that `b̈1c` is needed only
    /// for the public field: inlined into the controller, it is not computed at all.
    #[inline(always)]
    pub fn new(
        b3c: Jet3<T>,
        heading: &Jet3<T>,
        feedforward: &Jet3<T>,
    ) -> Result<Self, ControlError> {
        let c = b3c.cross(heading);
        let s0 = nalgebra::convert::<f64, T>(HEADING_FALLBACK_THRESHOLD);
        let q0 = s0 * s0;
        let heading_fallback = c.value.norm_squared() < q0;
        let numerator = if heading_fallback {
            fallback_numerator(&b3c, &c, heading, feedforward, q0)?
        } else {
            c
        };
        let b2c = numerator
            .normalize(min_norm::<T>())
            .ok_or(ControlError::HeadingSingular {
                cross_norm: to_f64(numerator.value.norm()),
            })?
            .unit;
        let b1c = b2c.cross(&b3c);
        let omega_c = Vector3::new(
            b3c.value.dot(&b2c.dot),
            b1c.value.dot(&b3c.dot),
            b2c.value.dot(&b1c.dot),
        );
        let omega_c_dot = Vector3::new(
            b3c.dot.dot(&b2c.dot) + b3c.value.dot(&b2c.ddot),
            b1c.dot.dot(&b3c.dot) + b1c.value.dot(&b3c.ddot),
            -(b1c.dot.dot(&b2c.dot) + b1c.value.dot(&b2c.ddot)),
        );
        let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
            b1c.value, b2c.value, b3c.value,
        ]));
        Ok(Self {
            rotation,
            b1c,
            b2c,
            b3c,
            omega_c,
            omega_c_dot,
            heading_fallback,
        })
    }
}
