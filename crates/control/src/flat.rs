//! References from flat outputs: a position trajectory with its derivatives up to snap and
//! a yaw angle with its first two rates give the whole [`TrackingReference`] of the law
//! (differential flatness of the VTOL model (1)/(2)).
//!
//! # The flatness recipe
//! With `z` down and the leader (2) `v̇_d = g e3 − (f_d/m) R_d e3`, the thrust acceleration
//! of the reference is `a_ff = (f_d/m) R_d e3 = g e3 − ẍ_d`, so
//!
//! | flat output | feeds |
//! |---|---|
//! | `x_d`, `ẋ_d` | `e_p`, `e_v` of (11) |
//! | acceleration `ẍ_d` | `a_ff = g e3 − ẍ_d` in `F` (11), hence `f` (12) and `b3c` (5) |
//! | jerk `x⃛_d` | `ȧ_ff = −x⃛_d` in `Ḟ`, hence `ḟ` and `ω_c` (through `ḃ3c`) |
//! | snap `x⁗_d` | `ä_ff = −x⁗_d` in `F̈`, hence `f̈` and `ω̇_c` (through `b̈3c`) |
//! | yaw `ψ`, `ψ̇`, `ψ̈` | `b1d`, `ḃ1d`, `b̈1d` of (6), hence `ω_c,z`, `ω̇_c,z` |
//!
//! The heading: with the yaw direction `c(ψ) = [cos ψ, sin ψ, 0]` and the reference thrust
//! axis `b3d = a_ff/‖a_ff‖`, `b2d = (b3d × c)/‖b3d × c‖` and `b1d = b2d × b3d`: the
//! projection of `c` onto the plane orthogonal to `b3d`, normalised. So `b1d ⊥ b3d` (as
//! `R_d e1` of a leader), `b2d` is horizontal, and the construction is well defined
//! whenever the reference is not in free fall (`‖a_ff‖ > 0`) and not pitched by 90° about
//! the yaw direction (`b3d ∦ c`). A leader (2) has exactly these flat outputs with
//! `ψ = atan2(−(R_d e2)_x, (R_d e2)_y)` (the yaw that makes `R_d e2` horizontal-orthogonal
//! to `c`, for an upright leader `(R_d e3)_z > 0`; inverted, the same `b1d` has the yaw
//! `ψ + π`; `tests/flat.rs` checks both constructors agree along a flight). The rates are
//! exact: `ċ = ψ̇ e3 × c`, `c̈ = ψ̈ e3 × c − ψ̇² c`, and the jets of the cross products
//! and normalisations ([`Jet3`]).

use nalgebra::{Matrix3, RealField, Rotation3, Vector3};
use vtol_dynamics::{LeaderInputs, VehicleParams, VehicleState};
use vtol_so3::to_f64;

use crate::error::ControlError;
use crate::intermediate::min_norm;
use crate::jet::{Jet3, ScalarJet};
use crate::reference::TrackingReference;

/// The flat outputs of the VTOL model at one instant: position `x_d` with its first four
/// derivatives (inertial frame, z down) and the yaw `ψ` with `ψ̇`, `ψ̈`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FlatOutputs<T: RealField + Copy> {
    /// `x_d`, m.
    pub position: Vector3<T>,
    /// `ẋ_d`, m/s.
    pub velocity: Vector3<T>,
    /// `ẍ_d`, m/s².
    pub acceleration: Vector3<T>,
    /// `x⃛_d`, m/s³.
    pub jerk: Vector3<T>,
    /// `x⁗_d`, m/s⁴.
    pub snap: Vector3<T>,
    /// `ψ`, rad: `b1d` points along `[cos ψ, sin ψ, 0]` projected orthogonally to `b3d`.
    pub yaw: T,
    /// `ψ̇`, rad/s.
    pub yaw_rate: T,
    /// `ψ̈`, rad/s².
    pub yaw_acceleration: T,
}

