//! The coupled-attitude tracking law of Section III: thrust (11)–(12), intermediate attitude
//! (5)–(7) and torque (16), with the Lyapunov values (14) and (19) as diagnostics.

use nalgebra::{Matrix3, RealField, Rotation3, Vector3};
use vtol_dynamics::{Inputs, VehicleParams, VehicleState, all_finite_parts};
use vtol_so3::{attitude_error, attitude_error_vector_unchecked, to_f64};

use crate::error::ControlError;
use crate::gains::{AttitudeGains, Gains};
use crate::heading::{HeadingFrame, HeadingMode, HeadingState};
use crate::intermediate::{IntermediateAttitude, min_norm};
use crate::jet::{Jet3, Saturation};
use crate::reference::TrackingReference;

/// `E` counts as outside D when `1 + tr E ≤ √ε`: there `e_E` (17) and `Ψ` (19) are
/// dominated by round-off (`tr E` of a rotation by π is `−1` only up to round-off).
fn domain_margin<T: RealField + Copy>() -> T {
    T::default_epsilon().sqrt()
}

/// `err`, unless the state or the reference is not finite: then the
/// [`ControlError::NonFinite`] an up-front check would have given (see `Controller::core`).
#[cold]
#[inline(never)]
fn input_error<T: RealField + Copy>(
    state: &VehicleState<T>,
    reference: &TrackingReference<T>,
    err: ControlError,
) -> ControlError {
    if !state.is_finite() {
        ControlError::NonFinite {
            what: "vehicle state",
        }
    } else if !reference.is_finite() {
        ControlError::NonFinite {
            what: "tracking reference",
        }
    } else {
        err
    }
}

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
    /// [`HeadingMode::Blend`]).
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

