//! A lower bound on the thrust a follower inherits: the feed-forward `a_ff` of (33),
//! raised along the virtual leader's thrust axis `u = R_vt e₃` where its component
//! `s = a_ffᵀ u` falls below `upper/m`, so that `a_ffᵀ u ≥ lower/m` always.
//!
//! # Why
//! Theorem 1 assumes the reference thrust `f_d = m‖a_ff‖ > f_min > m(k1 + k2)`
//! (Assumption 1, bound (21)); then `‖F‖ ≥ ‖a_ff‖ − (k1 + k2) > 0` in (11) and `b3c`, `ω_c`,
//! `ω̇_c` are bounded. A follower's `a_ff = Σ γ_ij (f_j/m) R_j e₃` is its parents'
//! commanded thrust: in transients the parents' thrust dips and their thrust axes spread
//! (two parents with opposite axes cancel), so `‖a_ff‖` can reach 0 and `‖F‖` with it
//! (the body-rate blow-up of sample 251 of the V-B sweep at t = 0.028 s).
//!
//! # The correction
//! With `ψ` a C² lower saturation (`ψ(s) = s` for `s ≥ s₁ = upper/m`, `ψ(s) ≥ lower/m`),
//! `a'_ff = a_ff + ρ(s) u`, `ρ(s) = ψ(s) − s ≥ 0`, so `a'_ffᵀ u = ψ(s) ≥ lower/m` and
//! `‖a'_ff‖ ≥ lower/m`: with `lower > m(k1 + k2)`, `‖F‖ ≥ (lower − m(k1 + k2))/m > 0`.
//! `u`, `s` are smooth (no direction of `a_ff` is needed, so no `1/‖a_ff‖`; a continuous
//! map that bounds `‖a_ff‖` itself away from 0 and is the identity for large `a_ff` does
//! not exist), and the rates follow in closed form:
//! `u̇ = R_vt (ω_vt × e₃)`, `ü = R_vt (ω_vt × (ω_vt × e₃) + ω̇_vt × e₃)`,
//! `ṡ = ȧᵀu + aᵀu̇`, `s̈ = äᵀu + 2ȧᵀu̇ + aᵀü`, `ρ̇ = (ψ' − 1) ṡ`,
//! `ρ̈ = ψ'' ṡ² + (ψ' − 1) s̈`, `ȧ' = ȧ + ρ̇ u + ρ u̇`, `ä' = ä + ρ̈ u + 2ρ̇ u̇ + ρ ü`.
//! In `Exact` kinematics `ω_vt`, `ω̇_vt` are the true rates of (27) and these are exact;
//! in `Paper` mode they carry the same approximation (30) as the heading `b1d`.
//!
//! `ψ(s) = s₁ − w q((s₁ − s)/w)` with `w = 2(upper − lower)/m`,
//! `q(x) = x − x³ + x⁴/2` on `[0, 1]`, `q(x) = x` below and `1/2` above:
//! `q' = (1 − x)²(1 + 2x) ∈ [0, 1]`, `q'' = 6x(x − 1)`, continuous at both ends, so `ψ` is
//! C², non-decreasing, and `ψ ≥ s₁ − w/2 = lower/m`.
//!
//! # What it costs
//! The reference's `v̇_vt = g e₃ − a_ff` is unchanged, so the velocity error of (9) gains
//! the term `a'_ff − a_ff = ρ u`: a disturbance of norm `ρ ≤ (upper − m s)/m` while the
//! inherited thrust component `m s` is below `upper`, zero above. Where Assumption 1
//! holds with margin (`m s ≥ upper`) the law is (33) as printed, bit for bit.

use nalgebra::{RealField, Vector3};

use crate::virtual_leader::VirtualLeader;

/// The thrust floor: `a_ffᵀ R_vt e₃ ≥ lower/m`, the identity where `m a_ffᵀ R_vt e₃ ≥ upper`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ThrustFloor<T> {
    /// The guaranteed inherited thrust along `R_vt e₃`, N (`> m(k1 + k2)` for Theorem 1's
    /// `‖F‖ > 0`).
    pub lower: T,
    /// Above this inherited thrust component, N, nothing changes (`> lower`).
    pub upper: T,
}

impl<T: RealField + Copy> ThrustFloor<T> {
    /// True when `0 ≤ lower < upper`, both finite.
    pub fn is_valid(&self) -> bool {
        let finite = self.lower.is_finite() && self.upper.is_finite();
        finite && self.lower >= T::zero() && self.lower < self.upper
    }

    /// `ψ(s)`, `ψ'(s)`, `ψ''(s)` (module docs) for a vehicle of mass `mass`.
    pub fn saturation(&self, s: T, mass: T) -> (T, T, T) {
        let one = T::one();
        let two = one + one;
        let s1 = self.upper / mass;
        let w = two * (self.upper - self.lower) / mass;
        let x = (s1 - s) / w;
        if x <= T::zero() {
            (s, one, T::zero())
        } else if x >= one {
            (s1 - w / two, T::zero(), T::zero())
        } else {
            let x2 = x * x;
            let q = x - x2 * x + x2 * x2 / two;
            let dq = (one - x) * (one - x) * (one + two * x);
            let ddq = nalgebra::convert::<f64, T>(6.0) * x * (x - one);
            (s1 - w * q, dq, -ddq / w)
        }
    }

    /// `vl` with its feed-forward raised as in the module docs (`mass`: the fleet's `m`).
    /// Unchanged, bit for bit, where `m a_ffᵀ R_vt e₃ ≥ upper`.
    #[inline]
    pub fn apply(&self, vl: &VirtualLeader<T>, mass: T) -> VirtualLeader<T> {
        let r = vl.attitude.matrix();
        let u: Vector3<T> = r.column(2).into_owned();
        let (a, a_dot, a_ddot) = (vl.feedforward, vl.feedforward_dot, vl.feedforward_ddot);
        let s = a.dot(&u);
        if s * mass >= self.upper {
            return *vl;
        }
        let (w, wd) = (vl.angular_velocity, vl.angular_acceleration);
        // R (ω × e₃) = ω_y R e₁ − ω_x R e₂; ω × (ω × e₃) + ω̇ × e₃ =
        // (ω_x ω_z + ω̇_y, ω_y ω_z − ω̇_x, −(ω_x² + ω_y²)).
        let u_dot = r.column(0) * w.y - r.column(1) * w.x;
        let c = Vector3::new(w.x * w.z + wd.y, w.y * w.z - wd.x, -(w.x * w.x + w.y * w.y));
        let u_ddot = r * c;
        let two = T::one() + T::one();
        let s_dot = a_dot.dot(&u) + a.dot(&u_dot);
        let s_ddot = a_ddot.dot(&u) + two * a_dot.dot(&u_dot) + a.dot(&u_ddot);
        let (psi, dpsi, ddpsi) = self.saturation(s, mass);
        let rho = psi - s;
        let rho_dot = (dpsi - T::one()) * s_dot;
        let rho_ddot = ddpsi * s_dot * s_dot + (dpsi - T::one()) * s_ddot;
        VirtualLeader {
            feedforward: a + u * rho,
            feedforward_dot: a_dot + u * rho_dot + u_dot * rho,
            feedforward_ddot: a_ddot + u * rho_ddot + u_dot * (two * rho_dot) + u_ddot * rho,
            ..*vl
        }
    }
}
