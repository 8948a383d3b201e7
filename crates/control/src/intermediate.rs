//! The intermediate attitude `R_c` (5)–(7), its body rate `ω_c` and acceleration `ω̇_c` in
//! closed form, and the continuous Remark 4 fallback heading.
//!
//! With the columns `b_ic` of `R_c` and their derivatives (from [`Jet3`]),
//! `ω̂_c = R_cᵀ Ṙ_c` has entries `b_iᵀ ḃ_j`, so `ω_c = [b3cᵀḃ2c, b1cᵀḃ3c, b2cᵀḃ1c]` and
//! `ω̇_c = [ḃ3cᵀḃ2c + b3cᵀb̈2c, ḃ1cᵀḃ3c + b1cᵀb̈3c, ḃ2cᵀḃ1c + b2cᵀb̈1c]`, equal to the
//! paper's `(R_cᵀ Ṙ_c)^∨` and `(−ω̂_c R_cᵀ Ṙ_c + R_cᵀ R̈_c)^∨` (after (7)).
//!
//! # Evaluation
//! These are evaluated from dot products, without differentiating unit vectors. With
//! `ḃ_i = R_c ω̂_c e_i` (`ḃ1c = ω_z b2c − ω_y b3c`, `ḃ2c = −ω_z b1c + ω_x b3c`,
//! `ḃ3c = ω_y b1c − ω_x b2c`) and, for `b3c = x/r` (`x = F` in the controller, (5);
//! `r = ‖x‖`, `ṙ = b3cᵀẋ`), `ḃ3c = (ẋ − ṙ b3c)/r`, `b̈3c = (ẍ − r̈ b3c − 2ṙ ḃ3c)/r`:
//! `ω_x = −b2cᵀẋ/r`, `ω_y = b1cᵀẋ/r`, `ω̇_x = ω_yω_z − (b2cᵀẍ + 2ṙω_x)/r`,
//! `ω̇_y = (b1cᵀẍ − 2ṙω_y)/r − ω_xω_z`. The heading `h` (`b1d` in (6), the blended heading
//! in the fallback) enters only through `b2c ∝ b3c × h ⊥ h`: differentiating `b2cᵀh ≡ 0`
//! once and twice, with `h1 = b1cᵀh = ‖b3c × h‖ > 0` and `h3 = b3cᵀh`,
//! `ω_z = (b2cᵀḣ + ω_x h3)/h1` and
//! `ω̇_z = ω_xω_y + ((ω̇_x + ω_yω_z) h3 + 2(ω_x b3cᵀḣ − ω_z b1cᵀḣ) + b2cᵀḧ)/h1`. These are
//! the entries above rewritten with the frame relations, not an approximation (the
//! finite-difference tests check them against `R_c` itself). The jets of the columns are
//! then `ḃ_i = R_c (ω_c × e_i)`, `b̈_i = R_c (ω_c × (ω_c × e_i) + ω̇_c × e_i)`.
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
///
/// ```
/// assert_eq!(vtol_control::intermediate::min_norm::<f64>(), f64::EPSILON.sqrt());
/// ```
#[must_use]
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

/// The Remark 4 blended heading `h = b1d + w(q) b1s` (as a jet) for
/// `q = ‖b3c × b1d‖² < q0`, `b3c = x/r`, `ṙ = b3cᵀẋ`. Out of line: a real leader never
/// gets here.
#[cold]
#[inline(never)]
fn fallback_heading<T: RealField + Copy>(
    axis: Jet3<T>,
    r: T,
    b3c: Vector3<T>,
    r_dot: T,
    heading: Jet3<T>,
    feedforward: Jet3<T>,
    q0: T,
) -> Result<Jet3<T>, ControlError> {
    // By value: copies are made on this cold path only, not on the caller's hot path.
    let c = axis.normalized_with(r, b3c, r_dot).unit.cross(&heading);
    let q = c.dot_product(&c);
    let secondary = feedforward
        .cross(&heading)
        .normalize(min_norm::<T>())
        .ok_or(ControlError::HeadingSingular {
            cross_norm: to_f64(q.value.sqrt()),
        })?;
    Ok(heading + secondary.unit.scale(&blend_weight(&q, q0)))
}