/// The intermediates of one evaluation that the diagnostics report (see
/// [`Controller::evaluate`]).
struct Core<T: RealField + Copy> {
    law: LawOutput<T>,
    e_p: Vector3<T>,
    e_v: Vector3<T>,
    f_vec: Vector3<T>,
    /// `√(1 + e_pᵀe_p)`, for `V_p` (14).
    sat_p_root: T,
    rc: IntermediateAttitude<T>,
    /// `E = R_cᵀ R`.
    e: Matrix3<T>,
    e_e: Vector3<T>,
    e_omega: Vector3<T>,
    heading: HeadingState,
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
        self.virtual_control_parts(&e_p, &e_v, &reference.feedforward)
            .0
    }

    /// `F` (11) from `e_p`, `e_v` and `a_ff`, with the saturation factors of `e_p`, `e_v`
    /// (reused by [`Controller::evaluate`] for `Ḟ`, `F̈`).
    #[inline]
    fn virtual_control_parts(
        &self,
        e_p: &Vector3<T>,
        e_v: &Vector3<T>,
        a_ff: &Vector3<T>,
    ) -> (Vector3<T>, Saturation<T>, Saturation<T>) {
        let sat_p = Saturation::new(e_p);
        let sat_v = Saturation::new(e_v);
        let f = e_p * (self.gains.k1 * sat_p.u) + e_v * (self.gains.k2 * sat_v.u) + a_ff;
        (f, sat_p, sat_v)
    }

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

    /// The law itself, shared by [`Controller::evaluate`] and
    /// [`Controller::evaluate_law`]; inlined into both so that `evaluate_law` drops what
    /// only the diagnostics read.
    ///
    /// A non-finite state or reference is reported as [`ControlError::NonFinite`] before
    /// any other error, as if checked first, but the check runs only on the error path:
    /// every entry of both reaches `f`, `ḟ`, `f̈` or `τ` through products and sums (not only
    /// through a comparison or a divisor), where NaN stays NaN and ±∞ becomes ±∞ or NaN, so
    /// a non-finite entry always ends in one of the checks below (`‖F‖` not finite, a
    /// normalisation refused, or the output check). `tests/law.rs` sets every single entry
    /// to NaN and ±∞ in turn, at three operating points, to confirm it.
    #[inline(always)]
    fn core(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
    ) -> Result<Core<T>, ControlError> {
        self.core_unchecked_inputs(state, reference, heading)
            .map_err(|err| input_error(state, reference, err))
    }

    /// [`Controller::core`] without the input checks.
    #[inline(always)]
    fn core_unchecked_inputs(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
    ) -> Result<Core<T>, ControlError> {
        let one = T::one();
        let m = self.params.mass();
        let Gains { k1, k2, .. } = self.gains;
        let AttitudeGains { alpha1, alpha2 } = self.attitude;
        let a_ff = reference.feedforward_jet();
        let r = state.attitude.matrix();
        let b3 = r.column(2).into_owned();
        let omega = state.angular_velocity;

        // (11), (12): F and f from the errors' values.
        let e_p = state.position - reference.position;
        let e_v = state.velocity - reference.velocity;
        let (f_vec, sat_p, sat_v) = self.virtual_control_parts(&e_p, &e_v, &a_ff.value);
        let f_norm = f_vec.norm();
        if !f_norm.is_finite() || f_norm <= min_norm::<T>() {
            return Err(ControlError::VanishingVirtualControl {
                norm: to_f64(f_norm),
            });
        }
        let thrust = m * f_norm;
        // ė_v = a_ff − (f/m) R e3 along (1a), (2a).
        let e_v_dot = a_ff.value - b3 * f_norm;
        // Ḟ needs only ė_p = e_v and ė_v; then ḟ = m b3cᵀḞ gives ë_v. With σ(x) = u x and
        // the jets (u, u̇, ü) of e_p's and e_v's factors (`Saturation`, u and u̇ before ë_v
        // is known), F's rates collected per vector (e_v and ė_v occur in both σ terms):
        // Ḟ = k1 u̇_p e_p + (k1 u_p + k2 u̇_v) e_v + k2 u_v ė_v + ȧ_ff,
        // F̈ = k1 ü_p e_p + (2 k1 u̇_p + k2 ü_v) e_v + (k1 u_p + 2 k2 u̇_v) ė_v + k2 u_v ë_v
        //     + ä_ff.
        let two = one + one;
        let sat_p = sat_p.with_rate(&e_p, &e_v);
        let sat_v = sat_v.with_rate(&e_v, &e_v_dot);
        let (k1u_p, k2u_v) = (k1 * sat_p.u, k2 * sat_v.u);
        let f_dot = e_p * (k1 * sat_p.u_dot)
            + e_v * (k1u_p + k2 * sat_v.u_dot)
            + e_v_dot * k2u_v
            + a_ff.dot;
        let b3c_value = f_vec * (one / f_norm);
        let f_norm_dot = b3c_value.dot(&f_dot);
        // R (ω × e3) with ω × e3 = (ω_y, −ω_x, 0): ω_y R e1 − ω_x R e2.
        let r_w_e3 = r.column(0) * omega.y - r.column(1) * omega.x;
        let e_v_ddot = a_ff.dot - b3 * f_norm_dot - r_w_e3 * f_norm;
        let u_p = sat_p.u_jet(&e_p, &e_v, &e_v_dot);
        let u_v = sat_v.u_jet(&e_v, &e_v_dot, &e_v_ddot);
        let f_ddot = e_p * (k1 * u_p.ddot)
            + e_v * (two * k1 * u_p.dot + k2 * u_v.ddot)
            + e_v_dot * (k1u_p + two * k2 * u_v.dot)
            + e_v_ddot * k2u_v
            + a_ff.ddot;
        let f_jet = Jet3::new(f_vec, f_dot, f_ddot);
        let normalized = f_jet.normalized_with(f_norm, b3c_value, f_norm_dot);

        // (5)–(7) and the closed-form ω_c, ω̇_c, with the heading of `self.heading`.
        let (b1d, hybrid) = (reference.heading_jet(), self.heading != HeadingMode::Blend);
        let rc = if hybrid && !heading.active.is_primary() {
            let h = HeadingFrame::new(&b1d, &a_ff)?.candidate(heading.active);
            let rc = IntermediateAttitude::from_axis_with(
                &f_jet, f_norm, b3c_value, f_norm_dot, &h, &a_ff, false,
            )?;
            IntermediateAttitude {
                heading_fallback: true,
                ..rc
            }
        } else {
            IntermediateAttitude::from_axis_with(
                &f_jet, f_norm, b3c_value, f_norm_dot, &b1d, &a_ff, !hybrid,
            )?
        };

        // E = R_cᵀ R, e_E (17) (no Ψ: only the diagnostics need it). With `1 + tr E > √ε`
        // `e_E` is finite for a finite E; a non-finite E (from a non-finite or absurdly
        // large attitude) makes τ non-finite, caught below.
        let e = rc.rotation.matrix().tr_mul(r);
        let trace = e.trace();
        if trace <= domain_margin::<T>() - one {
            return Err(ControlError::OutsideDomain {
                trace: to_f64(trace),
            });
        }
        let e_e = attitude_error_vector_unchecked(&e, trace);
        let et_omega_c = e.tr_mul(&rc.omega_c);
        let e_omega = omega - et_omega_c;
        // (16): −α1 e_E − α2 e_ω − (Jω)^∧ω − J ê_ω Eᵀω_c + J Eᵀω̇_c, the two J terms as one
        // product and `ê_ω Eᵀω_c = ω × Eᵀω_c` (as `e_ω = ω − Eᵀω_c`); α1, α2 per axis
        // (`−(x α) = x (−α)` exactly, so scalar gains give the scalar law bit for bit).
        let torque = -e_e.component_mul(&alpha1)
            - e_omega.component_mul(&alpha2)
            - self.params.inertia_mul(&omega).cross(&omega)
            + self
                .params
                .inertia_mul(&(e.tr_mul(&rc.omega_c_dot) - omega.cross(&et_omega_c)));

        let law = LawOutput {
            inputs: Inputs { thrust, torque },
            thrust_dot: m * normalized.norm.dot,
            thrust_ddot: m * normalized.norm.ddot,
            heading_fallback: rc.heading_fallback,
        };
        if !all_finite_parts(&[
            &[thrust, law.thrust_dot, law.thrust_ddot],
            torque.as_slice(),
        ]) {
            return Err(ControlError::NonFinite {
                what: "control output (overflow)",
            });
        }
        Ok(Core {
            law,
            e_p,
            e_v,
            f_vec,
            sat_p_root: sat_p.root,
            rc,
            e,
            e_e,
            e_omega,
            heading: if hybrid {
                heading
            } else {
                HeadingState::PRIMARY
            },
        })
    }
}
