//! `vtol-sim sweep` and `vtol-sim merge`: a sharded sweep merged equals the unsharded one,
//! and bad sweep, shard and merge inputs exit with status 2, one line on stderr, and
//! write nothing.

use std::path::{Path, PathBuf};

mod common;

use common::{run, s, stderr};

fn tmp(tag: &str) -> PathBuf {
    common::fresh_dir("sweep-cli", tag)
}

/// The V-B scenario shortened to 2 s at a 5 ms step, PNG only, `extra` appended.
fn scenario(dir: &Path, name: &str, extra: &str) -> PathBuf {
    let text = common::paper_text(2.0, 0.005, "[\"png\"]");
    common::write(dir, name, &format!("{text}\n{extra}"))
}

#[test]
fn sharded_sweep_merges_into_the_unsharded_one() {
    let dir = tmp("merge");
    let sc = scenario(&dir, "sc.toml", "");
    let whole = dir.join("whole");
    let o = run(&[
        "sweep",
        s(&sc),
        "--samples",
        "5",
        "--seed",
        "3",
        "--out",
        s(&whole),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("Wilson 95 % CI") && text.contains("wall time"),
        "{text}"
    );
    let mut shards = Vec::new();
    for k in 1..=2 {
        let d = dir.join(format!("s{k}"));
        let shard = format!("{k}/2");
        let o = run(&[
            "-q",
            "sweep",
            s(&sc),
            "--samples",
            "5",
            "--seed",
            "3",
            "--shard",
            &shard,
            "--threads",
            "1",
            "--out",
            s(&d),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(o.stdout.is_empty(), "--quiet printed");
        shards.push(d);
    }
    let merged = dir.join("merged");
    let o = run(&[
        "-q",
        "merge",
        s(&shards[1]),
        s(&shards[0]),
        "--out",
        s(&merged),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "samples.csv",
        "sweep.json",
        "scenario.toml",
        "convergence_times.png",
        "attitude_vs_convergence.png",
    ] {
        let a = std::fs::read(whole.join(f)).unwrap_or_default();
        let b = std::fs::read(merged.join(f)).unwrap_or_default();
        assert!(!a.is_empty() && a == b, "{f} differs");
    }
    // One sample replayed alone from the sweep's scenario copy: a full run folder.
    let one = dir.join("one");
    let o = run(&[
        "-q",
        "sample",
        s(&whole.join("scenario.toml")),
        "--seed",
        "3",
        "--index",
        "4",
        "--out",
        s(&one),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(one.join("log.csv").is_file() && one.join("summary.json").is_file());
    // 5 samples + the header.
    let csv = std::fs::read_to_string(merged.join("samples.csv")).unwrap_or_default();
    assert_eq!(csv.lines().count(), 6);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs `args`, expecting status 2, one stderr line containing `needle`, and `out` absent.
fn refused(args: &[&str], needle: &str, out: &Path) {
    let o = run(args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
    assert!(!out.exists(), "{args:?} wrote {}", out.display());
}

#[test]
fn bad_sweep_shard_and_merge_inputs_write_nothing() {
    let dir = tmp("bad");
    let sc = scenario(&dir, "sc.toml", "");
    let out = dir.join("out");
    let o = s(&out);
    let base = |extra: &[&'static str]| {
        let mut v = vec!["sweep", s(&sc), "--samples", "4", "--seed", "1", "--out", o];
        v.extend_from_slice(extra);
        v
    };
    let sc_ = s(&sc).to_string();
    refused(
        &["sweep", &sc_, "--samples", "0", "--seed", "1", "--out", o],
        "--samples 0",
        &out,
    );
    refused(&base(&["--shard", "0/2"]), "--shard 0/2", &out);
    refused(&base(&["--shard", "3/2"]), "--shard 3/2", &out);
    refused(&base(&["--shard", "two"]), "--shard two", &out);
    refused(
        &base(&["--shard", "5/5"]),
        "more shards than the 4 samples",
        &out,
    );
    refused(&base(&["--threads", "0"]), "--threads 0", &out);
    refused(
        &base(&["--attitude-margin", "200"]),
        "sweep.attitude_margin_deg",
        &out,
    );
    let bad_key = scenario(&dir, "key.toml", "[sweep]\nbox = 1.0\n");
    refused(
        &[
            "sweep",
            s(&bad_key),
            "--samples",
            "2",
            "--seed",
            "1",
            "--out",
            o,
        ],
        "sweep",
        &out,
    );
    let bad_range = scenario(&dir, "range.toml", "[sweep]\nlambda_range = [0.9, 0.1]\n");
    refused(
        &[
            "sweep",
            s(&bad_range),
            "--samples",
            "2",
            "--seed",
            "1",
            "--out",
            o,
        ],
        "sweep.lambda_range",
        &out,
    );

    // Shards to merge: 1/2 and 2/2 of seed 1, and 1/2 of seed 2.
    let shard = |seed: &str, k: &str, name: &str| {
        let d = dir.join(name);
        let r = run(&[
            "-q",
            "sweep",
            s(&sc),
            "--samples",
            "2",
            "--seed",
            seed,
            "--shard",
            k,
            "--out",
            s(&d),
        ]);
        assert!(r.status.success(), "{}", stderr(&r));
        d
    };
    let a1 = shard("1", "1/2", "a1");
    let a2 = shard("1", "2/2", "a2");
    let b1 = shard("2", "1/2", "b1");
    refused(&["merge", s(&a1), "--out", o], "missing shard(s) 2/2", &out);
    refused(
        &["merge", s(&a1), s(&a1), s(&a2), "--out", o],
        "given twice",
        &out,
    );
    refused(&["merge", s(&a2), s(&b1), "--out", o], "seed", &out);
    refused(
        &["merge", s(&a1), s(&dir.join("nowhere")), "--out", o],
        "cannot read",
        &out,
    );
    // A shard of another scenario (other ranges).
    let other = scenario(&dir, "other.toml", "[sweep]\nvelocity_range_m_s = 0.1\n");
    let c2 = dir.join("c2");
    let r = run(&[
        "-q",
        "sweep",
        s(&other),
        "--samples",
        "2",
        "--seed",
        "1",
        "--shard",
        "2/2",
        "--out",
        s(&c2),
    ]);
    assert!(r.status.success(), "{}", stderr(&r));
    refused(
        &["merge", s(&a1), s(&c2), "--out", o],
        "not the same scenario",
        &out,
    );
    // A tampered CSV.
    let csv = a2.join("samples.csv");
    let text = std::fs::read_to_string(&csv).unwrap_or_default();
    std::fs::write(&csv, text.replacen("\n1,", "\n7,", 1)).unwrap_or_default();
    refused(
        &["merge", s(&a1), s(&a2), "--out", o],
        "does not hold exactly",
        &out,
    );
    let _ = std::fs::remove_dir_all(&dir);
}
