//! Faults and disturbances: parent loss on the Fig. 4 graph, orphans, sensor
//! noise, wind, message delay, rotor limits, determinism, and "all faults off".

mod common;
use common::bits;

use std::f64::consts::PI;

use nalgebra::Vector3;
use vtol_control::Gains;
use vtol_dynamics::{SinusoidalTorque, VehicleParams, VehicleState};
use vtol_formation::faults::{Airframe, RotorAllocation};
use vtol_formation::{
    Edge, FaultConfig, FaultEvent, Formation, FormationConfig, Graph, ParentLoss, RotorLimits,
    SensorNoise, Wind, hover_leader,
};
use vtol_so3::{distance, from_euler};

/// The assumed Fig. 4 graph (docs/errata.md): 1 ← 0, 2 ← 0, 3 ← {1, 2}.
fn fig4() -> Graph {
    Graph::new(
        3,
        &[
            Edge::new(1, 0),
            Edge::new(2, 0),
            Edge::new(3, 1),
            Edge::new(3, 2),
        ],
    )
    .unwrap()
}

fn initial() -> (Vec<VehicleState<f64>>, Vec<Vector3<f64>>) {
    let followers = vec![
        VehicleState::at_rest(
            Vector3::new(5.0, 6.0, -8.0),
            from_euler(PI / 10.0, PI / 16.0, PI / 8.0),
        ),
        VehicleState::at_rest(
            Vector3::new(-10.0, 5.0, -20.0),
            from_euler(PI / 10.0, 0.0, 0.0),
        ),
        VehicleState::at_rest(
            Vector3::new(-5.0, 8.0, -15.0),
            from_euler(PI / 6.0, 0.0, 0.0),
        ),
    ];
    let offsets = vec![
        Vector3::new(10.0, -10.0, -5.0),
        Vector3::new(-10.0, -10.0, -5.0),
        Vector3::new(-10.0, 10.0, -5.0),
    ];
    (followers, offsets)
}

/// Section V-B: the leader flies under the sinusoidal torque of the paper.
fn flying(faults: FaultConfig) -> FormationConfig<f64> {
    let (followers, offsets) = initial();
    let mut leader = VehicleState::at_rest(Vector3::zeros(), from_euler(0.0, 0.0, 0.0));
    leader.velocity = Vector3::new(0.5, 0.5, 0.0);
    let mut cfg = FormationConfig::new(
        VehicleParams::paper(),
        Gains::paper(),
        43.3,
        (leader, Box::new(SinusoidalTorque::paper())),
        fig4(),
        followers,
        offsets,
    );
    cfg.faults = faults;
    cfg
}

/// Section V-A: set-point formation around a hovering leader.
fn hovering(faults: FaultConfig) -> FormationConfig<f64> {
    let params = VehicleParams::paper();
    let (leader, schedule) = hover_leader(&params, Vector3::zeros(), 0.0);
    let (followers, offsets) = initial();
    let mut cfg = FormationConfig::new(
        params,
        Gains::paper(),
        params.mass() * params.gravity(),
        (leader, Box::new(schedule)),
        fig4(),
        followers,
        offsets,
    );
    cfg.faults = faults;
    cfg
}

/// `‖p_i − p_0 − d_i0‖` and `∠R_0ᵀR_i` of follower `i`.
fn errors(f: &Formation<f64>, i: usize) -> (f64, f64) {
    let (s0, s) = (f.states()[0], f.states()[i]);
    (
        (s.position - s0.position - f.offsets()[i]).norm(),
        distance(&s0.attitude, &s.attitude),
    )
}

/// Runs to `horizon` at `dt`; returns the peak over followers of the position and
/// attitude errors over `[window, horizon]`.
fn run(f: &mut Formation<f64>, dt: f64, horizon: f64, window: f64) -> (f64, f64) {
    let mut peak = (0.0f64, 0.0f64);
    while f.time() < horizon - 1e-9 {
        f.step(dt).unwrap();
        assert!(f.states().iter().all(|s| s.is_finite()));
        if f.time() >= window {
            for i in 1..=f.followers() {
                let (p, r) = errors(f, i);
                peak = (peak.0.max(p), peak.1.max(r));
            }
        }
    }
    peak
}

