//! Every file in `scenarios/` parses, validates, passes what `vtol-sim validate` checks
//! on the built formation (Theorem 1's gains, Lemma 4's `D`, the first step), whatever its
//! laws, and survives a round trip through TOML; and the two scenarios no other test runs, `trajectory_lemniscate.toml` and
//! `mixed_laws.toml`, converge, run unchanged (their own horizons and steps).

use std::path::{Path, PathBuf};

use vtol_sim::Scenario;
use vtol_sim::scenario::law::LawName;

fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn load(name: &str) -> Scenario {
    let path = scenarios_dir().join(name);
    Scenario::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn every_shipped_scenario_is_runnable() {
    let dir = scenarios_dir();
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(Result::ok)
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    for name in &names {
        let s = load(name);
        vtol_sim::law_setup::check_runnable(&s).unwrap_or_else(|e| panic!("{name}: {e}"));
        // Written back (as a run folder's scenario.toml) and read again, it is the same.
        let text = s.to_toml_string().unwrap_or_else(|e| panic!("{name}: {e}"));
        let back = Scenario::from_toml_str(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(back, s, "{name} changed in a round trip:\n{text}");
    }
    // The folder was read (not an empty or wrong directory): the files shipped today.
    for expected in [
        "paper_formation.toml",
        "paper_set_point.toml",
        "trajectory_lemniscate.toml",
        "mixed_laws.toml",
    ] {
        assert!(
            names.iter().any(|n| n == expected),
            "{expected} in {names:?}"
        );
    }
    assert!(names.len() >= 9, "{names:?}");
}

#[test]
fn the_lemniscate_formation_converges_and_reports_the_leaders_thrust() {
    let s = load("trajectory_lemniscate.toml");
    let r = vtol_sim::runner::run(&s).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(r.summary.followers.len(), 3);
    for f in &r.summary.followers {
        // The run's criterion (‖e_p‖ < 0.1 m, attitude error < 1° to the end), reached
        // well before the 40 s horizon.
        let t = f.convergence_time_s.unwrap_or(f64::INFINITY);
        assert!(t < 30.0, "follower {} converged at {t}: {f:?}", f.id);
        assert!(f.final_position_error_m < 0.1, "{f:?}");
    }
    // The leader's thrust along the lemniscate of Gerono a [sin θ, ½ sin 2θ, 0], θ = ω t:
    // the horizontal acceleration is a ω² [sin θ, 2 sin 2θ], of squared norm
    // a² ω⁴ (s + 16 s (1 − s)) with s = sin² θ, largest at s = 17/32; f_d = m ‖g e₃ − a‖.
    // At t0 (θ = 0) it is m g, the smallest value.
    let (m, g, a, w) = (0.5, 9.81, 3.0, 0.4);
    let s_max: f64 = 17.0 / 32.0;
    let acc_max = a * w * w * (s_max + 16.0 * s_max * (1.0 - s_max)).sqrt();
    let f_max = m * (g * g + acc_max * acc_max).sqrt();
    let [lo, hi] = r.summary.leader_thrust_range_n;
    // 1e-9 N: rounding of the closed form. 1e-5 N: the 2 ms steps sample θ every
    // 0.0008 rad and f_d is flat (quadratic) at its maximum, so the largest sampled value
    // misses the true one by far less.
    assert!(
        (r.summary.leader_thrust_n - m * g).abs() < 1e-9,
        "{:?}",
        r.summary
    );
    assert!((lo - m * g).abs() < 1e-9, "min f_d {lo} vs m g");
    assert!(
        hi <= f_max + 1e-9 && hi > f_max - 1e-5,
        "max f_d {hi} vs {f_max}"
    );
    // The log's leader rows carry the same thrust (the summary is not the nominal m g).
    let logged = r
        .log
        .rows()
        .iter()
        .filter(|row| row.agent == 0)
        .map(|row| row.thrust)
        .fold(0.0, f64::max);
    assert!(
        logged > m * g + 0.01 && logged <= hi,
        "logged {logged}, range {lo}..{hi}"
    );
}

#[test]
fn the_mixed_laws_formation_converges() {
    let s = load("mixed_laws.toml");
    assert_eq!(
        s.follower_laws(),
        [LawName::Peng2018, LawName::Lee2010, LawName::Peng2018]
    );
    let r = vtol_sim::runner::run(&s).unwrap_or_else(|e| panic!("{e}"));
    for f in &r.summary.followers {
        // The run's criterion within the paper's 60 s horizon (the all-paper run converges
        // by 30 s; see tests/paper_scenarios.rs at the workspace root).
        assert!(
            f.convergence_time_s.is_some(),
            "follower {} did not converge: {f:?}",
            f.id
        );
        assert!(f.final_position_error_m < 0.1, "{f:?}");
    }
    // Lee's follower has no fallback heading.
    assert!(!r.summary.followers[1].heading_fallback_used);
    // A constant-thrust leader: the range is the one value f0 = 43.3 N of the file.
    assert_eq!(r.summary.leader_thrust_n, 43.3);
    assert_eq!(r.summary.leader_thrust_range_n, [43.3, 43.3]);
}
