//! Faults and disturbances through the scenario path (`[faults]` table → runner →
//! summary): parent loss, a follower left without parent, constant wind against the
//! closed-form steady state, and noise + gusts keeping the errors bounded.

use vtol_formation::FaultEvent;
use vtol_sim::sweep::{self, Shard, SweepPlan, SweepSpec};
use vtol_sim::{Run, Scenario};

const PAPER: &str = include_str!("../../../scenarios/paper_formation.toml");
const SET_POINT: &str = include_str!("../../../scenarios/paper_set_point.toml");
const PARENT_LOSS: &str = include_str!("../../../scenarios/paper_parent_loss.toml");

/// `text` at a 5 ms step with `faults` (TOML) inserted before `[output]`.
fn with_faults(text: &str, faults: &str) -> Scenario {
    let text = text
        .replacen("step_s = 0.001", "step_s = 0.005", 1)
        .replacen("[output]", &format!("{faults}\n[output]"), 1);
    Scenario::from_toml_str(&text).unwrap_or_else(|e| panic!("{e}"))
}

fn run(s: &Scenario) -> Run {
    vtol_sim::run(s).unwrap_or_else(|e| panic!("{e}"))
}

/// `max ‖e_p‖` and `max ∠(R_0, R_i)` over the followers for `t ≥ t0`.
fn late_errors(run: &Run, t0: f64) -> (f64, f64) {
    run.log
        .rows()
        .iter()
        .filter(|r| r.agent > 0 && r.t >= t0)
        .fold((0.0, 0.0), |(p, a), r| {
            (p.max(r.position_error_norm()), a.max(r.attitude_error_deg))
        })
}

#[test]
fn shipped_parent_loss_scenario_still_converges() {
    // Follower 3 (parents 1 and 2) loses parent 2 at t = 10 s; the shipped file unchanged
    // (1 ms RK4, 60 s). Measured (release, `vtol-sim run`): t_conv = 29.95, 27.35 and
    // 32.10 s (32.10 vs 29.70 s without the loss), finals ≤ 4e-7 m, ≤ 2e-6°.
    let s = Scenario::from_toml_str(PARENT_LOSS).unwrap_or_else(|e| panic!("{e}"));
    let r = run(&s);
    let sum = &r.summary;
    assert!(sum.all_converged(), "{}", sum.table());
    for f in &sum.followers {
        assert!(
            f.final_position_error_m < 1e-4 && f.final_attitude_error_deg < 0.1,
            "{f:?}"
        );
        assert_eq!(f.orphaned_at_s, None);
    }
    // The drop is recorded once, at the control period that starts at 10 s (the clock is
    // accumulated step by step, so it reads 10 s only to within round-off).
    let drops: Vec<&FaultEvent> = sum.fault_events.iter().collect();
    assert!(
        matches!(
            drops.as_slice(),
            [FaultEvent::ParentDropped { time, child: 3, parent: 2 }] if (*time - 10.0).abs() < 1e-9
        ),
        "{drops:?}"
    );
    assert!(sum.errors.is_empty(), "{:?}", sum.errors);
}

#[test]
fn follower_without_parent_is_reported_not_a_panic() {
    // Follower 1's only parent (the leader) falls silent at 5 s: it is orphaned and holds
    // its last reference while the leader flies on (≈ 0.87 m/s), so it cannot converge.
    // Follower 3 still hears 1 and 2.
    let loss = "[faults]\n[[faults.parent_loss]]\nparent = 0\nchild = 1\ntime_s = 5.0\n";
    let mut s = with_faults(PAPER, loss);
    s.simulation.duration_s = 20.0;
    let r = run(&s);
    let sum = &r.summary;
    assert_eq!(sum.orphans(), vec![1], "{}", sum.table());
    let t = sum.followers[0].orphaned_at_s.unwrap_or(f64::NAN);
    // At the step starting at 5 s, up to the clock's accumulated round-off.
    assert!((t - 5.0).abs() < 1e-9, "orphaned at {t}");
    assert_eq!(sum.errors.len(), 1);
    assert!(
        sum.errors[0].starts_with("follower 1 orphaned"),
        "{:?}",
        sum.errors
    );
    assert!(sum.table().contains("error: follower 1 orphaned"));
    assert!(sum.followers[0].convergence_time_s.is_none());
    assert!(
        r.log
            .rows()
            .iter()
            .all(|row| row.p.iter().all(|x| x.is_finite()))
    );

    // Through a sweep: the outcome lists the orphan and the summary counts the sample.
    let mut s = s.clone();
    s.simulation.duration_s = 8.0;
    s.sweep = Some(SweepSpec {
        attitude: sweep::AttitudeSampling::Nominal,
        ..SweepSpec::default()
    });
    let plan = SweepPlan::new(s, 9, 2, Shard::WHOLE).unwrap_or_else(|e| panic!("{e}"));
    let out = sweep::run_sweep(&plan, Some(1), &|_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        out.iter().all(|o| o.orphaned == [1] && o.error.is_none()),
        "{out:?}"
    );
    assert_eq!(sweep::summarise(&plan, &out).orphaned_samples, 2);
}

