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
    let text = include_str!("../scenarios/paper_set_point.toml");
    match vtol::sim::run_scenario_text(text, None, &mut |_| true) {
        Ok(job) => {
            print!("{}", job.run.summary.table());
            println!(
                "wrote {} files to {}/",
                job.written.files.len(),
                job.dir.display()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("paper_set_point: {e}");
            ExitCode::FAILURE
        }
    }
}
