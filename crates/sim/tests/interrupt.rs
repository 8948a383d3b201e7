//! Hardening: a `vtol-sim run` interrupted by SIGINT, SIGTERM or SIGKILL at several points
//! leaves its output folder absent, the complete old run, or the complete new run (never
//! a mix): the run is written into a temporary sibling and renamed into place. SIGINT and
//! SIGTERM exit with 130 / 143 and leave no temporary; SIGKILL may leave one, which the
//! next write of the folder removes. `sweep` and `plot` are interrupted the same way.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;

use common::PAPER;

fn scratch(tag: &str) -> PathBuf {
    common::fresh_dir("interrupt", tag)
}

/// A scenario file of `duration` seconds at 1 ms steps, with the PNG figures.
fn scenario(dir: &Path, name: &str, duration: &str, csv: bool) -> PathBuf {
    let text = PAPER
        .replacen("duration_s = 60.0", &format!("duration_s = {duration}"), 1)
        .replacen("csv = true", &format!("csv = {csv}"), 1)
        .replacen("formats = [\"png\", \"svg\"]", "formats = [\"png\"]", 1);
    let path = dir.join(name);
    std::fs::write(&path, text).expect("write scenario");
    path
}

/// Every file of a folder with its contents (the summary's wall time masked).
fn contents(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut m = BTreeMap::new();
    for e in std::fs::read_dir(dir).expect("read dir") {
        let e = e.expect("entry");
        let name = e.file_name().to_string_lossy().into_owned();
        let mut bytes = std::fs::read(e.path()).expect("read");
        if name == "summary.json" {
            let text = String::from_utf8_lossy(&bytes);
            bytes = text
                .lines()
                .filter(|l| !l.contains("wall_time_s"))
                .collect::<Vec<_>>()
                .join("\n")
                .into_bytes();
        }
        m.insert(name, bytes);
    }
    m
}

fn run_to_end(scenario: &Path, out: &Path) -> Duration {
    let t0 = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_vtol-sim"))
        .args(["--quiet", "run"])
        .arg(scenario)
        .arg("--out")
        .arg(out)
        .output()
        .expect("spawn");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    t0.elapsed()
}

/// Names in `dir` (recursively) that are temporaries (`.NAME.tmp-PID-K.EXT`).
fn temporaries(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return out;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') && name.contains(".tmp-") {
            out.push(name);
        } else if e.path().is_dir() {
            out.extend(temporaries(&e.path()));
        }
    }
    out
}

/// Spawns `vtol-sim --quiet ARGS`, sends `signal` after `delay`, and returns the exit code
/// (`None`: ended by a signal, as SIGKILL does).
fn interrupt(args: &[&std::ffi::OsStr], signal: &str, delay: Duration) -> Option<i32> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_vtol-sim"))
        .arg("--quiet")
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn");
    std::thread::sleep(delay);
    let _ = Command::new("kill")
        .args(["-s", signal, &child.id().to_string()])
        .status();
    child.wait().expect("wait").code()
}

/// The exit code expected for `signal`: 128 + its number, or 0 when the command had
/// already finished.
fn check_code(signal: &str, code: Option<i32>, what: &str) -> bool {
    let conventional = match signal {
        "INT" => Some(130),
        "TERM" => Some(143),
        _ => None,
    };
    assert!(
        code == conventional || code == Some(0),
        "{what}: SIG{signal} gave exit code {code:?}"
    );
    code != Some(0)
}

fn copy_dir(from: &Path, to: &Path) {
    let _ = std::fs::remove_dir_all(to);
    std::fs::create_dir_all(to).expect("mkdir");
    for e in std::fs::read_dir(from).expect("read dir") {
        let e = e.expect("entry");
        std::fs::copy(e.path(), to.join(e.file_name())).expect("copy");
    }
}

