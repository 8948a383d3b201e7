//! `simulation.heading`: the hybrid heading of `vtol_control::heading` (the default) and
//! the Remark 4 blend, wired through the formation (one logic state per follower).

use vtol_control::{HeadingReference, HeadingState};
use vtol_formation::Formation;
use vtol_sim::error::ScenarioError;
use vtol_sim::scenario::heading::{HeadingKey, HybridHeadingSpec};
use vtol_sim::sweep::SweepSpec;
use vtol_sim::{Scenario, setup};

const PAPER_FORMATION: &str = include_str!("../../../scenarios/paper_formation.toml");
const PAPER_SET_POINT: &str = include_str!("../../../scenarios/paper_set_point.toml");

/// `text` with `simulation.heading = heading` (after the kinematics key) and `extra`
/// (tables) at the end.
fn with_heading(text: &str, heading: &str, extra: &str) -> String {
    let key = "kinematics = \"paper\"";
    assert!(text.contains(key), "the scenario names its kinematics");
    let text = text.replacen(key, &format!("{key}\nheading = \"{heading}\""), 1);
    format!("{text}\n{extra}")
}

fn scenario(text: &str) -> Scenario {
    Scenario::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"))
}

fn invalid_path(text: &str) -> String {
    match Scenario::from_toml_str(text) {
        Err(ScenarioError::Invalid { path, .. }) => path,
        other => panic!("expected an invalid field, got {other:?}"),
    }
}

/// Sample `index` of the README's seed-1 V-B sweep (default ranges), with `heading`.
fn vb_sample(heading: &str, index: usize) -> (Scenario, Formation<f64>) {
    let s = scenario(&with_heading(PAPER_FORMATION, heading, ""));
    let d = vtol_sim::sweep::sample::draw(&s, &SweepSpec::default(), 1, index)
        .unwrap_or_else(|e| panic!("{}", e.reason));
    (d.scenario, d.formation)
}

fn peak_torque(f: &Formation<f64>) -> f64 {
    f.law_outputs()
        .map(|o| o.inputs.torque.norm())
        .fold(0.0, f64::max)
}

#[test]
fn default_is_hybrid_and_blend_stays_selectable() {
    let s = scenario(PAPER_FORMATION);
    assert_eq!(s.simulation.heading, HeadingKey::Hybrid);
    assert!(matches!(
        setup::heading_mode(&s),
        Ok(vtol_control::HeadingMode::Hybrid(_))
    ));
    let b = scenario(&with_heading(PAPER_FORMATION, "blend", ""));
    assert_eq!(b.simulation.heading, HeadingKey::Blend);
    assert_eq!(
        setup::heading_mode(&b),
        Ok(vtol_control::HeadingMode::Blend)
    );
    // Written back and parsed again: the same scenario (blend is written, hybrid is not).
    let text = b.to_toml_string().unwrap_or_else(|e| panic!("{e}"));
    assert!(text.contains("heading = \"blend\""));
    assert_eq!(scenario(&text), b);
    let text = s.to_toml_string().unwrap_or_else(|e| panic!("{e}"));
    assert!(!text.contains("heading"));
    // The thresholds table, partly given: the rest are the defaults.
    let t = scenario(&with_heading(
        PAPER_FORMATION,
        "hybrid",
        "[simulation.hybrid_heading]\nswitch_below = 0.25\n",
    ));
    let spec = t
        .simulation
        .hybrid_heading
        .unwrap_or_else(|| panic!("table parsed"));
    assert_eq!(spec.switch_below, 0.25);
    assert_eq!(spec.admit_above, HybridHeadingSpec::default().admit_above);
    assert_eq!(scenario(&t.to_toml_string().unwrap()), t);
}

