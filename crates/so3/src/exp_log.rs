//! The exponential map of SO(3) (Rodrigues, eq. (10)) and its principal logarithm.

use nalgebra::{Matrix3, RealField, Rotation3, Vector3};

use crate::hat::vee_antisymmetric;
use crate::scalar::c;

/// Below this angle (rad) `exp` and `log` use their Taylor series. At θ = 1e-4 the first
/// omitted terms (θ⁶/5040 in `exp`, 5x⁶/112 in `log`) are ~1e-26, far below `f64`
/// round-off; the closed forms have no cancellation above it.
pub(crate) fn small_angle<T: RealField + Copy>() -> T {
    c(1e-4)
}

/// `exp(ω̂)` by Rodrigues' formula `I + (sin θ/θ) ω̂ + ((1 − cos θ)/θ²) ω̂²`, θ = ‖ω‖
/// (eq. (10) with `ω = θ n`).
///
/// Both coefficients come from one `sin_cos(θ/2)`: `sin θ/θ = sin(θ/2) cos(θ/2)/(θ/2)` and
/// `(1 − cos θ)/θ² = ½ (sin(θ/2)/(θ/2))²`, neither of which cancels; below θ = 1e-4 both
/// use their Taylor series. `ω̂² = ω ωᵀ − θ² I` is expanded entry by entry.
///
/// Defined for every finite `ω` (angles beyond π wrap); a non-finite `ω` gives a
/// non-finite matrix, which callers should reject with [`crate::all_finite`].
#[inline]
pub fn exp<T: RealField + Copy>(omega: &Vector3<T>) -> Rotation3<T> {
    let theta2 = omega.norm_squared();
    let (a, b) = if theta2 < small_angle::<T>() * small_angle::<T>() {
        (
            T::one() - theta2 / c(6.0) + theta2 * theta2 / c(120.0),
            c::<T>(0.5) - theta2 / c(24.0) + theta2 * theta2 / c(720.0),
        )
    } else {
        let half = theta2.sqrt() / c(2.0);
        let (sh, ch) = half.sin_cos();
        let s = sh / half;
        (s * ch, c::<T>(0.5) * s * s)
    };
    rodrigues(omega, a, b)
}

/// The rotation angle `θ ∈ [0, π]` of `r` from `sin θ = ‖(R − Rᵀ)^∨‖/2` and
/// `cos θ = (tr R − 1)/2`, accurate over the whole range (unlike `acos` alone near 0 and π).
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
