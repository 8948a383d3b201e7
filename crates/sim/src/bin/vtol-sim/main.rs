//! `vtol-sim`: run, validate and plot TOML scenarios of the vtol formation simulator.
//!
//! ```text
//! vtol-sim run scenarios/paper_formation.toml [--out DIR]
//! vtol-sim validate scenarios/paper_formation.toml
//! vtol-sim plot out/paper_formation
//! vtol-sim sweep scenarios/paper_formation.toml --samples 64 --seed 1 [--threads K]
//!     [--shard K/N|auto] [--out DIR]
//! vtol-sim merge out/a out/b ... --out DIR
//! vtol-sim sample out/paper_formation-sweep/scenario.toml --seed 1 --index 53
//! ```
//! Bad input exits with status 2 and one line on stderr naming the field and the reason;
//! a failed run or write exits with status 1. Nothing is written unless the run succeeded.

mod args;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use args::{FigureArg, FormatArg, parse_gif_size, parse_shard, parse_size};
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use vtol_sim::animate::{AnimationOptions, GIF_FILE, write_frame_png, write_gif};
use vtol_sim::output::{LOG_FILE, SCENARIO_FILE};
use vtol_sim::plot::{FIGURE_SIZE, draw_figure_sized};
use vtol_sim::scenario::{FigureKind, ImageFormat};
use vtol_sim::sweep::{self, AttitudeSampling, Shard, SweepError, SweepPlan};
use vtol_sim::{Log, Progress, Scenario, run_scenario_text};

/// Writes to stdout; a closed stdout (`vtol-sim … | head -0`) ends the process quietly with
/// status 0 instead of `println!`'s panic.
fn write_stdout(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|()| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("vtol-sim: error: cannot write to stdout: {e}");
        std::process::exit(1);
    }
}

/// `print!` that exits quietly on a closed stdout (see [`write_stdout`]).
macro_rules! out {
    ($($t:tt)*) => { write_stdout(format_args!($($t)*)) };
}

/// `println!` that exits quietly on a closed stdout (see [`write_stdout`]).
macro_rules! outln {
    ($($t:tt)*) => { write_stdout(format_args!("{}\n", format_args!($($t)*))) };
}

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
        /// Only these figures (repeat the flag for several); default: the scenario's list.
        #[arg(long = "figure", value_name = "FIGURE", value_enum)]
        figures: Vec<FigureArg>,
        /// Only these image formats (repeat for several); default: the scenario's list.
        #[arg(long = "format", value_name = "FORMAT", value_enum)]
        formats: Vec<FormatArg>,
        /// Image size in pixels, `WIDTHxHEIGHT` with 400 ≤ WIDTH ≤ 8000, 300 ≤ HEIGHT ≤ 8000
        /// (default 1600x1100).
        #[arg(long, value_name = "WIDTHxHEIGHT", value_parser = parse_size)]
        size: Option<(u32, u32)>,
        /// Write the figures to this folder instead of the run folder.
        #[arg(long)]
        to: Option<PathBuf>,
    },
    /// Draw an animated GIF of the formation in 3D from a finished run's log.csv
    /// (quadrotor crosses oriented by their attitude, trails, formation slots).
    Animate {
        /// The run folder (holding log.csv).
        run_dir: PathBuf,
        /// Frames per second (1–30).
        #[arg(long, default_value_t = 10)]
        fps: u32,
        /// Length of the GIF in seconds (the run is time-lapsed into it; 0.5–120).
        #[arg(long, default_value_t = 12.0)]
        duration: f64,
        /// Image size in pixels, `WIDTHxHEIGHT` (160–1920 × 120–1080).
        #[arg(long, value_name = "WIDTHxHEIGHT", default_value = "480x360", value_parser = parse_gif_size)]
        size: (u32, u32),
        /// Output file (default: RUN_DIR/formation.gif).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also write frame N (0-based) as a PNG still next to the GIF (`….png`).
        #[arg(long, value_name = "N")]
        still: Option<usize>,
    },
    /// Monte Carlo sweep: run N samples drawn around the scenario (ranges from its
    /// `[sweep]` table, overridden by the flags below) and write samples.csv, sweep.json
    /// and figures.
    Sweep {
        /// The scenario file (TOML).
        scenario: PathBuf,
        /// Samples in the whole sweep.
        #[arg(long)]
        samples: usize,
        /// Seed: sample i draws from a generator keyed by (seed, i) only.
        #[arg(long)]
        seed: u64,
        /// Worker threads (default: one per core); results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Run only shard K of N (1-based, contiguous blocks of samples), or `auto`: the
        /// shard of this job from a Slurm job array (SLURM_ARRAY_TASK_ID/MIN/MAX/COUNT) or a
        /// Kubernetes Indexed Job (JOB_COMPLETION_INDEX with VTOL_SHARD_COUNT); combine the
        /// shard folders with `vtol-sim merge`.
        #[arg(long, value_name = "K/N|auto", value_parser = parse_shard)]
        shard: Option<Shard>,
        /// Output folder (default: out/<name>-sweep, or out/<name>-sweep-K-of-N).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Half-width of the position box on every axis, m (overrides sweep.position_box_m).
        #[arg(long)]
        position_box: Option<f64>,
        /// Velocity range ±, m/s (overrides sweep.velocity_range_m_s).
        #[arg(long)]
        velocity_range: Option<f64>,
        /// Body-rate range ±, rad/s (overrides sweep.angular_velocity_range_rad_s).
        #[arg(long)]
        rate_range: Option<f64>,
        /// Margin to the boundary of D, degrees (overrides sweep.attitude_margin_deg).
        #[arg(long)]
        attitude_margin: Option<f64>,
        /// Keep the scenario's attitudes instead of drawing them (sweep.attitude = "nominal").
        #[arg(long)]
        nominal_attitude: bool,
    },
    /// Re-run one sample of a sweep with its full log, summary and figures (give the
    /// sweep folder's scenario.toml, which holds the ranges the sweep used).
    Sample {
        /// The scenario file (TOML), e.g. out/<name>-sweep/scenario.toml.
        scenario: PathBuf,
        /// The sweep's seed.
        #[arg(long)]
        seed: u64,
        /// The sample's index.
        #[arg(long)]
        index: usize,
        /// Output folder (default: out/<name>-sample-<index>).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Merge the folders of every shard of one sweep into the unsharded result.
    Merge {
        /// The shard folders (each written by `vtol-sim sweep --shard K/N`).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
    },
}

