//! The exponential map of SO(3) (Rodrigues, eq. (10)) and its principal logarithm.

use nalgebra::{Matrix3, RealField, Rotation3, Vector3};

use crate::hat::vee_antisymmetric;
use crate::scalar::{all_finite, c, poly};

/// Below this angle (rad) `log` uses its Taylor series. At θ = 1e-4 the first omitted
/// term (5x⁶/112) is ~1e-26, far below `f64` round-off; the closed form has no
/// cancellation above it.
pub(crate) fn small_angle<T: RealField + Copy>() -> T {
    c(1e-4)
}

/// Below this angle (rad) `exp` uses the Taylor series of its coefficients (see
/// [`exp_coefficients`]): 0.12 rad covers the stage increments `h ω` of Lie-group
/// integrators (`h = 10 ms` up to 12 rad/s) without trigonometric calls.
const EXP_SERIES_ANGLE: f64 = 0.12;

/// The Rodrigues coefficients `(sin θ/θ, (1 − cos θ)/θ²)` from `θ² = ‖ω‖²`.
///
/// Below θ = [`EXP_SERIES_ANGLE`] their Taylor series through θ⁸,
/// `sin θ/θ = Σₖ (−θ²)ᵏ/(2k+1)!` and `(1 − cos θ)/θ² = Σₖ (−θ²)ᵏ/(2k+2)!`, k ≤ 4, in
/// Horner form. The first omitted terms at θ = 0.12 are `θ¹⁰/11! = 1.6e-17` and
/// `θ¹⁰/12! = 1.3e-18`, below half an ulp of the coefficients (≥ 0.49, ulp ≥ 5.5e-17), so
/// the series is as accurate as the closed form; the Horner sums add < 0.6 ulp.
///
/// Above, both come from one `sin_cos(θ/2)`: `sin θ/θ = sin(θ/2) cos(θ/2)/(θ/2)` and
/// `(1 − cos θ)/θ² = ½ (sin(θ/2)/(θ/2))²`, neither of which cancels.
#[inline]
pub(crate) fn exp_coefficients<T: RealField + Copy>(theta2: T) -> (T, T) {
    let cut: T = c(EXP_SERIES_ANGLE);
    if theta2 < cut * cut {
        let a = poly(
            theta2,
            &[1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0],
        );
        let b = poly(
            theta2,
            &[
                0.5,
                -1.0 / 24.0,
                1.0 / 720.0,
                -1.0 / 40320.0,
                1.0 / 3628800.0,
            ],
        );
        (a, b)
    } else {
        let half = theta2.sqrt() / c(2.0);
        let (sh, ch) = half.sin_cos();
        let s = sh / half;
        (s * ch, c::<T>(0.5) * s * s)
    }
}

/// Above this `θ²` (θ > 1e8 rad) `exp` and the Jacobians switch to [`LargeAngle`]: the
/// products of their closed forms (`θ²`, `θ⁵`, `(1 − cos θ)/θ² · ω ωᵀ`) overflow or
/// underflow long before `f64::MAX` (`‖ω‖² = ∞` from ‖ω‖ ≈ 1.3e154, `θ⁵` from 1e61). No
/// realistic input gets here (the integrators refuse increments ≥ π); the branch makes the
/// documented domain, every finite vector, true. On the hot path it costs one comparison:
/// the branch itself is a cold, out-of-line function taking the vector's entries by value
/// (a reference would keep the vector in memory in every caller `exp` is inlined into;
/// see docs/performance.md, "The formation step after the split").
pub(crate) const LARGE_ANGLE_SQ: f64 = 1e16;

/// `θ² ≥ LARGE_ANGLE_SQ` (also when `θ²` overflowed to +∞; callers test the vector for
/// finiteness, which a NaN `θ²` fails).
#[inline]
pub(crate) fn is_large<T: RealField + Copy>(theta2: T) -> bool {
    theta2 >= c(LARGE_ANGLE_SQ)
}

/// A large rotation vector `ω = θ n` as unit axis, `θ/4` and `(sin θ, cos θ)`, computed
/// without overflow for every finite `ω`: `θ/4 = (s/4) ‖ω/s‖` with `s = max |ωᵢ|` (finite
/// even where `θ` itself exceeds `f64::MAX`, up to `√3 · f64::MAX`), `sin`, `cos` of
/// `θ/4` (libm reduces the argument exactly), then the double-angle formulas twice (a few
/// ulps each).
pub(crate) struct LargeAngle<T: RealField + Copy> {
    /// `n = ω/θ`.
    pub(crate) axis: Vector3<T>,
    /// `θ/4`.
    pub(crate) quarter: T,
    /// `sin(θ/2)`, `cos(θ/2)`.
    pub(crate) half_sin_cos: (T, T),
    /// `sin θ`, `cos θ`.
    pub(crate) sin_cos: (T, T),
}