#[test]
fn parent_loss_two_parent_follower_still_converges() {
    let faults = FaultConfig {
        parent_loss: vec![ParentLoss {
            parent: 2,
            time: 5.0,
            child: None,
        }],
        ..FaultConfig::default()
    };
    let mut f = Formation::new(flying(faults)).unwrap();
    assert_eq!(f.gamma(3), &[0.5, 0.5]);
    run(&mut f, 0.01, 4.0, 0.0);
    assert!(f.events().is_empty());
    let (peak_p, peak_r) = run(&mut f, 0.01, 60.0, 50.0);
    eprintln!("parent loss: peak errors over [50, 60] s: {peak_p:e} m, {peak_r:e} rad");
    // Eq. (28) re-applied: the remaining parent 1 is first (λ = 1), so γ = [1, 0].
    assert_eq!(f.lambda(3), &[1.0, 0.0]);
    assert_eq!(f.gamma(3), &[1.0, 0.0]);
    let st = f.status(3).unwrap();
    assert_eq!(st.active_parents, 1);
    assert!(st.orphaned_at.is_none() && !f.orphaned(3));
    // The loss takes effect at the first period starting at or after 5 s: the step that
    // starts at 5 s, although 500 additions of 0.01 leave the clock a few ulps off 5
    // (the formation counts times within √ε of a step start as due).
    match f.events() {
        [
            FaultEvent::ParentDropped {
                time,
                child: 3,
                parent: 2,
            },
        ] => assert!((*time - 5.0).abs() < 1e-9, "{time}"),
        other => panic!("{other:?}"),
    }
    // Follower 3 reaches p_0 + d_30 through parent 1 alone: Theorem 2 on the reduced
    // graph, with exponential convergence; 1e-3 m / rad after 30 s leaves a wide margin
    // over the measured value (printed above), while a follower tracking a wrong target
    // would be off by metres.
    assert!(peak_p < 1e-3 && peak_r < 1e-3, "{peak_p:e} {peak_r:e}");
}

#[test]
fn orphans_are_reported_and_hover() {
    // The leader falls silent at t = 2 s: followers 1 and 2 (its only children) are
    // orphaned; follower 3 keeps following them.
    let faults = FaultConfig {
        parent_loss: vec![ParentLoss {
            parent: 0,
            time: 2.0,
            child: None,
        }],
        ..FaultConfig::default()
    };
    let mut f = Formation::new(flying(faults)).unwrap();
    run(&mut f, 0.01, 2.0 - 1e-3, 0.0);
    assert!(!f.orphaned(1));
    f.step(0.01).unwrap();
    assert!(f.orphaned(1) && f.orphaned(2) && !f.orphaned(3));
    assert_eq!(f.status(1).unwrap().active_parents, 0);
    let at = f.status(1).unwrap().orphaned_at.unwrap();
    assert!((at - 2.0).abs() < 1e-9, "{at}");
    let orphaned: Vec<usize> = f
        .events()
        .iter()
        .filter_map(|e| match e {
            FaultEvent::Orphaned { follower, .. } => Some(*follower),
            _ => None,
        })
        .collect();
    assert_eq!(orphaned, vec![1, 2]);
    // The hold target: the last reference p_vt + d_i0 (recorded at 2 s).
    let hold = f.virtual_leader(1).unwrap().position + f.offsets()[1];
    run(&mut f, 0.01, 40.0, 40.0);
    assert!(f.states().iter().all(|s| s.is_finite()));
    // The orphan hovers at its hold point (Corollary 1, set point): after 38 s the
    // set-point errors have decayed exponentially; 1e-3 m and 1e-3 m/s are loose.
    let s1 = f.states()[1];
    assert!(
        (s1.position - hold).norm() < 1e-3,
        "{}",
        (s1.position - hold).norm()
    );
    assert!(s1.velocity.norm() < 1e-3);
    // Follower 3 sits at the average of its parents' leader estimates plus its offset.
    let p3 = f.states()[3].position;
    let est = ((f.states()[1].position - f.offsets()[1])
        + (f.states()[2].position - f.offsets()[2]))
        / 2.0;
    assert!((p3 - est - f.offsets()[3]).norm() < 1e-3);
    // Losing the leader at t0 itself: everyone of level 1 is orphaned at construction.
    let faults = FaultConfig {
        parent_loss: vec![ParentLoss {
            parent: 0,
            time: 0.0,
            child: Some(1),
        }],
        ..FaultConfig::default()
    };
    let mut g = Formation::new(flying(faults)).unwrap();
    assert!(g.orphaned(1) && !g.orphaned(2));
    run(&mut g, 0.01, 5.0, 5.0);
    assert!(g.states().iter().all(|s| s.is_finite()));
}