impl<T: RealField + Copy> FlatOutputs<T> {
    /// Hover at `position` with yaw `yaw` (all derivatives zero).
    ///
    /// # Example
    /// ```
    /// use vtol_control::{FlatOutputs, TrackingReference};
    /// use vtol_dynamics::VehicleParams;
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = VehicleParams::<f64>::paper();
    /// let p = Vector3::new(0.0, 0.0, -2.0);
    /// let flat = FlatOutputs::hover(p, 0.0);
    /// // Hovering with zero yaw is the set point of Section III-C.
    /// let from_flat = TrackingReference::from_flat(&params, &flat)?;
    /// assert_eq!(from_flat, TrackingReference::set_point(&params, p, Rotation3::identity())?);
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn hover(position: Vector3<T>, yaw: T) -> Self {
        let z = Vector3::zeros();
        Self {
            position,
            velocity: z,
            acceleration: z,
            jerk: z,
            snap: z,
            yaw,
            yaw_rate: T::zero(),
            yaw_acceleration: T::zero(),
        }
    }

    /// True when every entry is finite.
    pub fn is_finite(&self) -> bool {
        vtol_dynamics::all_finite_parts(&[
            self.position.as_slice(),
            self.velocity.as_slice(),
            self.acceleration.as_slice(),
            self.jerk.as_slice(),
            self.snap.as_slice(),
            &[self.yaw, self.yaw_rate, self.yaw_acceleration],
        ])
    }
}

impl<T: RealField + Copy> TrackingReference<T> {
    /// The reference of the flat outputs `flat` for a vehicle with gravity
    /// `params.gravity()` (see the [module docs](crate::flat) for the recipe):
    /// `a_ff = g e3 − ẍ_d`, `ȧ_ff = −x⃛_d`, `ä_ff = −x⁗_d`, and the heading `b1d` from the
    /// yaw, projected orthogonally to `b3d = a_ff/‖a_ff‖`.
    ///
    /// # Errors
    /// [`ControlError::NonFinite`] for a non-finite entry,
    /// [`ControlError::DegenerateFlatOutputs`] in free fall (`‖a_ff‖ ≤ √ε`) or when the yaw
    /// direction is parallel to `b3d` (`‖b3d × c‖ ≤ √ε`).
    ///
    /// # Example
    /// ```
    /// use vtol_control::{ControlError, FlatOutputs, TrackingReference};
    /// use vtol_dynamics::VehicleParams;
    /// use vtol_so3::Vector3;
    ///
    /// let params = VehicleParams::<f64>::paper();
    /// // Accelerating north at 1 m/s² with the nose east (yaw 90°): a_ff = g e3 − ẍ_d.
    /// let flat = FlatOutputs {
    ///     acceleration: Vector3::new(1.0, 0.0, 0.0),
    ///     ..FlatOutputs::hover(Vector3::zeros(), std::f64::consts::FRAC_PI_2)
    /// };
    /// let r = TrackingReference::from_flat(&params, &flat)?;
    /// assert_eq!(r.feedforward, Vector3::new(-1.0, 0.0, 10.0));
    /// assert!(r.heading.y > 0.99 && r.heading.dot(&r.feedforward).abs() < 1e-12);
    /// // Free fall (ẍ_d = g e3) has no thrust direction.
    /// let falling = FlatOutputs { acceleration: Vector3::new(0.0, 0.0, 10.0), ..flat };
    /// assert!(matches!(
    ///     TrackingReference::from_flat(&params, &falling),
    ///     Err(ControlError::DegenerateFlatOutputs { .. })
    /// ));
    /// # Ok::<(), ControlError>(())
    /// ```
    pub fn from_flat(
        params: &VehicleParams<T>,
        flat: &FlatOutputs<T>,
    ) -> Result<Self, ControlError> {
        if !flat.is_finite() {
            return Err(ControlError::NonFinite {
                what: "flat outputs",
            });
        }
        let Frame { a_ff, b1, .. } = frame(params, flat)?;
        Ok(Self {
            position: flat.position,
            velocity: flat.velocity,
            feedforward: a_ff.value,
            feedforward_dot: a_ff.dot,
            feedforward_ddot: a_ff.ddot,
            heading: b1.value,
            heading_dot: b1.dot,
            heading_ddot: b1.ddot,
        })
    }
}

