//! The coupled-attitude tracking law of Section III: thrust (11)–(12), intermediate attitude
//! (5)–(7) and torque (16), with the Lyapunov values (14) and (19) as diagnostics.
//!
//! [`Controller`] holds a vehicle's gains and heading mode and is the public entry point;
//! `evaluation` is the law itself (shared, bit for bit, by both entry points) and
//! `diagnostics` adds `Ψ`, `V_p` (14) and `V_R` (19) for [`Controller::evaluate`].

mod diagnostics;
mod evaluation;

use nalgebra::{RealField, Vector3};
use vtol_dynamics::{Inputs, VehicleParams, VehicleState};
use vtol_so3::to_f64;

use crate::error::ControlError;
use crate::gains::{AttitudeGains, Gains};
use crate::heading::{HeadingMode, HeadingState};
use crate::intermediate::min_norm;
use crate::jet::Saturation;
use crate::reference::TrackingReference;

pub use self::diagnostics::{ControlOutput, Diagnostics};
use self::evaluation::input_error;

/// What a vehicle needs to fly and what it publishes to its children: `(f, τ)` of (12),
/// (16) and `ḟ`, `f̈`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LawOutput<T: RealField + Copy> {
    /// `f = m‖F‖` (12), N, and `τ` (16), N·m, body frame.
    pub inputs: Inputs<T>,
    /// `ḟ = m b3cᵀ Ḟ`, N/s.
    pub thrust_dot: T,
    /// `f̈ = m (ḃ3cᵀ Ḟ + b3cᵀ F̈)`, N/s².
    pub thrust_ddot: T,
    /// True when the Remark 4 fallback heading was blended in (see [`crate::intermediate`]),
    /// or a hybrid heading other than `b1d` is active (see [`crate::heading`]).
    pub heading_fallback: bool,
}

/// The tracking controller of Theorem 1 for one vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Controller<T: RealField + Copy> {
    params: VehicleParams<T>,
    gains: Gains<T>,
    attitude: AttitudeGains<T>,
    /// `ᾱ1/α1,i`, the weights of `e_ω` in the per-axis `V_R` (all 1 for scalar gains).
    v_r_weights: Vector3<T>,
    f_min: T,
    heading: HeadingMode<T>,
}

