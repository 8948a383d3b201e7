//! The `vtol-sim` binary: `run`, `validate`, `plot`, `--quiet`, exit codes and one-line
//! errors on bad input, with nothing written.

use std::path::{Path, PathBuf};

mod common;

use common::{bin, stderr};

fn tmp(tag: &str) -> PathBuf {
    common::fresh_dir("sim-cli", tag)
}

/// The V-B scenario shortened to 1 s with PNG figures only (fast).
fn short_scenario(dir: &Path) -> PathBuf {
    common::write(
        dir,
        "short.toml",
        &common::paper_text(1.0, 0.001, "[\"png\"]"),
    )
}

#[test]
fn run_validate_and_plot() {
    let dir = tmp("ok");
    let scenario = short_scenario(&dir);
    let out = dir.join("run");
    let o = bin()
        .arg("validate")
        .arg(&scenario)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("valid"));

    let o = bin()
        .args(["--quiet", "run"])
        .arg(&scenario)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        o.stdout.is_empty() && o.stderr.is_empty(),
        "--quiet printed something"
    );
    assert!(out.join("log.csv").is_file() && out.join("summary.json").is_file());

    // Re-plot from the CSV after removing a figure: it comes back.
    let figure = out.join("inputs.png");
    std::fs::remove_file(&figure).unwrap_or_default();
    let o = bin()
        .arg("plot")
        .arg(&out)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(figure.is_file());

    // Without --quiet, run prints the summary table.
    let o = bin()
        .arg("run")
        .arg(&scenario)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && text.contains("t_conv/s") && text.contains("fallback"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_exits_2_with_one_line_and_writes_nothing() {
    let dir = tmp("bad");
    let good = std::fs::read_to_string(short_scenario(&dir)).unwrap_or_default();
    // The unclosed `[gains` header: the parser stops after the name, at column 7.
    let gains_line = good
        .lines()
        .position(|l| l == "[gains]")
        .map_or(0, |k| k + 1);
    assert!(gains_line > 0, "test setup: no [gains] table");
    let syntax = format!("line {gains_line}, column 7");
    let cases = [
        (
            "syntax",
            good.replacen("[gains]", "[gains", 1),
            syntax.as_str(),
        ),
        (
            "unknown",
            good.replacen("k1 = 5.0", "k1 = 5.0\nk3 = 2", 1),
            "gains.k3",
        ),
        (
            "missing",
            good.replacen("offset_m = [25.0, -25.0, -15.0]", "", 1),
            "missing field `offset_m`",
        ),
        (
            "cycle",
            good.replacen("{ child = 1, parent = 0 }", "{ child = 1, parent = 3 }", 1),
            "cycle",
        ),
        (
            "gains",
            good.replacen("k2 = 3.0", "k2 = 6.0", 1),
            "Theorem 1",
        ),
        (
            "nan",
            good.replacen("gravity_m_s2 = 10.0", "gravity_m_s2 = nan", 1),
            "vehicle.gravity_m_s2",
        ),
    ];
    for (tag, text, needle) in cases {
        let path = dir.join(format!("{tag}.toml"));
        std::fs::write(&path, text).unwrap_or_default();
        let out = dir.join(format!("out-{tag}"));
        for cmd in ["run", "validate"] {
            let o = bin()
                .arg(cmd)
                .arg(&path)
                .args(if cmd == "run" {
                    vec!["--out".into(), out.clone().into_os_string()]
                } else {
                    vec![]
                })
                .output()
                .unwrap_or_else(|e| panic!("{e}"));
            let err = stderr(&o);
            assert_eq!(o.status.code(), Some(2), "{tag} {cmd}: {err}");
            assert_eq!(err.lines().count(), 1, "{tag} {cmd}: not one line: {err}");
            assert!(err.contains(needle), "{tag} {cmd}: `{needle}` not in {err}");
            assert!(!out.exists(), "{tag} {cmd}: wrote {}", out.display());
        }
    }
    // A missing file is bad input too.
    let o = bin()
        .arg("validate")
        .arg(dir.join("nope.toml"))
        .output()
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}