fn noise() -> SensorNoise {
    SensorNoise {
        position: 0.02,
        velocity: 0.02,
        attitude: 0.002,
        angular_velocity: 0.005,
    }
}

fn gusty() -> Wind {
    Wind {
        constant: [0.5, -0.25, 0.0],
        gust_amplitude: 0.5,
        ..Wind::default()
    }
}

fn noisy_windy(seed: u64) -> FaultConfig {
    FaultConfig {
        seed,
        sensor_noise: Some(noise()),
        wind: Some(Wind {
            leader: true,
            ..gusty()
        }),
        ..FaultConfig::default()
    }
}

/// Noise (σ_p = σ_v = 0.02, σ_R = 0.002 rad, σ_ω = 0.005 rad/s, redrawn every 10 ms)
/// and wind (2 N / 1 N constant plus gusts bounded by 3 N per axis, independent per
/// vehicle) keep the errors bounded after the transient. The bounds are the measured
/// peaks (printed) times about 2.
#[test]
fn noise_and_wind_keep_errors_bounded() {
    let only = |noise: Option<SensorNoise>, wind: Option<Wind>| FaultConfig {
        seed: 11,
        sensor_noise: noise,
        wind,
        ..FaultConfig::default()
    };
    let mut f = Formation::new(flying(only(Some(noise()), None))).unwrap();
    let (np, nr) = run(&mut f, 0.01, 60.0, 20.0);
    let mut g = Formation::new(flying(only(None, Some(gusty())))).unwrap();
    let (wp, wr) = run(&mut g, 0.01, 60.0, 20.0);
    let mut h = Formation::new(flying(noisy_windy(11))).unwrap();
    let (bp, br) = run(&mut h, 0.01, 60.0, 20.0);
    eprintln!(
        "peak errors over [20, 60] s: noise {np:e} m {nr:e} rad; wind {wp:e} m {wr:e} rad; \
         both (+ leader wind) {bp:e} m {br:e} rad"
    );
    // Measured: noise 0.014 m / 0.0025 rad; wind 0.69 m / 0.027 rad; both 0.23 m /
    // 0.020 rad (the leader's wind makes the followers' relative wind smaller).
    assert!(np < 0.03 && nr < 0.005, "{np:e} {nr:e}");
    assert!(wp < 1.4 && wr < 0.055, "{wp:e} {wr:e}");
    assert!(bp < 0.5 && br < 0.04, "{bp:e} {br:e}");
    assert!(
        g.wind_force(1.0, 0) == Vector3::zeros(),
        "leader off by default"
    );
    let w = g.wind_force(1.0, 1) - Vector3::new(0.5, -0.25, 0.0);
    assert!(
        w.amax() <= 0.5 && w.amax() > 0.0,
        "gusts within their bound: {w}"
    );
}

/// A delay of `k` periods (continuous control, period = the 10 ms step): around a
/// hovering leader the formation converges exactly; behind a flying leader, follower `i`
/// of level `ℓ` converges to the leader's position `ℓ k` periods ago (each level adds one
/// delay), so the error against that lagged target vanishes.
#[test]
fn message_delay_converges() {
    for k in [1usize, 3, 10] {
        let faults = FaultConfig {
            delay_periods: k,
            ..FaultConfig::default()
        };
        let mut f = Formation::new(hovering(faults.clone())).unwrap();
        let (hp, hr) = run(&mut f, 0.01, 60.0, 50.0);
        let mut g = Formation::new(flying(faults)).unwrap();
        let mut leader = vec![g.states()[0].position];
        let mut lagged = 0.0f64;
        let mut plain = 0.0f64;
        while g.time() < 60.0 - 1e-9 {
            g.step(0.01).unwrap();
            leader.push(g.states()[0].position);
            if g.time() >= 50.0 {
                let now = leader.len() - 1;
                for i in 1..=3 {
                    let lag = g.graph().level(i).unwrap() * k;
                    let s = g.states()[i].position - g.offsets()[i];
                    lagged = lagged.max((s - leader[now - lag]).norm());
                    plain = plain.max((s - leader[now]).norm());
                }
            }
        }
        eprintln!(
            "delay {k}: hover {hp:e} m {hr:e} rad; flying: vs lagged leader {lagged:e} m, \
             vs current leader {plain:e} m"
        );
        // Measured: hover 3.9e-6 m, 5.4e-7 rad for every k (1e-4 is a wide margin).
        // Flying (the V-B leader is fast by then): the lagged target explains most of
        // the error (k = 1: 0.25 m left of 1.25 m); what remains is the staircase of a
        // reference refreshed once per period, independent of k.
        assert!(hp < 1e-4 && hr < 1e-4, "{hp:e} {hr:e}");
        assert!(
            lagged.is_finite() && lagged < 0.5 * plain,
            "{lagged:e} {plain:e}"
        );
    }
}

