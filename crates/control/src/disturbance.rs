//! External forces on the vehicle: a known (measured or estimated) force fed forward, and
//! a saturated integral action that estimates a slowly varying one.
//!
//! # Frame and sign
//! `F_ext` is the force on the vehicle (N, inertial frame, z down) in
//! `m v̇ = m g e3 − f R e3 + F_ext` (as `vtol_dynamics::rhs_with_force`). With `d = F_ext/m`
//! the velocity error obeys `ė_v = a_ff + d − (f/m) R e3`, so replacing `a_ff` by
//! `a_ff + d` (and `ȧ_ff`, `ä_ff` by `ȧ_ff + ḋ`, `ä_ff + d̈`) in (11) gives `F` the
//! compensation and makes the law's own `ė_v = a_ff − ‖F‖ b3`, `ë_v` (from which `ω_c`,
//! `ω̇_c` are computed) those of the true dynamics again: [`with_external_force`] does
//! exactly this, so the law itself is unchanged (and `evaluate_law` no slower). Unknown
//! rates may be passed as zero; then `ω_c`, `ω̇_c` miss the terms of `ḋ`, `d̈` only.
//! Theorem 1's condition becomes `f_min − m(k1 + k2) > 0` for the thrust `m‖a_ff + d‖`.
//!
//! # Saturated integral action
//! [`IntegralAction`] estimates `d` as `d̂ = D σ(z/D)` (`σ` of (11), so `‖d̂‖ < D`) with
//! the caller's state `z` driven by `ż = γ σ(e_p)`. Linearised about the reference with a
//! constant `d`, `e_p⃛ + k2 ë_p + k1 ė_p + γ e_p = 0`: stable (Routh) iff `γ < k1 k2`, and
//! then `e_p → 0` with `d̂ → d` (a constant wind leaves no steady error) as long as
//! `‖d‖ < D`. Since `‖d̂‖ < D`, the thrust of the compensated reference stays above
//! `f_min − m D`, so Theorem 1's check becomes `f_min − m(k1 + k2 + D) > 0` and the bound
//! (21) `m(‖a_ff‖ − k1 − k2 − D) ≤ f ≤ m(‖a_ff‖ + k1 + k2 + D)`; [`IntegralAction::new`]
//! refuses gains that break either. `ḋ̂`, `d̈̂` are exact (from `e_p`, `e_v`: no algebraic
//! loop), so `ω_c`, `ω̇_c` stay consistent. No allocation; the caller integrates `z`.

use nalgebra::{RealField, Vector3};
use vtol_dynamics::VehicleState;
use vtol_so3::to_f64;

use crate::controller::Controller;
use crate::error::ControlError;
use crate::jet::Jet3;
use crate::reference::TrackingReference;

/// `reference` with the external force `force` (N, inertial frame, on the vehicle; value
/// and first two time derivatives) on a vehicle of mass `mass` (kg) fed forward:
/// `a_ff + F_ext/m` and its rates (see the [module docs](self)).
///
/// # Example
/// ```
/// use vtol_control::{Jet3, TrackingReference, disturbance::with_external_force};
/// use vtol_dynamics::VehicleParams;
/// use vtol_so3::{Rotation3, Vector3};
///
/// let params = VehicleParams::<f64>::paper();
/// let r = TrackingReference::set_point(&params, Vector3::zeros(), Rotation3::identity())?;
/// // A 4.34 N push to the north on 4.34 kg: a_ff gains 1 m/s² along x.
/// let push = Jet3::new(Vector3::new(4.34, 0.0, 0.0), Vector3::zeros(), Vector3::zeros());
/// let c = with_external_force(&r, params.mass(), &push);
/// assert_eq!(c.feedforward, Vector3::new(1.0, 0.0, 10.0));
/// assert_eq!((c.position, c.heading), (r.position, r.heading));
/// # Ok::<(), vtol_control::ControlError>(())
/// ```
pub fn with_external_force<T: RealField + Copy>(
    reference: &TrackingReference<T>,
    mass: T,
    force: &Jet3<T>,
) -> TrackingReference<T> {
    with_acceleration(reference, &(*force * (T::one() / mass)))
}

