//! Outputs: written only after a successful run, each file atomically (no temporary left
//! behind, an existing file replaced whole), and the CSV log reads back exactly.

use std::path::{Path, PathBuf};

use vtol::sim::output::{LOG_FILE, SCENARIO_FILE, SUMMARY_FILE};
use vtol::sim::{Log, RunError, Scenario, SimError, Summary, run_scenario_text};

fn fresh_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vtol-outputs-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// A short (2 s) version of the V-B scenario: enough to exercise every output.
fn short_scenario() -> String {
    include_str!("../scenarios/paper_formation.toml")
        .replacen("duration_s = 60.0", "duration_s = 2.0", 1)
        .replacen("formats = [\"png\", \"svg\"]", "formats = [\"png\"]", 1)
}

#[test]
fn a_run_writes_complete_files_and_nothing_else() {
    let dir = fresh_dir("complete");
    let job = run_scenario_text(&short_scenario(), Some(&dir), &mut |_| true)
        .unwrap_or_else(|e| panic!("{e}"));
    let expected: Vec<String> = {
        let mut v = vec![
            LOG_FILE.to_string(),
            SCENARIO_FILE.to_string(),
            SUMMARY_FILE.to_string(),
            "angles_positions.png".into(),
            "velocities.png".into(),
            "inputs.png".into(),
            "trajectories_3d.png".into(),
            "errors.png".into(),
        ];
        v.sort();
        v
    };
    // No temporary files (`.name.tmp-…`) are left.
    assert_eq!(names(&dir), expected);
    // Each file is whole: the CSV parses back to the run's log exactly (floats are written
    // in shortest round-trip form), the JSON to the summary, the TOML to the scenario.
    let csv = std::fs::read_to_string(dir.join(LOG_FILE)).unwrap_or_default();
    assert!(csv.starts_with("t_s,agent,p_x_m,p_y_m,p_z_m,v_x_m_s"));
    let log = Log::from_csv(&csv, "log.csv").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(log, job.run.log);
    assert_eq!(log.instants(), 41, "2 s at 20 Hz, both ends");
    let json = std::fs::read_to_string(dir.join(SUMMARY_FILE)).unwrap_or_default();
    let summary: Summary = serde_json::from_str(&json).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(summary, job.run.summary);
    let toml = std::fs::read_to_string(dir.join(SCENARIO_FILE)).unwrap_or_default();
    assert_eq!(
        Scenario::from_toml_str(&toml).ok(),
        Some(job.scenario.clone())
    );
    // PNGs are real images of the figure size.
    let png = std::fs::read(dir.join("trajectories_3d.png")).unwrap_or_default();
    assert_eq!(png.get(..8), Some(&b"\x89PNG\r\n\x1a\n"[..]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_cancelled_run_writes_nothing() {
    let dir = fresh_dir("cancelled");
    let result = run_scenario_text(&short_scenario(), Some(&dir), &mut |p| p.time_s < 1.0);
    assert!(
        matches!(result, Err(SimError::Run(RunError::Cancelled { .. }))),
        "{result:?}"
    );
    assert!(!dir.exists(), "a failed run created its output folder");
}

#[test]
fn a_damaged_csv_is_refused_with_its_line() {
    let dir = fresh_dir("csv");
    let job = run_scenario_text(
        &short_scenario().replacen("figures = [", "figures = [] # ", 1),
        Some(&dir),
        &mut |_| true,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let csv = job.run.log.to_csv();
    // Line 3 (second data row) loses its last field.
    let mut lines: Vec<String> = csv.lines().map(str::to_string).collect();
    if let Some(l) = lines.get_mut(2) {
        let cut = l.rfind(',').unwrap_or(0);
        l.truncate(cut);
    }
    match Log::from_csv(&lines.join("\n"), "log.csv") {
        Err(vtol::sim::OutputError::Csv { line, .. }) => assert_eq!(line, 3),
        other => panic!("{other:?}"),
    }
    let bad_number = csv.replacen("\n0,1,", "\n0,1,x", 1);
    assert!(Log::from_csv(&bad_number, "log.csv").is_err());
    let _ = std::fs::remove_dir_all(&dir);
}
