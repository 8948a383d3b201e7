//! Sweeps under `controller = "lee2010"` and a per-follower mix of laws: the same samples
//! as the paper's sweep of the scenario (same seed, same drawn initial conditions, gains,
//! graph and fault seed), flown by the scenario's laws, with finite figures.
//!
//! The runs use the shipped V-B scenario with a 5 ms RK4 step over 10 s (a fraction of a
//! second a sample in the test profile); convergence is not the point here, pairing is.

mod common;

use vtol_sim::Scenario;
use vtol_sim::scenario::law::{FeedbackSpec, LawName, LeeGainsSpec};
use vtol_sim::sweep::{self, SampleOutcome, Shard, SweepPlan, SweepSpec};

const SAMPLES: usize = 4;
const SEED: u64 = 11;

/// The V-B scenario over 10 s with gains drawn ±10 % (so that the gain draws are paired
/// too) and every follower on `laws[i]`; Lee's law with the paper's `σ` on its feedback
/// (as published, it diverges from V-B's tens of metres of initial error: the README's
/// comparison of the laws).
fn scenario(laws: [LawName; 3]) -> Scenario {
    let mut s = common::paper(10.0, "[]");
    s.sweep = Some(SweepSpec {
        gain_scale_range: 0.1,
        ..SweepSpec::default()
    });
    s.lee_gains_table = Some(LeeGainsSpec {
        feedback: FeedbackSpec::Saturated,
        ..LeeGainsSpec::default()
    });
    for (f, law) in s.followers.iter_mut().zip(laws) {
        f.controller = Some(law);
    }
    s
}

fn plan(laws: [LawName; 3]) -> SweepPlan {
    SweepPlan::new(scenario(laws), SEED, SAMPLES, Shard::WHOLE).unwrap_or_else(|e| panic!("{e}"))
}

const PENG: [LawName; 3] = [LawName::Peng2018; 3];
const LEE: [LawName; 3] = [LawName::Lee2010; 3];
const MIXED: [LawName; 3] = [LawName::Peng2018, LawName::Lee2010, LawName::Peng2018];

/// The figures measured on the run (not on the drawn states).
fn run_figures(o: &SampleOutcome) -> [Option<f64>; 6] {
    [
        o.peak_position_error_m,
        o.peak_attitude_error_deg,
        o.final_position_error_m,
        o.final_attitude_error_deg,
        o.min_thrust_margin_n,
        o.peak_torque_n_m,
    ]
}

/// Every figure a finished sample has, finite.
fn assert_finite(o: &SampleOutcome, label: &str) {
    assert!(
        o.error.is_none(),
        "{label} sample {}: {:?}",
        o.sample,
        o.error
    );
    let drawn = [o.initial_attitude_error_deg, o.initial_position_error_m];
    for (k, x) in drawn.iter().chain(&run_figures(o)).enumerate() {
        assert!(
            x.is_some_and(f64::is_finite),
            "{label} sample {}: figure #{k} is {x:?}",
            o.sample
        );
    }
}

#[test]
fn lee_and_mixed_sweeps_draw_the_paper_sweeps_samples() {
    let (peng, lee, mixed) = (plan(PENG), plan(LEE), plan(MIXED));
    // Each plan keeps its laws (the draws must not silently fly the paper's law).
    assert_eq!(lee.scenario.follower_laws(), LEE.to_vec());
    assert_eq!(mixed.scenario.follower_laws(), MIXED.to_vec());
    for i in 0..SAMPLES {
        let draw = |p: &SweepPlan| {
            sweep::sample::draw(&p.scenario, &p.spec(), SEED, i)
                .unwrap_or_else(|e| panic!("sample {i}: {e:?}"))
        };
        let (a, b, c) = (draw(&peng), draw(&lee), draw(&mixed));
        for (label, other) in [("lee2010", &b), ("mixed", &c)] {
            // The drawn initial states, exactly (bit for bit: the same generator calls).
            assert_eq!(
                a.formation.states(),
                other.formation.states(),
                "{label} sample {i}: initial states"
            );
            assert_eq!(a.scenario.gains, other.scenario.gains, "{label} sample {i}");
            assert_eq!(a.scenario.graph, other.scenario.graph, "{label} sample {i}");
            assert_eq!(
                a.scenario.faults, other.scenario.faults,
                "{label} sample {i}"
            );
            assert_eq!(a.attitude_draws, other.attitude_draws, "{label} sample {i}");
            assert_eq!(
                a.initial_attitude_error.to_bits(),
                other.initial_attitude_error.to_bits(),
                "{label} sample {i}"
            );
        }
    }
    let run =
        |p: &SweepPlan| sweep::run_sweep(p, Some(2), &|_| {}).unwrap_or_else(|e| panic!("{e}"));
    let (op, ol, om) = (run(&peng), run(&lee), run(&mixed));
    for (label, out) in [("peng2018", &op), ("lee2010", &ol), ("mixed", &om)] {
        assert_eq!(out.len(), SAMPLES);
        for o in out {
            assert_finite(o, label);
        }
    }
    let mut differ = 0;
    for ((p, l), m) in op.iter().zip(&ol).zip(&om) {
        // Paired samples: the figures of the drawn states agree to the bit.
        for o in [l, m] {
            assert_eq!(o.sample, p.sample);
            assert_eq!(o.initial_position_error_m, p.initial_position_error_m);
            assert_eq!(o.initial_attitude_error_deg, p.initial_attitude_error_deg);
            assert_eq!(o.attitude_draws, p.attitude_draws);
        }
        // Lee's law has no fallback heading.
        assert!(!l.heading_fallback, "sample {}", l.sample);
        // The laws really differ: the runs do (worst-follower figures, so compare them
        // all: in the mixed sweep the worst follower of one figure may be a paper one).
        if run_figures(l) != run_figures(p) && run_figures(m) != run_figures(p) {
            differ += 1;
        }
    }
    assert_eq!(
        differ, SAMPLES,
        "Lee's runs equal the paper's: {ol:?} vs {op:?}"
    );
    // `vtol-sim sample` replays a Lee sample with the sweep's figures.
    let (_, peak) = common::replay(&lee, 1);
    assert_eq!(Some(peak), ol[1].peak_torque_n_m);
}

#[test]
fn lee_sweep_needs_the_paper_law_that_draws_its_samples() {
    // Theorem 1 fails for the paper's law (f_min − m(k1 + k2) = 30 − 34.72 < 0) while
    // Lee's law, with its own gains, would fly: the sweep is refused, naming the table
    // (`gains`, Theorem 1's condition on f_min) and why the paper's law matters.
    let mut s = scenario(LEE);
    s.gains.f_min_n = 30.0;
    s.lee_gains_table = Some(LeeGainsSpec {
        kx_n_m: Some(20.0),
        kv_n_s_m: Some(12.0),
        feedback: FeedbackSpec::Saturated,
        ..LeeGainsSpec::default()
    });
    let e = SweepPlan::new(s, SEED, SAMPLES, Shard::WHOLE)
        .err()
        .unwrap_or_else(|| panic!("a sweep without a valid paper law was accepted"))
        .to_string();
    assert!(e.starts_with("gains") && e.contains("f_min"), "{e}");
    assert!(e.contains("controller = \"peng2018\""), "{e}");
}