#[test]
fn an_interrupted_run_leaves_the_old_run_the_new_run_or_nothing() {
    let root = scratch("run");
    // Old: 1 s with a CSV log; new: 20 s (about a second of run and writing here) without one (so a mix would show a log.csv next
    // to the new scenario.toml, or old figures with the new summary).
    let old_s = scenario(&root, "old.toml", "1.0", true);
    let new_s = scenario(&root, "new.toml", "20.0", false);
    let (old_ref, new_ref) = (root.join("old_ref"), root.join("new_ref"));
    run_to_end(&old_s, &old_ref);
    run_to_end(&new_s, &new_ref);
    let (old, new) = (contents(&old_ref), contents(&new_ref));
    assert_ne!(
        old.keys().collect::<Vec<_>>(),
        new.keys().collect::<Vec<_>>()
    );

    // The delays spread over the run's wall time here (measured now: the machine's load
    // varies), so that some land in the simulation and some in the writing.
    let wall = run_to_end(&new_s, &root.join("new_ref2"));
    let mut seen = BTreeMap::<&str, usize>::new();
    let mut interrupted = 0;
    for signal in ["INT", "TERM", "KILL"] {
        for fraction in [0.05, 0.2, 0.4, 0.6, 0.85] {
            let out = root.join("out");
            copy_dir(&old_ref, &out);
            let code = interrupt(
                &[
                    "run".as_ref(),
                    new_s.as_os_str(),
                    "--out".as_ref(),
                    out.as_os_str(),
                ],
                signal,
                wall.mul_f64(fraction),
            );
            let what = format!("run, {fraction} of {wall:?}");
            interrupted += usize::from(check_code(signal, code, &what));
            if signal != "KILL" {
                let left = temporaries(&root);
                assert!(left.is_empty(), "SIG{signal}, {what}: left {left:?}");
            }
            let state = if !out.exists() {
                "absent"
            } else {
                let now = contents(&out);
                if now == old {
                    "old"
                } else if now == new {
                    "new"
                } else {
                    panic!(
                        "SIG{signal}, {what}: a mixed folder {:?}",
                        now.keys().collect::<Vec<_>>()
                    )
                }
            };
            *seen.entry(state).or_default() += 1;
        }
    }
    // 15 interruptions; each ended in one of the three states (asserted above), and most
    // caught the run still going (the last delays may come after its end).
    assert_eq!(seen.values().sum::<usize>(), 15, "{seen:?}");
    assert!(
        interrupted >= 5,
        "only {interrupted} of 15 signals caught the run"
    );
    eprintln!("interruptions ended as {seen:?}; {interrupted} caught the run");
    // Whatever SIGKILL left is removed by the next run into the same folder.
    run_to_end(&new_s, &root.join("out"));
    let left = temporaries(&root);
    assert!(left.is_empty(), "after a final run: {left:?}");
    assert_eq!(contents(&root.join("out")), new);
    let _ = std::fs::remove_dir_all(&root);
}

/// A temporary sibling left by a process that has ended (as SIGKILL leaves one) is removed
/// by the next run into the folder; one of a live process is kept.
#[test]
fn the_next_run_removes_the_temporaries_of_ended_processes() {
    let root = scratch("stale");
    let s = scenario(&root, "short.toml", "0.5", true);
    // A process id that has ended: a child that was waited for.
    let mut dead = Command::new("true").spawn().expect("spawn true");
    let _ = dead.wait();
    let dead = dead.id();
    let live = std::process::id();
    let stale = root.join(format!(".out.tmp-{dead}-0.tmp"));
    let busy = root.join(format!(".out.tmp-{live}-0.tmp"));
    // Not temporaries of `out` (another folder's, or not of the pattern): never touched.
    let others = [
        root.join(format!(".other.tmp-{dead}-0.tmp")),
        root.join(format!(".out.tmp-{dead}-x.tmp")),
    ];
    for d in [&stale, &busy].into_iter().chain(&others) {
        std::fs::create_dir_all(d).expect("mkdir");
        std::fs::write(d.join("log.csv"), "partial").expect("write");
    }
    run_to_end(&s, &root.join("out"));
    assert!(
        !stale.exists(),
        "the ended process's temporary is still there"
    );
    assert!(busy.exists(), "a live process's temporary was removed");
    for o in &others {
        assert!(o.exists(), "{} was removed", o.display());
    }
    assert!(root.join("out").join("scenario.toml").is_file());
    let _ = std::fs::remove_dir_all(&root);
}

