//! Section V-B of Peng, Guo & Geng (2018): formation tracking of a flying leader by three
//! followers over the (assumed) Fig. 4 graph. Runs `scenarios/paper_formation.toml`,
//! writes `out/paper_formation/` (CSV log, JSON summary, Figs. 9–12 as PNG and SVG) and
//! prints the per-follower summary.
//!
//! ```text
//! cargo run --release --example paper_formation
//! ```

use std::process::ExitCode;

fn main() -> ExitCode {
    vtol::sim::run_example(
        "paper_formation",
        include_str!("../scenarios/paper_formation.toml"),
    )
}
