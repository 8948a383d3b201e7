#![cfg(feature = "parallel")]
//! Per-level parallel evaluation is bit-identical to the sequential one, with and
//! without faults.

use nalgebra::Vector3;
use vtol_control::Gains;
use vtol_dynamics::{SinusoidalTorque, VehicleParams, VehicleState};
use vtol_formation::{
    FaultConfig, Formation, FormationConfig, ParentLoss, SensorNoise, Wind, layered,
};
use vtol_so3::exp;

fn formation(n: usize, faults: FaultConfig) -> Formation<f64> {
    // Width 200: levels long enough to be split (the parallel path needs ≥ 64).
    let graph = layered(n, 200, 3, 5).unwrap();
    let offsets: Vec<_> = (0..n)
        .map(|k| Vector3::new((k % 20) as f64 * 4.0, (k / 20) as f64 * 4.0, -10.0))
        .collect();
    let followers: Vec<_> = offsets
        .iter()
        .enumerate()
        .map(|(k, d)| {
            VehicleState::at_rest(
                d + Vector3::new(1.0, -0.5, 0.5),
                exp(&Vector3::new(0.1, 0.05, 0.001 * k as f64)),
            )
        })
        .collect();
    let mut leader = VehicleState::at_rest(Vector3::zeros(), exp(&Vector3::new(0.0, 0.0, 1.0)));
    leader.velocity = Vector3::new(0.45, 0.55, 0.5);
    let mut cfg = FormationConfig::new(
        VehicleParams::paper(),
        Gains::paper(),
        43.3,
        leader,
        Box::new(SinusoidalTorque::paper()),
        graph,
        followers,
        offsets,
    );
    cfg.faults = faults;
    Formation::new(cfg).unwrap()
}

fn bits(f: &Formation<f64>) -> Vec<u64> {
    f.states()
        .iter()
        .flat_map(|s| {
            let mut v: Vec<u64> = s.position.iter().map(|x| x.to_bits()).collect();
            v.extend(s.velocity.iter().map(|x| x.to_bits()));
            v.extend(s.attitude.matrix().iter().map(|x| x.to_bits()));
            v.extend(s.angular_velocity.iter().map(|x| x.to_bits()));
            v
        })
        .collect()
}

#[test]
fn parallel_equals_sequential() {
    let faulty = FaultConfig {
        seed: 9,
        sensor_noise: Some(SensorNoise {
            position: 0.01,
            velocity: 0.01,
            attitude: 0.001,
            angular_velocity: 0.001,
        }),
        wind: Some(Wind {
            constant: [0.3, 0.0, 0.0],
            gust_amplitude: 0.3,
            ..Wind::default()
        }),
        delay_periods: 2,
        parent_loss: vec![ParentLoss {
            parent: 1,
            time: 0.05,
            child: None,
        }],
        ..FaultConfig::default()
    };
    for faults in [FaultConfig::default(), faulty] {
        let mut seq = formation(600, faults.clone());
        let mut par = formation(600, faults);
        par.set_parallel(true);
        assert!(par.parallel() && !seq.parallel());
        for _ in 0..20 {
            seq.step(0.01).unwrap();
            par.step(0.01).unwrap();
        }
        assert_eq!(bits(&seq), bits(&par));
        assert_eq!(seq.events(), par.events());
        assert_eq!(seq.outputs(), par.outputs());
        assert!(seq.law_outputs().eq(par.law_outputs()));
    }
}
