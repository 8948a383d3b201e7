//! Section V-A of Peng, Guo & Geng (2018): set-point stabilisation of three followers
//! around a hovering leader over the (assumed) Fig. 4 graph. Runs `scenarios/paper_set_point.toml`,
//! writes `out/paper_set_point/` (CSV log, JSON summary, Figs. 5–8 as PNG and SVG) and
//! prints the per-follower summary.
//!
//! ```text
//! cargo run --release --example paper_set_point
//! ```

use std::process::ExitCode;

fn main() -> ExitCode {
    vtol::sim::run_example(
        "paper_set_point",
        include_str!("../scenarios/paper_set_point.toml"),
    )
}
