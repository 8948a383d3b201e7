//! `vtol-sim validate` and `vtol-sim run`: one scenario checked, or run and written.

use std::path::Path;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use vtol_sim::{Progress, Scenario, run_scenario_text};

use crate::{Failure, bad_input, failed};

/// `vtol-sim validate PATH`: parsed, checked at `t0` and at the first step, with the
/// warnings of Assumption 1 and of the step size.
pub(crate) fn validate(path: &Path, quiet: bool) -> Result<(), Failure> {
    let s = Scenario::from_file(path).map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    // Theorem 1's gains, Lemma 4's domain and the first step, on the built formation.
    vtol_sim::law_setup::check_runnable(&s)
        .map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    // Assumption 1 at depth: a warning, with the numbers, where it is not certified.
    let report = vtol_sim::setup::build(&s)
        .and_then(|f| vtol_sim::certificate::report(&s, &f))
        .map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    for w in report.warnings() {
        eprintln!("vtol-sim: warning: {}: {w}", path.display());
    }
    // The step against the closed loop's linearised modes (`Scenario::step_warnings`).
    for w in s.step_warnings() {
        eprintln!("vtol-sim: warning: {}: {w}", path.display());
    }
    if !quiet {
        outln!(
            "{}: valid ({} followers, {} edges, {} s at {} s steps)",
            path.display(),
            s.followers.len(),
            s.graph.edges.len(),
            s.simulation.duration_s,
            s.simulation.integrator.step_s
        );
        // The per-level gains (when certified) and every follower's certified margin.
        for line in report.lines() {
            outln!("  {line}");
        }
    }
    Ok(())
}

/// `vtol-sim run PATH`: the run written whole to `out` (default `out/<name>`), with a
/// progress bar for runs longer than a second.
pub(crate) fn run(path: &Path, out: Option<&Path>, quiet: bool) -> Result<(), Failure> {
    let text =
        vtol_sim::bounded::read_to_string_at_most(path, vtol_sim::bounded::MAX_SCENARIO_BYTES)
            .map_err(|e| bad_input(format!("cannot read {}: {e}", path.display())))?;
    let started = Instant::now();
    let mut bar: Option<ProgressBar> = None;
    let mut progress = |p: Progress| {
        // Show a bar only for runs that last longer than a second.
        if !quiet && bar.is_none() && started.elapsed() > Duration::from_secs(1) {
            let b = ProgressBar::new(p.steps_total as u64);
            if let Ok(style) = ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} steps, eta {eta}",
            ) {
                b.set_style(style);
            }
            bar = Some(b);
        }
        if let Some(b) = &bar {
            b.set_position(p.steps_done as u64);
        }
        true
    };
    let result = run_scenario_text(&text, out, &mut progress);
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let job = result.map_err(|e| {
        if e.is_bad_input() {
            bad_input(format!("{}: {e}", path.display()))
        } else {
            failed(e)
        }
    })?;
    if !quiet {
        out!("{}", job.run.summary.table());
        outln!(
            "wrote {} files to {}",
            job.written.files.len(),
            job.dir.display()
        );
    }
    Ok(())
}
