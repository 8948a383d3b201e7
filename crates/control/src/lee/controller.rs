//! The Lee 2010 law itself: errors, thrust `f`, moment `M`, and the commanded thrust's
//! rates `ḟ`, `f̈` along the true dynamics (see the [module documentation](super)).

use nalgebra::{Matrix3, RealField, Rotation3, Vector3};
use vtol_dynamics::{Inputs, VehicleParams, VehicleState, all_finite_parts};

use crate::controller::LawOutput;
use crate::error::ControlError;
use crate::law::TrackingLaw;
use crate::lee::desired::DesiredAttitude;
use crate::lee::feedback::{Errors, LeeFeedback, ThrustVector};
use crate::lee::gains::LeeGains;
use crate::reference::TrackingReference;

/// Everything one evaluation of the Lee 2010 law computes besides the inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LeeDiagnostics<T: RealField + Copy> {
    /// `e_x = x − x_d`, m.
    pub position_error: Vector3<T>,
    /// `e_v = v − v_d`, m/s.
    pub velocity_error: Vector3<T>,
    /// The commanded thrust vector `X = −A = kx e_x + kv e_v + m a_ff` (with `σ(e_x)`,
    /// `σ(e_v)` for [`LeeFeedback::Saturated`]), N (`b3d = X/‖X‖`).
    pub thrust_vector: Vector3<T>,
    /// `R_d = [b2d × b3d, b2d, b3d]`.
    pub desired_attitude: Rotation3<T>,
    /// `Ω_d`, rad/s.
    pub omega_d: Vector3<T>,
    /// `Ω̇_d`, rad/s².
    pub omega_d_dot: Vector3<T>,
    /// `e_R = ½ (R_dᵀR − RᵀR_d)^∨`.
    pub e_r: Vector3<T>,
    /// `e_Ω = Ω − RᵀR_d Ω_d`, rad/s.
    pub e_omega: Vector3<T>,
    /// `Ψ = ½ tr(I − R_dᵀR) ∈ [0, 2]`.
    pub psi: T,
}

/// The result of [`LeeController::evaluate`]: `(f, M)`, `ḟ`, `f̈` and the diagnostics.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LeeOutput<T: RealField + Copy> {
    /// `f = X · R e3`, N, and `M`, N·m (body frame).
    pub inputs: Inputs<T>,
    /// `ḟ`, N/s.
    pub thrust_dot: T,
    /// `f̈`, N/s².
    pub thrust_ddot: T,
    /// Errors, `R_d`, `Ω_d`, `Ω̇_d`, `Ψ`.
    pub diagnostics: LeeDiagnostics<T>,
}

impl<T: RealField + Copy> LeeOutput<T> {
    /// What a vehicle flies and publishes ([`TrackingLaw`]'s output).
    pub fn law(&self) -> LawOutput<T> {
        LawOutput {
            inputs: self.inputs,
            thrust_dot: self.thrust_dot,
            thrust_ddot: self.thrust_ddot,
            heading_fallback: false,
        }
    }
}

/// The geometric SE(3) tracking controller of Lee, Leok & McClamroch (2010) for one vehicle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LeeController<T: RealField + Copy> {
    params: VehicleParams<T>,
    gains: LeeGains<T>,
    feedback: LeeFeedback,
}

impl<T: RealField + Copy> LeeController<T> {
    /// A controller for the vehicle `params`; refuses non-finite or non-positive gains
    /// ([`ControlError::LeeInvalidGain`]).
    ///
    /// # Errors
    /// [`ControlError::LeeInvalidGain`] naming the first gain that is not finite and `> 0`.
    ///
    /// # Example
    /// ```
    /// use vtol_control::{LeeController, LeeGains, TrackingReference};
    /// use vtol_dynamics::{VehicleParams, VehicleState};
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = VehicleParams::<f64>::paper();
    /// let lee = LeeController::new(params, LeeGains::lee2010(params.mass()))?;
    /// let reference = TrackingReference::set_point(&params, Vector3::zeros(), Rotation3::identity())?;
    /// // On the set point: hover thrust m g and no torque.
    /// let out = lee.evaluate(&VehicleState::at_rest(Vector3::zeros(), Rotation3::identity()), &reference)?;
    /// assert!((out.inputs.thrust - 43.4).abs() < 1e-12 && out.inputs.torque.norm() < 1e-12);
    /// assert!(LeeController::new(params, LeeGains::uniform(1.0, 0.0, 1.0, 1.0)).is_err());
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn new(params: VehicleParams<T>, gains: LeeGains<T>) -> Result<Self, ControlError> {
        gains.validate()?;
        Ok(Self {
            params,
            gains,
            feedback: LeeFeedback::Linear,
        })
    }

    /// The same law with the position/velocity feedback `feedback` ([`LeeFeedback`];
    /// [`LeeFeedback::Linear`], Lee's eq. (15), unless set).
    #[must_use]
    pub fn with_feedback(self, feedback: LeeFeedback) -> Self {
        Self { feedback, ..self }
    }

    /// The position/velocity feedback.
    pub fn feedback(&self) -> LeeFeedback {
        self.feedback
    }

    /// The vehicle parameters.
    pub fn params(&self) -> &VehicleParams<T> {
        &self.params
    }