impl<T: RealField + Copy> IntermediateAttitude<T> {
    /// Builds `R_c` from `b3c` (a unit jet, (5)), the heading `b1d` and the feed-forward
    /// `a_ff` (only used for the fallback direction): [`IntermediateAttitude::from_axis`]
    /// with `x = b3c`, `‖x‖ = 1`, `ṙ = 0`.
    ///
    /// # Errors
    /// As [`IntermediateAttitude::from_axis`]: [`ControlError::HeadingSingular`] when the
    /// heading is (nearly) parallel to `b3c` and the fallback cannot fix it.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use vtol_control::{IntermediateAttitude, Jet3};
    ///
    /// // Thrust axis b3c = e3 and heading b1d = e1, both constant: R_c = I, ω_c = 0.
    /// let rc = IntermediateAttitude::new(
    ///     Jet3::constant(Vector3::<f64>::z()),
    ///     &Jet3::constant(Vector3::x()),
    ///     &Jet3::constant(Vector3::z()),
    /// )
    /// .unwrap();
    /// assert!((rc.rotation.matrix() - nalgebra::Matrix3::identity()).amax() < 1e-15);
    /// assert!(rc.omega_c.norm() < 1e-15 && !rc.heading_fallback);
    /// ```
    pub fn new(
        b3c: Jet3<T>,
        heading: &Jet3<T>,
        feedforward: &Jet3<T>,
    ) -> Result<Self, ControlError> {
        Self::from_axis(&b3c, T::one(), b3c.value, T::zero(), heading, feedforward)
    }

    /// Builds `R_c` from the jet of a vector `x` along the thrust axis, `b3c = x/‖x‖` (5),
    /// given `r = ‖x‖ > 0`, `b3c = x/r` and `ṙ = b3cᵀẋ` (the controller passes `x = F`
    /// (11), whose norm and rate it has already computed), the heading `b1d` and the
    /// feed-forward `a_ff` (only used for the fallback direction). See the
    /// [module documentation](self) for the formulas.
    ///
    /// # Errors
    /// [`ControlError::VanishingVirtualControl`] unless `r` is finite and `> 0`;
    /// [`ControlError::HeadingSingular`] when `‖b3c × h‖ ≤ √ε` for the heading `h` used
    /// (`b1d`, or the Remark 4 blend; also when the fallback's `a_ff × b1d` vanishes).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use vtol_control::{ControlError, IntermediateAttitude, Jet3};
    ///
    /// // x = 2 e3 with ẋ = 2 e1: the thrust axis tips towards e1 at 1 rad/s, about body y.
    /// let x = Jet3::new(Vector3::new(0.0, 0.0, 2.0), Vector3::new(2.0, 0.0, 0.0), Vector3::zeros());
    /// let (h, ff) = (Jet3::constant(Vector3::x()), Jet3::constant(Vector3::z()));
    /// let rc = IntermediateAttitude::from_axis(&x, 2.0, Vector3::z(), 0.0, &h, &ff).unwrap();
    /// assert!((rc.omega_c - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
    /// // r must be finite and > 0.
    /// let bad = IntermediateAttitude::from_axis(&x, 0.0, Vector3::z(), 0.0, &h, &ff);
    /// assert!(matches!(bad, Err(ControlError::VanishingVirtualControl { .. })));
    /// ```
    #[inline(always)]
    pub fn from_axis(
        axis: &Jet3<T>,
        r: T,
        b3c: Vector3<T>,
        r_dot: T,
        heading: &Jet3<T>,
        feedforward: &Jet3<T>,
    ) -> Result<Self, ControlError> {
        Self::from_axis_with(axis, r, b3c, r_dot, heading, feedforward, true)
    }

