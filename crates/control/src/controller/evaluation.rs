//! The evaluation core of the law: `e_p`, `e_v`, `F` (11) and its rates, `f` (12), `R_c`
//! (5)–(7) with `ω_c`, `ω̇_c`, `E`, `e_E` (17), `e_ω` and `τ` (16), shared by
//! [`Controller::evaluate_law`] and [`Controller::evaluate`].

use nalgebra::{Matrix3, RealField, Vector3};
use vtol_dynamics::{Inputs, VehicleState, all_finite_parts};
use vtol_so3::{attitude_error_vector_unchecked, to_f64};

use super::{Controller, LawOutput};
use crate::error::ControlError;
use crate::gains::{AttitudeGains, Gains};
use crate::heading::{HeadingFrame, HeadingMode, HeadingReference, HeadingState};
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
pub(super) fn input_error<T: RealField + Copy>(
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

/// `R_c` (5)–(7) with the hybrid heading's active candidate `active` (not `b1d`) in (6),
/// from the jet of `F` (11), `‖F‖`, `b3c = F/‖F‖` and `b3cᵀḞ`. Out of line, taking
/// values: an evaluation on the primary `b1d` never gets here, and a reference to the
/// hot path's locals would make it keep them in memory.
#[cold]
#[inline(never)]
fn candidate_attitude<T: RealField + Copy>(
    f_jet: Jet3<T>,
    f_norm: T,
    b3c: Vector3<T>,
    f_norm_dot: T,
    reference: &TrackingReference<T>,
    active: HeadingReference,
) -> Result<IntermediateAttitude<T>, ControlError> {
    let a_ff = reference.feedforward_jet();
    let h = HeadingFrame::new(&reference.heading_jet(), &a_ff)?.candidate(active);
    let rc =
        IntermediateAttitude::from_axis_with(&f_jet, f_norm, b3c, f_norm_dot, &h, &a_ff, false)?;
    Ok(IntermediateAttitude {
        heading_fallback: true,
        ..rc
    })
}

/// The intermediates of one evaluation that the diagnostics report (see
/// [`Controller::evaluate`]).
pub(super) struct Core<T: RealField + Copy> {
    pub(super) law: LawOutput<T>,
    pub(super) e_p: Vector3<T>,
    pub(super) e_v: Vector3<T>,
    pub(super) f_vec: Vector3<T>,
    /// `√(1 + e_pᵀe_p)`, for `V_p` (14).
    pub(super) sat_p_root: T,
    pub(super) rc: IntermediateAttitude<T>,
    /// `E = R_cᵀ R`.
    pub(super) e: Matrix3<T>,
    pub(super) e_e: Vector3<T>,
    pub(super) e_omega: Vector3<T>,
    pub(super) heading: HeadingState,
}

impl<T: RealField + Copy> Controller<T> {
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
    pub(super) fn core(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
    ) -> Result<Core<T>, ControlError> {
        self.core_unchecked_inputs(state, reference, heading)
            .map_err(|err| input_error(state, reference, err))
    }

    /// [`Controller::core`] without the input checks. σ (11) has a rescaled branch for
    /// errors beyond `‖x‖ = 1e50` (`Saturation`); it is decided here once for both
    /// errors, so that the ordinary evaluation carries no test of it (the same formulas
    /// bit for bit) and the rescaled one is out of line.
    #[inline(always)]
    fn core_unchecked_inputs(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
    ) -> Result<Core<T>, ControlError> {
        let e_p = state.position - reference.position;
        let e_v = state.velocity - reference.velocity;
        if Saturation::is_ordinary(&e_p) && Saturation::is_ordinary(&e_v) {
            self.core_from_errors::<false>(state, reference, heading, e_p, e_v)
        } else {
            self.core_large_errors(state, reference, heading)
        }
    }

    /// [`Controller::core_unchecked_inputs`] for an error beyond σ's ordinary branch (or
    /// not finite).
    #[cold]
    #[inline(never)]
    fn core_large_errors(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
    ) -> Result<Core<T>, ControlError> {
        let e_p = state.position - reference.position;
        let e_v = state.velocity - reference.velocity;
        self.core_from_errors::<true>(state, reference, heading, e_p, e_v)
    }

    /// The law from `e_p = p − p_d`, `e_v = v − v_d`; `SCALED` as in
    /// `Saturation::new_in` (false: both errors take σ's ordinary branch).
    #[inline(always)]
    fn core_from_errors<const SCALED: bool>(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
        e_p: Vector3<T>,
        e_v: Vector3<T>,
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
        let (f_vec, sat_p, sat_v) = self.virtual_control_parts::<SCALED>(&e_p, &e_v, &a_ff.value);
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
        let sat_p = sat_p.with_rate_in::<SCALED>(&e_p, &e_v);
        let sat_v = sat_v.with_rate_in::<SCALED>(&e_v, &e_v_dot);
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
        let u_p = sat_p.u_jet_in::<SCALED>(&e_p, &e_v, &e_v_dot);
        let u_v = sat_v.u_jet_in::<SCALED>(&e_v, &e_v_dot, &e_v_ddot);
        let f_ddot = e_p * (k1 * u_p.ddot)
            + e_v * (two * k1 * u_p.dot + k2 * u_v.ddot)
            + e_v_dot * (k1u_p + two * k2 * u_v.dot)
            + e_v_ddot * k2u_v
            + a_ff.ddot;
        let f_jet = Jet3::new(f_vec, f_dot, f_ddot);
        let normalized = f_jet.normalized_with(f_norm, b3c_value, f_norm_dot);

        // (5)–(7) and the closed-form ω_c, ω̇_c, with the heading of `self.heading`.
        let hybrid = self.heading != HeadingMode::Blend;
        let rc = if hybrid && !heading.active.is_primary() {
            candidate_attitude(
                f_jet,
                f_norm,
                b3c_value,
                f_norm_dot,
                reference,
                heading.active,
            )?
        } else {
            IntermediateAttitude::from_axis_with(
                &f_jet,
                f_norm,
                b3c_value,
                f_norm_dot,
                &reference.heading_jet(),
                &a_ff,
                !hybrid,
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
