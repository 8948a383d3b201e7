//! Scenario text is bounded before it is parsed: the fuzzer once grew an input to 787 MB,
//! and the TOML lexer's token buffer for it (5.4 GB) aborted the process. Text over
//! `MAX_SCENARIO_BYTES` is refused with the limit named, from a string, a file, an endless
//! file, and on the command line.

use std::process::Command;

use vtol_sim::Scenario;
use vtol_sim::scenario::check::MAX_SCENARIO_BYTES;

const PAPER: &str = include_str!("../../../scenarios/paper_formation.toml");

/// The shipped scenario padded with a comment to just over the limit (still valid TOML).
fn oversized() -> String {
    let mut text = PAPER.to_string();
    text.push_str("# ");
    let pad = MAX_SCENARIO_BYTES as usize + 1 - text.len();
    text.push_str(&"x".repeat(pad));
    assert_eq!(text.len() as u64, MAX_SCENARIO_BYTES + 1);
    text
}

#[test]
fn text_over_the_bound_is_refused_and_text_at_it_is_parsed() {
    let e = Scenario::from_toml_str(&oversized()).expect_err("over the bound");
    assert!(e.to_string().contains("MAX_SCENARIO_BYTES"), "{e}");
    // The same scenario padded to exactly the bound parses.
    let mut at = oversized();
    at.pop();
    Scenario::from_toml_str(&at).expect("a scenario of MAX_SCENARIO_BYTES bytes");
}

#[test]
fn files_over_the_bound_are_refused_by_the_library_and_the_cli() {
    let dir = std::env::temp_dir().join(format!("vtol-input-size-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("mkdir");
    let path = dir.join("big.toml");
    std::fs::write(&path, oversized()).expect("write");
    let e = Scenario::from_file(&path).expect_err("over the bound");
    assert!(e.to_string().contains("MAX_SCENARIO_BYTES"), "{e}");
    for cmd in ["validate", "run"] {
        let o = Command::new(env!("CARGO_BIN_EXE_vtol-sim"))
            .args(["--quiet", cmd])
            .arg(&path)
            .arg("--out")
            .arg(dir.join("out"))
            .output()
            .expect("spawn");
        let err = String::from_utf8_lossy(&o.stderr);
        // `validate` takes no --out: clap refuses it with status 2 too, so check the
        // message only for `run` and a plain `validate` below.
        assert_eq!(o.status.code(), Some(2), "{cmd}: {err}");
        if cmd == "run" {
            assert!(err.contains(&MAX_SCENARIO_BYTES.to_string()), "{err}");
            assert!(!dir.join("out").exists(), "a refused run wrote its folder");
        }
    }
    let o = Command::new(env!("CARGO_BIN_EXE_vtol-sim"))
        .args(["--quiet", "validate"])
        .arg(&path)
        .output()
        .expect("spawn");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("MAX_SCENARIO_BYTES"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(unix)]
#[test]
fn an_endless_file_is_refused_not_read_for_ever() {
    let e = Scenario::from_file(std::path::Path::new("/dev/zero")).expect_err("endless");
    assert!(e.to_string().contains("MAX_SCENARIO_BYTES"), "{e}");
}