impl<T: RealField + Copy> LargeAngle<T> {
    /// For a finite `ω` with `‖ω‖ ≥ 1` (non-finite entries give NaN parts).
    #[inline(never)]
    pub(crate) fn new(omega: &Vector3<T>) -> Self {
        let s = omega.amax();
        let v = omega / s;
        let r = v.norm();
        let quarter = s * c(0.25) * r;
        let two: T = c(2.0);
        let double = |(sin, cos): (T, T)| (two * sin * cos, cos * cos - sin * sin);
        let half_sin_cos = double(quarter.sin_cos());
        Self {
            axis: v / r,
            quarter,
            half_sin_cos,
            sin_cos: double(half_sin_cos),
        }
    }

    /// `1/θ` (finite: `θ/4 ≥ 2.5e7`).
    #[inline]
    pub(crate) fn inv_theta(&self) -> T {
        c::<T>(0.25) / self.quarter
    }
}

/// `exp(ω̂)` by Rodrigues' formula `I + (sin θ/θ) ω̂ + ((1 − cos θ)/θ²) ω̂²`, θ = ‖ω‖
/// (eq. (10) with `ω = θ n`).
///
/// Below θ = 0.12 rad both coefficients are their Taylor series through θ⁸ (first omitted
/// terms < 1.6e-17, under half an ulp: as accurate as the closed forms, without trig;
/// this is the branch the stage increments of the Lie-group integrators take). Above, both
/// come from one `sin_cos(θ/2)`: `sin θ/θ = sin(θ/2) cos(θ/2)/(θ/2)` and
/// `(1 − cos θ)/θ² = ½ (sin(θ/2)/(θ/2))²`, neither of which cancels. `ω̂² = ω ωᵀ − θ² I` is
/// expanded entry by entry.
///
/// Defined for every finite `ω` (angles beyond π wrap); a non-finite `ω` gives a
/// non-finite matrix, which callers should reject with [`crate::all_finite`].
///
/// ```
/// use vtol_so3::{Vector3, exp};
///
/// // A quarter turn about z maps the body x axis to the inertial y axis.
/// let r = exp(&Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
/// assert!((r * Vector3::x() - Vector3::y()).norm() < 1e-15);
/// ```
#[must_use]
#[inline(always)]
pub fn exp<T: RealField + Copy>(omega: &Vector3<T>) -> Rotation3<T> {
    let theta2 = omega.norm_squared();
    if is_large(theta2) {
        // By value: a reference would make `omega` escape and keep it in memory on the
        // hot path of every caller `exp` is inlined into.
        return exp_large(omega.x, omega.y, omega.z, theta2);
    }
    let (a, b) = exp_coefficients(theta2);
    rodrigues(omega, a, b)
}

/// [`exp`] for rotation vectors known not to be huge, such as the stage increments of a
/// Lie-group integrator (`‖ω‖ < π`, checked by the caller): bit for bit [`exp`] whenever
/// `‖ω‖ < 1e8` rad or `ω` is not finite, without [`exp`]'s test for larger angles (one
/// comparison and branch per call on the integrators' hot path). Beyond `1e8` rad the
/// result loses accuracy (the argument of `sin_cos(θ/2)` is no longer exact) and is
/// `NaN` once `θ²` overflows; use [`exp`] there.
///
/// ```
/// use vtol_so3::{Vector3, exp, exp_small};
///
/// let w = Vector3::new(0.01, -0.02, 0.03);
/// assert_eq!(exp_small(&w), exp(&w));
/// let w = Vector3::new(2.0, -1.0, 0.5);
/// assert_eq!(exp_small(&w), exp(&w));
/// ```
#[must_use]
#[inline(always)]
pub fn exp_small<T: RealField + Copy>(omega: &Vector3<T>) -> Rotation3<T> {
    let (a, b) = exp_coefficients(omega.norm_squared());
    rodrigues(omega, a, b)
}

/// [`exp`] for `θ² ≥ LARGE_ANGLE_SQ` (`ω = (x, y, z)`), out of line and cold, so that the
/// ordinary branches of `exp` stay as cheap as before the branch existed.
#[cold]
#[inline(never)]
fn exp_large<T: RealField + Copy>(x: T, y: T, z: T, theta2: T) -> Rotation3<T> {
    let omega = Vector3::new(x, y, z);
    if all_finite(&omega) {
        // θ > 1e8 rad: the unit axis and (sin θ, cos θ) without overflow.
        let large = LargeAngle::new(&omega);
        let (sin, cos) = large.sin_cos;
        return rodrigues(&large.axis, sin, T::one() - cos);
    }
    let (a, b) = exp_coefficients(theta2);
    rodrigues(&omega, a, b)
}

