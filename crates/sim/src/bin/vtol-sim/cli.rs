//! The command line of `vtol-sim`: its subcommands and their flags (clap).

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use vtol_sim::sweep::Shard;

use crate::args::{FigureArg, FormatArg, parse_gif_size, parse_shard, parse_size};

#[derive(Parser)]
#[command(
    name = "vtol-sim",
    version,
    about = "Formation control of VTOL UAVs (Peng, Guo & Geng 2018): run, validate and plot scenarios"
)]
pub(crate) struct Cli {
    /// Print nothing but errors.
    #[arg(long, short, global = true)]
    pub(crate) quiet: bool,
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Subcommand)]
pub(crate) enum Command {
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
    /// and figures. The samples fly the scenario's laws (`controller`, per follower too);
    /// the draws do not depend on them, so one seed gives every law the same samples.
    Sweep {
        /// The scenario file (TOML).
        scenario: PathBuf,
        #[command(flatten)]
        options: SweepArgs,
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

/// The flags of `vtol-sim sweep`: the sample set, where to run it and where to write it,
/// and the overrides of the scenario's `[sweep]` ranges.
#[derive(Args)]
pub(crate) struct SweepArgs {
    /// Samples in the whole sweep.
    #[arg(long)]
    pub(crate) samples: usize,
    /// Seed: sample i draws from a generator keyed by (seed, i) only.
    #[arg(long)]
    pub(crate) seed: u64,
    /// Worker threads (default: one per core); results do not depend on it.
    #[arg(long)]
    pub(crate) threads: Option<usize>,
    /// Run only shard K of N (1-based, contiguous blocks of samples), or `auto`: the
    /// shard of this job from a Slurm job array (SLURM_ARRAY_TASK_ID/MIN/MAX/COUNT) or a
    /// Kubernetes Indexed Job (JOB_COMPLETION_INDEX with VTOL_SHARD_COUNT); combine the
    /// shard folders with `vtol-sim merge`.
    #[arg(long, value_name = "K/N|auto", value_parser = parse_shard)]
    pub(crate) shard: Option<Shard>,
    /// Output folder (default: out/<name>-sweep, or out/<name>-sweep-K-of-N).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Half-width of the position box on every axis, m (overrides sweep.position_box_m).
    #[arg(long)]
    pub(crate) position_box: Option<f64>,
    /// Velocity range ±, m/s (overrides sweep.velocity_range_m_s).
    #[arg(long)]
    pub(crate) velocity_range: Option<f64>,
    /// Body-rate range ±, rad/s (overrides sweep.angular_velocity_range_rad_s).
    #[arg(long)]
    pub(crate) rate_range: Option<f64>,
    /// Margin to the boundary of D, degrees (overrides sweep.attitude_margin_deg).
    #[arg(long)]
    pub(crate) attitude_margin: Option<f64>,
    /// Keep the scenario's attitudes instead of drawing them (sweep.attitude = "nominal").
    #[arg(long)]
    pub(crate) nominal_attitude: bool,
}
