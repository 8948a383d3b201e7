//! Gain design from bandwidths and damping ratios, by linearising the closed loop about
//! hover, with Theorem 1's thrust condition checked.
//!
//! # Position loop ((11) about hover)
//! With `R = R_c` the translational errors follow (9): `ë_p = −k1 σ(e_p) − k2 σ(e_v)`,
//! and for small errors `σ(x) ≈ x`: `ë_p + k2 ė_p + k1 e_p = 0` per axis. A bandwidth
//! (natural frequency) `ω_p` and damping `ζ_p` give `k1 = ω_p²`, `k2 = 2 ζ_p ω_p`. Far from
//! the reference the saturations cap the commanded acceleration at `k1 + k2`, which is why
//! Theorem 1 needs `f_min − m(k1 + k2) > 0` ((21): the thrust stays positive) and why a
//! vehicle needs `f_d,max + m(k1 + k2)` of thrust.
//!
//! # Attitude loop ((16), (17) about `E = I`)
//! For `E = exp(θ̂)` with small `θ`, `tr E ≈ 3 − ‖θ‖²`, so `Ψ ≈ ‖θ‖²/8` and
//! `e_E = (E − Eᵀ)^∨ / (2(1 + tr E)) ≈ θ/4`; with `ė_ω ≈ θ̈` (18) becomes, per body axis
//! `i` (diagonal `J`), `J_i θ̈_i + α2,i θ̇_i + (α1,i/4) θ_i = 0`. So `α1/4` is the
//! attitude loop's torsional stiffness (N·m/rad) and `α2` its rotational damping
//! (N·m·s/rad): `ω_i = √(α1,i / (4 J_i))`, `ζ_i = α2,i / (2 ω_i J_i)`, and conversely
//! `α1,i = 4 J_i ω_i²`, `α2,i = 2 ζ_i ω_i J_i`. The paper's `α1 = α2 = 0.5` on
//! `J = diag(0.1, 0.2, 0.3)` are `ω = (1.12, 0.79, 0.65) rad/s` with `ζ = (2.2, 1.6, 1.3)`:
//! a heavily damped attitude loop slower than its own position loop (`√k1 = 2.2 rad/s`).
//! Theorem 1 holds for any positive α's; the bandwidths only shape the transients.
//! These are the frequencies of the attitude error relative to `R_c`; about hover the
//! torque's total stiffness and damping in roll and pitch are larger, `α1/4 + α2 k2 + J k1`
//! and `α2 + J k2`, because `ω_c`, `ω̇_c` feed the position loop's response to a tilt
//! back (`tests/axis_gains.rs` measures both).
//! For a `J` with products of inertia the diagonal `J_i` is used (the per-axis
//! gains must then be equal on coupled axes, see [`AttitudeGains`]).

use nalgebra::{RealField, Vector3};
use vtol_dynamics::VehicleParams;
use vtol_so3::to_f64;

use crate::controller::Controller;
use crate::error::ControlError;
use crate::gains::{AttitudeGains, Gains};

/// Desired closed-loop behaviour about hover.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DesignSpec<T: RealField + Copy> {
    /// Position natural frequency `ω_p`, rad/s.
    pub position_bandwidth: T,
    /// Position damping ratio `ζ_p`.
    pub position_damping: T,
    /// Attitude natural frequencies per body axis (roll, pitch, yaw), rad/s.
    pub attitude_bandwidth: Vector3<T>,
    /// Attitude damping ratios per body axis.
    pub attitude_damping: Vector3<T>,
}

/// The thrust range the design must respect: the reference's thrust `f_d ∈ [min, max]`
/// (Assumption 1; `m g` for a hover) and the most the vehicle can produce.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ThrustRange<T: RealField + Copy> {
    /// `f_min` of Assumption 1, N.
    pub reference_min: T,
    /// The reference's largest thrust, N.
    pub reference_max: T,
    /// The vehicle's largest thrust, N.
    pub vehicle_max: T,
}

fn positive<T: RealField + Copy>(name: &'static str, x: T) -> Result<T, ControlError> {
    if x.is_finite() && x > T::zero() {
        Ok(x)
    } else {
        Err(ControlError::InvalidGain {
            name,
            value: to_f64(x),
        })
    }
}

/// `(k1, k2) = (ω_p², 2 ζ_p ω_p)` of (11) (see the module docs).
///
/// # Errors
/// [`ControlError::InvalidGain`] (`position_bandwidth`, `position_damping`) for a value
/// that is not finite and `> 0`.
///
/// # Example
/// ```
/// // 2 rad/s, ζ = 0.9: k1 = 4, k2 = 3.6.
/// let (k1, k2) = vtol_control::design::position_gains(2.0_f64, 0.9)?;
/// assert_eq!(k1, 4.0);
/// assert!((k2 - 3.6).abs() < 1e-15);
/// assert!(vtol_control::design::position_gains(0.0_f64, 0.9).is_err());
/// # Ok::<(), vtol_control::ControlError>(())
/// ```
pub fn position_gains<T: RealField + Copy>(
    bandwidth: T,
    damping: T,
) -> Result<(T, T), ControlError> {
    let w = positive("position_bandwidth", bandwidth)?;
    let z = positive("position_damping", damping)?;
    Ok((w * w, (z + z) * w))
}