/// The flags of `sweep` that override the scenario's `[sweep]` table.
struct Overrides {
    position_box: Option<f64>,
    velocity_range: Option<f64>,
    rate_range: Option<f64>,
    attitude_margin: Option<f64>,
    nominal_attitude: bool,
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

/// Parses the command line; `--help` and `--version` print and exit 0, a usage error is
/// one stderr line and status 2 (like every other bad input).
fn parse_cli() -> Result<Cli, ExitCode> {
    match Cli::try_parse() {
        Ok(cli) => Ok(cli),
        Err(e) if !e.use_stderr() => {
            out!("{}", e.render());
            Err(ExitCode::SUCCESS)
        }
        Err(e) => {
            let text = e.render().to_string();
            let first = text.lines().next().unwrap_or_default();
            let first = first.strip_prefix("error: ").unwrap_or(first);
            // clap lists an enum flag's possible values on a later line: keep them.
            let values = text
                .lines()
                .map(str::trim)
                .find(|l| l.starts_with("[possible values"))
                .map_or(String::new(), |l| format!(" {l}"));
            eprintln!("vtol-sim: error: {first}{values} (see --help)");
            Err(ExitCode::from(2))
        }
    }
}

fn main() -> ExitCode {
    let cli = match parse_cli() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    // SIGINT/SIGTERM: remove the temporaries, exit 130/143 (outputs whole or absent).
    if let Err(e) = vtol_sim::signals::exit_cleanly_on_signals() {
        eprintln!("warning: no clean exit on signals: {e}");
    }
    let result = match &cli.command {
        Command::Run { scenario, out } => run(scenario, out.as_deref(), cli.quiet),
        Command::Validate { scenario } => validate(scenario, cli.quiet),
        Command::Plot {
            run_dir,
            figures,
            formats,
            size,
            to,
        } => {
            let figures: Vec<FigureKind> = figures.iter().map(|&f| f.into()).collect();
            let formats: Vec<ImageFormat> = formats.iter().map(|&f| f.into()).collect();
            plot(run_dir, &figures, &formats, *size, to.as_deref(), cli.quiet)
        }
        Command::Sweep {
            scenario,
            samples,
            seed,
            threads,
            shard,
            out,
            position_box,
            velocity_range,
            rate_range,
            attitude_margin,
            nominal_attitude,
        } => {
            let overrides = Overrides {
                position_box: *position_box,
                velocity_range: *velocity_range,
                rate_range: *rate_range,
                attitude_margin: *attitude_margin,
                nominal_attitude: *nominal_attitude,
            };
            sweep(
                scenario,
                *samples,
                *seed,
                *threads,
                shard.unwrap_or(Shard::WHOLE),
                out.as_deref(),
                &overrides,
                cli.quiet,
            )
        }
        Command::Animate {
            run_dir,
            fps,
            duration,
            size,
            out,
            still,
        } => animate(
            run_dir,
            &AnimationOptions {
                fps: *fps,
                duration_s: *duration,
                size: *size,
            },
            out.as_deref(),
            *still,
            cli.quiet,
        ),
        Command::Merge { shards, out } => merge(shards, out, cli.quiet),
        Command::Sample {
            scenario,
            seed,
            index,
            out,
        } => sample(scenario, *seed, *index, out.as_deref(), cli.quiet),
    };
    // A signal's handler is removing the outputs: its exit status ends the process.
    vtol_sim::signals::hold_if_interrupted();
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
    // Theorem 1's gains, Lemma 4's domain and the first step, on the built formation.
    vtol_sim::law_setup::check_runnable(&s)
        .map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    // Assumption 1 at depth: a warning, with the numbers, where it is not certified.
    let certificate = vtol_sim::setup::build(&s)
        .and_then(|f| vtol_sim::certificate::certificate(&s, &f))
        .map_err(|e| bad_input(format!("{}: {e}", path.display())))?;
    for w in certificate.warnings() {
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
    }
    Ok(())
}

fn run(path: &Path, out: Option<&Path>, quiet: bool) -> Result<(), Failure> {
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

fn animate(
    dir: &Path,
    options: &AnimationOptions,
    out: Option<&Path>,
    still: Option<usize>,
    quiet: bool,
) -> Result<(), Failure> {
    let log = read_run_log(dir)?;
    let path = out.map_or_else(|| dir.join(GIF_FILE), Path::to_path_buf);
    if let Some(n) = still {
        let png = path.with_extension("png");
        write_frame_png(&png, &log, options, n).map_err(|e| bad_input(e.to_string()))?;
        if !quiet {
            outln!("wrote {}", png.display());
        }
    }
    let started = Instant::now();
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(options.frames() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} frames {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let frames = write_gif(&path, &log, options, &mut |k, _| bar.set_position(k as u64))
        .map_err(|e| bad_input(e.to_string()))?;
    bar.finish_and_clear();
    if !quiet {
        outln!(
            "wrote {} ({frames} frames, {} fps) in {:.1} s",
            path.display(),
            options.fps,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// A run folder's log: checked against its scenario.toml when there is one
/// ([`vtol_sim::log_match`]), otherwise read within the largest log a scenario may write.
fn read_run_log(dir: &Path) -> Result<Log, Failure> {
    let log_path = dir.join(LOG_FILE);
    let scenario_path = dir.join(SCENARIO_FILE);
    if scenario_path.exists() {
        let s = Scenario::from_file(&scenario_path).map_err(bad_input)?;
        return vtol_sim::log_match::read_log_of(&s, &log_path).map_err(bad_input);
    }
    let limit = vtol_sim::log_match::MAX_LOG_CSV_BYTES;
    let text = vtol_sim::bounded::read_to_string_at_most(&log_path, limit)
        .map_err(|e| bad_input(format!("cannot read {}: {e}", log_path.display())))?;
    Log::from_csv(&text, &log_path.display().to_string()).map_err(bad_input)
}

fn plot(
    dir: &Path,
    figures: &[FigureKind],
    formats: &[ImageFormat],
    size: Option<(u32, u32)>,
    to: Option<&Path>,
    quiet: bool,
) -> Result<(), Failure> {
    let size = size.unwrap_or(FIGURE_SIZE);
    let scenario_path = dir.join(SCENARIO_FILE);
    let s = Scenario::from_file(&scenario_path).map_err(bad_input)?;
    // Only the log of this scenario's run (vehicles, horizon, log rate), read bounded.
    let log = vtol_sim::log_match::read_log_of(&s, &dir.join(LOG_FILE)).map_err(bad_input)?;
    let kinds = if figures.is_empty() {
        s.output.figures.clone()
    } else {
        figures.to_vec()
    };
    let formats = if formats.is_empty() {
        s.output.formats.clone()
    } else {
        formats.to_vec()
    };
    let target = to.unwrap_or(dir);
    std::fs::create_dir_all(target)
        .map_err(|e| failed(format!("cannot create {}: {e}", target.display())))?;
    let mut count = 0;
    for &kind in &kinds {
        for &format in &formats {
            let path = target.join(format!("{}.{}", kind.file_stem(), format.extension()));
            draw_figure_sized(&path, &log, kind, format, &s.name, size).map_err(failed)?;
            count += 1;
        }
    }
    if !quiet {
        outln!("wrote {count} figures to {}", target.display());
    }
    Ok(())
}

fn sweep_failure(e: SweepError) -> Failure {
    if e.is_bad_input() {
        bad_input(e)
    } else {
        failed(e)
    }
}

#[allow(clippy::too_many_arguments)]
fn sweep(
    path: &Path,
    samples: usize,
    seed: u64,
    threads: Option<usize>,
    shard: Shard,
    out: Option<&Path>,
    o: &Overrides,
    quiet: bool,
) -> Result<(), Failure> {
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
    let dir = out.map_or_else(
        || {
            let name = if shard == Shard::WHOLE {
                format!("{}-sweep", plan.scenario.name)
            } else {
                format!(
                    "{}-sweep-{}-of-{}",
                    plan.scenario.name, shard.index, shard.count
                )
            };
            Path::new("out").join(name)
        },
        Path::to_path_buf,
    );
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

fn merge(shards: &[PathBuf], out: &Path, quiet: bool) -> Result<(), Failure> {
    let (summary, files) = sweep::merge_dirs(shards, out).map_err(sweep_failure)?;
    if !quiet {
        out!("{}", summary.text());
        outln!("wrote {} files to {}", files.len(), out.display());
    }
    Ok(())
}

fn sample(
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