/// `reference` with the disturbance acceleration `d = F_ext/m` (m/s², with rates) added
/// to the feed-forward.
///
/// # Example
/// ```
/// use vtol_control::{Jet3, TrackingReference, disturbance::with_acceleration};
/// use vtol_dynamics::VehicleParams;
/// use vtol_so3::{Rotation3, Vector3};
///
/// let params = VehicleParams::<f64>::paper();
/// let r = TrackingReference::set_point(&params, Vector3::zeros(), Rotation3::identity())?;
/// let d = Jet3::new(Vector3::new(0.0, -0.5, 0.0), Vector3::new(0.0, 0.1, 0.0), Vector3::zeros());
/// let c = with_acceleration(&r, &d);
/// assert_eq!((c.feedforward.y, c.feedforward_dot.y), (-0.5, 0.1));
/// # Ok::<(), vtol_control::ControlError>(())
/// ```
pub fn with_acceleration<T: RealField + Copy>(
    reference: &TrackingReference<T>,
    d: &Jet3<T>,
) -> TrackingReference<T> {
    TrackingReference {
        feedforward: reference.feedforward + d.value,
        feedforward_dot: reference.feedforward_dot + d.dot,
        feedforward_ddot: reference.feedforward_ddot + d.ddot,
        ..*reference
    }
}

/// A saturated integral action `d̂ = D σ(z/D)`, `ż = γ σ(e_p)` (see the
/// [module docs](self)); the state `z` (m/s²) is held and integrated by the caller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegralAction<T: RealField + Copy> {
    gain: T,
    bound: T,
}

