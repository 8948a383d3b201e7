//! Monte Carlo sweeps (`vtol-sim sweep`, `vtol-sim merge`): many runs of one scenario from
//! initial conditions (and optionally gains, λ and graphs) drawn around it, each reduced
//! to a [`SampleOutcome`], summarised with a confidence interval ([`SweepSummary`]).
//!
//! - [`shard`] the `K/N` slice of a sweep one job runs (the ranges are the scenario's
//!   `[sweep]` table, [`crate::scenario::sweep`]);
//! - [`sample`] one sample's generator, draws and outcome;
//! - [`laws`] the followers' laws: `controller = "lee2010"` (or a per-follower mix) flies
//!   the very samples the paper's sweep of the scenario draws, so laws compare pair by
//!   pair;
//! - [`stats`] the Wilson interval, quantiles and the summary;
//! - [`table`] `samples.csv`;
//! - [`figures`] the histogram and scatter figures;
//! - [`io`] writing a sweep folder whole or not at all, and merging shards.
//!
//! Samples run in parallel (rayon). Each is a pure function of the scenario, the ranges,
//! the seed and its index, and results are gathered in index order, so the outputs are
//! byte-identical whatever the thread count and however the sweep is sharded.

pub mod figures;
pub mod io;
pub mod laws;
pub mod sample;
pub mod shard;
pub mod shard_env;
pub mod stats;
pub mod table;

use std::path::{Path, PathBuf};

use rayon::prelude::*;

pub use crate::scenario::sweep::{AttitudeSampling, LayeredGraphSpec, SweepSpec};
pub use sample::{SampleOutcome, run_sample};
pub use shard::Shard;
pub use stats::{Quantiles, SweepSummary, wilson_interval};

use crate::error::{OutputError, ScenarioError};
use crate::scenario::Scenario;

/// Any failure of a sweep or a merge.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The scenario (or its `[sweep]` table) was refused.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A sweep argument is out of range (`--samples`, `--threads`, `--shard`, ...).
    #[error("{0}")]
    Argument(String),
    /// The shard folders cannot be merged.
    #[error("merge: {0}")]
    Merge(String),
    /// The thread pool could not be started.
    #[error("cannot start {threads} worker threads: {reason}")]
    Threads {
        /// Threads asked for.
        threads: usize,
        /// The reason.
        reason: String,
    },
    /// Writing the outputs failed.
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl SweepError {
    /// True for bad input (scenario, arguments, shard folders), false for a failure.
    pub fn is_bad_input(&self) -> bool {
        matches!(self, Self::Scenario(_) | Self::Argument(_) | Self::Merge(_))
    }
}

/// The most samples of one sweep (all shards together): the outcomes are held in memory
/// (a few hundred bytes each) and merged in one process.
pub const MAX_SAMPLES: usize = 1_000_000;

/// The most worker threads of one sweep process (`--threads`).
pub const MAX_THREADS: usize = 1024;

/// A sweep to run: the scenario (whose `sweep` table holds the effective ranges), the
/// seed, the number of samples and the shard of them to run.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPlan {
    /// The scenario, `sweep` set to the ranges used.
    pub scenario: Scenario,
    /// The seed.
    pub seed: u64,
    /// Samples of the whole sweep, ≥ 1.
    pub samples: usize,
    /// The slice this job runs.
    pub shard: Shard,
}

impl SweepPlan {
    /// A plan; the ranges are `scenario.sweep` (or the defaults), stored back into it.
    pub fn new(
        mut scenario: Scenario,
        seed: u64,
        samples: usize,
        shard: Shard,
    ) -> Result<Self, SweepError> {
        if samples == 0 {
            return Err(SweepError::Argument(
                "--samples 0: a sweep needs at least one sample".into(),
            ));
        }
        if samples > MAX_SAMPLES {
            return Err(SweepError::Argument(format!(
                "--samples {samples}: more than MAX_SAMPLES = {MAX_SAMPLES}"
            )));
        }
        if shard.index == 0 || shard.index > shard.count {
            return Err(SweepError::Argument(format!(
                "--shard {shard}: expected K/N with 1 ≤ K ≤ N"
            )));
        }
        if shard.count > samples {
            return Err(SweepError::Argument(format!(
                "--shard {shard}: more shards than the {samples} samples"
            )));
        }
        let spec = scenario.sweep.clone().unwrap_or_default();
        spec.validate()?;
        // The nominal scenario must itself be runnable (Theorem 1's gains, Lemma 4's D;
        // under the paper's law too when a follower flies Lee's, as the draws are the
        // paper's): refuse it as bad input here rather than fail every sample.
        laws::check_runnable(&scenario)?;
        scenario.sweep = Some(spec);
        Ok(Self {
            scenario,
            seed,
            samples,
            shard,
        })
    }