/// Per-rotor limits through the mixer: tight limits (4 × 20 N for a 43.4 N hover)
/// saturate in the transient, and are reported; the formation still converges (measured
/// peak errors over [50, 60] s: 7e-6 m, 9e-7 rad; 1e-3 is loose).
#[test]
fn rotor_limits_report_saturation() {
    let limits = |max| FaultConfig {
        rotor_limits: Some(RotorLimits {
            arm_length: 0.25,
            torque_coefficient: 0.016,
            thrust_coefficient: 8.5e-6,
            min_thrust: 0.0,
            max_thrust: max,
            layout: Airframe::Plus,
            allocation: RotorAllocation::Prioritized,
        }),
        ..FaultConfig::default()
    };
    let mut tight = Formation::new(flying(limits(20.0))).unwrap();
    let (tp, tr) = run(&mut tight, 0.01, 60.0, 50.0);
    let mut loose = Formation::new(flying(limits(1e3))).unwrap();
    let (lp, lr) = run(&mut loose, 0.01, 60.0, 50.0);
    let count = |f: &Formation<f64>| -> Vec<u64> {
        (1..=3)
            .map(|i| f.status(i).unwrap().saturated_periods)
            .collect()
    };
    eprintln!(
        "saturated periods: tight {:?} loose {:?}; peak errors over [50, 60] s: tight {tp:e} m \
         {tr:e} rad, loose {lp:e} m {lr:e} rad",
        count(&tight),
        count(&loose)
    );
    // Measured: tight [31, 0, 25], loose [15, 0, 0] (a rotor command below 0 N in the
    // first transient also saturates).
    assert!(count(&tight).iter().sum::<u64>() > 0);
    assert!(
        count(&tight)
            .iter()
            .zip(count(&loose))
            .all(|(t, l)| *t >= l)
    );
    assert!(
        (1..=3).all(|i| !tight.status(i).unwrap().saturated),
        "not at the end"
    );
    assert!(tp < 1e-3 && tr < 1e-3 && lp < 1e-3 && lr < 1e-3);
}

#[test]
fn determinism() {
    let mut a = Formation::new(flying(noisy_windy(5))).unwrap();
    let mut b = Formation::new(flying(noisy_windy(5))).unwrap();
    let mut c = Formation::new(flying(noisy_windy(6))).unwrap();
    for f in [&mut a, &mut b, &mut c] {
        run(f, 0.01, 3.0, 3.0);
    }
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(bits(&a), bits(&c));
}

#[test]
fn faults_off_is_fault_free() {
    let mut a = Formation::new(flying(FaultConfig::default())).unwrap();
    let mut plain = flying(FaultConfig::default());
    plain.faults = FaultConfig {
        seed: 1234,
        ..FaultConfig::default()
    };
    let mut b = Formation::new(plain).unwrap();
    run(&mut a, 0.01, 5.0, 5.0);
    run(&mut b, 0.01, 5.0, 5.0);
    assert_eq!(bits(&a), bits(&b));
}

/// The config is serde with defaults = off and unknown fields refused (for scenarios).
#[test]
fn config_serde() {
    let off: FaultConfig = serde_json::from_str("{}").unwrap();
    assert!(off.is_off() && off == FaultConfig::default());
    let c: FaultConfig = serde_json::from_str(
        r#"{"seed": 3, "delay_periods": 2, "wind": {"constant": [1, 0, 0]},
            "parent_loss": [{"parent": 2, "time": 5}]}"#,
    )
    .unwrap();
    assert_eq!(c.wind.unwrap().gust_components, 3);
    assert_eq!(c.parent_loss[0].child, None);
    assert!(serde_json::from_str::<FaultConfig>(r#"{"sed": 3}"#).is_err());
    assert!(serde_json::from_str::<FaultConfig>(r#"{"wind": {"gust": 1}}"#).is_err());
    // Validation names the field.
    let bad = FaultConfig {
        parent_loss: vec![ParentLoss {
            parent: 3,
            time: 1.0,
            child: None,
        }],
        ..FaultConfig::default()
    };
    let e = Formation::new(flying(bad)).err().unwrap().to_string();
    assert!(e.contains("parent_loss[0]"), "{e}");
}
