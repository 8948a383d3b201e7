//! The diagnostics of one evaluation: the intermediates of the law, `Ψ` and the Lyapunov
//! values `V_p` (14) and `V_R` (19) ([`Controller::evaluate`]).

use nalgebra::{RealField, Rotation3, Vector3};
use vtol_dynamics::{Inputs, VehicleState};
use vtol_so3::attitude_error;

use super::Controller;
use crate::error::ControlError;
use crate::heading::HeadingState;
use crate::reference::TrackingReference;

/// Everything one evaluation computes besides the inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Diagnostics<T: RealField + Copy> {
    /// `e_p = p − p_d`, m.
    pub position_error: Vector3<T>,
    /// `e_v = v − v_d`, m/s.
    pub velocity_error: Vector3<T>,
    /// The virtual control `F` (11), m/s².
    pub virtual_control: Vector3<T>,
    /// The intermediate attitude `R_c` (5)–(7).
    pub intermediate_attitude: Rotation3<T>,
    /// `ω_c = (R_cᵀ Ṙ_c)^∨`, rad/s.
    pub omega_c: Vector3<T>,
    /// `ω̇_c`, rad/s².
    pub omega_c_dot: Vector3<T>,
    /// `E = R_cᵀ R` (erratum 6, docs/errata.md: also for a set point).
    pub attitude_error: Rotation3<T>,
    /// `e_E` (17).
    pub e_e: Vector3<T>,
    /// `e_ω = ω − Eᵀ ω_c`, rad/s.
    pub e_omega: Vector3<T>,
    /// `V_p` (14).
    pub v_p: T,
    /// `V_R` (19).
    pub v_r: T,
    /// `Ψ = ln 2 − ½ ln(1 + tr E)` (19).
    pub psi: T,
    /// True when the Remark 4 fallback heading was blended in (see [`crate::intermediate`]),
    /// or a hybrid heading other than `b1d` is active (see [`crate::heading`]).
    pub heading_fallback: bool,
    /// The hybrid heading's logic state the law ran with ([`HeadingState::PRIMARY`] in
    /// [`HeadingMode::Blend`](crate::HeadingMode::Blend)).
    pub heading: HeadingState,
}

/// The result of one evaluation: the inputs `(f, τ)` of (12) and (16), the commanded
/// thrust's rates `ḟ`, `f̈` (a parent publishes them to its children) and the diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ControlOutput<T: RealField + Copy> {
    /// `f = m‖F‖` (12) and `τ` (16).
    pub inputs: Inputs<T>,
    /// `ḟ = m b3cᵀ Ḟ`, N/s.
    pub thrust_dot: T,
    /// `f̈ = m (ḃ3cᵀ Ḟ + b3cᵀ F̈)`, N/s².
    pub thrust_ddot: T,
    /// Intermediate quantities and Lyapunov values.
    pub diagnostics: Diagnostics<T>,
}

