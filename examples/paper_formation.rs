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
    let text = include_str!("../scenarios/paper_formation.toml");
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
            eprintln!("paper_formation: {e}");
            ExitCode::FAILURE
        }
    }
}
