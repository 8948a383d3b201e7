//! Euler angles Z-Y-X, `R = exp(ψ ê₃) exp(θ ê₂) exp(φ ê₁)` (eq. (8), Section V).

use nalgebra::{Matrix3, RealField, Rotation3, Vector3};

use crate::scalar::c;

/// `R(φ, θ, ψ) = Rz(ψ) Ry(θ) Rx(φ)`, eq. (8). Angles in radians.
pub fn from_euler<T: RealField + Copy>(phi: T, theta: T, psi: T) -> Rotation3<T> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = psi.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(
        cp * ct,
        -sp * cf + sf * st * cp,
        sp * sf + st * cp * cf,
        sp * ct,
        cp * cf + sf * st * sp,
        -cp * sf + st * sp * cf,
        -st,
        sf * ct,
        cf * ct,
    ))
}

/// Below this value of `cos θ` the attitude is treated as gimbal-locked.
fn gimbal_tolerance<T: RealField + Copy>() -> T {
    c(1e-9)
}

/// True when `|cos θ|` is so small that roll and yaw are not separable (θ = ±π/2).
pub fn is_gimbal_lock<T: RealField + Copy>(r: &Rotation3<T>) -> bool {
    let m = r.matrix();
    (m[(0, 0)] * m[(0, 0)] + m[(1, 0)] * m[(1, 0)]).sqrt() < gimbal_tolerance()
}

/// `[φ, θ, ψ]` (rad) with `φ, ψ ∈ (−π, π]`, `θ ∈ [−π/2, π/2]`, the inverse of [`from_euler`].
///
/// At gimbal lock (θ = ±π/2, see [`is_gimbal_lock`]) only `ψ ∓ φ` is defined: this
/// returns `φ = 0` and puts the whole rotation about the vertical into `ψ`.
pub fn to_euler<T: RealField + Copy>(r: &Rotation3<T>) -> Vector3<T> {
    let m = r.matrix();
    let cos_theta = (m[(0, 0)] * m[(0, 0)] + m[(1, 0)] * m[(1, 0)]).sqrt();
    let theta = (-m[(2, 0)]).atan2(cos_theta);
    if cos_theta < gimbal_tolerance() {
        // R₁₂ = ∓sin(ψ ∓ φ), R₂₂ = cos(ψ ∓ φ): with φ = 0, ψ = atan2(−R₁₂, R₂₂).
        Vector3::new(T::zero(), theta, (-m[(0, 1)]).atan2(m[(1, 1)]))
    } else {
        Vector3::new(
            m[(2, 1)].atan2(m[(2, 2)]),
            theta,
            m[(1, 0)].atan2(m[(0, 0)]),
        )
    }
}
