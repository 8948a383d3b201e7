#![cfg(feature = "parallel")]
//! Per-level parallel evaluation is bit-identical to the sequential one, with and
//! without faults.

mod common;
use common::{bits, reversed};

use nalgebra::Vector3;
use vtol_dynamics::VehicleState;
use vtol_formation::{
    FaultConfig, Formation, Graph, ParentLoss, SensorNoise, Wind, flying_leader, layered,
};
use vtol_so3::exp;

fn formation(n: usize, faults: FaultConfig) -> Formation<f64> {
    formation_on(layered(n, 200, 3, 5).unwrap(), faults)
}

fn formation_on(graph: Graph, faults: FaultConfig) -> Formation<f64> {
    let n = graph.followers();
    // Width 200: levels long enough to be split (the parallel path needs ≥ 64).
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
    let mut cfg = flying_leader(graph, followers, offsets);
    cfg.faults = faults;
    Formation::new(cfg).unwrap()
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

/// The same with agents whose level order is not the node order (inputs gathered from the
/// agents instead of written in place).
#[test]
fn parallel_equals_sequential_out_of_node_order() {
    let g = reversed(&layered(600, 200, 3, 5).unwrap());
    assert!(g.parents(600).is_empty() || g.parents(600).iter().all(|&p| p == 0));
    assert!((1..=600).any(|i| g.parents(i).iter().any(|&p| p > i)));
    let mut seq = formation_on(g.clone(), FaultConfig::default());
    let mut par = formation_on(g, FaultConfig::default());
    par.set_parallel(true);
    for _ in 0..20 {
        seq.step(0.01).unwrap();
        par.step(0.01).unwrap();
    }
    assert_eq!(bits(&seq), bits(&par));
    assert_eq!(seq.outputs(), par.outputs());
}
