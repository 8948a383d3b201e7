//! `simulation.thrust_floor`: the lower bound on the inherited thrust
//! (`vtol_follower::thrust_floor`) in scenarios.

use vtol_sim::error::ScenarioError;
use vtol_sim::scenario::thrust_floor::{FloorName, ThrustFloorSpec};
use vtol_sim::sweep::SweepSpec;
use vtol_sim::{Scenario, setup};

const PAPER_FORMATION: &str = include_str!("../../../scenarios/paper_formation.toml");

/// The V-B scenario with `thrust_floor = value` (`None`: the key removed, the default).
fn vb(value: Option<&str>) -> String {
    let key = "thrust_floor = \"off\"";
    assert!(PAPER_FORMATION.contains(key), "the paper file turns it off");
    match value {
        Some(v) => PAPER_FORMATION.replacen(key, &format!("thrust_floor = {v}"), 1),
        None => PAPER_FORMATION.replacen(key, "", 1),
    }
}

fn invalid_path(text: &str) -> String {
    match Scenario::from_toml_str(text) {
        Err(ScenarioError::Invalid { path, .. }) => path,
        other => panic!("expected an invalid field, got {other:?}"),
    }
}

#[test]
fn keys_parse_and_bad_floors_name_the_field() {
    let s = Scenario::from_toml_str(&vb(None)).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        s.simulation.thrust_floor,
        ThrustFloorSpec::Named(FloorName::Auto)
    );
    // auto: upper = f_min = 43 N, lower = 34.72 + (43 − 34.72)/4 = 36.79 N.
    let g = &s.gains;
    let fl = s
        .simulation
        .thrust_floor
        .floor(s.vehicle.mass_kg, g.k1 + g.k2, g.f_min_n)
        .unwrap()
        .unwrap_or_else(|| panic!("auto is on"));
    assert!((fl.upper - 43.0).abs() < 1e-12 && (fl.lower - 36.79).abs() < 1e-12);
    let off = Scenario::from_toml_str(PAPER_FORMATION).unwrap();
    assert_eq!(
        off.simulation.thrust_floor,
        ThrustFloorSpec::Named(FloorName::Off)
    );
    let text = off.to_toml_string().unwrap();
    assert!(text.contains("thrust_floor = \"off\""));
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), off);
    let e = Scenario::from_toml_str(&vb(Some("{ lower_n = 40.0, upper_n = 42.0 }"))).unwrap();
    assert_eq!(
        e.simulation.thrust_floor,
        ThrustFloorSpec::Explicit {
            lower_n: 40.0,
            upper_n: 42.0
        }
    );
    assert_eq!(
        Scenario::from_toml_str(&e.to_toml_string().unwrap()).unwrap(),
        e
    );
    // m(k1 + k2) = 34.72 N: a floor at or below it does not keep ‖F‖ > 0.
    assert_eq!(
        invalid_path(&vb(Some("{ lower_n = 34.0, upper_n = 42.0 }"))),
        "simulation.thrust_floor.lower_n"
    );
    assert_eq!(
        invalid_path(&vb(Some("{ lower_n = 40.0, upper_n = 40.0 }"))),
        "simulation.thrust_floor.upper_n"
    );
    assert_eq!(
        invalid_path(&vb(Some("{ lower_n = nan, upper_n = 42.0 }"))),
        "simulation.thrust_floor.lower_n"
    );
    assert!(Scenario::from_toml_str(&vb(Some("\"sometimes\""))).is_err());
}