#[test]
fn bad_heading_keys_name_the_field() {
    let table = |body: &str| {
        with_heading(
            PAPER_FORMATION,
            "hybrid",
            &format!("[simulation.hybrid_heading]\n{body}\n"),
        )
    };
    assert_eq!(
        invalid_path(&with_heading(
            PAPER_FORMATION,
            "blend",
            "[simulation.hybrid_heading]\nswitch_below = 0.3\n"
        )),
        "simulation.hybrid_heading"
    );
    for (body, field) in [
        ("switch_below = 0.05", "switch_below"),
        ("switch_below = nan", "switch_below"),
        ("admit_above = 0.9", "admit_above"),
        ("admit_above = 0.25", "admit_above"),
        ("hysteresis = 0.0", "hysteresis"),
        ("return_weight = 1.1", "return_weight"),
        ("return_weight = inf", "return_weight"),
        ("synergy_above_deg = 100.0", "synergy_above_deg"),
        ("synergy_above_deg = 181.0", "synergy_above_deg"),
        ("synergy_gap = 0.0", "synergy_gap"),
        ("synergy_gap = -1.0", "synergy_gap"),
    ] {
        assert_eq!(
            invalid_path(&table(body)),
            format!("simulation.hybrid_heading.{field}"),
            "{body}"
        );
    }
    // Unknown keys and values are refused by the parser, naming them.
    for text in [
        table("switch_bellow = 0.3"),
        with_heading(PAPER_FORMATION, "smooth", ""),
    ] {
        let e = Scenario::from_toml_str(&text).expect_err("refused");
        let msg = e.to_string();
        assert!(
            msg.contains("switch_bellow") || msg.contains("smooth"),
            "{msg}"
        );
    }
}

/// Far from the singular set the hybrid heading is the blend bit for bit: Section V-A
/// and V-B fly the same states with either key, and the primary `b1d` is never left.
#[test]
fn paper_runs_identical_with_either_heading() {
    for text in [PAPER_FORMATION, PAPER_SET_POINT] {
        let h = scenario(&with_heading(text, "hybrid", ""));
        let b = scenario(&with_heading(text, "blend", ""));
        let (mut fh, mut fb) = (
            setup::build(&h).unwrap_or_else(|e| panic!("{e}")),
            setup::build(&b).unwrap_or_else(|e| panic!("{e}")),
        );
        let dt = h.simulation.integrator.step_s;
        let steps = (h.simulation.duration_s / dt).round() as usize;
        for _ in 0..steps {
            fh.step(dt).unwrap_or_else(|e| panic!("{e}"));
            fb.step(dt).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(fh.states(), fb.states(), "t = {}", fh.time());
        }
        for i in 1..=fh.followers() {
            assert_eq!(fh.heading(i), Some(HeadingState::PRIMARY), "follower {i}");
        }
        assert!(fh.time() > 10.0, "the whole horizon ran");
    }
}

/// Sample 53 of the README's seed-1 V-B sweep: follower 3's `b3c` passes close to the
/// blended heading. The blend commands tens of kN·m there (79 536 N·m measured); the
/// hybrid heading jumps and stays below 500 N·m (the target; the samples that
/// never come near the singular set peak at up to ~240 N·m). Every recorded output
/// recomputed with the follower's heading state is the law that ran, bit for bit.
#[test]
fn sample_53_torque_bounded_by_the_hybrid_heading() {
    let (s, mut f) = vb_sample("hybrid", 53);
    let dt = s.simulation.integrator.step_s;
    let steps = (s.simulation.duration_s / dt).round() as usize;
    let (mut peak, mut left_primary, mut checked) = (peak_torque(&f), false, 0usize);
    for _ in 0..steps {
        f.step(dt)
            .unwrap_or_else(|e| panic!("t = {}: {e}", f.time()));
        peak = peak.max(peak_torque(&f));
        let h = f.heading(3).unwrap_or_else(|| panic!("follower 3"));
        if h.active != HeadingReference::B1d {
            left_primary = true;
            // The recorded output with its diagnostics reproduces the law that ran.
            let out = f
                .output(3)
                .unwrap_or_else(|| panic!("follower 3"))
                .unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(out.diagnostics.heading, h);
            let law = f.law_output(3).unwrap_or_else(|| panic!("follower 3"));
            assert_eq!(out.inputs, law.inputs);
            assert!(law.heading_fallback);
            checked += 1;
        }
    }
    assert!(left_primary, "the hybrid heading switched");
    assert!(checked > 10, "only {checked} steps away from b1d");
    assert!(
        f.heading(3).is_some_and(|h| h.switches >= 2),
        "jumped away and back"
    );
    assert!(peak <= 500.0, "hybrid peak |τ| = {peak} N·m");

    let (s, mut f) = vb_sample("blend", 53);
    let mut blend_peak = peak_torque(&f);
    for _ in 0..steps {
        if blend_peak > 1e4 {
            break;
        }
        f.step(s.simulation.integrator.step_s)
            .unwrap_or_else(|e| panic!("{e}"));
        blend_peak = blend_peak.max(peak_torque(&f));
        assert_eq!(f.heading(3), Some(HeadingState::PRIMARY));
    }
    assert!(blend_peak > 1e4, "the blend spikes: {blend_peak} N·m");
}

