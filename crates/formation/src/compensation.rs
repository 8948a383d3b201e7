//! Disturbances on the followers and how they compensate them: the plant's linear rotor
//! drag (`vtol_dynamics::LinearDrag`, on the followers, with the wind of
//! [`crate::faults`]), and each follower's drag feed-forward and saturated integral
//! action (`vtol_control::disturbance`), applied to the reference its virtual leader
//! gives before the law runs — so the law itself, and a formation without compensation,
//! are unchanged bit for bit.
//!
//! # The integral state, per control period
//! Each follower holds `z` (m/s²) of `d̂ = D σ(z/D)`, `ż = γ σ(e_p)`
//! (`IntegralAction`). `z` is held constant over a control period — every stage of one
//! integrator step in continuous mode, one sample period in zero-order hold — and
//! advanced once per period by explicit Euler: at the first evaluation of period `k`
//! (time `t_k`), `z ← z + (t_k − t_{k−1}) γ σ(e_p(t_{k−1}))`, with `e_p` the measured
//! position error against the virtual leader's (uncompensated) reference at that period's
//! first evaluation. The estimate's rates `ḋ̂`, `d̈̂` used for `ω_c`, `ω̇_c` are the exact
//! ones of the continuous `ż` (see `IntegralAction::estimate`); the per-period update
//! lags them by one period, a difference of order `γ · period`. Since `‖d̂‖ < D` always,
//! the thrust bound (21) holds with `D` added (Theorem 1's check in
//! `IntegralAction::new`). Depth-first stepping does not apply with an integral action.

use nalgebra::{RealField, Vector3};
use vtol_control::TrackingReference;
use vtol_control::disturbance::{IntegralAction, drag_feedforward, with_external_force};
use vtol_dynamics::{LinearDrag, VehicleParams, VehicleState};

use crate::agent::Agent;
use crate::agents::Agents;
use crate::faults::WindField;

/// How every follower compensates external forces (default: not at all).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Compensation<T: RealField + Copy> {
    /// The follower's model of its rotor drag `(d_x, d_y, d_z)`, N·s/m (body axes), fed
    /// forward along the reference (`drag_feedforward`, still air).
    pub drag: Option<Vector3<T>>,
    /// A saturated integral action (its bound `D` already checked against Theorem 1).
    pub integral: Option<IntegralAction<T>>,
}

impl<T: RealField + Copy> Default for Compensation<T> {
    fn default() -> Self {
        Self {
            drag: None,
            integral: None,
        }
    }
}

impl<T: RealField + Copy> Compensation<T> {
    /// True when nothing is compensated.
    pub fn is_none(&self) -> bool {
        self.drag.is_none() && self.integral.is_none()
    }
}

/// One follower's integral state (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct IntegralState<T: RealField + Copy> {
    /// `z`, m/s².
    pub(crate) z: Vector3<T>,
    /// `ż` at the last period's first evaluation.
    pub(crate) rate: Vector3<T>,
    /// The time of that evaluation (`None` before the first).
    pub(crate) since: Option<T>,
}

impl<T: RealField + Copy> Default for IntegralState<T> {
    fn default() -> Self {
        Self {
            z: Vector3::zeros(),
            rate: Vector3::zeros(),
            since: None,
        }
    }
}

/// `reference` with the drag feed-forward and the integral estimate of `comp` for the
/// vehicle `measured` with integral state `z`.
#[inline]
pub(crate) fn compensated<T: RealField + Copy>(
    comp: &Compensation<T>,
    params: &VehicleParams<T>,
    z: &Vector3<T>,
    measured: &VehicleState<T>,
    reference: TrackingReference<T>,
) -> TrackingReference<T> {
    let mut r = reference;
    if let Some(d) = &comp.drag
        && let Some(f) = drag_feedforward(&r, params.gravity(), d, &Vector3::zeros())
    {
        r = with_external_force(&r, params.mass(), &f);
    }
    if let Some(ia) = &comp.integral {
        r = ia.compensate(z, measured, &r);
    }
    r
}

impl<T: RealField + Copy> Agent<T> {
    /// The reference the law flies: `reference` compensated (unchanged without
    /// compensation). A recording evaluation keeps `ż` for the next period's update.
    #[inline(always)]
    pub(crate) fn compensate(
        &mut self,
        comp: &Compensation<T>,
        params: &VehicleParams<T>,
        measured: &VehicleState<T>,
        reference: TrackingReference<T>,
        record: bool,
    ) -> TrackingReference<T> {
        if comp.is_none() {
            return reference;
        }
        let st = &mut self.cold.integral;
        if record && let Some(ia) = &comp.integral {
            st.rate = ia.rate(measured, &reference);
        }
        compensated(comp, params, &st.z, measured, reference)
    }
}

impl<T: RealField + Copy, L> Agents<T, L> {
    /// The per-period Euler update of every follower's integral state at the first
    /// evaluation of the period starting at `t` (a repeated `t` changes nothing).
    pub(crate) fn advance_integrals(&mut self, t: T) {
        if self.shared.compensation.integral.is_none() {
            return;
        }
        for ag in self.agents.iter_mut().skip(1) {
            let st = &mut ag.cold.integral;
            if let Some(t0) = st.since
                && t > t0
            {
                st.z += st.rate * (t - t0);
            }
            st.since = Some(t);
        }
    }
}

/// The external force on vehicle `i` at `t` in state `x`: the wind of [`crate::faults`]
/// (if any) plus, on the followers (`i ≥ 1`), the rotor drag `−R D Rᵀ v` (if any).
#[inline]
pub(crate) fn plant_force<T: RealField + Copy>(
    wind: Option<&WindField<T>>,
    drag: Option<&LinearDrag<T>>,
    t: T,
    i: usize,
    x: &VehicleState<T>,
) -> Vector3<T> {
    let w = wind.map_or_else(Vector3::zeros, |w| w.force(t, i));
    match drag {
        Some(d) if i > 0 => w + d.force(x),
        _ => w,
    }
}
