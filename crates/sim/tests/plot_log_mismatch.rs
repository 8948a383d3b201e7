//! Hardening: `vtol-sim plot` (and `animate`) redraw a run from its folder's scenario.toml
//! and log.csv, so a log of another run is refused — another vehicle count, another
//! horizon, another log rate, or any log where the scenario writes none — with status 2,
//! one stderr line naming what differs, and nothing written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tmp(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("vtol-log-match-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("mkdir");
    dir
}

/// A shipped scenario at a 5 ms step, `duration` seconds logged at `rate` Hz, PNG only.
fn scenario(dir: &Path, shipped: &str, name: &str, duration: &str, rate: &str) -> PathBuf {
    let text = shipped
        .replacen("duration_s = 60.0", &format!("duration_s = {duration}"), 1)
        .replacen("step_s = 0.001", "step_s = 0.005", 1)
        .replacen("log_rate_hz = 20.0", &format!("log_rate_hz = {rate}"), 1)
        .replacen("formats = [\"png\", \"svg\"]", "formats = [\"png\"]", 1);
    assert!(
        text.contains(&format!("log_rate_hz = {rate}")),
        "no log rate to set"
    );
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write");
    path
}

fn sim(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vtol-sim"))
        .arg("--quiet")
        .args(args)
        .output()
        .expect("spawn")
}

fn run(scenario: &Path, out: &Path) {
    let o = sim(&[
        "run".as_ref(),
        scenario.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Every file of a folder with its bytes.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .expect("read dir")
        .flatten()
        .map(|e| {
            let bytes = std::fs::read(e.path()).expect("read");
            (e.file_name().to_string_lossy().into_owned(), bytes)
        })
        .collect();
    v.sort();
    v
}

/// `plot` of `dir` is refused with status 2 and a stderr line holding each of `words`, and
/// the folder is unchanged.
fn refused(dir: &Path, words: &[&str]) {
    let before = snapshot(dir);
    for cmd in ["plot", "animate"] {
        let o = sim(&[cmd.as_ref(), dir.as_os_str()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        assert_eq!(err.lines().count(), 1, "{cmd}: {err}");
        assert!(
            err.contains("is not the log of this folder's scenario.toml"),
            "{err}"
        );
        for w in words {
            assert!(err.contains(w), "{cmd}: `{w}` missing from: {err}");
        }
        assert_eq!(snapshot(dir), before, "{cmd} changed the folder");
    }
}

const FORMATION: &str = include_str!("../../../scenarios/paper_formation.toml");
const DAG: &str = include_str!("../../../scenarios/dag_12.toml");

#[test]
fn a_log_of_another_run_is_refused_naming_what_differs() {
    let root = tmp("mismatch");
    // The folder's own run: 3 followers, 1 s logged at 20 Hz (21 instants).
    let own = root.join("own");
    run(&scenario(&root, FORMATION, "own.toml", "1.0", "20.0"), &own);
    let own_log = std::fs::read(own.join("log.csv")).expect("own log");
    // Its own log plots (the refusals below are not of every log).
    let o = sim(&["plot".as_ref(), own.as_os_str()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    // The folder's bound: 85 rows (84 and the header) of 40 bytes per column.
    let big = format!(
        "more than {} bytes",
        85 * vtol_sim::log::CSV_HEADER.len() * 40
    );
    // (other scenario, words the refusal must name)
    let cases: [(&str, &str, &str, &[&str]); 4] = [
        // 11 followers instead of 3 (0.2 s: the log is smaller than the folder's).
        (
            DAG,
            "0.2",
            "20.0",
            &["12 agents", "11 followers", "3 followers"],
        ),
        // 11 followers over 1 s: larger than the folder's run can write, refused unread.
        (DAG, "1.0", "20.0", &[&big, "3 followers, 21 instants"]),
        // 2 s instead of 1 s: 41 instants instead of 21.
        (
            FORMATION,
            "2.0",
            "20.0",
            &["41 instants", "t = 2 s", "logs 21", "1 s"],
        ),
        // The same 21 instants, but 2 s at 10 Hz: instant 1 is at 0.1 s, not 0.05 s.
        (
            FORMATION,
            "2.0",
            "10.0",
            &["t = 0.1 s", "instant 1 is at 0.05 s"],
        ),
    ];
    for (k, (shipped, duration, rate, words)) in cases.into_iter().enumerate() {
        let other = root.join(format!("other{k}"));
        run(
            &scenario(&root, shipped, &format!("o{k}.toml"), duration, rate),
            &other,
        );
        std::fs::copy(other.join("log.csv"), own.join("log.csv")).expect("copy log");
        refused(&own, words);
    }
    std::fs::write(own.join("log.csv"), &own_log).expect("restore");
    let o = sim(&["plot".as_ref(), own.as_os_str()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_log_in_a_folder_whose_scenario_writes_none_is_refused() {
    let root = tmp("nocsv");
    let with = root.join("with");
    run(
        &scenario(&root, FORMATION, "with.toml", "1.0", "20.0"),
        &with,
    );
    let text = std::fs::read_to_string(root.join("with.toml"))
        .expect("scenario")
        .replacen("csv = true", "csv = false", 1);
    assert!(text.contains("csv = false"));
    let without_s = root.join("without.toml");
    std::fs::write(&without_s, text).expect("write");
    let without = root.join("without");
    run(&without_s, &without);
    assert!(!without.join("log.csv").exists());
    std::fs::copy(with.join("log.csv"), without.join("log.csv")).expect("copy");
    refused(&without, &["output.csv = false"]);
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn a_log_larger_than_the_run_can_write_is_refused_before_it_is_read_whole() {
    use vtol_sim::log_match::{LogShape, read_log_of};
    let root = tmp("big");
    let own = root.join("own");
    let sc = scenario(&root, FORMATION, "own.toml", "1.0", "20.0");
    run(&sc, &own);
    let s = vtol_sim::Scenario::from_file(&sc).expect("scenario");
    let shape = LogShape::of(&s);
    assert_eq!((shape.agents, shape.instants), (4, 21));
    // The real log is well inside the bound (a bound that refused it would be wrong).
    let real = std::fs::metadata(own.join("log.csv")).expect("log").len();
    assert!(
        real < shape.max_csv_bytes() / 2,
        "{real} vs {}",
        shape.max_csv_bytes()
    );
    read_log_of(&s, &own.join("log.csv")).expect("its own log");
    // (4 agents × 21 instants + the header) rows × the columns × 40 bytes per cell.
    let columns = vtol_sim::log::CSV_HEADER.len() as u64;
    assert_eq!(shape.max_csv_bytes(), 85 * columns * 40);
    // One byte over the bound: refused naming the bound, before any parsing.
    let big = vec![b'0'; usize::try_from(shape.max_csv_bytes()).expect("small") + 1];
    std::fs::write(own.join("log.csv"), big).expect("write");
    let e = read_log_of(&s, &own.join("log.csv")).expect_err("too big");
    assert!(
        e.to_string().contains(&shape.max_csv_bytes().to_string()),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&root);
}