impl<T: RealField + Copy> Controller<T> {
    /// One evaluation of the law for `state` tracking `reference`, with the diagnostics.
    ///
    /// The law is [`Controller::evaluate_law`]'s (the same core, bit for bit); this adds
    /// `Ψ` (19), `V_p` (14), `V_R` (19) and the intermediates. Besides the errors of
    /// `evaluate_law` it reports [`ControlError::NonFinite`] when `V_p` or `V_R` overflow
    /// (`‖e_p‖ ≳ 1e154` m or `‖e_ω‖ ≳ 1e154` rad/s, where the squares overflow while
    /// `σ(e_p)` still saturates and `τ` can stay finite).
    ///
    /// # Errors
    /// Those of [`Controller::evaluate_law`], and [`ControlError::NonFinite`] when `V_p` or
    /// `V_R` overflow.
    ///
    /// # Example
    /// ```
    /// use vtol_control::{Controller, Gains, TrackingReference};
    /// use vtol_dynamics::{VehicleParams, VehicleState};
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = VehicleParams::<f64>::paper();
    /// let law = Controller::set_point(params, Gains::paper())?;
    /// let target = Vector3::new(0.0, 0.0, -5.0);
    /// let reference = TrackingReference::set_point(&params, target, Rotation3::identity())?;
    /// // On the set point: hover thrust m g, no torque, both Lyapunov values 0.
    /// let out = law.evaluate(&VehicleState::at_rest(target, Rotation3::identity()), &reference)?;
    /// assert!((out.inputs.thrust - 43.4).abs() < 1e-12 && out.inputs.torque.norm() < 1e-12);
    /// assert!(out.diagnostics.v_p == 0.0 && out.diagnostics.v_r.abs() < 1e-15);
    /// // Displaced: V_p (14) > 0, and the law part is evaluate_law's, bit for bit.
    /// let away = VehicleState::at_rest(Vector3::new(1.0, 0.0, -5.0), Rotation3::identity());
    /// let out = law.evaluate(&away, &reference)?;
    /// assert!(out.diagnostics.v_p > 0.0);
    /// assert_eq!(out.inputs, law.evaluate_law(&away, &reference)?.inputs);
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn evaluate(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Result<ControlOutput<T>, ControlError> {
        let heading = self.memoryless_heading(state, reference)?;
        self.evaluate_with(state, reference, heading)
    }

    /// [`Controller::evaluate`] with the hybrid heading's logic state `heading` held (see
    /// [`Controller::evaluate_law_with`]).
    ///
    /// # Errors
    /// As [`Controller::evaluate`].
    ///
    /// # Example
    /// ```
    /// use vtol_control::{Controller, Gains, HeadingState, TrackingReference};
    /// use vtol_dynamics::{VehicleParams, VehicleState};
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = VehicleParams::<f64>::paper();
    /// let law = Controller::set_point(params, Gains::paper())?;
    /// let reference = TrackingReference::set_point(&params, Vector3::zeros(), Rotation3::identity())?;
    /// let state = VehicleState::at_rest(Vector3::new(0.5, 0.0, 0.0), Rotation3::identity());
    /// let out = law.evaluate_with(&state, &reference, HeadingState::PRIMARY)?;
    /// assert_eq!(out.diagnostics.heading, HeadingState::PRIMARY);
    /// assert_eq!(out, law.evaluate(&state, &reference)?);
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn evaluate_with(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
    ) -> Result<ControlOutput<T>, ControlError> {
        ControlError::check_rotation(state.attitude.matrix(), "state.attitude")?;
        let core = self.core(state, reference, heading)?;
        let one = T::one();
        let half = nalgebra::convert::<f64, T>(0.5);
        let e = Rotation3::from_matrix_unchecked(core.e);
        // Fails only if a non-rotation attitude with entries near f64::MAX overflows tr E
        // (then τ can still be finite): `core` checked `1 + tr E > √ε` and τ's finiteness.
        let err = attitude_error(&e)?;
        let v_p = self.gains.k1 * (core.sat_p_root - one) + half * core.e_v.norm_squared();
        // (19), per axis `ᾱ1 Ψ + ½ e_ωᵀ J (ᾱ1 A1⁻¹) e_ω` (see `AttitudeGains`); the weights
        // are exactly 1 for scalar gains, so this is (19) bit for bit.
        let v_r = self.gains.alpha1 * err.psi
            + half
                * core.e_omega.dot(
                    &self
                        .params
                        .inertia_mul(&core.e_omega.component_mul(&self.v_r_weights)),
                );
        if !(v_p.is_finite() && v_r.is_finite()) {
            return Err(ControlError::NonFinite {
                what: "control output (overflow)",
            });
        }
        let law = core.law;
        Ok(ControlOutput {
            inputs: law.inputs,
            thrust_dot: law.thrust_dot,
            thrust_ddot: law.thrust_ddot,
            diagnostics: Diagnostics {
                position_error: core.e_p,
                velocity_error: core.e_v,
                virtual_control: core.f_vec,
                intermediate_attitude: core.rc.rotation,
                omega_c: core.rc.omega_c,
                omega_c_dot: core.rc.omega_c_dot,
                attitude_error: e,
                e_e: core.e_e,
                e_omega: core.e_omega,
                v_p,
                v_r,
                psi: err.psi,
                heading_fallback: law.heading_fallback,
                heading: core.heading,
            },
        })
    }
}
