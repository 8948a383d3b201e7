//! The under-actuated VTOL UAV model of X. Peng, K. Guo, Z. Geng, "Full State Tracking and
//! Formation Control for Under-Actuated VTOL UAVs", IEEE Access 7 (2019), DOI
//! 10.1109/ACCESS.2018.2889370: eq. (1) / (25), its rotor mixer (Section II-A), Lie-group
//! integrators and the leader of eq. (2).
//!
//! Frames and units: the inertial frame has its z axis **down** (gravity is `+g e₃`); the
//! thrust `f` (N) acts along `−R e₃`; `R` maps body vectors to the inertial frame; `ω`
//! (rad/s) and `τ` (N·m) are in the body frame; positions in m, velocities in m/s.
//!
//! - Model: [`VehicleParams`], [`VehicleState`], [`Inputs`], [`rhs`] (eq. (1)),
//!   [`rhs_with_force`] (with an external force, for disturbance studies).
//! - Leader (eq. (2)): [`InputSchedule`] yielding [`LeaderInputs`] `(f, ḟ, f̈, τ)`;
//!   [`ConstantSchedule`], [`SinusoidalTorque`] (Section V-B), [`FnSchedule`].
//! - Actuation (Section II-A): [`QuadMixer`] and [`RotorCommand`]; for real airframes
//!   [`Allocator`] ("+", "X" or any four rotors, prioritised saturation, [`Allocation`])
//!   and a first-order rotor-speed lag [`MotorLag`].
//! - Integration on SO(3) × ℝ⁹: [`step`] (control evaluated at every stage), [`step_zoh`]
//!   (inputs held), `MultiStepper` (coupled vehicles, feature `alloc`),
//!   [`AdaptiveStepper`] (RKMK Dormand–Prince 5(4)). None of them allocates per step.
//!
//! ```
//! use vtol_dynamics::{Inputs, Method, VehicleParams, VehicleState, step};
//! use vtol_so3::{Rotation3, Vector3};
//!
//! let params = VehicleParams::<f64>::paper(); // m = 4.34 kg, J = diag(0.1, 0.2, 0.3)
//! let mut state = VehicleState::at_rest(Vector3::zeros(), Rotation3::identity());
//! // A law of your own, evaluated at every RK4 stage: hover thrust, damp the body rates.
//! let law = |_t: f64, s: &VehicleState<f64>| {
//!     let torque = -s.angular_velocity * 0.5;
//!     Ok::<_, core::convert::Infallible>(Inputs { thrust: 43.4, torque })
//! };
//! state.angular_velocity = Vector3::new(0.2, 0.0, 0.1);
//! for k in 0..1000 {
//!     state = step(Method::Rk4, &params, &state, f64::from(k) * 1e-3, 1e-3, law).unwrap();
//! }
//! assert!(state.angular_velocity.norm() < 0.2 && state.is_finite());
//! ```
#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

mod allocation;
mod error;
mod integrator;
mod leader;
mod mixer;
mod model;
mod motor;

pub use allocation::{Allocation, Allocator, MAX_ALLOCATION_CONDITION, Rotor, Saturation, Spin};
pub use error::{DynamicsError, StepError};
pub use integrator::{AdaptiveSolution, AdaptiveStep, AdaptiveStepper, Method, step, step_zoh};
#[cfg(feature = "alloc")]
pub use integrator::{MultiStepper, WithForce};
pub use leader::{ConstantSchedule, FnSchedule, InputSchedule, LeaderInputs, SinusoidalTorque};
pub use mixer::{QuadMixer, RotorCommand};
pub use model::{
    Inputs, LinearDrag, MIN_INERTIA_EIGEN_RATIO, StateDerivative, VehicleParams, VehicleState,
    all_finite_parts, rhs, rhs_with_force,
};
pub use motor::MotorLag;

/// The README's example, run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
