//! Jacobians of the exponential map and their inverses.
//!
//! Convention: `exp(u + δ) ≈ exp(u) exp(J_r(u) δ)` and `exp(u + δ) ≈ exp(J_l(u) δ) exp(u)`.
//! Equivalently, along `R(t) = exp(u(t))` the body rate is `(Rᵀ Ṙ)^∨ = J_r(u) u̇`; Lie-group
//! integrators (RKMK) invert this with `J_r⁻¹`, and the exact derivative of the virtual
//! leader's attitude (27) chains them.
//!
//! With θ = ‖u‖: `J_r = I − B û + C û²`, `J_l = I + B û + C û²`,
//! `J_r⁻¹ = I + ½ û + D û²`, `J_l⁻¹ = I − ½ û + D û²`, where
//! `B = (1 − cos θ)/θ²`, `C = (θ − sin θ)/θ³`, `D = 1/θ² − cos(θ/2)/(2θ sin(θ/2))`.
//! `B` is the second Rodrigues coefficient of [`crate::exp`] (one definition; its
//! half-angle closed form does not cancel, its series starts below 0.12 rad). Each other
//! coefficient switches to its Taylor series below θ = 0.3, where the closed forms
//! lose digits to cancellation (`C`, `D` and the derivative coefficients cancel like
//! `1/θ²`, ~1e-14 relative at 0.3); every series is truncated where the first omitted term
//! is below `f64` round-off (1.1e-16 relative) at θ = 0.3. These coefficients multiply
//! `û²` (size θ²), so the matrices are accurate to a few ulps throughout.
//! `J_r⁻¹` is singular at θ = 2π (outside the principal range of [`crate::log`]).

use nalgebra::{Matrix3, RealField, Vector3};

use crate::exp_log::{LargeAngle, exp_coefficients, is_large};
use crate::hat::hat;
use crate::scalar::{all_finite, c, poly};

/// Below this angle the coefficient series are used.
const SERIES_ANGLE: f64 = 0.3;

/// `B(θ) = (1 − cos θ)/θ²`: the second Rodrigues coefficient of [`crate::exp`], computed
/// there (one definition for both).
#[inline]
fn coeff_b<T: RealField + Copy>(theta2: T) -> T {
    exp_coefficients(theta2).1
}

/// `C(θ) = (θ − sin θ)/θ³`.
fn coeff_c<T: RealField + Copy>(theta: T, theta2: T) -> T {
    if theta < c(SERIES_ANGLE) {
        poly(
            theta2,
            &[
                1.0 / 6.0,
                -1.0 / 120.0,
                1.0 / 5040.0,
                -1.0 / 362880.0,
                1.0 / 39916800.0,
                -1.0 / 6227020800.0,
            ],
        )
    } else {
        (theta - theta.sin()) / (theta2 * theta)
    }
}

/// `D(θ) = 1/θ² − cos(θ/2)/(2θ sin(θ/2))`, from `θ²` alone (no square root or trig in
/// the series branch).
fn coeff_d<T: RealField + Copy>(theta2: T) -> T {
    if theta2 < c::<T>(SERIES_ANGLE) * c(SERIES_ANGLE) {
        poly(
            theta2,
            &[
                1.0 / 12.0,
                1.0 / 720.0,
                1.0 / 30240.0,
                1.0 / 1209600.0,
                1.0 / 47900160.0,
                691.0 / 1307674368000.0,
            ],
        )
    } else {
        let theta = theta2.sqrt();
        let half = theta / c(2.0);
        T::one() / theta2 - half.cos() / (c::<T>(2.0) * theta * half.sin())
    }
}

/// `B'(θ)/θ`, for the time derivative of `J_r`.
fn coeff_db<T: RealField + Copy>(theta: T, theta2: T) -> T {
    if theta < c(SERIES_ANGLE) {
        poly(
            theta2,
            &[
                -1.0 / 12.0,
                1.0 / 180.0,
                -1.0 / 6720.0,
                1.0 / 453600.0,
                -1.0 / 47900160.0,
                1.0 / 7264857600.0,
            ],
        )
    } else {
        theta.sin() / (theta2 * theta) - c::<T>(2.0) * (T::one() - theta.cos()) / (theta2 * theta2)
    }
}

