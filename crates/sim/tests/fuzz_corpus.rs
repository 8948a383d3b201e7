//! Replays the kept fuzz corpus (`tests/fuzz_corpus/*.toml`: inputs that once panicked,
//! aborted, hung or returned `Ok` with a non-finite figure, see `examples/fuzz`): each
//! must now end in a parse error, a validation error, a run error or a finite run, within
//! a time limit. Inputs found but not yet fixed wait in `tests/fuzz_corpus/new/` (not
//! replayed here).

#[path = "../examples/fuzz/pipeline.rs"]
mod pipeline;

use std::path::Path;
use std::sync::mpsc;
use std::time::Duration;

use pipeline::{Outcome, exercise};

/// Per input: a short run of a shipped scenario takes milliseconds; 60 s leaves room for
/// a loaded machine and a debug build, and still turns a hang into a failure.
const LIMIT: Duration = Duration::from_secs(60);

#[test]
fn kept_corpus_replays_cleanly() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz_corpus");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .expect("tests/fuzz_corpus")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "the kept corpus is empty");
    let mut failures = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let (tx, rx) = mpsc::channel();
        let worker = std::thread::spawn(move || {
            let _ = tx.send(exercise(&text));
        });
        match rx.recv_timeout(LIMIT) {
            Ok(Outcome::NonFiniteOk) => {
                failures.push(format!("{}: Ok with NaN/inf", path.display()))
            }
            Ok(_) => {
                worker.join().unwrap();
            }
            // The sender dropped without sending: the worker panicked.
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                failures.push(format!("{}: panicked", path.display()))
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {
                failures.push(format!("{}: still running after {LIMIT:?}", path.display()))
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} corpus inputs fail:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}

/// The detector the fuzzer uses for "Ok with a non-finite figure" sees NaN and ±∞ in a
/// `Debug` dump and nothing else.
#[test]
fn non_finite_detector() {
    assert!(pipeline::has_non_finite(&format!("{:?}", [1.0, f64::NAN])));
    assert!(pipeline::has_non_finite(&format!(
        "{:?}",
        Some(f64::NEG_INFINITY)
    )));
    assert!(pipeline::has_non_finite(&format!("x: {:?}", f64::INFINITY)));
    assert!(!pipeline::has_non_finite(&format!(
        "{:?} info inform 1e308",
        [1.0, -0.0]
    )));
    // Names are strings, not figures (the fuzzer once flagged a scenario named "inf"),
    // escaped quotes included; a number after the string still counts.
    assert!(!pipeline::has_non_finite(&format!(
        "{:?}",
        ("inf", "a \" inf \\", "-inf", "NaN")
    )));
    assert!(pipeline::has_non_finite(&format!(
        "{:?}",
        ("inf", f64::NAN)
    )));
}
