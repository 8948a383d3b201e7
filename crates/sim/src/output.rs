//! Writing a finished run to disk: `scenario.toml` (the scenario as run), `log.csv`,
//! `summary.json` and the figures. Every file is written atomically: to a temporary file
//! in the same folder, then renamed over the target, so a reader never sees a half file
//! and a failure leaves the previous file (or none) in place.

use std::path::{Path, PathBuf};

use crate::error::OutputError;
use crate::log::Log;
use crate::plot;
use crate::scenario::Scenario;
use crate::summary::Summary;

/// File name of the CSV log in a run folder.
pub const LOG_FILE: &str = "log.csv";
/// File name of the JSON summary in a run folder.
pub const SUMMARY_FILE: &str = "summary.json";
/// File name of the scenario copy in a run folder.
pub const SCENARIO_FILE: &str = "scenario.toml";

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// A temporary sibling of `path`: same folder, hidden, unique to this process and call,
/// keeping the extension (image encoders choose the format by it).
pub(crate) fn temp_sibling(path: &Path) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("out");
    let ext = path.extension().and_then(|s| s.to_str()).unwrap_or("tmp");
    let name = format!(".{stem}.tmp-{}-{k}.{ext}", std::process::id());
    path.with_file_name(name)
}

/// Moves a finished temporary file over `path` (removing the temporary on failure).
pub(crate) fn commit(tmp: &Path, path: &Path) -> Result<(), OutputError> {
    std::fs::rename(tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(tmp);
        io_err(path)(e)
    })
}

/// Writes `bytes` to `path` atomically (temporary file in the same folder, fsync, rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    use std::io::Write;
    let tmp = temp_sibling(path);
    let result = (|| {
        let mut file = std::fs::File::create(&tmp)?;
        file.write_all(bytes)?;
        file.sync_all()
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io_err(path)(e));
    }
    commit(&tmp, path)
}

/// What [`write_run`] wrote.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Written {
    /// Every file, in the order written.
    pub files: Vec<PathBuf>,
}

/// Writes a finished run into `dir` (created if missing), as the scenario's `output`
/// table asks: the scenario copy always, then the CSV log, the JSON summary and the
/// figures.
pub fn write_run(
    dir: &Path,
    scenario: &Scenario,
    log: &Log,
    summary: &Summary,
) -> Result<Written, OutputError> {
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    let mut written = Written::default();
    let text = scenario
        .to_toml_string()
        .map_err(|e| OutputError::Scenario(e.to_string()))?;
    let path = dir.join(SCENARIO_FILE);
    write_atomic(&path, text.as_bytes())?;
    written.files.push(path);
    if scenario.output.csv {
        let path = dir.join(LOG_FILE);
        write_atomic(&path, log.to_csv().as_bytes())?;
        written.files.push(path);
    }
    if scenario.output.summary {
        let path = dir.join(SUMMARY_FILE);
        let mut json = serde_json::to_string_pretty(summary)?;
        json.push('\n');
        write_atomic(&path, json.as_bytes())?;
        written.files.push(path);
    }
    let files = plot::draw_all(
        dir,
        &scenario.name,
        log,
        &scenario.output.figures,
        &scenario.output.formats,
    )?;
    written.files.extend(files);
    Ok(written)
}
