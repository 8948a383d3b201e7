//! Hardening, "non-finite results reported as success": numbers beyond the
//! physically meaningful limits of `scenario::check` are refused at validation with the
//! limit named. (That a run whose log or summary holds NaN/inf is an error naming the
//! vehicle and the quantity, never `Ok`, is tested with the search itself, in
//! `summary.rs`.)

use vtol_sim::Scenario;
use vtol_sim::scenario::check::MAX_LENGTH_M;

const PAPER: &str = include_str!("../../../scenarios/paper_formation.toml");

/// The paper scenario with `from` replaced (once) by `to`; panics if `from` is absent, so
/// each case really edits the field it names.
fn edited(from: &str, to: &str) -> String {
    assert!(PAPER.contains(from), "{from:?} not in the paper scenario");
    PAPER.replacen(from, to, 1)
}

fn refused(text: &str) -> String {
    // `from_toml_str` validates too.
    match Scenario::from_toml_str(text).and_then(|s| s.validate()) {
        Err(e) => e.to_string(),
        Ok(()) => panic!("validated"),
    }
}

#[test]
fn huge_numbers_are_refused_with_the_field_and_the_limit() {
    // The fuzz finds (follower position/offset ≳ 1e154, inertia ≳ 1e160) and the gains.
    let cases = [
        (
            "position_m = [0.0, 30.0, -40.0]",
            "position_m = [1e154, 30.0, -40.0]",
            "followers[0].position_m[0]",
            "MAX_LENGTH_M",
        ),
        (
            "offset_m = [-20.0, -20.0, -8.0]",
            "offset_m = [-20.0, -2e200, -8.0]",
            "followers[0].offset_m[1]",
            "MAX_LENGTH_M",
        ),
        (
            "diagonal = [0.1, 0.2, 0.3]",
            "diagonal = [0.1, 1e160, 0.3]",
            "vehicle.inertia_kg_m2.diagonal[1]",
            "MAX_MASS",
        ),
    ];
    for (from, to, path, limit) in cases {
        let msg = refused(&edited(from, to));
        assert!(msg.starts_with(path), "{to}: {msg}");
        assert!(msg.contains(limit), "{to}: {msg}");
        // Printed in exponent form, not with hundreds of digits.
        assert!(msg.len() < 160, "{to}: {msg}");
    }
    let gains = PAPER
        .lines()
        .find(|l| l.starts_with("k1"))
        .expect("k1 line");
    let msg = refused(&edited(gains, "k1 = 1e300"));
    assert!(
        msg.starts_with("gains.k1") && msg.contains("MAX_GAIN"),
        "{msg}"
    );
}

#[test]
fn numbers_at_the_limits_are_accepted() {
    // The limits are inclusive and the shipped scenario is well inside them.
    let s = Scenario::from_toml_str(&edited(
        "position_m = [0.0, 30.0, -40.0]",
        &format!("position_m = [{MAX_LENGTH_M:e}, 30.0, -40.0]"),
    ))
    .expect("parse");
    s.validate()
        .expect("a position of exactly MAX_LENGTH_M is valid");
}