    /// The gains.
    pub fn gains(&self) -> &LeeGains<T> {
        &self.gains
    }

    /// One evaluation with the diagnostics.
    ///
    /// # Errors
    /// [`ControlError::NonFinite`] for a non-finite state, reference or output,
    /// [`ControlError::LeeVanishingThrustVector`] when `‖X‖ ≤ √ε`,
    /// [`ControlError::LeeHeadingSingular`] when `‖b3d × b1d‖ ≤ √ε`.
    #[inline]
    pub fn evaluate(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Result<LeeOutput<T>, ControlError> {
        if !state.is_finite() {
            return Err(ControlError::NonFinite {
                what: "vehicle state",
            });
        }
        if !reference.is_finite() {
            return Err(ControlError::NonFinite {
                what: "tracking reference",
            });
        }
        let out = self.core(state, reference)?;
        if !all_finite_parts(&[
            &[out.inputs.thrust, out.thrust_dot, out.thrust_ddot],
            out.inputs.torque.as_slice(),
        ]) {
            return Err(ControlError::NonFinite {
                what: "control output (overflow)",
            });
        }
        Ok(out)
    }

    /// The law, after the input checks.
    #[inline(always)]
    fn core(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Result<LeeOutput<T>, ControlError> {
        let half = nalgebra::convert::<f64, T>(0.5);
        let two = T::one() + T::one();
        let m = self.params.mass();
        let inv_m = T::one() / m;
        let LeeGains {
            kx,
            kv,
            k_r,
            k_omega,
        } = self.gains;
        let r = state.attitude.matrix();
        let omega = state.angular_velocity;
        let a_ff = reference.feedforward_jet();
        let b3 = r.column(2).into_owned();

        // Errors and the thrust vector X = −A (ẍ_d = g e3 − a_ff), f = −A · R e3, and the
        // rates along the dynamics: ė_v = a_ff − (f/m) R e3, (R e3)˙ = R (Ω × e3).
        let e_x = state.position - reference.position;
        let e_v = state.velocity - reference.velocity;
        let b3_dot = r.column(0) * omega.y - r.column(1) * omega.x;
        let errors = Errors {
            e_x,
            e_v,
            a_ff: &a_ff,
            b3,
            b3_dot,
            mass: m,
            inv_mass: inv_m,
        };
        let tv = match self.feedback {
            LeeFeedback::Linear => ThrustVector::linear(kx, kv, &errors),
            LeeFeedback::Saturated => ThrustVector::saturated(kx, kv, &errors),
        };
        let (x, x_dot, x_ddot) = (tv.x.value, tv.x.dot, tv.x.ddot);
        let (thrust, thrust_dot) = (tv.thrust, tv.thrust_dot);

        let desired = DesiredAttitude::new(&tv.x, &reference.heading_jet())?;
        let rd = desired.rotation.matrix();

        // E = R_dᵀR, e_R = ½ (E − Eᵀ)^∨, Ψ = ½ tr(I − E), e_Ω = Ω − Eᵀ Ω_d.
        let e: Matrix3<T> = rd.tr_mul(r);
        let e_r = Vector3::new(
            e[(2, 1)] - e[(1, 2)],
            e[(0, 2)] - e[(2, 0)],
            e[(1, 0)] - e[(0, 1)],
        ) * half;
        let psi = half * (T::one() + two - e.trace());
        let et_wd = e.tr_mul(&desired.omega);
        let e_omega = omega - et_wd;
        // M = −K_R e_R − K_Ω e_Ω + Ω × JΩ − J(Ω̂ RᵀR_d Ω_d − RᵀR_d Ω̇_d).
        let torque = -e_r.component_mul(&k_r) - e_omega.component_mul(&k_omega)
            + omega.cross(&self.params.inertia_mul(&omega))
            - self
                .params
                .inertia_mul(&(omega.cross(&et_wd) - e.tr_mul(&desired.omega_dot)));

        // f̈ = Ẍ·Re3 + 2 Ẋ·(Re3)˙ + X·(Re3)¨ with (Re3)¨ = R (Ω × (Ω × e3) + Ω̇ × e3) and
        // Ω̇ = J⁻¹(M − Ω × JΩ) from this evaluation's M.
        let omega_dot = self.params.angular_acceleration(&omega, &torque);
        let e3 = Vector3::z();
        let b3_ddot = r * (omega.cross(&omega.cross(&e3)) + omega_dot.cross(&e3));
        let thrust_ddot = x_ddot.dot(&b3) + two * x_dot.dot(&b3_dot) + x.dot(&b3_ddot);

        Ok(LeeOutput {
            inputs: Inputs { thrust, torque },
            thrust_dot,
            thrust_ddot,
            diagnostics: LeeDiagnostics {
                position_error: e_x,
                velocity_error: e_v,
                thrust_vector: x,
                desired_attitude: desired.rotation,
                omega_d: desired.omega,
                omega_d_dot: desired.omega_dot,
                e_r,
                e_omega,
                psi,
            },
        })
    }
}

impl<T: RealField + Copy> TrackingLaw<T> for LeeController<T> {
    #[inline]
    fn params(&self) -> &VehicleParams<T> {
        &self.params
    }

    #[inline]
    fn evaluate_law(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Result<LawOutput<T>, ControlError> {
        self.evaluate(state, reference).map(|out| out.law())
    }
}
