//! The position/velocity feedback of the Lee 2010 thrust vector `X`: linear as in Lee's
//! eq. (15), or saturated with the paper's `σ` of (11) (see the
//! [module documentation](super), "Saturated feedback").

use nalgebra::{RealField, Vector3};

use crate::jet::{Jet3, Saturation};

/// How `e_x`, `e_v` enter the commanded thrust vector `X = −A`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum LeeFeedback {
    /// Lee 2010 as printed: `X = kx e_x + kv e_v + m a_ff`.
    #[default]
    Linear,
    /// `X = kx σ(e_x) + kv σ(e_v) + m a_ff`, `σ(x) = x/√(1 + xᵀx)` as in (11): the same
    /// linearisation (`σ(x) = x + O(‖x‖³)`), and `‖X‖ < kx + kv + m‖a_ff‖` everywhere.
    Saturated,
}

/// The jet `(X, Ẋ, Ẍ)` of the thrust vector with `f = X·b3` and `ḟ`, along the true
/// dynamics (`ė_v = a_ff − (f/m) b3`, `ë_v = ȧ_ff − (ḟ/m) b3 − (f/m) ḃ3`).
pub(crate) struct ThrustVector<T: RealField + Copy> {
    pub(crate) x: Jet3<T>,
    pub(crate) thrust: T,
    pub(crate) thrust_dot: T,
}

/// The kinematic inputs of [`ThrustVector`]: errors, feed-forward jet, `b3`, `ḃ3`, `1/m`.
pub(crate) struct Errors<'a, T: RealField + Copy> {
    pub(crate) e_x: Vector3<T>,
    pub(crate) e_v: Vector3<T>,
    pub(crate) a_ff: &'a Jet3<T>,
    pub(crate) b3: Vector3<T>,
    pub(crate) b3_dot: Vector3<T>,
    pub(crate) mass: T,
    pub(crate) inv_mass: T,
}

impl<T: RealField + Copy> ThrustVector<T> {
    /// Lee's eq. (15): `X = kx e_x + kv e_v + m a_ff`.
    #[inline(always)]
    pub(crate) fn linear(kx: T, kv: T, e: &Errors<'_, T>) -> Self {
        let (m, inv_m, a_ff, b3, b3_dot) = (e.mass, e.inv_mass, e.a_ff, e.b3, e.b3_dot);
        let x = e.e_x * kx + e.e_v * kv + a_ff.value * m;
        let thrust = x.dot(&b3);
        let e_v_dot = a_ff.value - b3 * (thrust * inv_m);
        let x_dot = e.e_v * kx + e_v_dot * kv + a_ff.dot * m;
        let thrust_dot = x_dot.dot(&b3) + x.dot(&b3_dot);
        let e_v_ddot = a_ff.dot - b3 * (thrust_dot * inv_m) - b3_dot * (thrust * inv_m);
        let x_ddot = e_v_dot * kx + e_v_ddot * kv + a_ff.ddot * m;
        Self {
            x: Jet3::new(x, x_dot, x_ddot),
            thrust,
            thrust_dot,
        }
    }

    /// `X = kx σ(e_x) + kv σ(e_v) + m a_ff` with `σ̇`, `σ̈` in closed form ([`Saturation`],
    /// the factors of (11)): `σ(x) = u x`, `σ̇ = u̇ x + u ẋ`, `σ̈ = ü x + 2u̇ ẋ + u ẍ`.
    #[inline(always)]
    pub(crate) fn saturated(kx: T, kv: T, e: &Errors<'_, T>) -> Self {
        let (m, inv_m, a_ff, b3, b3_dot) = (e.mass, e.inv_mass, e.a_ff, e.b3, e.b3_dot);
        let (e_x, e_v) = (e.e_x, e.e_v);
        let sat_x = Saturation::new(&e_x);
        let sat_v = Saturation::new(&e_v);
        let x = e_x * (kx * sat_x.u) + e_v * (kv * sat_v.u) + a_ff.value * m;
        let thrust = x.dot(&b3);
        let e_v_dot = a_ff.value - b3 * (thrust * inv_m);
        let sat_x = sat_x.with_rate(&e_x, &e_v);
        let sat_v = sat_v.with_rate(&e_v, &e_v_dot);
        let sx_dot = e_x * sat_x.u_dot + e_v * sat_x.u;
        let sv_dot = e_v * sat_v.u_dot + e_v_dot * sat_v.u;
        let x_dot = sx_dot * kx + sv_dot * kv + a_ff.dot * m;
        let thrust_dot = x_dot.dot(&b3) + x.dot(&b3_dot);
        let e_v_ddot = a_ff.dot - b3 * (thrust_dot * inv_m) - b3_dot * (thrust * inv_m);
        let sx = sat_x.jet(&e_x, &e_v, &e_v_dot);
        let sv = sat_v.jet(&e_v, &e_v_dot, &e_v_ddot);
        let x_ddot = sx.ddot * kx + sv.ddot * kv + a_ff.ddot * m;
        Self {
            x: Jet3::new(x, x_dot, x_ddot),
            thrust,
            thrust_dot,
        }
    }
}
