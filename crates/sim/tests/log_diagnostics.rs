//! The log's diagnostics columns (`R_c`, `e_E`, `V_p`, `V_R`, the margin of (21), the
//! hybrid heading state) on the Section V-B formation, checked against quantities the log
//! also holds and against the summary, which tracks the margin at every integrator step.

use nalgebra::{Quaternion, UnitQuaternion};
use vtol_sim::log::CSV_HEADER;
use vtol_sim::{Log, Run, Scenario};

const PAPER: &str = include_str!("../../../scenarios/paper_formation.toml");

/// Section V-B over its first `duration` seconds at a 5 ms step, logged at `log_hz`.
fn run(duration: &str, log_hz: &str) -> Run {
    let text = PAPER
        .replacen("step_s = 0.001", "step_s = 0.005", 1)
        .replacen("duration_s = 60.0", &format!("duration_s = {duration}"), 1)
        .replacen("log_rate_hz = 20.0", &format!("log_rate_hz = {log_hz}"), 1);
    let s = Scenario::from_toml_str(&text).unwrap_or_else(|e| panic!("{e}"));
    vtol_sim::run(&s).unwrap_or_else(|e| panic!("{e}"))
}

fn unit(q: [f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(Quaternion::new(q[0], q[1], q[2], q[3]))
}

#[test]
fn e_e_is_the_attitude_error_of_the_logged_r_c_and_attitude() {
    // (17): e_E = (E − Eᵀ)^∨ / (2(1 + tr E)) with E = R_cᵀR; for the unit quaternion
    // q_E = q_c* q = (w, v) this is v / (2w) (since (E − Eᵀ)^∨ = 4wv, 1 + tr E = 4w²): an
    // independent route from the two logged quaternions. The quaternions carry a few ulps
    // of conversion error and w stays near 1 here, so 1e-12 is a wide margin.
    let r = run("20.0", "20.0");
    let mut kept = 0;
    for row in r.log.rows().iter().filter(|row| row.agent > 0) {
        let rc = unit(row.commanded_attitude);
        assert!((rc.into_inner().norm() - 1.0).abs() < 1e-14, "{row:?}");
        assert!(row.commanded_attitude[0] >= 0.0);
        let qe = rc.inverse() * unit(row.attitude_quaternion());
        assert!(qe.w > 0.1, "E far from I in this run: {row:?}");
        let want = qe.imag() / (2.0 * qe.w);
        for k in 0..3 {
            assert!((row.e_e[k] - want[k]).abs() < 1e-12, "t {} {row:?}", row.t);
        }
        assert!(row.v_p >= 0.0 && row.v_r >= 0.0, "{row:?}");
        kept += 1;
    }
    // 3 followers × 401 instants.
    assert_eq!(kept, 3 * 401);
}

#[test]
fn leader_rows_have_the_documented_values() {
    let r = run("2.0", "20.0");
    let mut kept = 0;
    for row in r.log.rows().iter().filter(|row| row.agent == 0) {
        assert_eq!(
            row.commanded_attitude,
            row.attitude_quaternion(),
            "R_c ≠ R_0"
        );
        assert_eq!((row.e_e, row.v_p, row.v_r), ([0.0; 3], 0.0, 0.0));
        assert_eq!((row.heading_reference, row.heading_switches), (0, 0));
        // f_0 − (f_0 − m(k1 + k2)) = m(k1 + k2) = 4.34 kg × (5 + 3) /s² = 34.72 N (the
        // scenario's vehicle and gains), up to the rounding of one subtraction near 43 N.
        assert!((row.thrust_margin - 34.72).abs() < 1e-12, "{row:?}");
        kept += 1;
    }
    assert_eq!(kept, 41);
}

#[test]
fn logged_margin_at_every_step_has_the_summary_minimum() {
    // At one row per integrator step the log sees every evaluation the summary does, so
    // its minimum of f − (f_d − m(k1 + k2)) is the summary's, bit for bit; at a coarser
    // log rate it can only be larger.
    let fine = run("3.0", "200.0");
    let coarse = run("3.0", "20.0");
    for (r, exact) in [(&fine, true), (&coarse, false)] {
        for f in &r.summary.followers {
            let logged = r
                .log
                .agent(f.id)
                .map(|row| row.thrust_margin)
                .fold(f64::INFINITY, f64::min);
            if exact {
                assert_eq!(logged, f.min_thrust_margin_n, "follower {}", f.id);
            } else {
                assert!(logged >= f.min_thrust_margin_n, "follower {}", f.id);
            }
        }
    }
    assert_eq!(fine.summary.followers.len(), 3);
}

#[test]
fn heading_state_without_hybrid_heading_is_the_primary() {
    let r = run("2.0", "20.0");
    assert!(
        r.log
            .rows()
            .iter()
            .all(|row| row.heading_reference == 0 && row.heading_switches == 0)
    );
    assert_eq!(r.log.rows().len(), 4 * 41);
}

#[test]
fn the_diagnostics_survive_the_csv_round_trip() {
    let r = run("2.0", "20.0");
    let text = r.log.to_csv();
    assert!(text.starts_with(&CSV_HEADER.join(",")));
    let back = Log::from_csv(&text, "log.csv").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(back, r.log);
}
