//! `vtol-sim`: run, validate and plot TOML scenarios of the vtol formation simulator.
//!
//! ```text
//! vtol-sim run scenarios/paper_formation.toml [--out DIR]
//! vtol-sim validate scenarios/paper_formation.toml
//! vtol-sim plot out/paper_formation
//! ```
//! Bad input exits with status 2 and one line on stderr naming the field and the reason;
//! a failed run or write exits with status 1. Nothing is written unless the run succeeded.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use vtol_sim::output::{LOG_FILE, SCENARIO_FILE};
use vtol_sim::plot::{FIGURE_SIZE, draw_figure_sized};
use vtol_sim::scenario::FigureKind;
use vtol_sim::{Log, Progress, Scenario, run_scenario_text};

#[derive(Parser)]
#[command(
    name = "vtol-sim",
    version,
    about = "Formation control of VTOL UAVs (Peng, Guo & Geng 2018): run, validate and plot scenarios"
)]
struct Cli {
    /// Print nothing but errors.
    #[arg(long, short, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario and write its CSV log, JSON summary and figures.
    Run {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Output folder (default: out/<scenario name>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Parse and validate a scenario without running it.
    Validate {
        /// The scenario file (TOML).
        scenario: PathBuf,
    },
    /// Redraw the figures of a finished run from its log.csv.
    Plot {
        /// The run folder (holding log.csv and scenario.toml).
        run_dir: PathBuf,
        /// Only these figures (e.g. `trajectories_3d`); default: the scenario's list.
        #[arg(long = "figure")]
        figures: Vec<String>,
        /// Image size in pixels, `WIDTHxHEIGHT` (default 1600x1100).
        #[arg(long)]
        size: Option<String>,
        /// Write the figures to this folder instead of the run folder.
        #[arg(long)]
        to: Option<PathBuf>,
    },
}

/// A failure: a one-line message and the exit status.
struct Failure {
    message: String,
    status: u8,
}

fn bad_input(message: impl std::fmt::Display) -> Failure {
    Failure {
        message: message.to_string(),
        status: 2,
    }
}

fn failed(message: impl std::fmt::Display) -> Failure {
    Failure {
        message: message.to_string(),
        status: 1,
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Run { scenario, out } => run(scenario, out.as_deref(), cli.quiet),
        Command::Validate { scenario } => validate(scenario, cli.quiet),
        Command::Plot {
            run_dir,
            figures,
            size,
            to,
        } => plot(run_dir, figures, size.as_deref(), to.as_deref(), cli.quiet),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            // One line: flatten any newline in a lower crate's message.
            eprintln!("vtol-sim: error: {}", f.message.replace('\n', " "));
            ExitCode::from(f.status)
        }
    }
}

fn validate(path: &Path, quiet: bool) -> Result<(), Failure> {
    let s = Scenario::from_file(path).map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    if !quiet {
        println!(
            "{}: valid ({} followers, {} edges, {} s at {} s steps)",
            path.display(),
            s.followers.len(),
            s.graph.edges.len(),
            s.simulation.duration_s,
            s.simulation.integrator.step_s
        );
    }
    Ok(())
}

fn run(path: &Path, out: Option<&Path>, quiet: bool) -> Result<(), Failure> {
    let text = std::fs::read_to_string(path)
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
        print!("{}", job.run.summary.table());
        println!(
            "wrote {} files to {}",
            job.written.files.len(),
            job.dir.display()
        );
    }
    Ok(())
}

fn parse_size(text: &str) -> Result<(u32, u32), Failure> {
    let parsed = text
        .split_once('x')
        .and_then(|(w, h)| Some((w.parse::<u32>().ok()?, h.parse::<u32>().ok()?)));
    match parsed {
        Some((w, h)) if (400..=8000).contains(&w) && (300..=8000).contains(&h) => Ok((w, h)),
        _ => Err(bad_input(format!(
            "--size {text}: expected WIDTHxHEIGHT with 400 ≤ WIDTH, 300 ≤ HEIGHT, both ≤ 8000"
        ))),
    }
}

fn parse_figure(name: &str) -> Result<FigureKind, Failure> {
    FigureKind::ALL
        .into_iter()
        .find(|k| k.file_stem() == name)
        .ok_or_else(|| {
            let names: Vec<&str> = FigureKind::ALL.iter().map(|k| k.file_stem()).collect();
            bad_input(format!(
                "--figure {name}: expected one of {}",
                names.join(", ")
            ))
        })
}

fn plot(
    dir: &Path,
    figures: &[String],
    size: Option<&str>,
    to: Option<&Path>,
    quiet: bool,
) -> Result<(), Failure> {
    let size = size.map(parse_size).transpose()?.unwrap_or(FIGURE_SIZE);
    let log_path = dir.join(LOG_FILE);
    let text = std::fs::read_to_string(&log_path)
        .map_err(|e| bad_input(format!("cannot read {}: {e}", log_path.display())))?;
    let log = Log::from_csv(&text, &log_path.display().to_string()).map_err(bad_input)?;
    let scenario_path = dir.join(SCENARIO_FILE);
    let s = Scenario::from_file(&scenario_path).map_err(bad_input)?;
    let kinds = if figures.is_empty() {
        s.output.figures.clone()
    } else {
        figures
            .iter()
            .map(|f| parse_figure(f))
            .collect::<Result<Vec<_>, _>>()?
    };
    let target = to.unwrap_or(dir);
    std::fs::create_dir_all(target)
        .map_err(|e| failed(format!("cannot create {}: {e}", target.display())))?;
    let mut count = 0;
    for &kind in &kinds {
        for &format in &s.output.formats {
            let path = target.join(format!("{}.{}", kind.file_stem(), format.extension()));
            draw_figure_sized(&path, &log, kind, format, &s.name, size).map_err(failed)?;
            count += 1;
        }
    }
    if !quiet {
        println!("wrote {count} figures to {}", target.display());
    }
    Ok(())
}
