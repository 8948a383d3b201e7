//! The attitude jet `(R, ω, ω̇)` of the geodesic iteration (27) in `Exact` mode: its
//! transpose, composition and one geodesic step with exact first and second derivatives
//! (erratum 4).

use nalgebra::{RealField, Rotation3, Vector3};
use vtol_so3::{exp, log, right_jacobian, right_jacobian_derivative, right_jacobian_inv};

/// A rotation with its body rate and the rate's derivative: `Ṙ = R ŵ`.
#[derive(Debug, Clone, Copy)]
pub(super) struct AttitudeJet<T: RealField + Copy> {
    pub(super) r: Rotation3<T>,
    pub(super) w: Vector3<T>,
    pub(super) w_dot: Vector3<T>,
}

impl<T: RealField + Copy> AttitudeJet<T> {
    /// `Rᵀ`: `d/dt Rᵀ = −ŵ Rᵀ = Rᵀ (−R w)^∧`, so the body rate is `−R w` and its
    /// derivative `−R ẇ` (the `Ṙ w = R ŵ w` term vanishes).
    fn transpose(&self) -> Self {
        Self {
            r: self.r.transpose(),
            w: -(self.r * self.w),
            w_dot: -(self.r * self.w_dot),
        }
    }

    /// `A B`: body rate `Bᵀa + b`, derivative `Bᵀȧ − b̂ Bᵀa + ḃ` (product rule with
    /// `d/dt Bᵀ = −b̂ Bᵀ`).
    fn compose(&self, b: &Self) -> Self {
        let bt = b.r.transpose();
        let bta = bt * self.w;
        Self {
            r: self.r * b.r,
            w: bta + b.w,
            w_dot: bt * self.w_dot - b.w.cross(&bta) + b.w_dot,
        }
    }

    /// One geodesic step of (27), `A exp(λ log(AᵀB))`, with exact derivatives:
    /// `u = log Q`, `Q = AᵀB`: `u̇ = J_r⁻¹(u) ω_Q`, `ü = J_r⁻¹(u)(ω̇_Q − J̇_r u̇)`; then
    /// `S = exp(λu)` has body rate `J_r(λu) λu̇` and derivative
    /// `J̇_r(λu)[λu̇] λu̇ + J_r(λu) λü`.
    pub(super) fn geodesic_step(&self, b: &Self, lambda: T) -> Self {
        let q = self.transpose().compose(b);
        let u = log(&q.r);
        let j_inv = right_jacobian_inv(&u);
        let u_dot = j_inv * q.w;
        let u_ddot = j_inv * (q.w_dot - right_jacobian_derivative(&u, &u_dot) * u_dot);
        let (lu, lu_dot, lu_ddot) = (u * lambda, u_dot * lambda, u_ddot * lambda);
        let jr = right_jacobian(&lu);
        let s = Self {
            r: exp(&lu),
            w: jr * lu_dot,
            w_dot: right_jacobian_derivative(&lu, &lu_dot) * lu_dot + jr * lu_ddot,
        };
        self.compose(&s)
    }
}
