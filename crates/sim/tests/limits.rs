//! Hardening, "unbounded sizes from the file" and "hangs": every count and every
//! derived allocation is bounded at validation with the limit named in the message, and
//! the rejection sampler's work is bounded (a margin near 180° is refused).

use vtol_sim::Scenario;

const PAPER: &str = include_str!("../../../scenarios/paper_formation.toml");

/// The validation message of the paper scenario with each `(from, to)` replaced and
/// `extra` (TOML tables) appended; panics when it is accepted or a `from` is absent.
fn refused(edits: &[(&str, &str)], extra: &str) -> String {
    let mut text = PAPER.to_string();
    for (from, to) in edits {
        assert!(text.contains(from), "{from:?} not in the paper scenario");
        text = text.replacen(from, to, 1);
    }
    text = format!("{text}\n{extra}");
    match Scenario::from_toml_str(&text).and_then(|s| s.validate()) {
        Err(e) => e.to_string(),
        Ok(()) => panic!("accepted: {edits:?} {extra}"),
    }
}

fn accepted(extra: &str) {
    let text = format!("{PAPER}\n{extra}");
    Scenario::from_toml_str(&text).unwrap_or_else(|e| panic!("{extra}: {e}"));
}

#[test]
fn huge_counts_are_refused_with_the_field_and_the_limit() {
    let none: &[(&str, &str)] = &[];
    let cases = [
        (
            none,
            "[faults]\ndelay_periods = 18446744073709551615",
            "faults.delay_periods",
            "MAX_DELAY_PERIODS",
        ),
        (
            none,
            "[faults]\nwind = { gust_amplitude_n = 1.0, gust_components = 4000000000 }",
            "faults.wind.gust_components",
            "MAX_GUST_COMPONENTS",
        ),
        (
            &[("duration_s = 60.0", "duration_s = 1e9")],
            "",
            "simulation.duration_s",
            "MAX_STEPS",
        ),
        (
            // 1e7 steps (≤ MAX_STEPS) but 1000 Hz × 4 agents × 1e4 s = 4e7 log rows.
            &[
                ("log_rate_hz = 20.0", "log_rate_hz = 1000.0"),
                ("duration_s = 60.0", "duration_s = 10000.0"),
            ],
            "",
            "simulation.log_rate_hz",
            "MAX_LOG_ROWS",
        ),
        (
            none,
            "[sweep]\nlayered_graph = { width = 3, max_parents = 18446744073709551615 }",
            "sweep.layered_graph.max_parents",
            "MAX_FOLLOWERS",
        ),
        (
            none,
            "[sweep]\nmax_attitude_draws = 18446744073709551615",
            "sweep.max_attitude_draws",
            "MAX_ATTITUDE_DRAWS",
        ),
        (
            none,
            "[sweep]\nattitude_margin_deg = 179.9",
            "sweep.attitude_margin_deg",
            "MIN_ATTITUDE_ACCEPTANCE",
        ),
    ];
    for (edits, extra, path, limit) in cases {
        let msg = refused(edits, extra);
        assert!(msg.starts_with(path), "{extra}: {msg}");
        assert!(msg.contains(limit), "{extra}: {msg}");
    }
}

#[test]
fn counts_within_the_limits_are_accepted() {
    // The same fields at ordinary values pass, so the refusals above are the limits'.
    accepted("[faults]\ndelay_periods = 3");
    accepted("[faults]\nwind = { gust_amplitude_n = 1.0, gust_components = 8 }");
    accepted("[sweep]\nlayered_graph = { width = 3, max_parents = 2 }");
    // A 160° margin keeps a draw with probability (a − sin a)/π ≈ 0.0022 (a = 20°), just
    // above MIN_ATTITUDE_ACCEPTANCE = 1e-3.
    accepted("[sweep]\nattitude_margin_deg = 160.0\nmax_attitude_draws = 100000");
}

#[test]
fn a_first_step_turning_by_pi_or_more_is_refused_by_build() {
    // |ω|·dt = 4 rad/s · 1 s > π on the first step; |ω| = 4 is within MAX_RATE_RAD_S, so
    // only the one-step check can refuse it. The same rate at 1 ms steps builds.
    let slow = "duration_s = 60.0\nintegrator = { method = \"rk4\", step_s = 0.001 }";
    assert!(PAPER.contains(slow));
    let spin = "angular_velocity_rad_s = [0.0, 0.0, 4.0]";
    for (from, to, path) in [
        (
            "angular_velocity_rad_s = [0.0, 0.0, 0.0]",
            spin.to_string(),
            "leader.angular_velocity_rad_s",
        ),
        (
            "[[followers]]",
            format!("[[followers]]\n{spin}"),
            "followers[0].angular_velocity_rad_s",
        ),
    ] {
        assert!(PAPER.contains(from));
        for (step, ok) in [("0.001", true), ("1.0", false)] {
            // A 1 s step needs a 1 Hz log (the log period is a whole number of steps).
            let text = PAPER
                .replacen(from, &to, 1)
                .replacen("step_s = 0.001", &format!("step_s = {step}"), 1)
                .replacen("log_rate_hz = 20.0", "log_rate_hz = 1.0", 1);
            // `from_toml_str` validates; `build` checks the formation's states again.
            let built = Scenario::from_toml_str(&text).and_then(|s| vtol_sim::setup::build(&s));
            match (built, ok) {
                (Ok(_), true) => {}
                (Err(e), false) => {
                    let e = e.to_string();
                    assert!(e.starts_with(path) && e.contains("below π"), "{e}");
                }
                (Ok(_), false) => panic!("{path} at step {step}: built"),
                (Err(e), true) => panic!("{path} at step {step}: {e}"),
            }
        }
    }
}