/// The rotation angle `θ ∈ [0, π]` of `r` from `sin θ = ‖(R − Rᵀ)^∨‖/2` and
/// `cos θ = (tr R − 1)/2`, accurate over the whole range (unlike `acos` alone near 0 and π).
///
/// ```
/// use vtol_so3::{Vector3, angle, exp};
///
/// assert!((angle(&exp(&Vector3::<f64>::new(0.0, 0.3, -0.4))) - 0.5).abs() < 1e-15);
/// ```
#[must_use]
pub fn angle<T: RealField + Copy>(r: &Rotation3<T>) -> T {
    let m = r.matrix();
    let s = skew_vector(m);
    let cos = (m.trace() - T::one()) / c(2.0);
    angle_from(s.norm(), cos)
}

/// `θ ∈ [0, π]` from `sin θ ≥ 0` and `cos θ`, with whichever inverse function is well
/// conditioned (derivative ≤ 2): `asin` below π/3, `acos` on (π/3, 2π/3), `π − asin` above.
/// Same accuracy as `atan2(sin, cos)`, but cheaper. `sin` is clamped to 1 so that a
/// matrix that is not quite a rotation cannot produce NaN.
#[inline]
fn angle_from<T: RealField + Copy>(sin: T, cos: T) -> T {
    let half: T = c(0.5);
    if cos >= half {
        sin.min(T::one()).asin()
    } else if cos > -half {
        cos.acos()
    } else {
        T::pi() - sin.min(T::one()).asin()
    }
}

/// `(R − Rᵀ)^∨ / 2 = sin θ · n` for `R = exp(θ n̂)`.
#[inline]
fn skew_vector<T: RealField + Copy>(m: &Matrix3<T>) -> Vector3<T> {
    vee_antisymmetric(m) / c::<T>(2.0)
}

/// The principal logarithm: `ω` with `exp(ω) = R` and `‖ω‖ ∈ [0, π]`.
///
/// The angle θ comes from both `‖s‖ = sin θ`, `s = (R − Rᵀ)^∨/2 = sin θ · n`, and
/// `(tr R − 1)/2 = cos θ` (as [`angle`]), which is accurate over all of `[0, π]`. Three
/// branches for the axis: a Taylor series of `asin(x)/x` for θ < 1e-4; `(θ / sin θ) s` for
/// θ ≤ 5π/6 (where `sin θ ≥ ½` keeps the axis accurate); and, above 5π/6, the axis from the
/// symmetric part
/// `(R + Rᵀ)/2 − cos θ I = (1 − cos θ) n nᵀ` (its best-conditioned column), with the sign of
/// `s`. The last stays accurate up to π, where `s → 0` and the naive formula loses every
/// digit. At exactly π, `±π n` are both valid; one is returned.
///
/// ```
/// use vtol_so3::{Vector3, exp, log};
///
/// let omega = Vector3::new(0.2, -1.0, 0.5);
/// assert!((log(&exp(&omega)) - omega).norm() < 1e-14);
/// ```
#[must_use]
#[inline]
pub fn log<T: RealField + Copy>(r: &Rotation3<T>) -> Vector3<T> {
    match log_parts(r.matrix()) {
        LogParts::Small(u) => u,
        LogParts::AxisAngle(n, theta) => n * theta,
    }
}

/// The logarithm split for reuse: near the identity the vector itself (Taylor branch),
/// otherwise the unit axis and the angle, so that callers scaling the angle (geodesics)
/// can rebuild `exp(λ θ n̂)` without renormalising.
pub(crate) enum LogParts<T: RealField + Copy> {
    /// θ < 1e-4: `log R` directly.
    Small(Vector3<T>),
    /// θ ≥ 1e-4: unit axis `n` and angle `θ ∈ (0, π]`.
    AxisAngle(Vector3<T>, T),
}

#[inline]
pub(crate) fn log_parts<T: RealField + Copy>(m: &Matrix3<T>) -> LogParts<T> {
    let s = skew_vector(m);
    let sin = s.norm();
    let cos = (m.trace() - T::one()) / c(2.0);
    // The axis s / sin θ has error ~ε / sin θ: use it while sin θ ≥ ½ or θ < π/2, and the
    // symmetric part only for θ > 5π/6, where sin θ → 0.
    if cos > T::zero() || sin >= c(0.5) {
        if sin < small_angle() && cos > T::zero() {
            // θ = asin(x), x = sin θ < 1e-4: asin(x)/x = 1 + x²/6 + 3x⁴/40 + O(x⁶).
            let s2 = sin * sin;
            return LogParts::Small(s * (T::one() + s2 / c(6.0) + s2 * s2 * c(3.0 / 40.0)));
        }
        // θ ≤ 5π/6: n = s / sin θ.
        LogParts::AxisAngle(s / sin, angle_from(sin, cos))
    } else {
        // θ > 5π/6: the axis from the symmetric part; pick the best-conditioned column.
        let theta = angle_from(sin, cos);
        let d = [m[(0, 0)], m[(1, 1)], m[(2, 2)]];
        let k = if d[0] >= d[1] && d[0] >= d[2] {
            0
        } else if d[1] >= d[2] {
            1
        } else {
            2
        };
        // Column k of (R + Rᵀ)/2 − cos θ I = (1 − cos θ) n_k n.
        let mut col: Vector3<T> = (m.column(k) + m.row(k).transpose()) / c::<T>(2.0);
        col[k] -= cos;
        // (1 − cos θ) n_k² ≥ (1 − cos θ)/3 > 0.6 for the largest diagonal entry: no
        // division by a small norm.
        let mut n = col / col.norm();
        if n.dot(&s) < T::zero() {
            n = -n;
        }
        LogParts::AxisAngle(n, theta)
    }
}