/// `α1,i = 4 J_i ω_i²`, `α2,i = 2 ζ_i ω_i J_i` of (16) (see the module docs).
///
/// # Errors
/// [`ControlError::InvalidGain`] (`attitude_bandwidth`, `attitude_damping`) for an entry
/// that is not finite and `> 0`; what [`AttitudeGains::validate_for`] refuses.
///
/// # Example
/// ```
/// use vtol_dynamics::VehicleParams;
/// use vtol_so3::Vector3;
///
/// let params = VehicleParams::<f64>::paper(); // J = diag(0.1, 0.2, 0.3)
/// let a = vtol_control::design::attitude_gains(&params, &Vector3::repeat(5.0), &Vector3::repeat(1.0))?;
/// // α1,i = 4 J_i ω², α2,i = 2 ζ ω J_i.
/// assert!((a.alpha1 - Vector3::new(10.0, 20.0, 30.0)).norm() < 1e-12);
/// assert!((a.alpha2 - Vector3::new(1.0, 2.0, 3.0)).norm() < 1e-12);
/// # Ok::<(), vtol_control::ControlError>(())
/// ```
pub fn attitude_gains<T: RealField + Copy>(
    params: &VehicleParams<T>,
    bandwidth: &Vector3<T>,
    damping: &Vector3<T>,
) -> Result<AttitudeGains<T>, ControlError> {
    let four = nalgebra::convert::<f64, T>(4.0);
    let mut g = AttitudeGains::isotropic(T::one(), T::one());
    for i in 0..3 {
        let w = positive("attitude_bandwidth", bandwidth[i])?;
        let z = positive("attitude_damping", damping[i])?;
        let j = params.inertia()[(i, i)];
        g.alpha1[i] = four * j * w * w;
        g.alpha2[i] = (z + z) * w * j;
    }
    g.validate_for(params)?;
    Ok(g)
}

/// A controller for `params` designed from `spec`: (11) gains from the position
/// bandwidth, per-axis (16) gains from the attitude bandwidths. Refuses what breaks
/// Theorem 1 for `thrust`: `f_min − m(k1 + k2) ≤ 0` ([`ControlError::ThrustCondition`]),
/// and a vehicle that cannot give the bound (21) `f_d,max + m(k1 + k2)`
/// ([`ControlError::ThrustUnavailable`]).
///
/// # Errors
/// [`ControlError::InvalidGain`] for a bad target, [`ControlError::ThrustCondition`] and
/// [`ControlError::ThrustUnavailable`] as above.
///
/// # Example
/// ```
/// use vtol_control::design::design;
/// use vtol_control::presets::Preset;
///
/// let p = Preset::<f64>::small_quadrotor();
/// let law = design(&p.params, &Preset::small_quadrotor_spec(), &p.hover_thrust())?;
/// assert_eq!(law.gains().k1, 4.0);
/// // 10 rad/s needs m(k1 + k2) = 0.5 × (100 + 18) = 59 N: far above m g (Theorem 1).
/// let greedy = vtol_control::design::DesignSpec { position_bandwidth: 10.0, ..Preset::small_quadrotor_spec() };
/// assert!(design(&p.params, &greedy, &p.hover_thrust()).is_err());
/// # Ok::<(), vtol_control::ControlError>(())
/// ```
pub fn design<T: RealField + Copy>(
    params: &VehicleParams<T>,
    spec: &DesignSpec<T>,
    thrust: &ThrustRange<T>,
) -> Result<Controller<T>, ControlError> {
    let (k1, k2) = position_gains(spec.position_bandwidth, spec.position_damping)?;
    let attitude = attitude_gains(params, &spec.attitude_bandwidth, &spec.attitude_damping)?;
    let needed = thrust.reference_max + params.mass() * (k1 + k2);
    if !(thrust.reference_max >= thrust.reference_min && needed <= thrust.vehicle_max) {
        return Err(ControlError::ThrustUnavailable {
            needed: to_f64(needed),
            available: to_f64(thrust.vehicle_max),
        });
    }
    let gains = Gains {
        k1,
        k2,
        alpha1: attitude.alpha1_min(),
        alpha2: attitude.alpha2.min(),
    };
    Controller::new(*params, gains, thrust.reference_min)?.with_attitude_gains(attitude)
}