/// `C'(θ)/θ`, for the time derivative of `J_r`.
fn coeff_dc<T: RealField + Copy>(theta: T, theta2: T) -> T {
    if theta < c(SERIES_ANGLE) {
        poly(
            theta2,
            &[
                -1.0 / 60.0,
                1.0 / 1260.0,
                -1.0 / 60480.0,
                1.0 / 4989600.0,
                -1.0 / 622702080.0,
                1.0 / 108972864000.0,
            ],
        )
    } else {
        (T::one() - theta.cos()) / (theta2 * theta2)
            - c::<T>(3.0) * (theta - theta.sin()) / (theta2 * theta2 * theta)
    }
}

/// Right Jacobian `J_r(u) = I − B û + C û²`.
///
/// ```
/// use vtol_so3::{Vector3, exp, right_jacobian};
///
/// // exp(u + δ) ≈ exp(u) exp(J_r(u) δ) to first order in δ.
/// let u = Vector3::new(0.3, -0.2, 0.5);
/// let d = Vector3::new(1e-6, 2e-6, -1e-6);
/// let lhs = exp(&(u + d));
/// let rhs = exp(&u) * exp(&(right_jacobian(&u) * d));
/// assert!((lhs.matrix() - rhs.matrix()).amax() < 1e-11); // O(‖δ‖²)
/// ```
#[must_use]
pub fn right_jacobian<T: RealField + Copy>(u: &Vector3<T>) -> Matrix3<T> {
    let theta2 = u.norm_squared();
    if is_large(theta2) && all_finite(u) {
        return large::right_jacobian(&LargeAngle::new(u));
    }
    let theta = theta2.sqrt();
    let w = hat(u);
    Matrix3::identity() - w * coeff_b(theta2) + w * w * coeff_c(theta, theta2)
}

/// Left Jacobian `J_l(u) = J_r(−u) = I + B û + C û²`.
///
/// ```
/// use vtol_so3::{Vector3, left_jacobian, right_jacobian};
///
/// let u = Vector3::new(0.3, -0.2, 0.5);
/// assert_eq!(left_jacobian(&u), right_jacobian(&-u));
/// ```
#[must_use]
pub fn left_jacobian<T: RealField + Copy>(u: &Vector3<T>) -> Matrix3<T> {
    right_jacobian(&-u)
}

/// Inverse right Jacobian `J_r⁻¹(u) = I + ½ û + D û²` (for ‖u‖ < 2π).
///
/// ```
/// use vtol_so3::{Matrix3, Vector3, right_jacobian, right_jacobian_inv};
///
/// let u = Vector3::new(0.3, -0.2, 0.5);
/// assert!((right_jacobian_inv(&u) * right_jacobian(&u) - Matrix3::identity()).amax() < 1e-15);
/// ```
#[must_use]
pub fn right_jacobian_inv<T: RealField + Copy>(u: &Vector3<T>) -> Matrix3<T> {
    let w = hat(u);
    let theta2 = u.norm_squared();
    if is_large(theta2) && all_finite(u) {
        let large = LargeAngle::new(u);
        let n = hat(&large.axis);
        return Matrix3::identity() + w * c::<T>(0.5) + n * n * large::d_theta2(&large);
    }
    Matrix3::identity() + w * c::<T>(0.5) + w * w * coeff_d(theta2)
}

/// `J_r⁻¹(u) v = v + ½ u × v + D u × (u × v)`: [`right_jacobian_inv`] applied to a vector
/// without forming the matrix (two cross products; no square root or trig for
/// `‖u‖ < 0.3`). This is `dexp⁻¹` in the body-frame convention `R = R₀ exp(u)`: along
/// such a curve the body rate `ω` gives `u̇ = J_r⁻¹(u) ω`, the Lie-group integrators'
/// coordinate ODE. Exact (the full series of `D`), not the truncated `dexp⁻¹` series.
///
/// ```
/// use vtol_so3::{Vector3, right_jacobian_inv, right_jacobian_inv_mul};
///
/// let (u, w) = (Vector3::new(0.3, -0.2, 0.5), Vector3::new(1.0, 2.0, 3.0));
/// assert!((right_jacobian_inv_mul(&u, &w) - right_jacobian_inv(&u) * w).norm() < 1e-14);
/// ```
#[must_use]
#[inline]
pub fn right_jacobian_inv_mul<T: RealField + Copy>(u: &Vector3<T>, v: &Vector3<T>) -> Vector3<T> {
    let theta2 = u.norm_squared();
    if is_large(theta2) {
        // By value, for the reason given in `exp`.
        return large::right_jacobian_inv_mul([u.x, u.y, u.z], [v.x, v.y, v.z], theta2);
    }
    let uv = u.cross(v);
    v + uv * c::<T>(0.5) + u.cross(&uv) * coeff_d(theta2)
}

