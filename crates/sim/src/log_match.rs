//! Whether a run folder's `log.csv` belongs to its `scenario.toml`: `plot` (and `animate`)
//! redraw a run from the two, so a log of another run (another vehicle count, horizon or
//! log rate) is refused, naming what differs, instead of drawing the wrong figures.

use std::path::Path;

use crate::error::OutputError;
use crate::log::{CSV_HEADER, Log};
use crate::scenario::Scenario;
use crate::scenario::check::MAX_LOG_ROWS;

/// Characters per CSV cell at most: Rust's shortest round-trip form of an `f64` takes at
/// most 24 (`-2.2250738585072014e-308`); the rest is slack for a separator and spaces.
const MAX_CELL_BYTES: u64 = 40;

/// The most bytes of any log a valid scenario writes ([`MAX_LOG_ROWS`] rows), the bound for
/// a log read without its scenario.
pub const MAX_LOG_CSV_BYTES: u64 =
    (MAX_LOG_ROWS as u64 + 1) * CSV_HEADER.len() as u64 * MAX_CELL_BYTES;

/// The log a run of a scenario writes: `agents` rows (leader and followers) at each of
/// `instants` instants, instant `j` at `t = (j · log_every) · step_s` (as the runner forms it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogShape {
    /// Agents, leader included (followers + 1).
    pub agents: usize,
    /// Logged instants, `t = 0` and `t = duration_s` included.
    pub instants: usize,
    /// Integrator steps between two logged instants.
    pub log_every: usize,
    /// The integrator step (s).
    pub step_s: f64,
}

impl LogShape {
    /// The shape of the log a run of `s` writes (`s` validated).
    pub fn of(s: &Scenario) -> Self {
        let sim = &s.simulation;
        let log_every = sim.log_every().max(1);
        Self {
            agents: s.follower_count() + 1,
            instants: sim.steps() / log_every + 1,
            log_every,
            step_s: sim.integrator.step_s,
        }
    }

    /// The time of instant `j` (s).
    pub fn time_of(&self, j: usize) -> f64 {
        (j.saturating_mul(self.log_every)) as f64 * self.step_s
    }

    /// An upper bound on the bytes of such a log's CSV (the most read of it).
    pub fn max_csv_bytes(&self) -> u64 {
        let cells = CSV_HEADER.len() as u64;
        let rows = (self.agents as u64).saturating_mul(self.instants as u64);
        rows.saturating_add(1)
            .saturating_mul(cells.saturating_mul(MAX_CELL_BYTES))
    }

    /// Ok when `log` has this shape; otherwise what differs, with both values.
    pub fn check(&self, log: &Log) -> Result<(), String> {
        if log.agents() != self.agents {
            return Err(format!(
                "it has {} agents (leader and {} followers), the scenario has {} followers",
                log.agents(),
                log.agents().saturating_sub(1),
                self.agents - 1
            ));
        }
        let last = self.time_of(self.instants - 1);
        if log.instants() != self.instants {
            let span = log
                .rows()
                .last()
                .map_or(String::new(), |r| format!(", up to t = {} s", r.t));
            return Err(format!(
                "it has {} instants{span}, the scenario's run logs {} (0 to {last} s every {} s)",
                log.instants(),
                self.instants,
                self.time_of(1)
            ));
        }
        for (k, row) in log.rows().iter().enumerate() {
            let j = k / self.agents;
            let t = self.time_of(j);
            // The runner forms t the same way, and the CSV keeps it bit for bit; the
            // tolerance only forgives a re-formatted log, far below one log period.
            if (row.t - t).abs() > 1e-9 * t.abs().max(1.0) {
                return Err(format!(
                    "line {}: t = {} s, the scenario's instant {j} is at {t} s \
                     (its log period is {} s)",
                    k + 2,
                    row.t,
                    self.time_of(1)
                ));
            }
        }
        Ok(())
    }
}

/// Reads `path` (a run folder's `log.csv`) for the run of `s`: refused when `s` writes no
/// CSV log, when the file is larger than such a log can be, when it is malformed
/// ([`Log::from_csv`]), and when its agents or times differ from the run's
/// ([`LogShape::check`]).
///
/// # Errors
/// [`OutputError::Io`] for a read failure or an oversized file, [`OutputError::Csv`] for a
/// malformed log, [`OutputError::LogMismatch`] for a log of another run.
pub fn read_log_of(s: &Scenario, path: &Path) -> Result<Log, OutputError> {
    let name = path.display().to_string();
    let mismatch = |reason: String| OutputError::LogMismatch {
        path: name.clone(),
        reason,
    };
    if !s.output.csv {
        return Err(mismatch(
            "the scenario has output.csv = false, so its run wrote no log".into(),
        ));
    }
    let shape = LogShape::of(s);
    let limit = shape.max_csv_bytes();
    if std::fs::metadata(path).is_ok_and(|m| m.len() > limit) {
        return Err(mismatch(format!(
            "it holds more than {limit} bytes, more than the scenario's run ({} followers, \
             {} instants) writes",
            shape.agents - 1,
            shape.instants
        )));
    }
    // Bounded also for a file that grows or is not a regular file.
    let text =
        crate::bounded::read_to_string_at_most(path, limit).map_err(|source| OutputError::Io {
            path: name.clone(),
            source,
        })?;
    let log = Log::from_csv(&text, &name)?;
    shape.check(&log).map_err(mismatch)?;
    Ok(log)
}
