//! Structure-aware fuzzing of `Scenario::from_toml_str` + `validate` + a short run, on
//! stable Rust.
//!
//! ```text
//! cargo run --example fuzz -p vtol-sim -- --inputs 20000 --seconds 60      # CI
//! cargo run --example fuzz -p vtol-sim -- --inputs 1000000 --seconds 36000 --seed 7
//! ```
//!
//! Inputs are mutations of the shipped scenarios (`scenarios/*.toml`) and of the kept
//! corpus, input `i` of seed `s` always the same (`mutate.rs`). The inputs run in a child
//! process (limited to 4 GiB of address space) so that an abort is survived: the parent
//! restarts the child after the input that killed it. In the child a panic hook counts
//! panics and `catch_unwind` keeps going; a watchdog thread reports an input that runs
//! longer than `--timeout-ms`, in wall time and in CPU time, as a hang and ends the child. Every panic, abort, hang and
//! `Ok` with a non-finite figure is written to the corpus folder (`--corpus`, default
//! `crates/sim/tests/fuzz_corpus/new/`) as a TOML file whose first line says what
//! happened; `tests/fuzz_corpus.rs` replays the kept ones. Exit status: 0 when nothing
//! was found, 1 otherwise (`--allow-nonfinite`: non-finite `Ok`s are reported, not failed).

mod mutate;
mod pipeline;

use std::collections::HashMap;
use std::io::Write;
use std::panic;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use mutate::{Rng, mutate};
use pipeline::{Outcome, exercise};

#[derive(Clone)]
struct Args {
    inputs: u64,
    seconds: f64,
    seed: u64,
    corpus: PathBuf,
    timeout_ms: u64,
    child_start: Option<u64>,
    /// Where the running input is kept for the parent (`--inflight`; default in /dev/shm
    /// when it exists: a file written twice per input on a disk slowed the run 7×).
    inflight: PathBuf,
    /// `--allow-nonfinite`: report `Ok` with a non-finite figure, don't fail on it (a
    /// known open class of vtol-sim (non-finite results of huge inputs); drop the flag from
    /// `.ci/run` once it is fixed).
    allow_nonfinite: bool,
}

fn parse_args() -> Args {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut a = Args {
        inputs: 20_000,
        seconds: 60.0,
        seed: 1,
        corpus: root.join("tests/fuzz_corpus/new"),
        timeout_ms: 10_000,
        child_start: None,
        inflight: PathBuf::new(),
        allow_nonfinite: false,
    };
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < argv.len() {
        let val = argv.get(i + 1).cloned().unwrap_or_default();
        match argv[i].as_str() {
            "--inputs" => a.inputs = val.parse().expect("--inputs N"),
            "--seconds" => a.seconds = val.parse().expect("--seconds S"),
            "--seed" => a.seed = val.parse().expect("--seed N"),
            "--corpus" => a.corpus = PathBuf::from(val),
            "--timeout-ms" => a.timeout_ms = val.parse().expect("--timeout-ms N"),
            "--child" => a.child_start = Some(val.parse().expect("--child START")),
            "--inflight" => a.inflight = PathBuf::from(val),
            "--allow-nonfinite" => {
                a.allow_nonfinite = true;
                i += 1;
                continue;
            }
            other => {
                eprintln!("unknown argument {other}");
                std::process::exit(2);
            }
        }
        i += 2;
    }
    if a.inflight.as_os_str().is_empty() {
        let shm = Path::new("/dev/shm");
        a.inflight = if shm.is_dir() {
            shm.join(format!("vtol-fuzz-{}.inflight", std::process::id()))
        } else {
            a.corpus.join(".inflight")
        };
    }
    a
}

/// The shipped scenarios and the kept corpus (replayed crashers make good seeds).
fn seeds() -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for dir in [root.join("../../scenarios"), root.join("tests/fuzz_corpus")] {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        let mut files: Vec<_> = entries.flatten().map(|e| e.path()).collect();
        files.sort();
        for p in files {
            if p.extension().is_some_and(|e| e == "toml")
                && let Ok(t) = std::fs::read_to_string(&p)
            {
                out.push(t);
            }
        }
    }
    assert!(!out.is_empty(), "no seed scenarios found");
    out
}

/// Input `i` of `seed`.
fn input(seeds: &[String], seed: u64, i: u64) -> String {
    let mut rng = Rng::new(seed.wrapping_mul(0x1_0000_0001).wrapping_add(i));
    let s = &seeds[rng.below(seeds.len())];
    mutate(&mut rng, s)
}