/// [`right_jacobian_inv_mul`] for `u` known not to be huge, such as a Lie-group
/// integrator's stage increment (`‖u‖ < π`, checked by the caller): bit for bit
/// [`right_jacobian_inv_mul`] whenever `‖u‖ < 1e8` or `u` is not finite, without its test
/// for larger `u` (one comparison and branch per call on the integrators' hot path).
/// Beyond, the result loses accuracy and is `NaN` once `‖u‖²` overflows.
///
/// ```
/// use vtol_so3::{Vector3, right_jacobian_inv_mul, right_jacobian_inv_mul_small};
///
/// let (u, w) = (Vector3::new(0.03, -0.02, 0.05), Vector3::new(1.0, 2.0, 3.0));
/// assert_eq!(right_jacobian_inv_mul_small(&u, &w), right_jacobian_inv_mul(&u, &w));
/// let u = Vector3::new(1.5, -0.7, 0.9);
/// assert_eq!(right_jacobian_inv_mul_small(&u, &w), right_jacobian_inv_mul(&u, &w));
/// ```
#[must_use]
#[inline(always)]
pub fn right_jacobian_inv_mul_small<T: RealField + Copy>(
    u: &Vector3<T>,
    v: &Vector3<T>,
) -> Vector3<T> {
    let uv = u.cross(v);
    v + uv * c::<T>(0.5) + u.cross(&uv) * coeff_d(u.norm_squared())
}

/// Inverse left Jacobian `J_l⁻¹(u) = J_r⁻¹(−u)`.
///
/// ```
/// use vtol_so3::{Matrix3, Vector3, left_jacobian, left_jacobian_inv};
///
/// let u = Vector3::new(0.3, -0.2, 0.5);
/// assert!((left_jacobian_inv(&u) * left_jacobian(&u) - Matrix3::identity()).amax() < 1e-15);
/// ```
#[must_use]
pub fn left_jacobian_inv<T: RealField + Copy>(u: &Vector3<T>) -> Matrix3<T> {
    right_jacobian_inv(&-u)
}

/// `d/dt J_r(u(t))` given `u` and `u̇`:
/// `−(B'/θ)(u·u̇) û − B û̇ + (C'/θ)(u·u̇) û² + C (û̇ û + û û̇)`.
///
/// Used for second derivatives along exp-coordinates (e.g. the angular acceleration of
/// the exact virtual-leader attitude). `d/dt J_r⁻¹ = −J_r⁻¹ (d/dt J_r) J_r⁻¹`.
///
/// ```
/// use vtol_so3::{Vector3, right_jacobian, right_jacobian_derivative};
///
/// // Against a central difference of J_r along u(t) = u + t u̇ (error O(h²) ≈ 1e-10).
/// let (u, u_dot) = (Vector3::new(0.3, -0.2, 0.5), Vector3::new(0.1, 0.4, -0.2));
/// let h = 1e-5;
/// let fd = (right_jacobian(&(u + u_dot * h)) - right_jacobian(&(u - u_dot * h))) / (2.0 * h);
/// assert!((right_jacobian_derivative(&u, &u_dot) - fd).amax() < 1e-9);
/// ```
#[must_use]
pub fn right_jacobian_derivative<T: RealField + Copy>(
    u: &Vector3<T>,
    u_dot: &Vector3<T>,
) -> Matrix3<T> {
    let theta2 = u.norm_squared();
    if is_large(theta2) && all_finite(u) {
        return large::right_jacobian_derivative(&LargeAngle::new(u), u_dot);
    }
    let theta = theta2.sqrt();
    let w = hat(u);
    let wd = hat(u_dot);
    let rate = u.dot(u_dot);
    -w * (coeff_db(theta, theta2) * rate) - wd * coeff_b(theta2)
        + w * w * (coeff_dc(theta, theta2) * rate)
        + (wd * w + w * wd) * coeff_c(theta, theta2)
}