    /// [`IntermediateAttitude::from_axis`] with the Remark 4 blend switched on (`blend`)
    /// or off: without it, (6) is evaluated with `heading` as given (the hybrid heading of
    /// [`crate::heading`] passes its active candidate, whose margin it keeps away from 0),
    /// and [`ControlError::HeadingSingular`] is returned when `‖b3c × h‖ ≤ √ε`.
    ///
    /// # Errors
    /// [`ControlError::HeadingSingular`] when `‖b3c × h‖ ≤ √ε` without the blend, or what
    /// [`IntermediateAttitude::from_axis`] reports with it.
    #[inline(always)]
    pub fn from_axis_with(
        axis: &Jet3<T>,
        r: T,
        b3c: Vector3<T>,
        r_dot: T,
        heading: &Jet3<T>,
        feedforward: &Jet3<T>,
        blend: bool,
    ) -> Result<Self, ControlError> {
        if !(r > T::zero() && r.is_finite()) {
            return Err(ControlError::VanishingVirtualControl { norm: to_f64(r) });
        }
        let two = T::one() + T::one();
        let s0 = nalgebra::convert::<f64, T>(HEADING_FALLBACK_THRESHOLD);
        let q0 = s0 * s0;
        // y = x × b1d = r (b3c × b1d): q = ‖b3c × b1d‖² = ‖y‖²/r².
        let y = axis.value.cross(&heading.value);
        let heading_fallback = blend && y.norm_squared() < q0 * r * r;
        let (h, y) = if heading_fallback {
            let h = fallback_heading(*axis, r, b3c, r_dot, *heading, *feedforward, q0)?;
            (h, axis.value.cross(&h.value))
        } else {
            (*heading, y)
        };
        // (6): b2c = y/‖y‖, refused when ‖b3c × h‖ = ‖y‖/r ≤ √ε.
        let r_y = y.norm();
        if !(r_y.is_finite() && r_y > min_norm::<T>() * r && r_y > T::zero()) {
            return Err(ControlError::HeadingSingular {
                cross_norm: to_f64(r_y / r),
            });
        }
        let inv_r_y = T::one() / r_y;
        let b2c = y * inv_r_y;
        let b1c = b2c.cross(&b3c);
        let inv_r = T::one() / r;
        // h1 = b1cᵀh = ‖b3c × h‖ = ‖y‖/r.
        let inv_h1 = r * inv_r_y;
        let h3 = b3c.dot(&h.value);
        let wx = -b2c.dot(&axis.dot) * inv_r;
        let wy = b1c.dot(&axis.dot) * inv_r;
        let wz = (b2c.dot(&h.dot) + wx * h3) * inv_h1;
        let wx_dot = wy * wz - (b2c.dot(&axis.ddot) + two * r_dot * wx) * inv_r;
        let wy_dot = (b1c.dot(&axis.ddot) - two * r_dot * wy) * inv_r - wx * wz;
        let wz_dot = wx * wy
            + ((wx_dot + wy * wz) * h3
                + two * (wx * b3c.dot(&h.dot) - wz * b1c.dot(&h.dot))
                + b2c.dot(&h.ddot))
                * inv_h1;
        let omega_c = Vector3::new(wx, wy, wz);
        let omega_c_dot = Vector3::new(wx_dot, wy_dot, wz_dot);
        let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[b1c, b2c, b3c]));
        // The columns' jets (public fields; not needed above).
        let column = |e: Vector3<T>| {
            let w_e = omega_c.cross(&e);
            Jet3::new(
                rotation * e,
                rotation * w_e,
                rotation * (omega_c.cross(&w_e) + omega_c_dot.cross(&e)),
            )
        };
        Ok(Self {
            rotation,
            b1c: column(Vector3::x()),
            b2c: column(Vector3::y()),
            b3c: column(Vector3::z()),
            omega_c,
            omega_c_dot,
            heading_fallback,
        })
    }
}
