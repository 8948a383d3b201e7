//! The `controller` scenario key (`"peng2018"` default, `"lee2010"`), the per-follower
//! `followers[i].controller` and the `[lee_gains]` table: parsed, written back, refused
//! with the field's path, and run (every follower converges, no NaN in the log; a
//! per-follower law changes only the followers that fly it or read from it).

use vtol_sim::runner::run;
use vtol_sim::scenario::Scenario;
use vtol_sim::scenario::law::LawName;

const PAPER: &str = include_str!("../../../scenarios/paper_formation.toml");

/// The paper's V-B formation at dt = 10 ms for `duration` s, with `head` added before the
/// first table and `follower2` inside follower 2's table.
fn scenario(
    head: &str,
    lee_table: &str,
    follower2: &str,
    duration: f64,
) -> Result<Scenario, String> {
    let mut text = format!("{head}\n{PAPER}\n{lee_table}\n");
    text = text.replace("duration_s = 60.0", &format!("duration_s = {duration}"));
    text = text.replace("step_s = 0.001", "step_s = 0.01");
    text = text.replace("id = 2\n", &format!("id = 2\n{follower2}\n"));
    Scenario::from_toml_str(&text).map_err(|e| e.to_string())
}

#[test]
fn parses_and_writes_back() {
    let s = scenario("", "", "", 1.0).unwrap();
    assert_eq!(s.controller, LawName::Peng2018);
    assert!(!s.uses_lee());
    assert!(
        !s.to_toml_string().unwrap().contains("controller"),
        "the default is not written"
    );
    let s = scenario(
        "controller = \"lee2010\"",
        "[lee_gains]\nfeedback = \"saturated\"\nkx_n_m = 20.0",
        "controller = \"peng2018\"",
        1.0,
    )
    .unwrap();
    assert_eq!(
        s.follower_laws(),
        [LawName::Lee2010, LawName::Peng2018, LawName::Lee2010]
    );
    let (g, fb) = s.lee_gains().unwrap();
    assert_eq!((g.kx, fb), (20.0, vtol_control::LeeFeedback::Saturated));
    // Defaults matched to [gains]: kv = m k2, kR = α1/4, kΩ = α2.
    let m = s.vehicle.mass_kg;
    assert_eq!(g.kv, m * s.gains.k2);
    assert_eq!(g.k_r.x, s.gains.alpha1 / 4.0);
    assert_eq!(g.k_omega.z, s.gains.alpha2);
    let back = Scenario::from_toml_str(&s.to_toml_string().unwrap()).unwrap();
    assert_eq!(back, s);
}

#[test]
fn refuses_bad_keys_with_their_path() {
    let e = scenario("controller = \"pid\"", "", "", 1.0).unwrap_err();
    assert!(e.contains("controller") && e.contains("peng2018"), "{e}");
    let e = scenario("", "", "controller = \"lee\"", 1.0).unwrap_err();
    assert!(e.contains("followers") && e.contains("controller"), "{e}");
    let e = scenario("", "[lee_gains]\nkx_n_m = -1.0", "", 1.0).unwrap_err();
    assert!(e.contains("lee_gains.kx_n_m"), "{e}");
    let e = scenario("", "[lee_gains]\nk_r_n_m = [1.0, 0.0, 1.0]", "", 1.0).unwrap_err();
    assert!(e.contains("lee_gains.k_r_n_m[1]"), "{e}");
    let e = scenario("", "[lee_gains]\nfeedback = \"clamped\"", "", 1.0).unwrap_err();
    assert!(e.contains("feedback"), "{e}");
    let e = scenario("", "[lee_gains]\nkz = 1.0", "", 1.0).unwrap_err();
    assert!(e.contains("kz"), "{e}");
    // A sweep of a Lee scenario is planned with its laws (tests/sweep_laws.rs runs them).
    let s = scenario("controller = \"lee2010\"", "", "", 1.0).unwrap();
    let plan = vtol_sim::sweep::SweepPlan::new(s, 1, 4, vtol_sim::sweep::Shard::WHOLE).unwrap();
    assert_eq!(plan.scenario.follower_laws(), [LawName::Lee2010; 3]);
}