/// Sample 251 of the seed-1 V-B sweep: follower 3's inherited thrust dips below
/// m(k1 + k2) = 34.72 N (its parents' thrust dips and their axes spread), so `F` of (11)
/// can vanish, and its commanded thrust falls to ~1 N. Without the floor the run is
/// refused by the step guard (blend) or commands over 1 kN·m (hybrid heading); with the
/// default floor follower 3's thrust stays at or above the floor's lower bound along the
/// virtual leader's axis and the torque below the 500 N·m target.
#[test]
fn sample_251_survives_with_the_floor() {
    let run = |text: &str| {
        let s = Scenario::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"));
        let d = vtol_sim::sweep::sample::draw(&s, &SweepSpec::default(), 1, 251)
            .unwrap_or_else(|e| panic!("{}", e.reason));
        let mut f = d.formation;
        let dt = d.scenario.simulation.integrator.step_s;
        let (mut peak, mut min_ff) = (0.0f64, f64::INFINITY);
        // The blow-up is at 0.028 s; 2 s covers the transient of the inherited thrust.
        for _ in 0..2000 {
            if let Err(e) = f.step(dt) {
                return Err(e.to_string());
            }
            peak = f
                .law_outputs()
                .map(|o| o.inputs.torque.norm())
                .fold(peak, f64::max);
            let vl = f.virtual_leader(3).unwrap_or_else(|| panic!("follower 3"));
            let u = vl.attitude.matrix().column(2).into_owned();
            min_ff = min_ff.min(vl.feedforward.dot(&u) * 4.34);
        }
        Ok((peak, min_ff))
    };
    let (peak, min_ff) = run(&vb(None)).unwrap_or_else(|e| panic!("{e}"));
    assert!(peak <= 500.0, "peak |τ| {peak} N·m");
    // The floor's lower bound 36.79 N, to round-off.
    assert!(min_ff >= 36.79 - 1e-9, "inherited thrust {min_ff} N");
    let (peak_off, min_off) = run(PAPER_FORMATION).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        peak_off > 1000.0 && min_off < 34.72,
        "{peak_off} N·m, {min_off} N"
    );
    let blend = PAPER_FORMATION.replacen(
        "kinematics = \"paper\"",
        "kinematics = \"paper\"\nheading = \"blend\"",
        1,
    );
    assert!(run(&blend).is_err(), "the blend without floor fails");
}

/// The summary reports each follower's certified and observed thrust margin: with the
/// floor every follower of V-B is certified (margin at least lower − m(k1 + k2) =
/// 2.07 N) and observes at least that; without it follower 3 (two parents, level 2) is
/// not certified, and the certificate's warnings name it with the numbers.
#[test]
fn summary_reports_certified_and_observed_margins() {
    let short = |text: &str| text.replacen("duration_s = 60.0", "duration_s = 3.0", 1);
    let s = Scenario::from_toml_str(&short(&vb(None))).unwrap();
    let run = vtol_sim::run(&s).unwrap_or_else(|e| panic!("{e}"));
    for f in &run.summary.followers {
        let c = f
            .certified_thrust_margin_n
            .unwrap_or_else(|| panic!("{f:?}"));
        let o = f
            .observed_thrust_margin_n
            .unwrap_or_else(|| panic!("{f:?}"));
        assert!(
            c >= 36.79 - 34.72 - 1e-9,
            "follower {}: certified {c}",
            f.id
        );
        assert!(
            o >= c - 1e-9,
            "follower {}: observed {o} < certified {c}",
            f.id
        );
        // Shared gains: every follower's band is the paper's m(k1 + k2) = 4.34 · 8 N.
        let band = f.thrust_band_n.unwrap_or_else(|| panic!("{f:?}"));
        assert!(
            (band - 34.72).abs() < 1e-9,
            "follower {}: band {band}",
            f.id
        );
    }
    let json = serde_json::to_string(&run.summary).unwrap();
    assert!(
        json.contains("\"certified_thrust_margin_n\"")
            && json.contains("\"observed_thrust_margin_n\"")
            && json.matches("\"thrust_band_n\"").count() == 1 + run.summary.followers.len()
    );

    let off = Scenario::from_toml_str(&short(PAPER_FORMATION)).unwrap();
    let f = setup::build(&off).unwrap();
    let cert = vtol_sim::certificate::certificate(&off, &f).unwrap();
    let warnings = cert.warnings();
    assert!(!cert.certified());
    assert!(
        warnings
            .iter()
            .any(|w| w.starts_with("follower 3 (level 2)")),
        "{warnings:?}"
    );
    let run = vtol_sim::run(&off).unwrap_or_else(|e| panic!("{e}"));
    let f3 = &run.summary.followers[2];
    assert!(
        f3.certified_thrust_margin_n.is_some_and(|c| c <= 0.0),
        "{f3:?}"
    );
}
