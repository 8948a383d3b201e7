//! The other settings of the format also reach the formation goal: the 12-UAV, 3-layer
//! DAG; zero-order-hold control; `exact` virtual-leader kinematics; a coarser step.
//!
//! Measured (vtol-sim run, this code): paper_formation with ZOH at 100 Hz converges at
//! 29.95 / 27.20 / 29.65 s; with `exact` kinematics at 29.95 / 27.35 / 29.65 s and
//! follower 3's final attitude error drops from 4.7e-5° (paper) to 8.5e-7°; at a 5 ms step
//! the convergence times equal the 1 ms ones to the 20 Hz log resolution. dag_12 at 1 ms:
//! every follower converges by 47.15 s (follower 9, three parents).

use vtol::sim::{Scenario, Summary};

const FORMATION: &str = include_str!("../scenarios/paper_formation.toml");

fn run(text: &str) -> Summary {
    let s = Scenario::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"));
    vtol::sim::run(&s).unwrap_or_else(|e| panic!("{e}")).summary
}

fn with(from: &str, to: &str) -> String {
    assert!(FORMATION.contains(from), "test setup: `{from}`");
    FORMATION.replacen(from, to, 1)
}

fn times(s: &Summary) -> Vec<f64> {
    for f in &s.followers {
        assert!(!f.heading_fallback_used, "{f:?}");
    }
    times_any_heading(s)
}

/// The convergence times, whatever heading reference the followers flew.
fn times_any_heading(s: &Summary) -> Vec<f64> {
    s.followers
        .iter()
        .map(|f| {
            f.convergence_time_s
                .unwrap_or_else(|| panic!("{}: UAV {} did not converge", s.scenario, f.id))
        })
        .collect()
}

#[test]
fn dag_12_converges() {
    // A 5 ms step keeps this test short (11 followers); the 1 ms run converges by 47.15 s.
    let text =
        include_str!("../scenarios/dag_12.toml").replacen("step_s = 0.001", "step_s = 0.005", 1);
    let s = run(&text);
    assert_eq!(s.followers.len(), 11);
    // Followers 2 and 3 start more than 150° from their R_c: the hybrid heading's
    // synergistic jump (docs/errata.md, "A hybrid heading for Remark 4") leaves b1d.
    for t in times_any_heading(&s) {
        assert!(t < 55.0, "converged only at {t} s");
    }
    // Three-parent followers are included (6, 9, 11).
    assert!(s.followers.iter().filter(|f| f.parents.len() == 3).count() == 3);
}

#[test]
fn zero_order_hold_and_exact_kinematics_converge() {
    let zoh = run(&with(
        "control = \"continuous\"",
        "control = { zero_order_hold = { rate_hz = 100.0 } }",
    ));
    for t in times(&zoh) {
        assert!(
            t < 38.0,
            "ZOH: converged only at {t} s (measured ≤ 29.95 s)"
        );
    }
    let exact = run(&with("kinematics = \"paper\"", "kinematics = \"exact\""));
    for t in times(&exact) {
        assert!(
            t < 38.0,
            "exact: converged only at {t} s (measured ≤ 29.95 s)"
        );
    }
    // Exact kinematics removes erratum 4's transient approximation for the two-parent
    // follower 3: its final attitude error is far below the paper mode's 4.7e-5°.
    let f3 = &exact.followers[2];
    assert!(f3.final_attitude_error_deg < 1e-5, "{f3:?}");
}

#[test]
fn a_coarser_step_gives_the_same_convergence() {
    let fine = times(&run(FORMATION));
    let coarse = times(&run(&with("step_s = 0.001", "step_s = 0.005")));
    for (a, b) in fine.iter().zip(&coarse) {
        // Within one log period (0.05 s) plus rounding.
        assert!((a - b).abs() <= 0.051, "1 ms: {a} s, 5 ms: {b} s");
    }
}