#[test]
fn constant_downward_wind_gives_the_closed_form_offset() {
    // Hover leader (Section V-A) and a constant wind force w = 0.5 N along e3 (down) on
    // every follower. At the equilibrium R = R_c is level, and (13) with the disturbance
    // gives k1 σ(e_p) = w/m, σ(x) = x/√(1+x²): e_p = s/√(1 − s²) e3 with s = w/(m k1)
    // = 0.5/(4.34·5) = 0.023041 → 0.023047 m. Follower 3 (parents 1, 2) shows the same
    // offset to the leader: its virtual leader carries its parents' offset, and its
    // feed-forward (their thrust) already cancels the wind, so it adds none of its own.
    let s = with_faults(
        SET_POINT,
        "[faults]\n[faults.wind]\nconstant_n = [0.0, 0.0, 0.5]\n",
    );
    let r = run(&s);
    let sm = 0.5 / (4.34 * 5.0);
    let expected = sm / (1.0f64 - sm * sm).sqrt();
    for i in 1..=3 {
        let last = r.log.agent(i).last().copied().unwrap_or_default();
        let [x, y, z] = last.position_error;
        // Residual transient at 60 s is ~1e-5 m (measured 0.02305 m); 1 % of the offset.
        assert!(
            (z - expected).abs() < 0.01 * expected,
            "UAV {i}: e_p,z = {z} vs {expected}"
        );
        assert!(x.abs() < 1e-3 && y.abs() < 1e-3, "UAV {i}: {x}, {y}");
    }
}

#[test]
fn noise_and_gusty_wind_keep_the_errors_bounded() {
    // V-B with sensor noise (σ_p = σ_v = 0.01, σ_R = σ_ω = 0.001) and wind 0.5/−0.3/0.2 N
    // plus gusts bounded by 0.5 N per axis. Measured over t ∈ [40, 60] s (5 ms step, seed
    // 11): max ‖e_p‖ = 0.524 m, max attitude error 1.37°. Asserted with a 2× margin.
    let faults = "[faults]\nseed = 11\n[faults.sensor_noise]\nposition_m = 0.01\n\
                  velocity_m_s = 0.01\nattitude_rad = 0.001\nangular_velocity_rad_s = 0.001\n\
                  [faults.wind]\nconstant_n = [0.5, -0.3, 0.2]\ngust_amplitude_n = 0.5\n";
    let s = with_faults(PAPER, faults);
    let r = run(&s);
    let (e_p, e_att) = late_errors(&r, 40.0);
    assert!(
        e_p < 1.05 && e_att < 2.75,
        "‖e_p‖ ≤ {e_p} m, attitude ≤ {e_att}°"
    );
    // The disturbance is really there: without it the same window is below 1e-2 m.
    assert!(e_p > 0.05, "{e_p}");
    // The same seed gives the same run; another seed another one.
    let again = run(&s);
    assert_eq!(again.log.rows(), r.log.rows());
    let mut other = s.clone();
    if let Some(f) = &mut other.faults {
        f.seed = 12;
    }
    assert_ne!(run(&other).log.rows(), r.log.rows());
}

#[test]
fn bad_fault_tables_name_the_key() {
    let cases = [
        (
            "[faults]\n[faults.sensor_noise]\nposition_m = -1.0\n",
            "faults.sensor_noise.position_m",
        ),
        (
            "[faults]\n[[faults.parent_loss]]\nparent = 2\nchild = 1\ntime_s = 1.0\n",
            "faults.parent_loss[0]",
        ),
        (
            "[faults]\n[faults.wind]\ngust_frequency_hz = [0.5, 0.1]\n",
            "faults.wind.gust_frequency_hz",
        ),
        ("[faults]\nnoise = 1\n", "faults"),
    ];
    for (table, key) in cases {
        let text = PAPER.replacen("[output]", &format!("{table}\n[output]"), 1);
        let e = Scenario::from_toml_str(&text)
            .map(|_| ())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(key), "{table}: {e}");
        assert!(!e.contains('\n'), "{e}");
    }
}