/// All followers on the saturated Lee law (60 s at 10 ms): every follower converges (the
/// run's own convergence criterion), and every logged number is finite.
#[test]
fn a_lee_formation_runs_and_converges() {
    let s = scenario(
        "controller = \"lee2010\"",
        "[lee_gains]\nfeedback = \"saturated\"",
        "",
        60.0,
    )
    .unwrap();
    let r = run(&s).unwrap();
    for f in &r.summary.followers {
        assert!(
            f.convergence_time_s.is_some(),
            "follower {} did not converge: {f:?}",
            f.id
        );
        assert!(f.final_position_error_m < 0.1, "follower {}: {f:?}", f.id);
    }
    for row in r.log.rows() {
        let nums = [row.thrust, row.attitude_error_deg]
            .into_iter()
            .chain(row.p)
            .chain(row.torque)
            .chain(row.position_error);
        for x in nums {
            assert!(x.is_finite(), "row at t = {}: {row:?}", row.t);
        }
    }
}

/// Follower 2 alone on Lee: follower 1 (parent: the leader) is unchanged bit for bit,
/// follower 2 is not, and follower 3 (a child of 1 and 2) changes with it.
#[test]
fn a_per_follower_law_changes_what_it_should() {
    let peng = run(&scenario("", "", "", 5.0).unwrap()).unwrap();
    let mixed = run(&scenario("", "", "controller = \"lee2010\"", 5.0).unwrap()).unwrap();
    let of = |r: &vtol_sim::runner::Run, agent: usize| -> Vec<u64> {
        r.log
            .rows()
            .iter()
            .filter(|row| row.agent == agent)
            .flat_map(|row| row.p.into_iter().chain([row.thrust]))
            .map(f64::to_bits)
            .collect()
    };
    assert_eq!(of(&peng, 1), of(&mixed, 1));
    assert_ne!(of(&peng, 2), of(&mixed, 2));
    assert_ne!(of(&peng, 3), of(&mixed, 3));
    // The pipeline (what `vtol-sim run` calls) flies the same laws as `run`.
    let text = PAPER
        .replace("duration_s = 60.0", "duration_s = 5.0")
        .replace("step_s = 0.001", "step_s = 0.01")
        .replace("id = 2\n", "id = 2\ncontroller = \"lee2010\"\n");
    let dir = std::env::temp_dir().join(format!("vtol-controller-key-{}", std::process::id()));
    let job = vtol_sim::pipeline::run_scenario_text(&text, Some(&dir), &mut |_| true).unwrap();
    assert_eq!(of(&job.run, 2), of(&mixed, 2));
    vtol_sim::law_setup::check_runnable(&job.scenario).unwrap();
}

/// The paper's followers in a formation with a Lee follower fly the scenario's
/// `simulation.heading`, as in an all-paper formation: the hybrid heading (the scenario
/// files' default) unless `heading = "blend"` is given.
#[test]
fn a_mixed_formation_keeps_the_scenario_heading() {
    use vtol_control::{AnyLaw, HeadingMode};
    let heading_of = |extra: &str| -> Vec<bool> {
        let text = PAPER
            .replace("duration_s = 60.0", "duration_s = 1.0")
            .replace("id = 2\n", "id = 2\ncontroller = \"lee2010\"\n")
            .replacen(
                "kinematics = \"paper\"",
                &format!("kinematics = \"paper\"\n{extra}"),
                1,
            );
        let s = Scenario::from_toml_str(&text).unwrap();
        let f = vtol_sim::law_setup::build(&s).unwrap();
        [1, 3]
            .into_iter()
            .map(|i| match f.follower_law(i) {
                Some(AnyLaw::Peng(c)) => matches!(c.heading_mode(), HeadingMode::Hybrid(_)),
                other => panic!("follower {i} flies the paper's law, got {other:?}"),
            })
            .collect()
    };
    assert_eq!(heading_of(""), [true, true]);
    assert_eq!(heading_of("heading = \"blend\""), [false, false]);
    // The all-paper formation of the same file, for comparison.
    let paper = vtol_sim::setup::build(&scenario("", "", "", 1.0).unwrap()).unwrap();
    assert!(matches!(paper.law().heading_mode(), HeadingMode::Hybrid(_)));
}
