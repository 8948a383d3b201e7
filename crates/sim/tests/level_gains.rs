//! `simulation.level_gains`: certified per-level gains in scenarios — parsed and written
//! back, designed so that every follower's certified margin is positive, flown with each
//! follower's own gains (its law, its band in the summary), and refused with the field
//! named where no positive gains certify or the combination is not supported.

use vtol_sim::error::ScenarioError;
use vtol_sim::scenario::level_gains::{CertifiedGainsSpec, LevelGainsName, LevelGainsSpec};
use vtol_sim::{Scenario, setup};

const PAPER_FORMATION: &str = include_str!("../../../scenarios/paper_formation.toml");

/// The V-B scenario (3 followers, 2 levels), `duration_s` seconds, the floor key `floor`
/// and `level_gains = gains` added to `[simulation]`.
fn vb(gains: &str, floor: &str, duration_s: f64) -> String {
    let key = "thrust_floor = \"off\"";
    assert!(PAPER_FORMATION.contains(key));
    PAPER_FORMATION
        .replacen(
            key,
            &format!("thrust_floor = {floor}\nlevel_gains = {gains}"),
            1,
        )
        .replacen(
            "duration_s = 60.0",
            &format!("duration_s = {duration_s}"),
            1,
        )
}

fn invalid_path(text: &str) -> String {
    match Scenario::from_toml_str(text) {
        Err(ScenarioError::Invalid { path, reason }) => {
            assert!(!reason.is_empty());
            path
        }
        other => panic!("expected an invalid field, got {other:?}"),
    }
}

#[test]
fn keys_parse_and_write_back() {
    let s = Scenario::from_toml_str(&vb("\"certified\"", "\"off\"", 1.0)).unwrap();
    assert_eq!(
        s.simulation.level_gains,
        LevelGainsSpec::Named(LevelGainsName::Certified)
    );
    assert_eq!(
        Scenario::from_toml_str(&s.to_toml_string().unwrap()).unwrap(),
        s
    );
    let s = Scenario::from_toml_str(&vb(
        "{ keep = 0.3, attitude_error_deg = 2.0 }",
        "\"off\"",
        1.0,
    ))
    .unwrap();
    assert_eq!(
        s.simulation.level_gains,
        LevelGainsSpec::Certified(CertifiedGainsSpec {
            keep: Some(0.3),
            attitude_error_deg: Some(2.0)
        })
    );
    assert_eq!(
        Scenario::from_toml_str(&s.to_toml_string().unwrap()).unwrap(),
        s
    );
    // The paper's file has none: shared, not written back.
    let paper = Scenario::from_toml_str(PAPER_FORMATION).unwrap();
    assert!(paper.simulation.level_gains.is_default());
    assert!(paper.level_gains().unwrap().is_none());
    assert!(!paper.to_toml_string().unwrap().contains("level_gains"));
}

/// Both levels fly less than the paper's `k1 + k2 = 8` (with which follower 3 is not
/// certified); on this two-level graph the largest common scale binds both (raising level
/// 1 costs level 2 its guarantee). Every certified margin is at least κ of its guarantee.
#[test]
fn certified_gains_are_per_level_and_certify() {
    let s = Scenario::from_toml_str(&vb("\"certified\"", "\"off\"", 1.0)).unwrap();
    let levels = s.level_gains().unwrap().unwrap();
    assert_eq!(levels.len(), 3);
    let sums: Vec<f64> = levels.iter().map(|g| g.k1 + g.k2).collect();
    assert!(
        sums[1] < 8.0 && sums[2] < 8.0 && sums[1] > 1.0 && sums[2] > 1.0,
        "{sums:?}"
    );
    let per_follower = s.follower_gains().unwrap();
    assert_eq!(per_follower[0], levels[1]);
    assert_eq!(per_follower[1], levels[1]);
    assert_eq!(per_follower[2], levels[2]);
    let bands = s.follower_bands().unwrap();
    assert!((bands[2] - 4.34 * sums[2]).abs() < 1e-12);
    let f = setup::build(&s).unwrap();
    // Each follower flies its own level's gains.
    for i in 1..=3 {
        assert_eq!(*f.follower_law(i).unwrap().gains(), per_follower[i - 1]);
    }
    let report = vtol_sim::certificate::report(&s, &f).unwrap();
    assert!(report.certificate.certified(), "{:?}", report.lines());
    for c in &report.certificate.followers {
        assert!(c.margin >= 0.5 * c.thrust_lower * (1.0 - 1e-12), "{c:?}");
    }
    let lines = report.lines();
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("certified gains, level 2")),
        "{lines:?}"
    );
    assert!(
        lines.iter().any(|l| l.starts_with("follower 3 (level 2)")),
        "{lines:?}"
    );
    // V-B starts up to 60° off: Lemma 4 does not keep the errors within 1°, and says so.
    let w = report.warnings();
    assert!(w.iter().any(|w| w.contains("theta_E = 1.000 deg")), "{w:?}");
}