impl<T: RealField + Copy> Controller<T> {
    /// A controller for a vehicle `params` tracking a reference whose thrust stays above
    /// `f_min` (Assumption 1). Refuses non-positive or non-finite gains and gains violating
    /// Theorem 1's `f_min − m(k1 + k2) > 0`.
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] for a gain that is not finite and `> 0`,
    /// [`ControlError::InvalidThrustBound`] for a non-finite `f_min`,
    /// [`ControlError::ThrustCondition`] when `f_min ≤ m(k1 + k2)`.
    ///
    /// # Example
    /// ```
    /// use vtol_control::{ControlError, Controller, Gains};
    /// use vtol_dynamics::VehicleParams;
    ///
    /// let params = VehicleParams::<f64>::paper(); // m = 4.34 kg
    /// // Section V: k1 = 5, k2 = 3, so Theorem 1 needs f_min > 4.34 × 8 = 34.72 N.
    /// let law = Controller::new(params, Gains::paper(), 43.0)?;
    /// assert_eq!(law.f_min(), 43.0);
    /// assert!(matches!(
    ///     Controller::new(params, Gains::paper(), 30.0),
    ///     Err(ControlError::ThrustCondition { .. })
    /// ));
    /// # Ok::<(), ControlError>(())
    /// ```
    pub fn new(params: VehicleParams<T>, gains: Gains<T>, f_min: T) -> Result<Self, ControlError> {
        gains.validate()?;
        if !f_min.is_finite() {
            return Err(ControlError::InvalidThrustBound {
                value: to_f64(f_min),
            });
        }
        let bound = params.mass() * (gains.k1 + gains.k2);
        if f_min - bound <= T::zero() {
            return Err(ControlError::ThrustCondition {
                f_min: to_f64(f_min),
                bound: to_f64(bound),
            });
        }
        Ok(Self {
            params,
            gains,
            attitude: AttitudeGains::isotropic(gains.alpha1, gains.alpha2),
            v_r_weights: Vector3::repeat(T::one()),
            f_min,
            heading: HeadingMode::Blend,
        })
    }

    /// This controller with per-axis attitude gains `attitude` in (16) (see
    /// [`AttitudeGains`] for the Lyapunov argument) instead of the scalar `α1`, `α2`.
    /// [`Controller::gains`] then reports `α1 = ᾱ1 = min_i α1,i` and `α2 = min_i α2,i`.
    /// Errors as [`AttitudeGains::validate_for`].
    ///
    /// # Errors
    /// As [`AttitudeGains::validate_for`].
    ///
    /// # Example
    /// ```
    /// use vtol_control::{AttitudeGains, Controller, Gains};
    /// use vtol_dynamics::VehicleParams;
    /// use vtol_so3::Vector3;
    ///
    /// let law = Controller::set_point(VehicleParams::<f64>::paper(), Gains::paper())?
    ///     .with_attitude_gains(AttitudeGains {
    ///         alpha1: Vector3::new(0.5, 0.8, 1.0),
    ///         alpha2: Vector3::new(0.5, 0.5, 0.7),
    ///     })?;
    /// // The scalar view reports the smallest entries.
    /// assert_eq!((law.gains().alpha1, law.gains().alpha2), (0.5, 0.5));
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn with_attitude_gains(self, attitude: AttitudeGains<T>) -> Result<Self, ControlError> {
        attitude.validate_for(&self.params)?;
        let a1 = attitude.alpha1_min();
        Ok(Self {
            gains: Gains {
                alpha1: a1,
                alpha2: attitude.alpha2.min(),
                ..self.gains
            },
            attitude,
            v_r_weights: attitude.alpha1.map(|a| a1 / a),
            ..self
        })
    }

    /// This controller with the heading chosen by `mode` near the Remark 4 singularity
    /// (default [`HeadingMode::Blend`]); refuses invalid hybrid parameters
    /// ([`ControlError::InvalidHeadingMode`]).
    ///
    /// # Errors
    /// [`ControlError::InvalidHeadingMode`] when [`crate::HybridHeading::validate`] refuses `mode`'s
    /// parameters.
    ///
    /// # Example
    /// ```
    /// use vtol_control::{Controller, Gains, HeadingMode, HybridHeading};
    /// use vtol_dynamics::VehicleParams;
    ///
    /// let law = Controller::set_point(VehicleParams::<f64>::paper(), Gains::paper())?
    ///     .with_heading(HeadingMode::Hybrid(HybridHeading::default()))?;
    /// assert!(matches!(law.heading_mode(), HeadingMode::Hybrid(_)));
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn with_heading(mut self, mode: HeadingMode<T>) -> Result<Self, ControlError> {
        if let HeadingMode::Hybrid(hybrid) = &mode {
            hybrid.validate()?;
        }
        self.heading = mode;
        Ok(self)
    }

    /// The heading mode.
    pub fn heading_mode(&self) -> HeadingMode<T> {
        self.heading
    }

    /// The hybrid heading's next logic state from `prev` for `state` tracking `reference`
    /// ([`crate::HybridHeading::select`] on `b3c = F/‖F‖` (5), (11)); `prev` unchanged in
    /// [`HeadingMode::Blend`]. Pure. Call it once per sample (at the start of an
    /// integration step) and hold the result for the step's evaluations
    /// ([`Controller::evaluate_law_with`]).
    ///
    /// # Errors
    /// [`ControlError::VanishingVirtualControl`] when `‖F‖ ≤ √ε`, or what
    /// [`crate::HybridHeading::select`] reports.
    ///
    /// # Example
    /// ```
    /// use vtol_control::{Controller, Gains, HeadingMode, HeadingState, HybridHeading, TrackingReference};
    /// use vtol_dynamics::{VehicleParams, VehicleState};
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = VehicleParams::<f64>::paper();
    /// let law = Controller::set_point(params, Gains::paper())?
    ///     .with_heading(HeadingMode::Hybrid(HybridHeading::default()))?;
    /// let target = Vector3::new(0.0, 0.0, -5.0);
    /// let reference = TrackingReference::set_point(&params, target, Rotation3::identity())?;
    /// let state = VehicleState::at_rest(Vector3::new(1.0, 0.0, -5.0), Rotation3::identity());
    /// // Far from the Remark 4 singularity the primary `b1d` stays active.
    /// let h = law.select_heading(&state, &reference, HeadingState::PRIMARY)?;
    /// assert_eq!(h, HeadingState::PRIMARY);
    /// let out = law.evaluate_law_with(&state, &reference, h)?;
    /// assert_eq!(out, law.evaluate_law(&state, &reference)?);
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn select_heading(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        prev: HeadingState,
    ) -> Result<HeadingState, ControlError> {
        let HeadingMode::Hybrid(hybrid) = &self.heading else {
            return Ok(prev);
        };
        let f_vec = self.virtual_control(&state.position, &state.velocity, reference);
        let f_norm = f_vec.norm();
        if !f_norm.is_finite() || f_norm <= min_norm::<T>() {
            return Err(input_error(
                state,
                reference,
                ControlError::VanishingVirtualControl {
                    norm: to_f64(f_norm),
                },
            ));
        }
        let (b3c, r) = (f_vec / f_norm, state.attitude.matrix());
        let (b1d, a_ff) = (&reference.heading, &reference.feedforward);
        let next = hybrid
            .select(prev, &b3c, r, b1d, a_ff)
            .map_err(|err| input_error(state, reference, err))?;
        // The synergistic jump compares V_R/ᾱ1 (19) of the law with each reference held.
        let lyapunov = |active| {
            let held = HeadingState { active, ..next };
            let out = self.evaluate_with(state, reference, held).ok()?;
            Some(out.diagnostics.v_r / self.gains.alpha1)
        };
        hybrid
            .synergy(next, &b3c, r, b1d, a_ff, lyapunov)
            .map_err(|err| input_error(state, reference, err))
    }

    /// A controller for set points (Section III-C, Corollary 1): `f_min = m g`.
    ///
    /// # Errors
    /// As [`Controller::new`] with `f_min = m g`.
    ///
    /// # Example
    /// ```
    /// use vtol_control::{Controller, Gains};
    /// use vtol_dynamics::VehicleParams;
    ///
    /// let params = VehicleParams::<f64>::paper();
    /// let law = Controller::set_point(params, Gains::paper())?;
    /// assert_eq!(law.f_min(), params.mass() * params.gravity()); // 43.4 N
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn set_point(params: VehicleParams<T>, gains: Gains<T>) -> Result<Self, ControlError> {
        Self::new(params, gains, params.mass() * params.gravity())
    }

    /// The vehicle parameters.
    pub fn params(&self) -> &VehicleParams<T> {
        &self.params
    }

    /// The gains (with per-axis attitude gains, the smallest `α1`, `α2`).
    pub fn gains(&self) -> &Gains<T> {
        &self.gains
    }

    /// The attitude gains of (16), per axis.
    pub fn attitude_gains(&self) -> &AttitudeGains<T> {
        &self.attitude
    }

    /// The thrust lower bound `f_min` of Assumption 1.
    pub fn f_min(&self) -> T {
        self.f_min
    }

    /// The virtual control `F = k1 σ(e_p) + k2 σ(e_v) + a_ff` (11), `σ(x) = x/√(1 + xᵀx)`,
    /// for a vehicle at `position`, `velocity`: the thrust acceleration of (3) and (9).
    ///
    /// # Example
    /// ```
    /// use vtol_control::{Controller, Gains, TrackingReference};
    /// use vtol_dynamics::VehicleParams;
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = VehicleParams::<f64>::paper();
    /// let law = Controller::set_point(params, Gains::paper())?;
    /// let target = Vector3::new(0.0, 0.0, -5.0);
    /// let reference = TrackingReference::set_point(&params, target, Rotation3::identity())?;
    /// // On the set point F = a_ff = g e3 (hover); 1 m to the north, F tilts by k1 σ(e_p).
    /// assert_eq!(law.virtual_control(&target, &Vector3::zeros(), &reference), Vector3::new(0.0, 0.0, 10.0));
    /// let f = law.virtual_control(&Vector3::new(1.0, 0.0, -5.0), &Vector3::zeros(), &reference);
    /// assert!((f.x - 5.0 / 2f64.sqrt()).abs() < 1e-12 && f.z == 10.0);
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn virtual_control(
        &self,
        position: &Vector3<T>,
        velocity: &Vector3<T>,
        reference: &TrackingReference<T>,
    ) -> Vector3<T> {
        let e_p = position - reference.position;
        let e_v = velocity - reference.velocity;
        self.virtual_control_parts::<true>(&e_p, &e_v, &reference.feedforward)
            .0
    }

    /// `F` (11) from `e_p`, `e_v` and `a_ff`, with the saturation factors of `e_p`, `e_v`
    /// (reused by [`Controller::evaluate`] for `Ḟ`, `F̈`). `SCALED = false` when both
    /// errors are known to take σ's ordinary branch (`Saturation::new_in`).
    #[inline]
    fn virtual_control_parts<const SCALED: bool>(
        &self,
        e_p: &Vector3<T>,
        e_v: &Vector3<T>,
        a_ff: &Vector3<T>,
    ) -> (Vector3<T>, Saturation<T>, Saturation<T>) {
        let sat_p = Saturation::new_in::<SCALED>(e_p);
        let sat_v = Saturation::new_in::<SCALED>(e_v);
        let f = e_p * (self.gains.k1 * sat_p.u) + e_v * (self.gains.k2 * sat_v.u) + a_ff;
        (f, sat_p, sat_v)
    }

    /// One evaluation of the law for `state` tracking `reference`: `(f, τ)` of (12), (16)
    /// and `ḟ`, `f̈`, without the diagnostics (no `Ψ`, `V_p`, `V_R`; the per-step path of a
    /// simulation).
    ///
    /// `e_p, e_v`; `F` (11); `f = m‖F‖` (12); `R_c` (5)–(7); `ω_c`, `ω̇_c` in closed form
    /// along the true dynamics (`ė_v = a_ff − (f/m) R e3`,
    /// `ë_v = ȧ_ff − (ḟ/m) R e3 − (f/m) R ω̂ e3`, with this evaluation's `f`, `ḟ`);
    /// `E = R_cᵀR`, `e_E` (17); `e_ω = ω − Eᵀω_c`; `τ` (16) with the hat of `e_ω`
    /// (erratum 2) and the vehicle's own gyroscopic term (erratum 7).
    ///
    /// In [`HeadingMode::Hybrid`] this is memoryless: the heading is selected from
    /// [`HeadingState::PRIMARY`] at every call, which keeps `‖b3c × h‖` away from 0 but
    /// loses the hysteresis (and the return to `b1d` in bounded jumps); a caller that can
    /// keep a [`HeadingState`] uses [`Controller::select_heading`] and
    /// [`Controller::evaluate_law_with`].
    ///
    /// # Errors
    /// [`ControlError::NonFinite`] for a non-finite state or reference or an overflowing
    /// output, [`ControlError::VanishingVirtualControl`] when `‖F‖ ≤ √ε`,
    /// [`ControlError::HeadingSingular`] (Remark 4), [`ControlError::OutsideDomain`] when
    /// `1 + tr E ≤ √ε` (outside Lemma 4's D, with round-off margin).
    ///
    /// # Example
    /// ```
    /// use vtol_control::{ControlError, Controller, Gains, TrackingReference};
    /// use vtol_dynamics::{VehicleParams, VehicleState};
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = VehicleParams::<f64>::paper();
    /// let law = Controller::set_point(params, Gains::paper())?;
    /// let reference = TrackingReference::set_point(&params, Vector3::zeros(), Rotation3::identity())?;
    /// let tilted = VehicleState::at_rest(Vector3::zeros(), Rotation3::new(Vector3::new(0.3, 0.0, 0.0)));
    /// let out = law.evaluate_law(&tilted, &reference)?;
    /// // The torque (16) rolls the vehicle back: τ_x < 0 for a positive roll.
    /// assert!(out.inputs.torque.x < 0.0);
    /// // Upside down is outside Lemma 4's domain D (1 + tr E = 0).
    /// let flipped = VehicleState::at_rest(Vector3::zeros(), Rotation3::new(Vector3::new(std::f64::consts::PI, 0.0, 0.0)));
    /// assert!(matches!(law.evaluate_law(&flipped, &reference), Err(ControlError::OutsideDomain { .. })));
    /// # Ok::<(), ControlError>(())
    /// ```
    #[inline]
    pub fn evaluate_law(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Result<LawOutput<T>, ControlError> {
        let heading = self.memoryless_heading(state, reference)?;
        self.core(state, reference, heading).map(|core| core.law)
    }

    /// [`Controller::evaluate_law`] with the hybrid heading's logic state `heading` held
    /// (from [`Controller::select_heading`]); in [`HeadingMode::Blend`] `heading` is
    /// ignored. With the primary active and `‖b3c × b1d‖ ≥ 0.1` the output is bit for bit
    /// the blend's.
    ///
    /// # Errors
    /// As [`Controller::evaluate_law`].
    #[inline]
    pub fn evaluate_law_with(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
    ) -> Result<LawOutput<T>, ControlError> {
        self.core(state, reference, heading).map(|core| core.law)
    }

    /// The heading state a memoryless evaluation uses: the primary in
    /// [`HeadingMode::Blend`], else selected from it.
    #[inline(always)]
    fn memoryless_heading(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Result<HeadingState, ControlError> {
        match self.heading {
            HeadingMode::Blend => Ok(HeadingState::PRIMARY),
            HeadingMode::Hybrid(_) => self.select_heading(state, reference, HeadingState::PRIMARY),
        }
    }
}
