//! vtol-sim: scenarios, runner, logs and figures for Section V of Peng, Guo & Geng (2018).
//!
//! A [`Scenario`] (TOML, plain data: [`scenario`]) describes the vehicles, gains, leader,
//! graph and integration settings; [`setup`] builds the `vtol_formation::Formation` from
//! it once per run (checking Theorem 1 through the controller and Lemma 4's domain);
//! [`runner`] steps it (Algorithm 1) and records every agent's state, inputs and errors;
//! [`output`] writes a CSV log, a JSON summary and the paper's figures (Figs. 5–8 and
//! 9–12, [`plot`]), each atomically (`atomic`); [`pipeline`] chains them; [`sweep`]
//! runs Monte Carlo studies. Imports go one way: `error` ← `scenario` ← `setup` ←
//! `runner` ← `pipeline`, and `atomic` ← `plot` ← `output` ← `pipeline`; nothing
//! imports `pipeline` or `sweep`.
//!
//! Paper: X. Peng, K. Guo, Z. Geng, "Full State Tracking and Formation Control for
//! Under-Actuated VTOL UAVs", *IEEE Access* 7 (2019), DOI
//! [10.1109/ACCESS.2018.2889370](https://doi.org/10.1109/ACCESS.2018.2889370).
#![warn(missing_docs)]

pub mod animate;
mod atomic;
pub mod bounded;
pub mod certificate;
pub mod curves;
pub mod error;
pub mod law_setup;
pub mod log;
pub mod log_match;
pub mod metrics;
pub mod output;
pub mod pipeline;
pub mod plot;
pub mod row_diagnostics;
pub mod runner;
pub mod scenario;
pub mod setup;
pub mod signals;
pub mod summary;
pub mod sweep;

pub use error::{OutputError, RunError, ScenarioError};
pub use log::{Log, LogRow};
pub use pipeline::{Job, SimError, run_example, run_scenario_text};
pub use runner::{Progress, Run, run, run_with_progress};
pub use scenario::Scenario;
pub use summary::{FollowerSummary, Summary};
pub use sweep::{SweepPlan, SweepSummary};

/// The README's example, run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
