//! One follower of a leader-follower VTOL formation, after Peng, Guo & Geng, "Full State
//! Tracking and Formation Control for Under-Actuated VTOL UAVs", IEEE Access 7 (2019),
//! DOI [10.1109/ACCESS.2018.2889370](https://doi.org/10.1109/ACCESS.2018.2889370),
//! Section IV: what one vehicle runs each control period, without a simulator's
//! scheduling of the fleet.
//!
//! - [`Message`]: what a parent publishes (Algorithm 1, step 2's inputs).
//! - [`weights`]: the `λ` check of (28) and one follower's `γ` (30), [`gamma_row`].
//! - [`virtual_leader`](mod@virtual_leader): the virtual leader (26)–(32) from the parents'
//!   messages.
//! - [`Follower`]: Algorithm 1, steps 2–7, over any single-vehicle law implementing
//!   [`vtol_control::TrackingLaw`] (the paper's [`vtol_control::Controller`] by default).
//!
//! Conventions as in `vtol-dynamics`: inertial z down, gravity `+g e₃`, thrust along
//! `−R e₃`, body-frame `ω` and `τ`, SI units. `no_std`: disable the default `std` feature
//! and enable `libm`; `serde` (optional) derives the messages' and virtual leader's serde.
//!
//! One follower behind a hovering leader, at 2 m north of it:
//!
//! ```
//! use nalgebra::{Rotation3, Vector3};
//! use vtol_control::{Controller, Gains};
//! use vtol_dynamics::{VehicleParams, VehicleState};
//! use vtol_follower::{Follower, KinematicsMode, Message};
//!
//! let params = VehicleParams::<f64>::paper();
//! let law = Controller::new(params, Gains::paper(), 43.3).unwrap();
//! let offset = Vector3::new(2.0, 0.0, 0.0);
//! let follower = Follower::new(law, offset, KinematicsMode::Paper).unwrap();
//!
//! // The leader hovers at the origin (f = m g) and publishes its message.
//! let hover = params.mass() * params.gravity();
//! let leader = Message {
//!     state: VehicleState::at_rest(Vector3::zeros(), Rotation3::identity()),
//!     offset: Vector3::zeros(),
//!     thrust: hover,
//!     thrust_dot: 0.0,
//!     thrust_ddot: 0.0,
//!     torque: Vector3::zeros(),
//! };
//! // The follower sits at its slot: its virtual leader is the leader (Lemma 5) and the
//! // law hovers it, f = m g.
//! let me = VehicleState::at_rest(offset, Rotation3::identity());
//! let out = follower.step(&me, [&leader].into_iter(), &[1.0], &[1.0]).unwrap();
//! assert_eq!(out.virtual_leader.position, Vector3::zeros());
//! assert!((out.law.inputs.thrust - hover).abs() < 1e-9);
//! // What it publishes to its own children.
//! let sent = follower.message(&me, &out.law);
//! assert_eq!(sent.offset, offset);
//! ```
#![no_std]
#![warn(missing_docs)]

#[cfg(any(feature = "std", test))]
extern crate std;

mod follower;
pub mod message;
pub mod thrust_floor;
pub mod virtual_leader;
pub mod weights;

pub use follower::{Follower, FollowerError, FollowerOutput};
pub use message::Message;
pub use thrust_floor::ThrustFloor;
pub use virtual_leader::{
    KinematicsMode, ParentTerms, ParentView, Published, VirtualLeader, VirtualLeaderError,
    virtual_leader, virtual_leader_from,
};
pub use weights::{DEFAULT_LAMBDA, WeightError, check_lambda, gamma_row};

/// The README's example, run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
