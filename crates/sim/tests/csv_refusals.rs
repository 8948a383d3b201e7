//! Hardening: `vtol-sim plot` of a log.csv holding NaN, and `vtol-sim merge` of a shard whose
//! samples.csv holds NaN, both exit with status 2 and one stderr line naming the file, the
//! line and the column, and write nothing. Also: `vtol-sim … | head -0` (a closed stdout)
//! exits quietly, without a panic message.

use std::path::{Path, PathBuf};
use std::process::Stdio;

mod common;

use common::{bin, run, s, stderr};

fn tmp(tag: &str) -> PathBuf {
    common::fresh_dir("csv-refusal", tag)
}

/// The V-B scenario shortened to 1 s at a 5 ms step, PNG only.
fn scenario(dir: &Path) -> PathBuf {
    common::write(dir, "sc.toml", &common::paper_text(1.0, 0.005, "[\"png\"]"))
}

/// Replaces cell `col` of line `line` (0-based, header = 0) of the CSV file at `path`.
fn poison(path: &Path, line: usize, col: usize, value: &str) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{e}"));
    let out: String = text
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k == line {
                let mut c: Vec<&str> = l.split(',').collect();
                c[col] = value;
                c.join(",") + "\n"
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    std::fs::write(path, out).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn plot_refuses_a_log_holding_nan_naming_line_and_column() {
    let dir = tmp("plot");
    let sc = scenario(&dir);
    let out = dir.join("run");
    let o = run(&["run", s(&sc), "--out", s(&out), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for (value, col, name) in [("NaN", 4, "p_z_m"), ("inf", 14, "f_n"), ("1..0", 32, "q_x")] {
        let log = out.join("log.csv");
        let original = std::fs::read_to_string(&log).unwrap_or_default();
        poison(&log, 3, col, value);
        let figs = dir.join(format!("figs-{col}"));
        let o = run(&["plot", s(&out), "--to", s(&figs)]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(
            e.contains("log.csv") && e.contains("line 4") && e.contains(name) && e.contains(value),
            "{e}"
        );
        assert_eq!(e.trim_end().lines().count(), 1, "{e}");
        assert!(!e.contains("panicked"), "{e}");
        let written = std::fs::read_dir(&figs).map(Iterator::count).unwrap_or(0);
        assert_eq!(written, 0, "figures written from a bad log");
        std::fs::write(&log, original).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn merge_refuses_a_shard_whose_samples_hold_nan() {
    let dir = tmp("merge");
    let sc = scenario(&dir);
    let (a, b) = (dir.join("a"), dir.join("b"));
    for (shard, out) in [("1/2", &a), ("2/2", &b)] {
        let o = run(&[
            "sweep",
            s(&sc),
            "--samples",
            "2",
            "--seed",
            "5",
            "--shard",
            shard,
            "--out",
            s(out),
            "-q",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    // Line 2 (the only sample of shard 2/2), column 5 = peak_position_error_m.
    poison(&b.join("samples.csv"), 1, 5, "NaN");
    let merged = dir.join("merged");
    let o = run(&["merge", s(&a), s(&b), "--out", s(&merged)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("samples.csv") && e.contains("line 2") && e.contains("peak_position_error_m"),
        "{e}"
    );
    assert!(!merged.join("samples.csv").exists(), "merge wrote a result");
}

#[test]
fn closed_stdout_exits_quietly() {
    let dir = tmp("pipe");
    let sc = scenario(&dir);
    // A reader that has gone away: spawn with a pipe and drop the read end at once.
    for args in [vec!["validate", s(&sc)], vec!["--help"]] {
        let mut child = bin()
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("{e}"));
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap_or_else(|e| panic!("{e}"));
        let e = stderr(&o);
        assert!(!e.contains("panicked"), "{args:?}: {e}");
        assert!(
            o.status.success() || o.status.code().is_none() || o.status.code() == Some(141),
            "{args:?}: {:?} {e}",
            o.status
        );
    }
}

#[test]
fn enum_flags_show_and_check_their_possible_values() {
    let o = run(&["plot", "--help"]);
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout);
    for v in [
        "angles_positions",
        "trajectories_3d",
        "errors",
        "png",
        "svg",
        "WIDTHxHEIGHT",
    ] {
        assert!(help.contains(v), "plot --help lacks {v}: {help}");
    }
    let o = run(&["sweep", "--help"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("--shard <K/N|auto>"));
    for (args, needle) in [
        (vec!["plot", "x", "--figure", "foo"], "trajectories_3d"),
        (
            vec!["plot", "x", "--format", "jpg"],
            "possible values: png, svg",
        ),
        (vec!["plot", "x", "--size", "10x10"], "--size 10x10"),
    ] {
        let o = run(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert_eq!(e.lines().count(), 1, "{args:?}: {e}");
        assert!(e.contains(needle), "{args:?}: {e}");
    }
}

#[test]
fn plot_format_and_figure_flags_select_the_files() {
    let dir = tmp("select");
    let sc = scenario(&dir);
    let out = dir.join("run");
    let o = run(&["run", s(&sc), "--out", s(&out), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let figs = dir.join("figs");
    let o = run(&[
        "plot",
        s(&out),
        "--figure",
        "errors",
        "--figure",
        "inputs",
        "--format",
        "svg",
        "--size",
        "800x600",
        "--to",
        s(&figs),
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut names: Vec<String> = std::fs::read_dir(&figs)
        .map(|d| {
            d.filter_map(|e| e.ok()?.file_name().into_string().ok())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    assert_eq!(names, ["errors.svg", "inputs.svg"]);
}
