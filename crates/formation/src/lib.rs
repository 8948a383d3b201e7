//! Leader-follower formation tracking of under-actuated VTOL UAVs over a directed acyclic
//! graph, after Peng, Guo & Geng, "Full State Tracking and Formation Control for
//! Under-Actuated VTOL UAVs", IEEE Access 7 (2019), DOI
//! [10.1109/ACCESS.2018.2889370](https://doi.org/10.1109/ACCESS.2018.2889370), Section IV:
//! the graph and its hierarchy (Assumption 2), the weights `λ` (28) and `γ` (30), and
//! Algorithm 1 for a whole fleet, with faults and disturbances.
//!
//! One follower's part — the messages parents publish, the geodesic virtual leader
//! (26)–(32), one follower's weights and its step — is the `no_std` crate
//! [`vtol_follower`], re-exported here ([`message`], [`virtual_leader`](mod@virtual_leader), [`weights`]).
//!
//! The modules, in the paper's words:
//! - [`config`](FormationConfig) / [`FormationError`]: what a formation is built from, and
//!   why it was refused;
//! - `follower_step`: Algorithm 1, steps 1–7, for one follower of the fleet; `parents`:
//!   how it reads its parents (one way, whatever the stepping);
//! - `schedule` (stage by stage, parallel levels) and `depth_first`: in which order the
//!   followers are evaluated within an integrator step;
//! - [`Link`] (`link`), parent loss (`loss`) and [`faults`]: what stands between a parent
//!   and a child;
//! - `records`: what each control period keeps for the accessors of [`Formation`].
//!
//! Conventions as in `vtol-dynamics`: inertial z down, gravity `+g e₃`, thrust along
//! `−R e₃`, body-frame `ω` and `τ`, SI units.
//!
//! # Typical use
//! The Section V-B formation (Fig. 4 graph, the paper's vehicles, gains and leader) for 5 s:
//!
//! ```
//! use vtol_formation::{Formation, flying_leader, paper};
//!
//! let followers = paper::FORMATION_FOLLOWERS.iter().map(|f| f.initial_state()).collect();
//! let offsets = paper::FORMATION_FOLLOWERS.iter().map(|f| f.offset()).collect();
//! let mut formation = Formation::new(flying_leader(paper::fig4_graph()?, followers, offsets))?;
//! // ‖p_i − (p_0 + d_i0)‖, the formation error of Theorem 2.
//! let error = |f: &Formation<f64>, i: usize| (f.states()[i].position - f.leader().position - f.offsets()[i]).norm();
//! let start = error(&formation, 1);
//! for _ in 0..500 {
//!     formation.step(0.01)?; // Algorithm 1 for every follower, RK4
//! }
//! assert!(error(&formation, 1) < start);
//! let thrust: Vec<f64> = formation.law_outputs().map(|o| o.inputs.thrust).collect();
//! assert!(thrust.iter().all(|&f| f > 0.0));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

mod actuation;
mod agent;
mod agents;
mod build;
pub mod certify;
mod compensation;
mod config;
mod depth_first;
mod error;
pub mod faults;
mod follower_laws;
mod follower_step;
pub mod formation;
pub mod graph;
mod leader;
mod link;
mod loss;
pub mod paper;
mod parents;
mod records;
mod rng;
mod schedule;
pub mod swarm;
pub mod weights;

pub use certify::{Certificate, CertifyConfig, CertifyError, FollowerCertificate, certify};
pub use compensation::Compensation;
pub use vtol_follower::{
    Follower, FollowerError, FollowerOutput, ThrustFloor, message, thrust_floor, virtual_leader,
};

pub use faults::{
    FaultConfig, FaultError, FaultEvent, FollowerStatus, ParentLoss, RotorLimits, SensorNoise, Wind,
};
pub use formation::{
    ControlMode, Formation, FormationConfig, FormationError, IdealLink, Link, hover_leader,
};
pub use graph::{Edge, Graph, GraphError, layered};
pub use message::Message;
pub use swarm::{flying_leader, layered_swarm};
pub use virtual_leader::{KinematicsMode, VirtualLeader, VirtualLeaderError};
pub use weights::{
    DEFAULT_LAMBDA, EdgeWeights, LambdaConfig, LambdaOverride, WeightError, gamma_row,
    gamma_weights, lambda_weights,
};

/// The README's example, run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