/// With the floor (`auto`, band from the largest level gains) every follower's observed
/// margin stays above the certified one at every step of a 2 s run, measured against its
/// own band.
#[test]
fn certified_run_with_floor_keeps_the_margin() {
    let s = Scenario::from_toml_str(&vb("\"certified\"", "\"auto\"", 2.0)).unwrap();
    let floor = s.thrust_floor().unwrap().unwrap();
    let widest = 4.34 * s.largest_gain_sum().unwrap();
    assert!((floor.lower - (widest + 0.25 * (43.0 - widest))).abs() < 1e-12);
    let run = vtol_sim::run(&s).unwrap_or_else(|e| panic!("{e}"));
    let levels = s.level_gains().unwrap().unwrap();
    // The run's band is the shared gains' (the paper's k1 + k2 = 8), each follower's its
    // level's: followers 1, 2 on level 1, follower 3 on level 2 (graph 1, 2 ← 0; 3 ← 1, 2).
    assert!((run.summary.thrust_band_n - 4.34 * 8.0).abs() < 1e-9);
    for (f, level) in run.summary.followers.iter().zip([1, 1, 2]) {
        let g = levels[level];
        let band = f.thrust_band_n.unwrap();
        // One product of the same f64s: round-off of a number of O(10) N.
        assert!((band - 4.34 * (g.k1 + g.k2)).abs() < 1e-12, "{band}");
        assert!(band < run.summary.thrust_band_n, "{band}");
    }
    for f in &run.summary.followers {
        let c = f.certified_thrust_margin_n.unwrap();
        let o = f.observed_thrust_margin_n.unwrap();
        assert!(c > 0.0, "follower {}: certified {c}", f.id);
        // Round-off of a norm of O(10) N.
        assert!(
            o >= c - 1e-9,
            "follower {}: observed {o} < certified {c}",
            f.id
        );
    }
}

#[test]
fn refusals_name_the_field() {
    assert_eq!(
        invalid_path(&vb("{ keep = 1.0 }", "\"off\"", 1.0)),
        "simulation.level_gains.keep"
    );
    assert_eq!(
        invalid_path(&vb("{ attitude_error_deg = 200.0 }", "\"off\"", 1.0)),
        "simulation.level_gains.attitude_error_deg"
    );
    // At 90° a parent's thrust may point anywhere in a half-space: no positive gains
    // certify level 2.
    assert_eq!(
        invalid_path(&vb("{ attitude_error_deg = 90.0 }", "\"off\"", 1.0)),
        "simulation.level_gains.attitude_error_deg"
    );
    let lee = vb("\"certified\"", "\"off\"", 1.0).replacen(
        "[[followers]]\nid = 2\n",
        "[[followers]]\nid = 2\ncontroller = \"lee2010\"\n",
        1,
    );
    assert_eq!(invalid_path(&lee), "simulation.level_gains");
}