/// `vtol-sim sweep` interrupted: the sweep folder is absent, the old sweep or the new one,
/// and SIGINT / SIGTERM leave no temporary.
#[test]
fn an_interrupted_sweep_leaves_no_temporary_and_no_mix() {
    let root = scratch("sweep");
    let sc = common::write(
        &root,
        "sweep.toml",
        &common::paper_text(4.0, 0.005, "[\"png\"]"),
    );
    let sweep = |samples: &str, out: &Path| {
        let t0 = Instant::now();
        let o = Command::new(env!("CARGO_BIN_EXE_vtol-sim"))
            .args(["--quiet", "sweep"])
            .arg(&sc)
            .args([
                "--samples",
                samples,
                "--seed",
                "1",
                "--threads",
                "1",
                "--out",
            ])
            .arg(out)
            .output()
            .expect("spawn");
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        t0.elapsed()
    };
    let (old_ref, new_ref) = (root.join("old_ref"), root.join("new_ref"));
    sweep("2", &old_ref);
    let wall = sweep("12", &new_ref);
    let (old, new) = (contents(&old_ref), contents(&new_ref));
    let mut interrupted = 0;
    for signal in ["INT", "TERM"] {
        for (k, fraction) in [0.1, 0.5, 0.9].into_iter().enumerate() {
            // Over the old sweep, and into a folder that does not exist yet.
            let out = root.join(format!("out-{signal}-{k}"));
            let fresh = root.join(format!("fresh-{signal}-{k}"));
            copy_dir(&old_ref, &out);
            for (dir, before) in [(&out, Some(&old)), (&fresh, None)] {
                let code = interrupt(
                    &[
                        "sweep".as_ref(),
                        sc.as_os_str(),
                        "--samples".as_ref(),
                        "12".as_ref(),
                        "--seed".as_ref(),
                        "1".as_ref(),
                        "--threads".as_ref(),
                        "1".as_ref(),
                        "--out".as_ref(),
                        dir.as_os_str(),
                    ],
                    signal,
                    wall.mul_f64(fraction),
                );
                let what = format!("sweep into {}, {fraction} of {wall:?}", dir.display());
                interrupted += usize::from(check_code(signal, code, &what));
                let left = temporaries(&root);
                assert!(left.is_empty(), "SIG{signal}, {what}: left {left:?}");
                let ok = if dir.exists() {
                    let now = contents(dir);
                    now == new || Some(&now) == before
                } else {
                    true
                };
                assert!(ok, "SIG{signal}, {what}: a mixed or partial folder");
            }
        }
    }
    assert!(
        interrupted >= 4,
        "only {interrupted} of 12 signals caught the sweep"
    );
    let _ = std::fs::remove_dir_all(&root);
}

/// `vtol-sim plot` interrupted: every figure in the folder is whole (no temporary left).
#[test]
fn an_interrupted_plot_leaves_no_temporary() {
    let root = scratch("plot");
    let s = scenario(&root, "run.toml", "20.0", true);
    let run_dir = root.join("run");
    run_to_end(&s, &run_dir);
    let plot = |signal: Option<(&str, Duration)>| {
        let args: [&std::ffi::OsStr; 6] = [
            "plot".as_ref(),
            run_dir.as_os_str(),
            "--format".as_ref(),
            "png".as_ref(),
            "--format".as_ref(),
            "svg".as_ref(),
        ];
        match signal {
            Some((sig, delay)) => interrupt(&args, sig, delay),
            None => Command::new(env!("CARGO_BIN_EXE_vtol-sim"))
                .arg("--quiet")
                .args(args)
                .status()
                .expect("spawn")
                .code(),
        }
    };
    let t0 = Instant::now();
    assert_eq!(plot(None), Some(0));
    let wall = t0.elapsed();
    let mut interrupted = 0;
    for signal in ["INT", "TERM"] {
        for fraction in [0.2, 0.5, 0.8] {
            let code = plot(Some((signal, wall.mul_f64(fraction))));
            let what = format!("plot, {fraction} of {wall:?}");
            interrupted += usize::from(check_code(signal, code, &what));
            let left = temporaries(&root);
            assert!(left.is_empty(), "SIG{signal}, {what}: left {left:?}");
        }
    }
    assert!(
        interrupted >= 2,
        "only {interrupted} of 6 signals caught the plot"
    );
    let _ = std::fs::remove_dir_all(&root);
}