    /// The effective ranges.
    pub fn spec(&self) -> SweepSpec {
        self.scenario.sweep.clone().unwrap_or_default()
    }

    /// The samples this plan runs.
    pub fn range(&self) -> std::ops::Range<usize> {
        self.shard.range(self.samples)
    }
}

/// Runs the plan's samples on `threads` worker threads (`None`: one per core), calling
/// `on_sample` as each finishes (from the workers, in any order). The outcomes come back
/// in sample order.
pub fn run_sweep(
    plan: &SweepPlan,
    threads: Option<usize>,
    on_sample: &(dyn Fn(&SampleOutcome) + Sync),
) -> Result<Vec<SampleOutcome>, SweepError> {
    let spec = plan.spec();
    let work = || {
        plan.range()
            .into_par_iter()
            .map(|i| {
                let o = run_sample(&plan.scenario, &spec, plan.seed, i);
                on_sample(&o);
                o
            })
            .collect::<Vec<_>>()
    };
    match threads {
        Some(0) => Err(SweepError::Argument(
            "--threads 0: at least one worker thread is needed".into(),
        )),
        Some(k) if k > MAX_THREADS => Err(SweepError::Argument(format!(
            "--threads {k}: more than MAX_THREADS = {MAX_THREADS}"
        ))),
        Some(k) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(k)
                .build()
                .map_err(|e| SweepError::Threads {
                    threads: k,
                    reason: e.to_string(),
                })?;
            Ok(pool.install(work))
        }
        None => Ok(work()),
    }
}

/// The summary of `outcomes` of `plan`.
pub fn summarise(plan: &SweepPlan, outcomes: &[SampleOutcome]) -> SweepSummary {
    SweepSummary::of(
        &plan.scenario.name,
        plan.seed,
        plan.samples,
        plan.shard,
        outcomes,
    )
}

/// Writes the outputs of a finished plan into `dir`; returns the files written.
pub fn write(
    dir: &Path,
    plan: &SweepPlan,
    outcomes: &[SampleOutcome],
    summary: &SweepSummary,
) -> Result<Vec<PathBuf>, SweepError> {
    let text = plan
        .scenario
        .to_toml_string()
        .map_err(|e| OutputError::Scenario(e.to_string()))?;
    Ok(io::write_sweep(
        dir,
        &plan.scenario,
        &text,
        outcomes,
        summary,
    )?)
}

/// Reads and validates the shard folders `dirs`, and writes the merged sweep into `out`
/// (exactly what the unsharded sweep writes). Nothing is written if any check fails.
pub fn merge_dirs(
    dirs: &[PathBuf],
    out: &Path,
) -> Result<(SweepSummary, Vec<PathBuf>), SweepError> {
    let shards = dirs
        .iter()
        .map(|d| io::read_shard(d))
        .collect::<Result<Vec<_>, _>>()?;
    let merged = io::merge(shards)?;
    let scenario = Scenario::from_toml_str(&merged.scenario_text)
        .map_err(|e| SweepError::Merge(format!("the shards' scenario.toml: {e}")))?;
    let summary = SweepSummary::of(
        &scenario.name,
        merged.seed,
        merged.outcomes.len(),
        Shard::WHOLE,
        &merged.outcomes,
    );
    let files = io::write_sweep(
        out,
        &scenario,
        &merged.scenario_text,
        &merged.outcomes,
        &summary,
    )?;
    Ok((summary, files))
}
