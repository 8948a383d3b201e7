//! The under-actuated VTOL UAV model of Peng, Guo & Geng (2018), eq. (1) / (25), its rotor
//! mixer (Section II-A), Lie-group integrators and the leader of eq. (2).
//!
//! Frames and units: the inertial frame has its z axis **down** (gravity is `+g e₃`); the
//! thrust `f` (N) acts along `−R e₃`; `R` maps body vectors to the inertial frame; `ω`
//! (rad/s) and `τ` (N·m) are in the body frame; positions in m, velocities in m/s.
#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

mod error;
mod model;

pub use error::DynamicsError;
pub use model::{Inputs, StateDerivative, VehicleParams, VehicleState, rhs};