#[test]
fn sweep_and_fault_tables_round_trip() {
    let extra = "[sweep]\nposition_box_m = [1.0, 2.0, 3.0]\nlambda_range = [0.2, 0.8]\n\
                 layered_graph = { width = 2, max_parents = 2 }\n\n[faults]\nseed = 3\n\
                 delay_periods = 2\n[faults.wind]\nconstant_n = [1.0, 0.0, 0.0]\n\
                 [[faults.parent_loss]]\nparent = 2\ntime_s = 10.0\n";
    let text = PAPER.replacen("[output]", &format!("{extra}\n[output]"), 1);
    let s = Scenario::from_toml_str(&text).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        s.sweep.as_ref().map(|w| w.position_box_m),
        Some([1.0, 2.0, 3.0])
    );
    let back = s.to_toml_string().unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(Scenario::from_toml_str(&back), Ok(s));
}

#[test]
fn message_delay_lags_the_formation_by_the_delay_per_hop() {
    // Messages arrive k = 4 control periods (4 × 5 ms = τ = 20 ms) late. With a hover
    // leader the reference is still, so the formation converges as without delay
    // (measured t_conv 33.1, 34.1, 37.1 s). With the V-B leader (≈ 51.7 m/s at 60 s,
    // it keeps accelerating) a follower of the leader trails it by about ‖v_0‖ τ and a
    // follower of followers by twice that, one τ per hop. Measured at 60 s: ‖e_p‖ =
    // 1.16 m for UAVs 1, 2 (1.12 ‖v_0‖τ: the leader also accelerates over τ and the
    // follower's own tracking lag adds) and 2.18 m for UAV 3 (2.11 ‖v_0‖τ).
    let delay = "[faults]\ndelay_periods = 4\n";
    let hover = run(&with_faults(SET_POINT, delay));
    assert!(hover.summary.all_converged(), "{}", hover.summary.table());
    let moving = run(&with_faults(PAPER, delay));
    let tau = 4.0 * 0.005;
    let v0 = moving.log.agent(0).last().map_or(0.0, |r| {
        (r.v[0] * r.v[0] + r.v[1] * r.v[1] + r.v[2] * r.v[2]).sqrt()
    });
    assert!(v0 > 40.0, "leader speed {v0}");
    for (i, hops) in [(1, 1.0), (2, 1.0), (3, 2.0)] {
        let e = moving
            .log
            .agent(i)
            .last()
            .map_or(f64::NAN, vtol_sim::LogRow::position_error_norm);
        let ratio = e / (hops * v0 * tau);
        assert!(
            (0.9..1.3).contains(&ratio),
            "UAV {i}: ‖e_p‖ = {e} m, {ratio} × hops·‖v_0‖τ"
        );
    }
}

#[test]
fn rotor_limits_are_counted_and_never_panic() {
    // 25 N per rotor (hover needs 10.85 N each), c_τ = 0.02 m: the large initial yaw and
    // roll torques saturate rotors (measured 61, 150 and 139 saturated periods, 5 ms
    // step) and the formation still converges, later (t_conv 33.4, 57.3, 55.8 s against
    // 33–37 s without limits).
    let limits = "[faults]\n[faults.rotor_limits]\narm_length_m = 0.25\n\
                  torque_coefficient_m = 0.02\nthrust_coefficient_n_s2_rad2 = 1.0e-5\n\
                  max_thrust_n = 25.0\n";
    let r = run(&with_faults(SET_POINT, limits));
    let sum = &r.summary;
    assert!(sum.all_converged(), "{}", sum.table());
    for f in &sum.followers {
        assert!(f.rotor_saturated_periods > 10, "{f:?}");
    }
    // The JSON summary carries the count.
    let json = serde_json::to_string(sum).unwrap_or_default();
    assert!(json.contains("\"rotor_saturated_periods\""), "{json}");
}

#[test]
fn each_sweep_sample_draws_its_own_noise() {
    // All ranges zero and nominal attitudes: the two samples differ only by the fault seed
    // each derives from (sweep seed, index), so noise makes their outcomes differ; the
    // same sweep run again is identical.
    let faults = "[faults]\nseed = 11\n[faults.sensor_noise]\nposition_m = 0.05\n";
    let mut s = with_faults(PAPER, faults);
    s.simulation.duration_s = 5.0;
    s.sweep = Some(SweepSpec {
        position_box_m: [0.0; 3],
        velocity_range_m_s: 0.0,
        angular_velocity_range_rad_s: 0.0,
        attitude: sweep::AttitudeSampling::Nominal,
        ..SweepSpec::default()
    });
    let plan = SweepPlan::new(s, 4, 2, Shard::WHOLE).unwrap_or_else(|e| panic!("{e}"));
    let a = sweep::run_sweep(&plan, Some(2), &|_| {}).unwrap_or_else(|e| panic!("{e}"));
    let b = sweep::run_sweep(&plan, Some(1), &|_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(a, b);
    assert_eq!(a[0].initial_position_error_m, a[1].initial_position_error_m);
    assert_ne!(a[0].peak_torque_n_m, a[1].peak_torque_n_m, "{a:?}");
}
