//! The Monte Carlo subcommands: `sweep` (a sample set drawn around a scenario, whole or
//! one shard), `merge` (the shards' folders into the unsharded result) and `sample` (one
//! sample replayed with its full log).

use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use vtol_sim::Scenario;
use vtol_sim::sweep::{self, AttitudeSampling, Shard, SweepError, SweepPlan};

use crate::cli::SweepArgs;
use crate::{Failure, bad_input, failed};

fn sweep_failure(e: SweepError) -> Failure {
    if e.is_bad_input() {
        bad_input(e)
    } else {
        failed(e)
    }
}

/// `vtol-sim sweep PATH …`: the flags `o` override the scenario's `[sweep]` ranges.
pub(crate) fn sweep(path: &Path, o: &SweepArgs, quiet: bool) -> Result<(), Failure> {
    let (samples, seed, threads) = (o.samples, o.seed, o.threads);
    let shard = o.shard.unwrap_or(Shard::WHOLE);
    if threads == Some(0) {
        return Err(bad_input(
            "--threads 0: at least one worker thread is needed",
        ));
    }
    let mut s =
        Scenario::from_file(path).map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    let mut spec = s.sweep.clone().unwrap_or_default();
    if let Some(h) = o.position_box {
        spec.position_box_m = [h; 3];
    }
    if let Some(v) = o.velocity_range {
        spec.velocity_range_m_s = v;
    }
    if let Some(w) = o.rate_range {
        spec.angular_velocity_range_rad_s = w;
    }
    if let Some(m) = o.attitude_margin {
        spec.attitude_margin_deg = m;
    }
    if o.nominal_attitude {
        spec.attitude = AttitudeSampling::Nominal;
    }
    s.sweep = Some(spec);
    let plan = SweepPlan::new(s, seed, samples, shard)
        .map_err(sweep_failure)
        .map_err(|f| bad_input(format!("{}: {}", path.display(), f.message)))?;
    let dir = o.out.clone().unwrap_or_else(|| {
        let name = if shard == Shard::WHOLE {
            format!("{}-sweep", plan.scenario.name)
        } else {
            format!(
                "{}-sweep-{}-of-{}",
                plan.scenario.name, shard.index, shard.count
            )
        };
        Path::new("out").join(name)
    });
    let range = plan.range();
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(range.len() as u64);
        if let Ok(style) = ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} samples, eta {eta}",
        ) {
            b.set_style(style);
        }
        b
    };
    let started = Instant::now();
    let result = sweep::run_sweep(&plan, threads, &|_| bar.inc(1));
    bar.finish_and_clear();
    let outcomes = result.map_err(sweep_failure)?;
    let wall = started.elapsed().as_secs_f64();
    let summary = sweep::summarise(&plan, &outcomes);
    let files = sweep::write(&dir, &plan, &outcomes, &summary).map_err(sweep_failure)?;
    if !quiet {
        out!("{}", summary.text());
        outln!(
            "wall time {wall:.2} s ({:.3} s per sample); wrote {} files to {}",
            wall / range.len().max(1) as f64,
            files.len(),
            dir.display()
        );
    }
    Ok(())
}

pub(crate) fn merge(shards: &[PathBuf], out: &Path, quiet: bool) -> Result<(), Failure> {
    let (summary, files) = sweep::merge_dirs(shards, out).map_err(sweep_failure)?;
    if !quiet {
        out!("{}", summary.text());
        outln!("wrote {} files to {}", files.len(), out.display());
    }
    Ok(())
}

pub(crate) fn sample(
    path: &Path,
    seed: u64,
    index: usize,
    out: Option<&Path>,
    quiet: bool,
) -> Result<(), Failure> {
    let s = Scenario::from_file(path).map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    let spec = s.sweep.clone().unwrap_or_default();
    let (scenario, run) = sweep::sample::replay(&s, &spec, seed, index)
        .map_err(|e| failed(format!("sample {index}: {e}")))?;
    let dir = out.map_or_else(
        || Path::new("out").join(format!("{}-sample-{index}", s.name)),
        Path::to_path_buf,
    );
    let written =
        vtol_sim::output::write_run(&dir, &scenario, &run.log, &run.summary).map_err(failed)?;
    if !quiet {
        out!("{}", run.summary.table());
        outln!("wrote {} files to {}", written.files.len(), dir.display());
    }
    Ok(())
}
