//! The whole job behind `vtol-sim run` and the examples: parse and validate a scenario,
//! run it, and only then write its outputs. A scenario that is refused, or a run that
//! fails, writes nothing.

use std::path::{Path, PathBuf};

use crate::error::{OutputError, RunError, ScenarioError};
use crate::output::{Written, write_run};
use crate::runner::{Progress, Run, simulate};
use crate::scenario::Scenario;
use crate::setup::build;

/// Any failure of [`run_scenario_text`].
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// Bad input: the scenario was refused.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The simulation failed.
    #[error(transparent)]
    Run(RunError),
    /// Writing the outputs failed.
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl From<RunError> for SimError {
    fn from(e: RunError) -> Self {
        match e {
            RunError::Scenario(e) => Self::Scenario(e),
            e => Self::Run(e),
        }
    }
}

impl SimError {
    /// True for bad input (the scenario), false for a failed run or write.
    pub fn is_bad_input(&self) -> bool {
        matches!(self, Self::Scenario(_))
    }
}

/// A finished job: the scenario, its run, where the outputs went.
#[derive(Debug, Clone)]
pub struct Job {
    /// The parsed scenario.
    pub scenario: Scenario,
    /// The run's log and summary.
    pub run: Run,
    /// The output folder.
    pub dir: PathBuf,
    /// The files written.
    pub written: Written,
}

/// The default output folder of a scenario: `out/<name>` under `root`.
pub fn default_out_dir(root: &Path, scenario: &Scenario) -> PathBuf {
    root.join("out").join(&scenario.name)
}

/// Parses and validates `text`, builds its formation (once), runs it and writes its
/// outputs into `out` (default `out/<name>` under the current folder). Nothing is written
/// unless parsing and the run succeed.
pub fn run_scenario_text(
    text: &str,
    out: Option<&Path>,
    progress: &mut dyn FnMut(Progress) -> bool,
) -> Result<Job, SimError> {
    let scenario = Scenario::from_toml_str(text)?;
    let run = if scenario.uses_lee() {
        simulate(&scenario, crate::law_setup::build(&scenario)?, progress)?
    } else {
        simulate(&scenario, build(&scenario)?, progress)?
    };
    let dir = out.map_or_else(|| Path::new("out").join(&scenario.name), Path::to_path_buf);
    let written = write_run(&dir, &scenario, &run.log, &run.summary)?;
    Ok(Job {
        scenario,
        run,
        dir,
        written,
    })
}

/// The front door of the shipped examples: runs a scenario's text into `out/<name>`,
/// prints the summary table and where the files went, or the error on stderr under
/// `label`. Returns the process exit code.
pub fn run_example(label: &str, text: &str) -> std::process::ExitCode {
    match run_scenario_text(text, None, &mut |_| true) {
        Ok(job) => {
            print!("{}", job.run.summary.table());
            println!(
                "wrote {} files to {}/",
                job.written.files.len(),
                job.dir.display()
            );
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{label}: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