/// `exp(θ n̂) = I + sin θ n̂ + (1 − cos θ) n̂²` for a unit axis `n` (eq. (10)).
#[inline]
pub(crate) fn exp_axis_angle<T: RealField + Copy>(n: &Vector3<T>, theta: T) -> Rotation3<T> {
    let (a, cos) = theta.sin_cos();
    let b = T::one() - cos;
    rodrigues(n, a, b)
}

/// `I + a ŵ + b ŵ²` expanded entry by entry (`ŵ² = w wᵀ − ‖w‖² I`).
#[inline]
fn rodrigues<T: RealField + Copy>(w: &Vector3<T>, a: T, b: T) -> Rotation3<T> {
    let (x, y, z) = (w.x, w.y, w.z);
    let (bxy, bxz, byz) = (b * x * y, b * x * z, b * y * z);
    let (bxx, byy, bzz) = (b * x * x, b * y * y, b * z * z);
    let (ax, ay, az) = (a * x, a * y, a * z);
    let one = T::one();
    Rotation3::from_matrix_unchecked(Matrix3::new(
        one - (byy + bzz),
        bxy - az,
        bxz + ay,
        bxy + az,
        one - (bxx + bzz),
        byz - ax,
        bxz - ay,
        byz + ax,
        one - (bxx + byy),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series branch of [`exp_coefficients`] against the closed forms `sin θ/θ` and
    /// `2 sin²(θ/2)/θ²` (libm, each within ~1 ulp) over the whole series range, up to the
    /// cut-off. Both sides round to ≲ 1.5 ulp of values in (0.49, 1], so 3 ulps of 1
    /// (3.3e-16) bounds an honest difference; dropping the θ⁸ terms would be off by
    /// `θ⁸/9! = 1.2e-13` at the cut-off and fail.
    #[test]
    fn exp_series_matches_closed_form() {
        let cut = EXP_SERIES_ANGLE;
        for i in 1..=2000 {
            let theta = cut * (i as f64 / 2000.0) * (1.0 - 1e-12);
            let (a, b) = exp_coefficients(theta * theta);
            let half = theta / 2.0;
            let a_ref = theta.sin() / theta;
            let b_ref = 2.0 * (half.sin() / theta).powi(2);
            assert!((a - a_ref).abs() <= 3.3e-16, "θ {theta}: a {a} vs {a_ref}");
            assert!((b - b_ref).abs() <= 3.3e-16, "θ {theta}: b {b} vs {b_ref}");
        }
    }

    /// Continuity at the cut-off: the two branches 1e-15 rad apart agree to 3 ulps of 1
    /// (the true change of either coefficient over 2e-15 rad is < 1e-16).
    #[test]
    fn exp_coefficients_continuous_at_the_cut_off() {
        let (lo, hi) = (EXP_SERIES_ANGLE - 1e-15, EXP_SERIES_ANGLE + 1e-15);
        let (a0, b0) = exp_coefficients(lo * lo);
        let (a1, b1) = exp_coefficients(hi * hi);
        assert!(lo * lo < EXP_SERIES_ANGLE * EXP_SERIES_ANGLE);
        assert!(hi * hi >= EXP_SERIES_ANGLE * EXP_SERIES_ANGLE);
        assert!((a0 - a1).abs() <= 3.3e-16, "{a0} vs {a1}");
        assert!((b0 - b1).abs() <= 3.3e-16, "{b0} vs {b1}");
    }

    /// `f32` takes the same series (the cut-off is only tighter than needed there).
    #[test]
    fn exp_series_f32() {
        let theta = 0.1f32;
        let (a, b) = exp_coefficients(theta * theta);
        // f32 round-off: a few ulps of 1 (1.2e-7 each).
        assert!((a - theta.sin() / theta).abs() < 4e-7);
        assert!((b - 2.0 * ((theta / 2.0).sin() / theta).powi(2)).abs() < 4e-7);
    }
}
