//! Writing a finished run to disk: `scenario.toml` (the scenario as run), `log.csv`,
//! `summary.json` and the figures, each atomically (temporary sibling, then rename).

use std::path::{Path, PathBuf};

use crate::atomic::{replace_dir_atomic, write_atomic};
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

/// What [`write_run`] wrote.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Written {
    /// Every file, in the order written.
    pub files: Vec<PathBuf>,
}

/// Writes a finished run into `dir`, as the scenario's `output` table asks: the scenario
/// copy always, then the CSV log, the JSON summary and the figures. The folder appears
/// whole or not at all (written to a temporary sibling folder, then renamed): an earlier
/// run there is replaced only once the new one is complete, and none of its files (an
/// old `log.csv`) survive.
pub fn write_run(
    dir: &Path,
    scenario: &Scenario,
    log: &Log,
    summary: &Summary,
) -> Result<Written, OutputError> {
    let files = replace_dir_atomic(dir, SCENARIO_FILE, |tmp| fill(tmp, scenario, log, summary))?;
    Ok(Written { files })
}

fn fill(
    dir: &Path,
    scenario: &Scenario,
    log: &Log,
    summary: &Summary,
) -> Result<Vec<PathBuf>, OutputError> {
    let mut written = Vec::new();
    let text = scenario
        .to_toml_string()
        .map_err(|e| OutputError::Scenario(e.to_string()))?;
    let path = dir.join(SCENARIO_FILE);
    write_atomic(&path, text.as_bytes())?;
    written.push(path);
    if scenario.output.csv {
        let path = dir.join(LOG_FILE);
        write_atomic(&path, log.to_csv().as_bytes())?;
        written.push(path);
    }
    if scenario.output.summary {
        let path = dir.join(SUMMARY_FILE);
        let mut json = serde_json::to_string_pretty(summary)?;
        json.push('\n');
        write_atomic(&path, json.as_bytes())?;
        written.push(path);
    }
    let files = plot::draw_all(
        dir,
        &scenario.name,
        log,
        &scenario.output.figures,
        &scenario.output.formats,
    )?;
    written.extend(files);
    Ok(written)
}
