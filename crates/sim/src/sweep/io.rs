//! A sweep's folder on disk, written whole or not at all, and the merge of shard folders.
//!
//! Every sweep folder (whole sweep, shard, or merge) holds `scenario.toml` (the scenario
//! with the effective `[sweep]` table), `samples.csv` and `sweep.json`; a complete sweep
//! (shard `1/1` or a merge) also holds the figures. All files are first written to
//! temporaries in the folder and only renamed into place once every one of them is
//! complete, so a failure leaves the folder as it was.

use std::path::{Path, PathBuf};

use crate::atomic::{commit, discard, temp_sibling};
use crate::error::OutputError;
use crate::output::SCENARIO_FILE;
use crate::scenario::Scenario;
use crate::sweep::figures::{SweepFigure, draw_figure};
use crate::sweep::sample::SampleOutcome;
use crate::sweep::shard::Shard;
use crate::sweep::stats::SweepSummary;
use crate::sweep::table;
use crate::sweep::{MAX_SAMPLES, SweepError};

/// The per-sample CSV.
pub const SAMPLES_FILE: &str = "samples.csv";
/// The JSON summary.
pub const SWEEP_FILE: &str = "sweep.json";

fn io_err(path: &Path, source: std::io::Error) -> OutputError {
    OutputError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Files staged as temporaries, renamed into place by [`Staged::commit`] or removed when
/// dropped uncommitted; and the folder made for them, if any (removed on a signal until
/// the commit).
struct Staged(Vec<(PathBuf, PathBuf)>, Option<PathBuf>);

impl Staged {
    fn bytes(&mut self, path: PathBuf, bytes: &[u8]) -> Result<(), OutputError> {
        use std::io::Write;
        let tmp = temp_sibling(&path);
        self.0.push((tmp.clone(), path));
        let mut file = std::fs::File::create(&tmp).map_err(|e| io_err(&tmp, e))?;
        file.write_all(bytes)
            .and_then(|()| file.sync_all())
            .map_err(|e| io_err(&tmp, e))
    }

    fn commit(mut self) -> Result<Vec<PathBuf>, OutputError> {
        let mut done = Vec::new();
        // The renames happen together: a signal waits for them (see `crate::signals`).
        let _commit = crate::signals::commit_guard();
        let staged = std::mem::take(&mut self.0);
        for (i, (tmp, path)) in staged.iter().enumerate() {
            if let Err(e) = commit(tmp, path) {
                staged[i + 1..].iter().for_each(|(t, _)| discard(t));
                return Err(e);
            }
            done.push(path.clone());
        }
        if let Some(made) = self.1.take() {
            crate::signals::untrack(&made);
        }
        Ok(done)
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        for (tmp, _) in &self.0 {
            discard(tmp);
        }
    }
}

/// Writes a sweep folder: `scenario_text` as `scenario.toml`, the samples, the summary
/// and, for a complete sweep, the figures in the scenario's image formats. Returns the
/// files written.
pub(crate) fn write_sweep(
    dir: &Path,
    scenario: &Scenario,
    scenario_text: &str,
    outcomes: &[SampleOutcome],
    summary: &SweepSummary,
) -> Result<Vec<PathBuf>, OutputError> {
    // A folder made here is removed again on failure or if a signal interrupts the writing.
    let made = (!dir.exists()).then(|| dir.to_path_buf());
    std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
    if let Some(made) = &made {
        crate::signals::track(made);
    }
    let written = stage_all(
        dir,
        scenario,
        scenario_text,
        outcomes,
        summary,
        made.clone(),
    );
    if let (Some(made), Err(_)) = (&made, &written) {
        let _ = std::fs::remove_dir(made);
        crate::signals::untrack(made);
    }
    written
}

fn stage_all(
    dir: &Path,
    scenario: &Scenario,
    scenario_text: &str,
    outcomes: &[SampleOutcome],
    summary: &SweepSummary,
    made: Option<PathBuf>,
) -> Result<Vec<PathBuf>, OutputError> {
    let mut staged = Staged(Vec::new(), made);
    staged.bytes(dir.join(SCENARIO_FILE), scenario_text.as_bytes())?;
    staged.bytes(dir.join(SAMPLES_FILE), table::to_csv(outcomes).as_bytes())?;
    let mut json = serde_json::to_string_pretty(summary)?;
    json.push('\n');
    staged.bytes(dir.join(SWEEP_FILE), json.as_bytes())?;
    if summary.shard == Shard::WHOLE {
        for figure in SweepFigure::ALL {
            for &format in &scenario.output.formats {
                let path = dir.join(format!("{}.{}", figure.file_stem(), format.extension()));
                let tmp = temp_sibling(&path);
                staged.0.push((tmp.clone(), path.clone()));
                draw_figure(
                    &tmp,
                    figure,
                    format,
                    &scenario.name,
                    outcomes,
                    scenario.simulation.duration_s,
                )
                .map_err(|reason| OutputError::Plot {
                    path: path.display().to_string(),
                    reason,
                })?;
            }
        }
    }
    staged.commit()
}

/// The most bytes of a `sweep.json` read back (its per-sample errors included).
pub const MAX_SWEEP_JSON_BYTES: u64 = 256 << 20;

/// One shard folder read back.
#[derive(Debug, Clone)]
pub(crate) struct ShardDir {
    /// The folder.
    pub dir: PathBuf,
    /// `scenario.toml` as written.
    pub scenario_text: String,
    /// `sweep.json`.
    pub summary: SweepSummary,
    /// `samples.csv`.
    pub outcomes: Vec<SampleOutcome>,
}

/// Reads a sweep folder (one shard or a whole sweep).
pub(crate) fn read_shard(dir: &Path) -> Result<ShardDir, SweepError> {
    // Each file is read within the size a sweep of MAX_SAMPLES samples writes.
    let read = |name: &str, limit: u64| {
        let path = dir.join(name);
        crate::bounded::read_to_string_at_most(&path, limit)
            .map_err(|e| SweepError::Merge(format!("cannot read {}: {e}", path.display())))
    };
    let scenario_text = read(SCENARIO_FILE, crate::bounded::MAX_SCENARIO_BYTES)?;
    let json = read(SWEEP_FILE, MAX_SWEEP_JSON_BYTES)?;
    let summary: SweepSummary = serde_json::from_str(&json)
        .map_err(|e| SweepError::Merge(format!("{}: {e}", dir.join(SWEEP_FILE).display())))?;
    let samples_limit = (MAX_SAMPLES as u64 + 1) * table::HEADER.len() as u64 * 40;
    let outcomes = table::from_csv(&read(SAMPLES_FILE, samples_limit)?)
        .map_err(|e| SweepError::Merge(format!("{}, {e}", dir.join(SAMPLES_FILE).display())))?;
    Ok(ShardDir {
        dir: dir.to_path_buf(),
        scenario_text,
        summary,
        outcomes,
    })
}

/// A merged sweep: the scenario text and every sample in order.
#[derive(Debug, Clone)]
pub(crate) struct Merged {
    /// `scenario.toml` of the shards (identical in all).
    pub scenario_text: String,
    /// The sweep's seed.
    pub seed: u64,
    /// All samples, in order.
    pub outcomes: Vec<SampleOutcome>,
}

/// Checks that `shards` are the complete set of shards of one sweep (same scenario and
/// ranges, seed, sample count and shard count; each shard once; each holding exactly its
/// samples) and concatenates them in sample order.
pub(crate) fn merge(mut shards: Vec<ShardDir>) -> Result<Merged, SweepError> {
    let bad = |m: String| Err(SweepError::Merge(m));
    let Some(first) = shards.first() else {
        return bad("no shard folders given".into());
    };
    let (seed, samples, count) = (
        first.summary.seed,
        first.summary.samples,
        first.summary.shard.count,
    );
    let first_dir = first.dir.display().to_string();
    // Counts from a file: bounded before any loop or allocation over them.
    if samples == 0 || samples > MAX_SAMPLES {
        return bad(format!(
            "{first_dir}: a sweep of {samples} samples (1 to MAX_SAMPLES = {MAX_SAMPLES})"
        ));
    }
    if count == 0 || count > samples {
        return bad(format!(
            "{first_dir}: a {count}-way split of {samples} samples (1 to {samples} shards)"
        ));
    }
    let first_text = first.scenario_text.clone();
    for s in &shards {
        let d = s.dir.display();
        if s.scenario_text != first_text {
            return bad(format!(
                "{d}: scenario.toml differs from {first_dir}'s: not the same scenario and \
                 sweep ranges"
            ));
        }
        let m = &s.summary;
        if m.seed != seed {
            return bad(format!(
                "{d}: seed {} differs from {first_dir}'s {seed}",
                m.seed
            ));
        }
        if m.samples != samples {
            return bad(format!(
                "{d}: a sweep of {} samples, {first_dir} of {samples}",
                m.samples
            ));
        }
        if m.shard.count != count {
            return bad(format!(
                "{d}: shard {} of a {}-way split, {first_dir} of a {count}-way split",
                m.shard, m.shard.count
            ));
        }
        if m.shard.index == 0 || m.shard.index > count {
            return bad(format!("{d}: shard {} is not K/N with 1 ≤ K ≤ N", m.shard));
        }
        let range = m.shard.range(samples);
        let held = s.outcomes.iter().map(|o| o.sample);
        if !held.eq(range.clone()) || m.count != s.outcomes.len() {
            return bad(format!(
                "{d}: samples.csv does not hold exactly samples {}..{} of shard {}",
                range.start, range.end, m.shard
            ));
        }
    }
    shards.sort_by_key(|s| s.summary.shard.index);
    for pair in shards.windows(2) {
        if let [a, b] = pair
            && a.summary.shard.index == b.summary.shard.index
        {
            return bad(format!(
                "shard {} given twice ({} and {})",
                a.summary.shard,
                a.dir.display(),
                b.dir.display()
            ));
        }
    }
    let missing: Vec<String> = (1..=count)
        .filter(|k| !shards.iter().any(|s| s.summary.shard.index == *k))
        .map(|k| format!("{k}/{count}"))
        .collect();
    if !missing.is_empty() {
        return bad(format!("missing shard(s) {}", missing.join(", ")));
    }
    let outcomes = shards.into_iter().flat_map(|s| s.outcomes).collect();
    Ok(Merged {
        scenario_text: first_text,
        seed,
        outcomes,
    })
}
