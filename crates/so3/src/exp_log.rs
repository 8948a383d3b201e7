//! The exponential map of SO(3) (Rodrigues, eq. (10)) and its principal logarithm.

use nalgebra::{Matrix3, RealField, Rotation3, Vector3};

use crate::hat::{hat, vee_antisymmetric};
use crate::scalar::c;

/// Below this angle (rad) the small-angle Taylor branches are used. Chosen so that the
/// first omitted Taylor term is below `f64` round-off.
pub(crate) fn small_angle<T: RealField + Copy>() -> T {
    c(1e-4)
}

/// `exp(ω̂)` by Rodrigues' formula `I + (sin θ/θ) ω̂ + ((1 − cos θ)/θ²) ω̂²`, θ = ‖ω‖.
///
/// The second coefficient is evaluated as `½ (sin(θ/2)/(θ/2))²`, which has no
/// cancellation; below [`small_angle`] both use their Taylor series.
pub fn exp<T: RealField + Copy>(omega: &Vector3<T>) -> Rotation3<T> {
    let theta2 = omega.norm_squared();
    let theta = theta2.sqrt();
    let (a, b) = if theta < small_angle() {
        (
            T::one() - theta2 / c(6.0) + theta2 * theta2 / c(120.0),
            c::<T>(0.5) - theta2 / c(24.0) + theta2 * theta2 / c(720.0),
        )
    } else {
        let half = theta / c(2.0);
        let s = half.sin() / half;
        (theta.sin() / theta, c::<T>(0.5) * s * s)
    };
    let w = hat(omega);
    Rotation3::from_matrix_unchecked(Matrix3::identity() + w * a + w * w * b)
}

/// The rotation angle `θ ∈ [0, π]` of `r`, from `atan2(‖(R − Rᵀ)^∨‖/2, (tr R − 1)/2)`,
/// accurate over the whole range (unlike `acos` near 0 and π).
pub fn angle<T: RealField + Copy>(r: &Rotation3<T>) -> T {
    let m = r.matrix();
    let s = skew_vector(m);
    let cos = (m.trace() - T::one()) / c(2.0);
    s.norm().atan2(cos)
}

/// `(R − Rᵀ)^∨ / 2 = sin θ · n` for `R = exp(θ n̂)`.
#[inline]
fn skew_vector<T: RealField + Copy>(m: &Matrix3<T>) -> Vector3<T> {
    vee_antisymmetric(m) / c::<T>(2.0)
}

/// The principal logarithm: `ω` with `exp(ω) = R` and `‖ω‖ ∈ [0, π]`.
///
/// Three branches: a Taylor series of `θ/sin θ` near the identity; `θ/sin θ · s` with
/// `s = (R − Rᵀ)^∨/2` for moderate angles; and, for angles above 2π/3, the axis from the
/// symmetric part `(R + Rᵀ)/2 − cos θ I = (1 − cos θ) n nᵀ`, which stays accurate up to π
/// where `s → 0`. At exactly π the sign of the axis is arbitrary (both are valid).
pub fn log<T: RealField + Copy>(r: &Rotation3<T>) -> Vector3<T> {
    let m = r.matrix();
    let s = skew_vector(m);
    let sin = s.norm();
    let cos = (m.trace() - T::one()) / c(2.0);
    let theta = sin.atan2(cos);
    if cos > c(-0.5) {
        // θ < 2π/3: ω = (θ / sin θ) s.
        let factor = if theta < small_angle() {
            // θ = asin(sin) here (cos > 0): asin(x)/x = 1 + x²/6 + 3x⁴/40 + …
            let s2 = sin * sin;
            T::one() + s2 / c(6.0) + s2 * s2 * c(3.0 / 40.0)
        } else {
            theta / sin
        };
        s * factor
    } else {
        // θ ≥ 2π/3: the axis from the symmetric part; pick the best-conditioned column.
        let sym: Matrix3<T> = (m + m.transpose()) / c::<T>(2.0) - Matrix3::identity() * cos;
        let mut k = 0;
        for i in 1..3 {
            if sym[(i, i)] > sym[(k, k)] {
                k = i;
            }
        }
        let col: Vector3<T> = sym.column(k).into_owned();
        let mut n = col / col.norm();
        if n.dot(&s) < T::zero() {
            n = -n;
        }
        n * theta
    }
}