fn fnv(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

/// Writes a crasher: the first line says what happened (a TOML comment).
fn save(corpus: &Path, kind: &str, note: &str, text: &str) -> PathBuf {
    let _ = std::fs::create_dir_all(corpus);
    let path = corpus.join(format!("{kind}-{:016x}.toml", fnv(text)));
    let note: String = note
        .lines()
        .next()
        .unwrap_or("")
        .chars()
        .take(300)
        .collect();
    let _ = std::fs::write(&path, format!("# {kind}: {note}\n{text}"));
    path
}

/// Panic message without digits (so that the same site with other values counts once).
fn site(msg: &str) -> String {
    msg.chars()
        .filter(|c| !c.is_ascii_digit())
        .take(200)
        .collect()
}

fn child(args: &Args, start: u64) {
    let seeds = seeds();
    let inflight = args.inflight.clone();
    let _ = std::fs::create_dir_all(&args.corpus);
    let last_panic = Arc::new(Mutex::new(String::new()));
    {
        let last = Arc::clone(&last_panic);
        panic::set_hook(Box::new(move |info| {
            let loc = info
                .location()
                .map(|l| format!(" at {}:{}", l.file(), l.line()));
            let msg = info
                .payload()
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| info.payload().downcast_ref::<String>().cloned())
                .unwrap_or_default();
            *last.lock().unwrap() = format!("{msg}{}", loc.unwrap_or_default());
        }));
    }
    // Watchdog: the index and start time (ms since `epoch`) of the running input.
    let epoch = Instant::now();
    let current = Arc::new((AtomicU64::new(u64::MAX), AtomicU64::new(0)));
    {
        let current = Arc::clone(&current);
        let (corpus, limit) = (args.corpus.clone(), args.timeout_ms);
        let inflight = inflight.clone();
        std::thread::spawn(move || {
            // The process's CPU time when this input was first seen: on a loaded machine
            // (the long run is `nice`d) wall time alone reports starvation as a hang.
            let mut seen = (u64::MAX, cpu_ms());
            loop {
                std::thread::sleep(Duration::from_millis(100));
                let i = current.0.load(Ordering::SeqCst);
                let since = current.1.load(Ordering::SeqCst);
                let now = epoch.elapsed().as_millis() as u64;
                if i != seen.0 {
                    seen = (i, cpu_ms());
                }
                let busy = match (cpu_ms(), seen.1) {
                    (Some(c), Some(c0)) => c.saturating_sub(c0) > limit,
                    _ => true,
                };
                if i != u64::MAX && now.saturating_sub(since) > limit && busy {
                    let text = std::fs::read_to_string(&inflight).unwrap_or_default();
                    let text = text.split_once('\n').map(|x| x.1).unwrap_or("").to_string();
                    let p = save(
                        &corpus,
                        "hang",
                        &format!("input {i} ran > {limit} ms"),
                        &text,
                    );
                    eprintln!("HANG input {i}: {}", p.display());
                    println!("HANG {i}");
                    let _ = std::io::stdout().flush();
                    std::process::exit(3);
                }
            }
        });
    }
    let deadline = epoch + Duration::from_secs_f64(args.seconds.max(0.0));
    let mut counts: HashMap<&'static str, u64> = HashMap::new();
    let mut sites: HashMap<String, u32> = HashMap::new();
    let mut i = start;
    let mut last_report = Instant::now();
    while i < args.inputs && Instant::now() < deadline {
        // The index first: an abort while the input is generated still moves the parent on.
        let _ = std::fs::write(&inflight, format!("{i}\n"));
        let text = match panic::catch_unwind(|| input(&seeds, args.seed, i)) {
            Ok(t) => t,
            Err(_) => {
                // A defect of the mutator (or of `toml`'s serialiser), not of vtol-sim.
                eprintln!("mutator panic at input {i}: {}", last_panic.lock().unwrap());
                *counts.entry("mutator_panic").or_insert(0) += 1;
                i += 1;
                continue;
            }
        };
        let _ = std::fs::write(&inflight, format!("{i}\n{text}"));
        current
            .1
            .store(epoch.elapsed().as_millis() as u64, Ordering::SeqCst);
        current.0.store(i, Ordering::SeqCst);
        let result = panic::catch_unwind(panic::AssertUnwindSafe(|| exercise(&text)));
        current.0.store(u64::MAX, Ordering::SeqCst);
        let key = match result {
            Ok(Outcome::ParseError) => "parse_error",
            Ok(Outcome::Invalid) => "invalid",
            Ok(Outcome::RunError) => "run_error",
            Ok(Outcome::Ran) => "ran",
            Ok(Outcome::NonFiniteOk) => {
                let p = save(
                    &args.corpus,
                    "nonfinite",
                    "Ok with a non-finite figure",
                    &text,
                );
                eprintln!("NON-FINITE OK input {i}: {}", p.display());
                "nonfinite_ok"
            }
            Err(_) => {
                let msg = last_panic.lock().unwrap().clone();
                let seen = sites.entry(site(&msg)).or_insert(0);
                *seen += 1;
                if *seen <= 3 {
                    let p = save(&args.corpus, "panic", &msg, &text);
                    eprintln!("PANIC input {i}: {msg}\n  -> {}", p.display());
                }
                "panic"
            }
        };
        *counts.entry(key).or_insert(0) += 1;
        i += 1;
        if last_report.elapsed() > Duration::from_secs(10) {
            eprintln!("... input {i}, {counts:?}");
            last_report = Instant::now();
        }
        if i.is_multiple_of(100) {
            print_stats(i, &counts);
        }
    }
    print_stats(i, &counts);
    let _ = std::fs::remove_file(&inflight);
    println!("DONE {i}");
}

