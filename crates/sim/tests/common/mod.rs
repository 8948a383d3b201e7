//! Fixtures shared by vtol-sim's integration tests: the `vtol-sim` binary, fresh scratch
//! folders, and the shipped V-B scenario shortened for speed.
//!
//! Every test file that declares `mod common;` compiles its own copy of this module and
//! uses only a part of it, hence the `dead_code` allowance.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use vtol_sim::Scenario;
use vtol_sim::sweep::SweepPlan;

/// The shipped Section V-B scenario (60 s, RK4 at 1 ms, PNG and SVG figures).
pub const PAPER: &str = include_str!("../../../../scenarios/paper_formation.toml");

/// The `vtol-sim` binary of this build.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_vtol-sim"))
}

/// Runs `vtol-sim args…` to the end.
pub fn run(args: &[&str]) -> Output {
    bin().args(args).output().unwrap_or_else(|e| panic!("{e}"))
}

/// A path as a command-line argument (the scratch folders are UTF-8).
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap_or_default()
}

/// What a process wrote to stderr.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// An empty scratch folder `vtol-<suite>-<pid>-<tag>` in the temporary folder: removed
/// first if a previous run left it, then created.
pub fn fresh_dir(suite: &str, tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vtol-{suite}-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::create_dir_all(&dir);
    dir
}

/// The V-B scenario's text over `duration_s` at an RK4 step of `step_s`, its figure
/// formats replaced by `formats` (a TOML array, e.g. `["png"]` or `[]`).
pub fn paper_text(duration_s: f64, step_s: f64, formats: &str) -> String {
    let text = PAPER
        .replacen(
            "duration_s = 60.0",
            &format!("duration_s = {duration_s:?}"),
            1,
        )
        .replacen("step_s = 0.001", &format!("step_s = {step_s:?}"), 1)
        .replacen(
            "formats = [\"png\", \"svg\"]",
            &format!("formats = {formats}"),
            1,
        );
    // The shipped file still holds the keys replaced (a changed file must fail here).
    assert!(
        text.contains(&format!("duration_s = {duration_s:?}"))
            && text.contains(&format!("step_s = {step_s:?}"))
            && text.contains(&format!("formats = {formats}")),
        "paper_formation.toml no longer has the keys the tests shorten"
    );
    text
}

/// [`paper_text`] at a 5 ms step, parsed.
pub fn paper(duration_s: f64, formats: &str) -> Scenario {
    Scenario::from_toml_str(&paper_text(duration_s, 0.005, formats))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// `text` written to `dir/name`; the file's path.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    path
}

/// Sample `index` of `plan` replayed alone (`vtol-sim sample`): its stand-alone scenario
/// and its peak torque over the followers, to compare with the sweep's outcome.
pub fn replay(plan: &SweepPlan, index: usize) -> (Scenario, f64) {
    let (scenario, run) =
        vtol_sim::sweep::sample::replay(&plan.scenario, &plan.spec(), plan.seed, index)
            .unwrap_or_else(|e| panic!("{e}"));
    let peak = run
        .summary
        .followers
        .iter()
        .map(|f| f.peak_torque_n_m)
        .fold(0.0, f64::max);
    (scenario, peak)
}
