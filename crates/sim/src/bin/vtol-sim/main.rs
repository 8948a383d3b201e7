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

use std::process::ExitCode;

use clap::Parser;
use vtol_sim::animate::AnimationOptions;
use vtol_sim::scenario::{FigureKind, ImageFormat};

use cli::{Cli, Command};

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
    ($($t:tt)*) => { $crate::write_stdout(format_args!($($t)*)) };
}

/// `println!` that exits quietly on a closed stdout (see [`write_stdout`]).
macro_rules! outln {
    ($($t:tt)*) => { $crate::write_stdout(format_args!("{}\n", format_args!($($t)*))) };
}

// The modules come after the macros, which they use (macros are scoped textually).
mod args;
mod cli;
mod monte_carlo;
mod redraw;
mod run;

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
        Command::Run { scenario, out } => run::run(scenario, out.as_deref(), cli.quiet),
        Command::Validate { scenario } => run::validate(scenario, cli.quiet),
        Command::Plot {
            run_dir,
            figures,
            formats,
            size,
            to,
        } => {
            let figures: Vec<FigureKind> = figures.iter().map(|&f| f.into()).collect();
            let formats: Vec<ImageFormat> = formats.iter().map(|&f| f.into()).collect();
            redraw::plot(run_dir, &figures, &formats, *size, to.as_deref(), cli.quiet)
        }
        Command::Sweep { scenario, options } => monte_carlo::sweep(scenario, options, cli.quiet),
        Command::Animate {
            run_dir,
            fps,
            duration,
            size,
            out,
            still,
        } => redraw::animate(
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
        Command::Merge { shards, out } => monte_carlo::merge(shards, out, cli.quiet),
        Command::Sample {
            scenario,
            seed,
            index,
            out,
        } => monte_carlo::sample(scenario, *seed, *index, out.as_deref(), cli.quiet),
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
