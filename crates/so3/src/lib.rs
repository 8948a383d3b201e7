//! Lie-group math on SO(3) for the vtol workspace, after X. Peng, K. Guo, Z. Geng, "Full
//! State Tracking and Formation Control for Under-Actuated VTOL UAVs", IEEE Access 7
//! (2019), DOI 10.1109/ACCESS.2018.2889370.
//!
//! Rotations are nalgebra's [`Rotation3`] at the API, so callers interoperate freely with
//! nalgebra and `UnitQuaternion`. Everything is generic over the scalar
//! `T: RealField + Copy` (tested with `f64` and `f32`).
//!
//! Conventions (Peng, Guo & Geng 2018, Section II): `hat(x) y = x × y`; a rotation `R` maps
//! body-frame vectors to the inertial frame (in the vtol crates the inertial z axis points
//! down); `exp`/`log` are the exponential map and its principal inverse; Euler angles are
//! Z-Y-X as in eq. (8).
//!
//! `no_std`: disable the default `std` feature and enable `libm` for targets without std.
//! The `serde` feature derives `Serialize`/`Deserialize` for [`AttitudeError`].
//!
//! ```
//! use vtol_so3::{Rotation3, Vector3, distance, exp, geodesic, log};
//!
//! // A rotation by 0.9 rad about a unit axis, and back to its rotation vector.
//! let omega = Vector3::new(0.3, -0.4, 0.0) * (0.9 / 0.5);
//! let r = exp(&omega);
//! assert!((log(&r) - omega).norm() < 1e-14);
//!
//! // log stays accurate next to π, where the naive acos-based formula loses digits.
//! let near_pi = Vector3::new(0.0, 0.6, 0.8) * (std::f64::consts::PI - 1e-7);
//! assert!((log(&exp(&near_pi)) - near_pi).norm() < 1e-12);
//!
//! // Eq. (27)'s step: 30 % of the way along the geodesic from `a` to `b`.
//! let a = Rotation3::<f64>::identity();
//! let g = geodesic(&a, &r, 0.3);
//! assert!((distance(&a, &g) - 0.3 * distance(&a, &r)).abs() < 1e-14);
//! ```
//!
//! Paper: X. Peng, K. Guo, Z. Geng, "Full State Tracking and Formation Control for
//! Under-Actuated VTOL UAVs", *IEEE Access* 7 (2019), DOI
//! [10.1109/ACCESS.2018.2889370](https://doi.org/10.1109/ACCESS.2018.2889370).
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

pub use attitude_error::{
    AttitudeError, attitude_error, attitude_error_vector, attitude_error_vector_unchecked,
};
pub use error::So3Error;
pub use euler::{from_euler, is_gimbal_lock, to_euler};
pub use exp_log::{angle, exp, exp_small, log};
pub use geodesic::{distance, geodesic};
pub use hat::{hat, vee, vee_antisymmetric};
pub use jacobian::{
    left_jacobian, left_jacobian_inv, right_jacobian, right_jacobian_derivative,
    right_jacobian_inv, right_jacobian_inv_mul, right_jacobian_inv_mul_small,
};
pub use projection::{check_rotation, nearest_rotation, rotation_from_matrix, rotation_tolerance};
pub use scalar::{all_finite, to_f64};

pub use nalgebra::{Matrix3, RealField, Rotation3, Vector3};

/// The README's example, run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