/// The Jacobians for `θ > 1e8` rad (see [`LargeAngle`]), with every coefficient multiplied
/// by the power of `θ` that turns `û` into `n̂ = û/θ`, so that no `θᵏ` is formed:
/// `J_r = I − (Bθ) n̂ + (Cθ²) n̂²` with `Bθ = (1 − cos θ)/θ`, `Cθ² = 1 − sin θ/θ`;
/// `J_r⁻¹ = I + ½ û + (Dθ²) n̂²` with `Dθ² = 1 − (θ/2) cot(θ/2)`.
mod large {
    use nalgebra::{Matrix3, RealField, Vector3};

    use crate::exp_log::LargeAngle;
    use crate::hat::hat;
    use crate::scalar::{all_finite, c};

    /// `J_r = I − (Bθ) n̂ + (Cθ²) n̂²`.
    pub(super) fn right_jacobian<T: RealField + Copy>(large: &LargeAngle<T>) -> Matrix3<T> {
        let (sin, cos) = large.sin_cos;
        let inv = large.inv_theta();
        let n = hat(&large.axis);
        let one = T::one();
        Matrix3::identity() - n * ((one - cos) * inv) + n * n * (one - sin * inv)
    }

    /// [`super::right_jacobian_inv_mul`] for `θ² ≥ LARGE_ANGLE_SQ`, out of line (cold), so
    /// that the ordinary branch stays small enough to be inlined into the integrators.
    #[cold]
    #[inline(never)]
    pub(super) fn right_jacobian_inv_mul<T: RealField + Copy>(
        [ux, uy, uz]: [T; 3],
        [vx, vy, vz]: [T; 3],
        theta2: T,
    ) -> Vector3<T> {
        let (u, v) = (&Vector3::new(ux, uy, uz), &Vector3::new(vx, vy, vz));
        let uv = u.cross(v);
        if !all_finite(u) {
            return v + uv * c::<T>(0.5) + u.cross(&uv) * super::coeff_d(theta2);
        }
        let large = LargeAngle::new(u);
        let n = large.axis;
        v + uv * c::<T>(0.5) + n.cross(&n.cross(v)) * d_theta2(&large)
    }

    /// `Dθ² = 1 − (θ/2) cos(θ/2)/sin(θ/2)`: of size up to `θ/2 · |cot(θ/2)|`, so it can
    /// exceed the `f64` range next to the poles `θ = 2πk` (then ±∞).
    pub(super) fn d_theta2<T: RealField + Copy>(large: &LargeAngle<T>) -> T {
        let (sh, ch) = large.half_sin_cos;
        T::one() - large.quarter * c::<T>(2.0) * (ch / sh)
    }

    /// `d/dt J_r` with `û = θ n̂`, `u·u̇ = θ (n·u̇)`:
    /// `−(B'θ)(n·u̇) n̂ − B û̇ + (C'θ²)(n·u̇) n̂² + (Cθ)(û̇ n̂ + n̂ û̇)`, where
    /// `B'θ = sin θ/θ − 2(1 − cos θ)/θ²`, `B = (1 − cos θ)/θ²`,
    /// `C'θ² = (1 − cos θ)/θ − 3/θ + 3 sin θ/θ²`, `Cθ = 1/θ − sin θ/θ²`.
    pub(super) fn right_jacobian_derivative<T: RealField + Copy>(
        large: &LargeAngle<T>,
        u_dot: &Vector3<T>,
    ) -> Matrix3<T> {
        let (sin, cos) = large.sin_cos;
        let inv = large.inv_theta();
        let one = T::one();
        let (two, three): (T, T) = (c(2.0), c(3.0));
        let one_minus_cos = one - cos;
        let n = hat(&large.axis);
        let wd = hat(u_dot);
        let rate = large.axis.dot(u_dot);
        let db = sin * inv - two * one_minus_cos * inv * inv;
        let b = one_minus_cos * inv * inv;
        let dc = one_minus_cos * inv - three * inv + three * sin * inv * inv;
        let cc = inv - sin * inv * inv;
        -n * (db * rate) - wd * b + n * n * (dc * rate) + (wd * n + n * wd) * cc
    }
}