impl<T: RealField + Copy> FlatOutputs<T> {
    /// The leader (2) that flies these flat outputs exactly, in closed form: its state
    /// `(p, v, R, ω)` and inputs `(f, ḟ, f̈, τ)` for the vehicle `params`.
    ///
    /// `R = [b1d, b2d, b3d]` (the frame of [`TrackingReference::from_flat`], so the
    /// reference [`TrackingReference::from_leader`] makes of the result is `from_flat`'s up
    /// to rounding); `f = m‖a_ff‖` with `ḟ`, `f̈` the rates of the norm, so that
    /// `v̇ = g e3 − (f/m) R e3 = ẍ_d` (2); `ω = (b3·ḃ2, b1·ḃ3, b2·ḃ1)`, the vee of
    /// `RᵀṘ`, and `ω̇ = (ḃ3·ḃ2 + b3·b̈2, ḃ1·ḃ3 + b1·b̈3, ḃ2·ḃ1 + b2·b̈1)`, the vee of
    /// `ṘᵀṘ + RᵀR̈`; `τ = J ω̇ − (J ω) × ω` inverts (1)'s rotational dynamics. Errors as
    /// [`TrackingReference::from_flat`].
    pub fn leader(
        &self,
        params: &VehicleParams<T>,
    ) -> Result<(VehicleState<T>, LeaderInputs<T>), ControlError> {
        if !self.is_finite() {
            return Err(ControlError::NonFinite {
                what: "flat outputs",
            });
        }
        let Frame {
            thrust, b1, b2, b3, ..
        } = frame(params, self)?;
        let rate = Vector3::new(
            b3.value.dot(&b2.dot),
            b1.value.dot(&b3.dot),
            b2.value.dot(&b1.dot),
        );
        let accel = Vector3::new(
            b3.dot.dot(&b2.dot) + b3.value.dot(&b2.ddot),
            b1.dot.dot(&b3.dot) + b1.value.dot(&b3.ddot),
            b2.dot.dot(&b1.dot) + b2.value.dot(&b1.ddot),
        );
        let j_w = params.inertia_mul(&rate);
        let torque = params.inertia_mul(&accel) - j_w.cross(&rate);
        let attitude = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[
            b1.value, b2.value, b3.value,
        ]));
        let m = params.mass();
        Ok((
            VehicleState {
                position: self.position,
                velocity: self.velocity,
                attitude,
                angular_velocity: rate,
            },
            LeaderInputs {
                thrust: m * thrust.value,
                thrust_dot: m * thrust.dot,
                thrust_ddot: m * thrust.ddot,
                torque,
            },
        ))
    }
}

/// The thrust acceleration `a_ff = g e3 − ẍ_d` with its norm, and the reference frame
/// `(b1d, b2d, b3d)` of flat outputs, as jets (see the [module docs](crate::flat)).
struct Frame<T: RealField + Copy> {
    a_ff: Jet3<T>,
    thrust: ScalarJet<T>,
    b1: Jet3<T>,
    b2: Jet3<T>,
    b3: Jet3<T>,
}

/// The [`Frame`] of `flat`, with the checks of [`TrackingReference::from_flat`] except
/// finiteness.
fn frame<T: RealField + Copy>(
    params: &VehicleParams<T>,
    flat: &FlatOutputs<T>,
) -> Result<Frame<T>, ControlError> {
    let g = params.gravity();
    let a_ff = Jet3::new(
        Vector3::new(
            -flat.acceleration.x,
            -flat.acceleration.y,
            g - flat.acceleration.z,
        ),
        -flat.jerk,
        -flat.snap,
    );
    let eps = min_norm::<T>();
    let n3 = a_ff
        .normalize(eps)
        .ok_or(ControlError::DegenerateFlatOutputs {
            what: "thrust acceleration g e3 - acceleration (free fall)",
            norm: to_f64(a_ff.value.norm()),
        })?;
    let b3 = n3.unit;
    let (s, c) = flat.yaw.sin_cos();
    let (w, w_dot) = (flat.yaw_rate, flat.yaw_acceleration);
    let dir = Vector3::new(c, s, T::zero());
    let perp = Vector3::new(-s, c, T::zero());
    let yaw_dir = Jet3::new(dir, perp * w, perp * w_dot - dir * (w * w));
    let b2_raw = b3.cross(&yaw_dir);
    let b2 = b2_raw
        .normalize(eps)
        .ok_or(ControlError::DegenerateFlatOutputs {
            what: "yaw direction parallel to the thrust axis",
            norm: to_f64(b2_raw.value.norm()),
        })?
        .unit;
    let b1 = b2.cross(&b3);
    Ok(Frame {
        a_ff,
        thrust: n3.norm,
        b1,
        b2,
        b3,
    })
}