/// This process's user + system CPU time in ms (`/proc/self/stat`; `None` elsewhere).
fn cpu_ms() -> Option<u64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which may hold spaces) in parentheses.
    let rest = stat.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    // utime and stime are fields 14 and 15 of the whole line, 12 and 13 here (0-based
    // 11, 12), in clock ticks (USER_HZ = 100 on Linux).
    let ticks = f.get(11)?.parse::<u64>().ok()? + f.get(12)?.parse::<u64>().ok()?;
    Some(ticks * 10)
}

/// A cumulative stats line on stdout (every 100 inputs and at the end; the parent keeps
/// the last one, so an abort loses at most the categories of 100 inputs, not their count).
fn print_stats(next: u64, counts: &HashMap<&'static str, u64>) {
    let g = |k| counts.get(k).copied().unwrap_or(0);
    println!(
        "STATS {next} {} {} {} {} {} {}",
        g("parse_error"),
        g("invalid"),
        g("run_error"),
        g("ran"),
        g("nonfinite_ok"),
        g("panic")
    );
}

fn parent(args: &Args) -> i32 {
    let exe = std::env::current_exe().expect("current exe");
    let started = Instant::now();
    let mut start = 0u64;
    let names = [
        "parse_error",
        "invalid",
        "run_error",
        "ran",
        "nonfinite_ok",
        "panic",
    ];
    let mut totals = [0u64; 6];
    let (mut aborts, mut hangs) = (0u64, 0u64);
    while start < args.inputs {
        let left = args.seconds - started.elapsed().as_secs_f64();
        if left <= 0.0 {
            break;
        }
        // 4 GiB of address space: a terabyte allocation aborts instead of swapping.
        let out = Command::new("sh")
            .arg("-c")
            .arg("ulimit -v 4194304 2>/dev/null; exec \"$0\" \"$@\"")
            .arg(&exe)
            .args(["--child", &start.to_string()])
            .args(["--inputs", &args.inputs.to_string()])
            .args(["--seconds", &format!("{left}")])
            .args(["--seed", &args.seed.to_string()])
            .args(["--timeout-ms", &args.timeout_ms.to_string()])
            .arg("--corpus")
            .arg(&args.corpus)
            .arg("--inflight")
            .arg(&args.inflight)
            .stderr(Stdio::inherit())
            .output()
            .expect("spawn the fuzz child");
        let stdout = String::from_utf8_lossy(&out.stdout);
        let mut next = start;
        for line in stdout.lines().rev() {
            let f: Vec<&str> = line.split_whitespace().collect();
            if f.first() == Some(&"STATS") && f.len() == 8 {
                next = f[1].parse().unwrap_or(start);
                for (t, v) in totals.iter_mut().zip(&f[2..]) {
                    *t += v.parse::<u64>().unwrap_or(0);
                }
                break;
            }
        }
        match out.status.code() {
            Some(0) => break,
            Some(3) => {
                hangs += 1;
                let idx: u64 = stdout
                    .lines()
                    .rev()
                    .find_map(|l| l.strip_prefix("HANG "))
                    .and_then(|x| x.trim().parse().ok())
                    .unwrap_or(next);
                start = idx + 1;
            }
            _ => {
                aborts += 1;
                let text = std::fs::read_to_string(&args.inflight).unwrap_or_default();
                let (idx, body) = text.split_once('\n').unwrap_or(("", ""));
                let idx: u64 = idx.parse().unwrap_or(next);
                let p = save(
                    &args.corpus,
                    "abort",
                    &format!("child died: {}", out.status),
                    body,
                );
                eprintln!("ABORT input {idx} ({}): {}", out.status, p.display());
                start = idx + 1;
            }
        }
    }
    let _ = std::fs::remove_file(&args.inflight);
    let ran: u64 = totals.iter().sum::<u64>() + aborts + hangs;
    println!(
        "fuzz: {ran} inputs in {:.1} s (seed {}): {}, aborts {aborts}, hangs {hangs}",
        started.elapsed().as_secs_f64(),
        args.seed,
        names
            .iter()
            .zip(totals)
            .map(|(n, v)| format!("{n} {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let nonfinite = if args.allow_nonfinite { 0 } else { totals[4] };
    let found = nonfinite + totals[5] + aborts + hangs;
    if found > 0 {
        println!(
            "fuzz: {found} defects; inputs written to {}",
            args.corpus.display()
        );
        1
    } else {
        0
    }
}

fn main() {
    let args = parse_args();
    match args.child_start {
        Some(start) => child(&args, start),
        None => std::process::exit(parent(&args)),
    }
}
