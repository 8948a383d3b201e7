//! Lie-group math on SO(3) for the vtol workspace.
//!
//! Rotations are nalgebra's [`Rotation3`] at the API, so callers interoperate freely with
//! nalgebra and `UnitQuaternion`. Everything is generic over the scalar
//! `T: RealField + Copy` (tested with `f64` and `f32`).
//!
//! Conventions (Peng, Guo & Geng 2018, Section II): `hat(x) y = x × y`; a rotation maps
//! body-frame vectors to the inertial frame; `exp`/`log` are the exponential map and its
//! principal inverse; Euler angles are Z-Y-X as in eq. (8).
//!
//! `no_std`: disable the default `std` feature and enable `libm` for targets without std.
#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "vtol-so3 needs either the `std` or the `libm` feature for floating-point functions"
);

mod attitude_error;
mod error;
mod euler;
mod exp_log;
mod geodesic;
mod hat;
mod jacobian;
mod projection;
mod scalar;

pub use attitude_error::{AttitudeError, attitude_error};
pub use error::So3Error;
pub use euler::{from_euler, is_gimbal_lock, to_euler};
pub use exp_log::{angle, exp, log};
pub use geodesic::{distance, geodesic};
pub use hat::{hat, vee, vee_antisymmetric};
pub use jacobian::{
    left_jacobian, left_jacobian_inv, right_jacobian, right_jacobian_derivative, right_jacobian_inv,
};
pub use projection::{nearest_rotation, rotation_from_matrix};
pub use scalar::{all_finite, to_f64};

pub use nalgebra::{Matrix3, RealField, Rotation3, Vector3};
