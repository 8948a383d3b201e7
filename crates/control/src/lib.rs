//! The coupled-attitude full-state tracking controller of Peng, Guo & Geng (2018),
//! Section III: a virtual control `F` (11) sets the thrust `f = m‖F‖` (12) and the thrust
//! axis of an intermediate attitude `R_c` (5)–(7), whose heading comes from the reference;
//! the torque (16) makes `R` track `R_c`. `ω_c`, `ω̇_c` are computed in closed form (no
//! finite differences), so one evaluation needs no torque and has no algebraic loop.
//!
//! [`Controller::evaluate_law`] gives what a vehicle flies and publishes (`f`, `τ`, `ḟ`,
//! `f̈`): the per-step entry point. [`Controller::evaluate`] runs the same law and adds the
//! diagnostics (`R_c`, `E`, `Ψ`, the Lyapunov values (14), (19), ...).
//!
//! Conventions as in `vtol-dynamics`: inertial z axis down, gravity `+g e3`, thrust along
//! `−R e3`, body-frame `ω` and `τ`, SI units. Errata followed (docs/errata.md): 2 (hat
//! of `e_ω` in (16)), 6 (`E = R_cᵀR` also for a set point), 7 (own gyroscopic term), 9
//! (`‖F‖` guarded).
//!
//! `no_std`: disable the default `std` feature and enable `libm`.
//!
//! # Typical use
//! A follower 1 m north of a leader hovering at 10 m altitude (z down):
//!
//! ```
//! use vtol_control::{Controller, Gains, TrackingReference};
//! use vtol_dynamics::{LeaderInputs, VehicleParams, VehicleState};
//! use vtol_so3::{Rotation3, Vector3};
//!
//! let params = VehicleParams::<f64>::paper(); // 4.34 kg, g = 10 m/s²
//! // Assumption 1 and Theorem 1: f_min = 43 N > m(k1 + k2) = 34.72 N.
//! let law = Controller::new(params, Gains::paper(), 43.0)?;
//! let leader = VehicleState::at_rest(Vector3::new(0.0, 0.0, -10.0), Rotation3::identity());
//! let hover = LeaderInputs { thrust: 43.4, thrust_dot: 0.0, thrust_ddot: 0.0, torque: Vector3::zeros() };
//! let reference = TrackingReference::from_leader(&params, &leader, &hover);
//! let me = VehicleState::at_rest(Vector3::new(1.0, 0.0, -10.0), Rotation3::identity());
//! let out = law.evaluate(&me, &reference)?; // (f, τ) of (12), (16) and the diagnostics
//! assert!(out.inputs.thrust > 0.0 && out.diagnostics.v_p > 0.0);
//! // The per-step path: the same law without the diagnostics.
//! assert_eq!(law.evaluate_law(&me, &reference)?.inputs, out.inputs);
//! # Ok::<(), vtol_control::ControlError>(())
//! ```
//!
//! Paper: X. Peng, K. Guo, Z. Geng, "Full State Tracking and Formation Control for
//! Under-Actuated VTOL UAVs", *IEEE Access* 7 (2019), DOI
//! [10.1109/ACCESS.2018.2889370](https://doi.org/10.1109/ACCESS.2018.2889370).
#![no_std]
#![warn(missing_docs)]

#[cfg(feature = "std")]
extern crate std;

#[cfg(feature = "alloc")]
extern crate alloc;

mod any_law;
mod controller;
pub mod design;
pub mod disturbance;
mod error;
pub mod flat;
mod gains;
pub mod heading;
pub mod intermediate;
pub mod jet;
mod law;
pub mod lee;
pub mod presets;
mod reference;
mod rotor;
pub mod trajectory;

pub use any_law::{AnyLaw, AnyOutput};
pub use controller::{ControlOutput, Controller, Diagnostics, LawOutput};
pub use error::ControlError;
pub use flat::FlatOutputs;
pub use gains::{AttitudeGains, Gains};
pub use heading::{HeadingMode, HeadingReference, HeadingState, HybridHeading};
pub use intermediate::{HEADING_FALLBACK_THRESHOLD, IntermediateAttitude};
pub use jet::{Jet3, Normalized, ScalarJet};
pub use law::TrackingLaw;
pub use lee::{LeeController, LeeDiagnostics, LeeFeedback, LeeGains, LeeOutput};
pub use reference::{SET_POINT_TILT_TOLERANCE, TrackingReference};
pub use trajectory::{Trajectory, TrajectoryError};

/// The README's example, run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