/// Sample `index` of the seed-1 V-B sweep with the user defaults (`heading = "hybrid"`,
/// `thrust_floor = "auto"`) and the hybrid heading's table `table`.
fn vb_default_sample(index: usize, table: &str) -> (Scenario, Formation<f64>) {
    let text = PAPER_FORMATION.replacen("thrust_floor = \"off\"", "thrust_floor = \"auto\"", 1);
    assert!(
        text.contains("thrust_floor = \"auto\""),
        "the floor key is set"
    );
    let s = scenario(&with_heading(&text, "hybrid", table));
    let d = vtol_sim::sweep::sample::draw(&s, &SweepSpec::default(), 1, index)
        .unwrap_or_else(|e| panic!("{}", e.reason));
    (d.scenario, d.formation)
}

/// Peak `‖τ‖` over the first `horizon` seconds (or `Err` with the failure).
fn peak_torque_until(f: &mut Formation<f64>, dt: f64, horizon: f64) -> Result<f64, String> {
    let mut peak = peak_torque(f);
    for _ in 0..(horizon / dt).round() as usize {
        f.step(dt).map_err(|e| format!("t = {}: {e}", f.time()))?;
        peak = peak.max(peak_torque(f));
    }
    Ok(peak)
}

/// Samples 959, 803 and 181 of the seed-1 V-B sweep with the user defaults: follower 3
/// starts 138–148° from its `R_c` with `V_R(0)` up to 6.6 (a commanded attitude turning at
/// 7 rad/s at t = 0), and without the synergistic jump passes within 0.1° of 180° in the
/// first 0.7 s (585, 534 and 470 N·m measured). With it every follower's torque stays
/// below 500 N·m, the V-B sweep's target (samples far from `∂D` peak at up to ~240 N·m).
/// 3 s covers the approaches (the last at t = 0.63 s) and the recovery.
#[test]
fn samples_near_the_domain_boundary_torque_bounded_by_the_synergy() {
    for index in [959, 803, 181] {
        let (s, mut f) = vb_default_sample(index, "");
        let dt = s.simulation.integrator.step_s;
        let peak = peak_torque_until(&mut f, dt, 3.0).unwrap_or_else(|e| panic!("{index}: {e}"));
        assert!(peak <= 500.0, "sample {index}: peak |τ| = {peak} N·m");
        let h = f.heading(3).unwrap_or_else(|| panic!("follower 3"));
        if index != 803 {
            assert!(h.switches >= 1, "sample {index}: follower 3 never jumped");
        }
    }
    // The same initial condition without the rule (θ_s = 180°): the spike is back.
    let (s, mut f) = vb_default_sample(
        959,
        "[simulation.hybrid_heading]\nsynergy_above_deg = 180.0\n",
    );
    let dt = s.simulation.integrator.step_s;
    let peak = peak_torque_until(&mut f, dt, 0.2).unwrap_or_else(|e| panic!("{e}"));
    assert!(peak > 500.0, "without the synergy: {peak} N·m");
}
