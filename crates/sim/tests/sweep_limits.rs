//! Hardening, sizes from the command line and from files: the sweep's sample and thread
//! counts, the counts a merge reads from `sweep.json`, and the per-vehicle buffers that
//! `faults.delay_periods` and `faults.wind.gust_components` size are bounded with the
//! limit named, before anything is allocated or looped over.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use vtol_sim::Scenario;
use vtol_sim::scenario::faults::{MAX_DELAY_SLOTS, MAX_GUST_TERMS};
use vtol_sim::sweep::{MAX_SAMPLES, MAX_THREADS};

mod common;

use common::{PAPER, s};

fn tmp(tag: &str) -> PathBuf {
    common::fresh_dir("sweep-limits", tag)
}

fn sim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_vtol-sim"))
        .arg("--quiet")
        .args(args)
        .output()
        .expect("spawn")
}

/// Exit status 2, one stderr line holding `words`, and `out` not written.
fn refused(args: &[&str], words: &str, out: &Path) {
    let o = sim(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains(words), "`{words}` missing: {err}");
    assert!(!out.exists(), "{args:?} wrote {}", out.display());
}

/// The V-B scenario at 1 s and 5 ms steps, PNG only.
fn short(dir: &Path) -> PathBuf {
    common::write(dir, "sc.toml", &common::paper_text(1.0, 0.005, "[\"png\"]"))
}

#[test]
fn sweep_sample_and_thread_counts_are_bounded() {
    let dir = tmp("cli");
    let sc = short(&dir);
    let out = dir.join("out");
    let too_many = (MAX_SAMPLES + 1).to_string();
    refused(
        &[
            "sweep",
            s(&sc),
            "--seed",
            "1",
            "--samples",
            &too_many,
            "--out",
            s(&out),
        ],
        &format!("MAX_SAMPLES = {MAX_SAMPLES}"),
        &out,
    );
    refused(
        &[
            "sweep",
            s(&sc),
            "--seed",
            "1",
            "--samples",
            "18446744073709551615",
            "--out",
            s(&out),
        ],
        "MAX_SAMPLES",
        &out,
    );
    let threads = (MAX_THREADS + 1).to_string();
    refused(
        &[
            "sweep",
            s(&sc),
            "--seed",
            "1",
            "--samples",
            "2",
            "--threads",
            &threads,
            "--out",
            s(&out),
        ],
        &format!("MAX_THREADS = {MAX_THREADS}"),
        &out,
    );
    // At the limits' side: 2 samples on 2 threads run.
    let o = sim(&[
        "sweep",
        s(&sc),
        "--seed",
        "1",
        "--samples",
        "2",
        "--threads",
        "2",
        "--out",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn merge_bounds_the_counts_it_reads_from_sweep_json() {
    let dir = tmp("merge");
    let sc = short(&dir);
    let shard = dir.join("shard");
    let o = sim(&[
        "sweep",
        s(&sc),
        "--seed",
        "1",
        "--samples",
        "2",
        "--shard",
        "1/1",
        "--out",
        s(&shard),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json = std::fs::read_to_string(shard.join("sweep.json")).expect("sweep.json");
    assert!(json.contains("\"samples\": 2,"), "{json}");
    assert!(json.contains("\"count\": 1\n"), "{json}");
    let out = dir.join("merged");
    // The sweep's size and the shard count (a 10¹⁸-way loop before these bounds).
    for (from, to, words) in [
        (
            "\"samples\": 2,",
            "\"samples\": 1000000000000000000,",
            "MAX_SAMPLES",
        ),
        ("\"samples\": 2,", "\"samples\": 0,", "MAX_SAMPLES"),
        (
            "\"count\": 1\n",
            "\"count\": 1000000000000000000\n",
            "-way split of 2 samples",
        ),
        ("\"index\": 1,", "\"index\": 7,", "not K/N"),
    ] {
        assert!(json.contains(from), "{from} not in {json}");
        std::fs::write(shard.join("sweep.json"), json.replacen(from, to, 1)).expect("write");
        refused(&["merge", s(&shard), "--out", s(&out)], words, &out);
    }
    std::fs::write(shard.join("sweep.json"), &json).expect("restore");
    let o = sim(&["merge", s(&shard), "--out", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The paper scenario with `n` followers, each a child of the leader, and `faults` appended.
fn star(n: usize, faults: &str) -> String {
    let mut table: toml::Table = PAPER.parse().expect("paper toml");
    let follower = table["followers"].as_array().expect("followers")[0].clone();
    let mut followers = Vec::new();
    let mut edges = Vec::new();
    for i in 1..=n {
        let mut f = follower.clone();
        let t = f.as_table_mut().expect("table");
        t.insert("id".into(), toml::Value::Integer(i as i64));
        let (x, y) = ((i % 40) as f64 * 3.0, (i / 40) as f64 * 3.0);
        let at = |z: f64| toml::Value::Array(vec![x.into(), y.into(), z.into()]);
        t.insert("offset_m".into(), at(-10.0));
        t.insert("position_m".into(), at(-20.0));
        followers.push(f);
        let mut e = toml::Table::new();
        e.insert("child".into(), toml::Value::Integer(i as i64));
        e.insert("parent".into(), toml::Value::Integer(0));
        edges.push(toml::Value::Table(e));
    }
    table.insert("followers".into(), toml::Value::Array(followers));
    let graph = table["graph"].as_table_mut().expect("graph");
    graph.insert("edges".into(), toml::Value::Array(edges));
    // Any per-follower extras of the paper's graph (losses) are dropped with `faults`.
    table.remove("faults");
    format!("{}\n{faults}", toml::to_string(&table).expect("toml"))
}

#[test]
fn per_vehicle_buffers_are_bounded_by_their_product() {
    // 300 followers (301 vehicles): 10 000 delay periods buffer 3.01·10⁶ messages.
    let e = Scenario::from_toml_str(&star(300, "[faults]\ndelay_periods = 9999"))
        .expect_err("too many buffered messages");
    let text = e.to_string();
    assert!(text.contains("faults.delay_periods"), "{text}");
    assert!(
        text.contains(&format!("MAX_DELAY_SLOTS = {MAX_DELAY_SLOTS}")),
        "{text}"
    );
    // 301 × 5 001 = 1.5·10⁶ messages: accepted.
    Scenario::from_toml_str(&star(300, "[faults]\ndelay_periods = 5000")).expect("within");
    // 1 101 vehicles × 3 axes × 1 000 sinusoids = 3.3·10⁶ terms; 999 vehicles give 2.997·10⁶.
    let wind =
        |k: usize| format!("[faults]\nwind = {{ gust_amplitude_n = 1.0, gust_components = {k} }}");
    let e = Scenario::from_toml_str(&star(1100, &wind(1000))).expect_err("too many gusts");
    let text = e.to_string();
    assert!(text.contains("faults.wind.gust_components"), "{text}");
    assert!(
        text.contains(&format!("MAX_GUST_TERMS = {MAX_GUST_TERMS}")),
        "{text}"
    );
    Scenario::from_toml_str(&star(998, &wind(1000))).expect("within");
}
