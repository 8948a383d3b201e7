//! A scenario serialised and parsed back is identical, for the shipped files and for
//! variants that exercise every alternative of the format.

use vtol::sim::Scenario;

fn round_trip(text: &str) -> Scenario {
    let s = Scenario::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"));
    let written = s.to_toml_string().unwrap_or_else(|e| panic!("{e}"));
    let back = Scenario::from_toml_str(&written).unwrap_or_else(|e| panic!("{e}\n{written}"));
    assert_eq!(s, back, "round trip changed the scenario:\n{written}");
    // And a second pass is a fixed point of the text itself.
    assert_eq!(back.to_toml_string().ok(), Some(written));
    s
}

#[test]
fn shipped_scenarios_round_trip() {
    round_trip(include_str!("../scenarios/paper_set_point.toml"));
    round_trip(include_str!("../scenarios/paper_formation.toml"));
    let big = round_trip(include_str!("../scenarios/dag_12.toml"));
    assert_eq!(big.followers.len(), 11);
    // Some followers have two or three parents.
    let parents = |i: usize| big.graph.edges.iter().filter(|e| e.child == i).count();
    assert!((1..=11).any(|i| parents(i) == 2) && (1..=11).any(|i| parents(i) == 3));
}

#[test]
fn every_alternative_round_trips() {
    let base = include_str!("../scenarios/paper_formation.toml");
    let variants = [
        (
            "inertia_kg_m2 = { diagonal = [0.1, 0.2, 0.3] }",
            "inertia_kg_m2 = { full = [[0.1, 0.01, 0.0], [0.01, 0.2, 0.0], [0.0, 0.0, 0.3]] }",
        ),
        (
            "euler_deg = [0.0, 0.0, 60.0]",
            "euler_rad = [0.0, 0.0, 1.0471975511965976]",
        ),
        (
            "inputs = { sinusoidal_torque = { thrust_n = 43.3, amplitude_n_m = 1.0e-4, angular_frequency_rad_s = 0.01 } }",
            "inputs = { constant = { thrust_n = 43.3, torque_n_m = [0.0, 1.0e-4, 0.0] } }",
        ),
        (
            "inputs = { sinusoidal_torque = { thrust_n = 43.3, amplitude_n_m = 1.0e-4, angular_frequency_rad_s = 0.01 } }",
            "inputs = \"hover\"",
        ),
        (
            "control = \"continuous\"",
            "control = { zero_order_hold = { rate_hz = 100.0 } }",
        ),
        ("kinematics = \"paper\"", "kinematics = \"exact\""),
        ("method = \"rk4\"", "method = \"lie_euler\""),
        ("formats = [\"png\", \"svg\"]", "formats = []"),
        ("[output]\ncsv = true", "[output]\ncsv = false"),
    ];
    for (from, to) in variants {
        assert!(base.contains(from), "test setup: `{from}`");
        round_trip(&base.replacen(from, to, 1));
    }
    // Defaults (no [output] table, no velocities, no λ) survive as well.
    let minimal = base
        .split("[output]")
        .next()
        .unwrap_or(base)
        .replace("velocity_m_s = [0.45, 0.55, 0.5]\n", "")
        .replace(", lambda = 0.5", "");
    let s = round_trip(&minimal);
    assert_eq!(s.graph.default_lambda, 0.5);
}