#[test]
fn theorem_1_and_the_first_rotation_are_refused_by_validate_not_only_by_run() {
    // The fuzz's remaining run errors were Theorem 1 refusals at build: `validate` now
    // checks the gains as the controller does. k1 = 6: m(k1 + k2) = 4.34 · 9 = 39.06 <
    // 43 passes; k1 = 7: 43.4 ≥ 43 fails.
    for (k1, ok) in [("6.0", true), ("7.0", false)] {
        let text = PAPER.replacen("k1 = 5.0", &format!("k1 = {k1}"), 1);
        let s = Scenario::from_toml_str(&text);
        match (s, ok) {
            (Ok(s), true) => s.validate().expect("k1 = 6 is valid"),
            // The condition ties mass, k1, k2 and f_min: the `gains` table is named.
            (Err(e), false) => {
                let e = e.to_string();
                assert!(e.starts_with("gains: Theorem 1"), "{e}");
            }
            (Ok(_), false) => panic!("k1 = 7 validated"),
            (Err(e), true) => panic!("k1 = 6: {e}"),
        }
    }
    let text = PAPER
        .replacen(
            "angular_velocity_rad_s = [0.0, 0.0, 0.0]",
            "angular_velocity_rad_s = [0.0, 0.0, 4.0]",
            1,
        )
        .replacen("step_s = 0.001", "step_s = 1.0", 1)
        .replacen("log_rate_hz = 20.0", "log_rate_hz = 1.0", 1);
    let e = Scenario::from_toml_str(&text).expect_err("|ω|·dt = 4 rad refused");
    assert!(
        e.to_string().starts_with("leader.angular_velocity_rad_s"),
        "{e}"
    );
}

#[test]
fn a_scenario_broken_at_the_first_step_is_refused_by_check_runnable() {
    // A leader torque of 1e6 N·m (≤ MAX_GAIN) on J = diag(0.1, 0.2, 0.3) spins it at
    // ~1e7 rad/s²: over a 10 ms step it turns by ≫ π, which the integrator refuses. The
    // data are valid; `setup::check_runnable` (what `vtol-sim validate` runs) takes the
    // first step and names the leader. With 1e-4 N·m (the shipped value) it builds.
    let shipped = "amplitude_n_m = 1.0e-4";
    assert!(PAPER.contains(shipped));
    for (torque, ok) in [("1.0e-4", true), ("1.0e6", false)] {
        let text = PAPER
            .replacen(shipped, &format!("amplitude_n_m = {torque}"), 1)
            .replacen("step_s = 0.001", "step_s = 0.01", 1);
        let s = Scenario::from_toml_str(&text).expect("the data are valid");
        match (vtol_sim::setup::check_runnable(&s), ok) {
            (Ok(_), true) => {}
            (Err(e), false) => {
                let e = e.to_string();
                assert!(e.starts_with("leader") && e.contains("first step"), "{e}");
            }
            (Ok(_), false) => panic!("torque {torque}: built"),
            (Err(e), true) => panic!("torque {torque}: {e}"),
        }
    }
}

/// A nearly singular inertia (λ_min / λ_max below `MIN_INERTIA_EIGEN_RATIO`), diagonal or
/// full, is refused by validation naming `vehicle.inertia_kg_m2` and the limit; a merely
/// unequal one (ratio 1e-3) is accepted.
#[test]
fn nearly_singular_inertia_is_refused_naming_the_field_and_the_limit() {
    let from = "inertia_kg_m2 = { diagonal = [0.1, 0.2, 0.3] }";
    for to in [
        "inertia_kg_m2 = { diagonal = [0.1, 1e-9, 0.3] }",
        // Full: eigenvalues 0.2 ± 0.2(1 − 1e-8) and 0.3: ratio ≈ 5e-9 / 0.3.
        "inertia_kg_m2 = { full = [[0.2, 0.199999998, 0.0], [0.199999998, 0.2, 0.0], [0.0, 0.0, 0.3]] }",
    ] {
        let e = refused(&[(from, to)], "");
        assert!(e.contains("vehicle.inertia_kg_m2"), "{e}");
        assert!(e.contains("MIN_INERTIA_EIGEN_RATIO = 1e-6"), "{e}");
    }
    let ok = PAPER.replacen(from, "inertia_kg_m2 = { diagonal = [0.1, 3e-4, 0.3] }", 1);
    assert_ne!(ok, PAPER);
    Scenario::from_toml_str(&ok).expect("ratio 1e-3 is a valid (unusual) vehicle");
}