impl<T: RealField + Copy> IntegralAction<T> {
    /// An integral action with gain `γ` (1/s³ · m, > 0, below `k1 k2`) and bound `D`
    /// (m/s², > 0) for `controller`. Refuses `D` breaking Theorem 1's check
    /// `f_min − m(k1 + k2 + D) > 0` ([`ControlError::ThrustCondition`]) and
    /// `γ ≥ k1 k2` ([`ControlError::IntegralGainTooLarge`]).
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] for a `γ` or `D` that is not finite and `> 0`, and the two
    /// above.
    ///
    /// # Example
    /// ```
    /// use vtol_control::{Controller, Gains, TrackingReference, disturbance::IntegralAction};
    /// use vtol_dynamics::{VehicleParams, VehicleState};
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = VehicleParams::<f64>::paper();
    /// let law = Controller::new(params, Gains::paper(), 43.0)?;
    /// // γ < k1 k2 = 15 and f_min − m(k1 + k2 + D) = 43 − 4.34 × 9 > 0.
    /// let ia = IntegralAction::new(&law, 2.0, 1.0)?;
    /// assert_eq!(ia.bound(), 1.0);
    /// assert!(IntegralAction::new(&law, 20.0, 1.0).is_err()); // γ ≥ k1 k2
    /// let reference = TrackingReference::set_point(&params, Vector3::zeros(), Rotation3::identity())?;
    /// let state = VehicleState::at_rest(Vector3::new(1.0, 0.0, 0.0), Rotation3::identity());
    /// // ż = γ σ(e_p) points along e_p; a large z saturates d̂ below D.
    /// assert!(ia.rate(&state, &reference).x > 0.0);
    /// let d = ia.estimate(&Vector3::new(100.0, 0.0, 0.0), &state, &reference);
    /// assert!(d.value.x < 1.0 && d.value.x > 0.99);
    /// let c = ia.compensate(&Vector3::new(100.0, 0.0, 0.0), &state, &reference);
    /// assert_eq!(c.feedforward, reference.feedforward + d.value);
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn new(controller: &Controller<T>, gain: T, bound: T) -> Result<Self, ControlError> {
        for (name, value) in [("integral_gain", gain), ("integral_bound", bound)] {
            if !(value.is_finite() && value > T::zero()) {
                return Err(ControlError::InvalidGain {
                    name,
                    value: to_f64(value),
                });
            }
        }
        let g = controller.gains();
        let limit = g.k1 * g.k2;
        if gain >= limit {
            return Err(ControlError::IntegralGainTooLarge {
                gain: to_f64(gain),
                limit: to_f64(limit),
            });
        }
        let needed = controller.params().mass() * (g.k1 + g.k2 + bound);
        if controller.f_min() - needed <= T::zero() {
            return Err(ControlError::ThrustCondition {
                f_min: to_f64(controller.f_min()),
                bound: to_f64(needed),
            });
        }
        Ok(Self { gain, bound })
    }

    /// `D`, m/s².
    pub fn bound(&self) -> T {
        self.bound
    }

    /// `ż = γ σ(e_p)` for the vehicle `state` tracking `reference`.
    pub fn rate(&self, state: &VehicleState<T>, reference: &TrackingReference<T>) -> Vector3<T> {
        let e_p = state.position - reference.position;
        e_p * (self.gain / (T::one() + e_p.norm_squared()).sqrt())
    }

    /// The estimate `d̂ = D σ(z/D)` with its exact rates along `ż = γ σ(e_p)`,
    /// `z̈ = γ σ̇(e_p)` (`ė_p = e_v`).
    pub fn estimate(
        &self,
        z: &Vector3<T>,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Jet3<T> {
        let e_p = state.position - reference.position;
        let e_v = state.velocity - reference.velocity;
        let sigma = Jet3::new(e_p, e_v, Vector3::zeros()).saturate();
        let inv_d = T::one() / self.bound;
        let z_jet = Jet3::new(*z, sigma.value * self.gain, sigma.dot * self.gain);
        (z_jet * inv_d).saturate() * self.bound
    }

    /// `reference` with `d̂` fed forward ([`with_acceleration`]).
    pub fn compensate(
        &self,
        z: &Vector3<T>,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> TrackingReference<T> {
        with_acceleration(reference, &self.estimate(z, state, reference))
    }
}

/// The force of a linear rotor drag `F = −R D Rᵀ (v − w)` (N; `D = diag(drag)` in N·s/m,
/// `w` a constant wind velocity, m/s) evaluated along the reference, with exact rates, to
/// feed forward with [`with_external_force`]: `R_d = [b1d, b3d × b1d, b3d]` with
/// `b3d = a_ff/‖a_ff‖`, `F = −Σ_i d_i b_i (b_iᵀ u)`, `u = v_d − w` with
/// `u̇ = v̇_d = g e3 − a_ff`, `ü = −ȧ_ff`. `None` when `a_ff` vanishes. Near the
/// reference this is the drag the vehicle feels; the remaining mismatch (from `R ≠ R_d`,
/// `v ≠ v_d`) is left to the feedback and the integral action.
///
/// # Example
/// ```
/// use vtol_control::{TrackingReference, disturbance::drag_feedforward};
/// use vtol_dynamics::VehicleParams;
/// use vtol_so3::{Rotation3, Vector3};
///
/// let params = VehicleParams::<f64>::paper();
/// let r = TrackingReference::set_point(&params, Vector3::zeros(), Rotation3::identity())?;
/// // Hovering in a 2 m/s north wind with drag 0.3 N·s/m on each axis: 0.6 N to the north.
/// let f = drag_feedforward(&r, 10.0, &Vector3::repeat(0.3), &Vector3::new(2.0, 0.0, 0.0)).unwrap();
/// assert!((f.value - Vector3::new(0.6, 0.0, 0.0)).norm() < 1e-12);
/// # Ok::<(), vtol_control::ControlError>(())
/// ```
pub fn drag_feedforward<T: RealField + Copy>(
    reference: &TrackingReference<T>,
    gravity: T,
    drag: &Vector3<T>,
    wind: &Vector3<T>,
) -> Option<Jet3<T>> {
    let a_ff = reference.feedforward_jet();
    let b3 = a_ff.normalize(crate::intermediate::min_norm::<T>())?.unit;
    let b1 = reference.heading_jet();
    let b2 = b3.cross(&b1);
    let u = Jet3::new(
        reference.velocity - wind,
        Vector3::z() * gravity - a_ff.value,
        -a_ff.dot,
    );
    let term = |b: &Jet3<T>, d: T| b.scale(&b.dot_product(&u)) * d;
    Some(-(term(&b1, drag.x) + term(&b2, drag.y) + term(&b3, drag.z)))
}
