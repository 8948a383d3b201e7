//! Depth-first stepping (`Formation::set_depth_first`; by default on with the parallel
//! levels, continuous mode and the ideal link) is the stage-by-stage RK4 of the whole
//! formation, bit for bit: the formation is triangular, so the order in which vehicles are
//! visited does not change any operation. Checked on random layered DAGs (one to three parents, numbered forwards
//! and backwards), both kinematics modes, both integrators, sequential and parallel.

mod common;
use common::{bits, reversed};

use nalgebra::Vector3;
use proptest::prelude::*;
use vtol_dynamics::{DynamicsError, Method, VehicleState};
use vtol_formation::{
    FaultConfig, Formation, FormationConfig, FormationError, Graph, KinematicsMode, Wind,
    flying_leader, layered,
};
use vtol_so3::exp;

fn config(
    graph: Graph,
    kinematics: KinematicsMode,
    method: Method,
    seed: u64,
) -> FormationConfig<f64> {
    let n = graph.followers();
    let offsets: Vec<_> = (0..n)
        .map(|k| Vector3::new((k % 7) as f64 * 4.0, (k / 7) as f64 * 4.0, -10.0))
        .collect();
    // Initial errors of a few metres and up to ~0.4 rad, varied by follower and seed.
    let followers: Vec<_> = offsets
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let a = (k as f64 + seed as f64 * 0.37).sin();
            let b = (k as f64 * 1.7 + seed as f64).cos();
            VehicleState::at_rest(
                d + Vector3::new(3.0 * a, -2.0 * b, 1.5 * a * b),
                exp(&Vector3::new(0.3 * a, 0.2 * b, 0.4 * a)),
            )
        })
        .collect();
    let mut cfg = flying_leader(graph, followers, offsets);
    cfg.kinematics = kinematics;
    cfg.method = method;
    cfg
}

fn law_bits(f: &Formation<f64>) -> Vec<u64> {
    f.law_outputs()
        .flat_map(|o| {
            let mut v = vec![
                o.inputs.thrust.to_bits(),
                o.thrust_dot.to_bits(),
                o.thrust_ddot.to_bits(),
            ];
            v.extend(o.inputs.torque.iter().map(|x| x.to_bits()));
            v
        })
        .collect()
}

/// Runs `steps` steps of `dt` on two copies, depth-first and stage by stage, and checks
/// states, recorded law outputs and time agree bit for bit after every step.
fn same_both_ways(make: impl Fn() -> FormationConfig<f64>, steps: usize, dt: f64, parallel: bool) {
    let mut df = Formation::new(make()).unwrap();
    df.set_depth_first(true);
    let mut sb = Formation::new(make()).unwrap();
    sb.set_depth_first(false);
    #[cfg(feature = "parallel")]
    {
        df.set_parallel(parallel);
        sb.set_parallel(parallel);
    }
    #[cfg(not(feature = "parallel"))]
    let _ = parallel;
    assert!(df.steps_depth_first() && !sb.steps_depth_first());
    for k in 0..steps {
        df.step(dt).unwrap();
        sb.step(dt).unwrap();
        assert_eq!(bits(&df), bits(&sb), "states differ after step {k}");
        assert_eq!(
            law_bits(&df),
            law_bits(&sb),
            "law outputs differ after step {k}"
        );
    }
    assert_eq!(df.time().to_bits(), sb.time().to_bits());
    // The steps moved the vehicles (guards against comparing two frozen formations).
    let moved = df.states()[1].position - make().followers[0].position;
    assert!(moved.norm() > 1e-3, "follower 1 moved {}", moved.norm());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn depth_first_equals_stage_by_stage(
        n in 1usize..16,
        width in 1usize..5,
        graph_seed in 0u64..1000,
        seed in 0u64..1000,
        exact in any::<bool>(),
        rk4 in any::<bool>(),
        backwards in any::<bool>(),
    ) {
        let g = layered(n, width, 3, graph_seed).unwrap();
        let g = if backwards { reversed(&g) } else { g };
        let kin = if exact { KinematicsMode::Exact } else { KinematicsMode::Paper };
        let method = if rk4 { Method::Rk4 } else { Method::LieEuler };
        same_both_ways(|| config(g.clone(), kin, method, seed), 40, 0.01, false);
    }
}

/// Levels of 100 followers: long enough for the parallel split (≥ 64 per level).
#[cfg(feature = "parallel")]
#[test]
fn depth_first_parallel_equals_stage_by_stage() {
    let g = layered(300, 100, 3, 11).unwrap();
    same_both_ways(
        || config(g.clone(), KinematicsMode::Paper, Method::Rk4, 3),
        10,
        0.01,
        true,
    );
    let r = reversed(&g);
    same_both_ways(
        || config(r.clone(), KinematicsMode::Exact, Method::Rk4, 5),
        10,
        0.01,
        true,
    );
}

/// Depth-first is on by default exactly with the parallel levels, and applies only where
/// its premise holds: not with wind (a force on every stage).
#[test]
fn depth_first_only_where_it_applies() {
    let g = layered(5, 2, 3, 1).unwrap();
    let mut f = Formation::new(config(g.clone(), KinematicsMode::Paper, Method::Rk4, 0)).unwrap();
    // By default: exactly when the levels run in parallel.
    assert!(!f.steps_depth_first());
    #[cfg(feature = "parallel")]
    {
        f.set_parallel(true);
        assert!(f.steps_depth_first());
        f.set_parallel(false);
    }
    f.set_depth_first(true);
    assert!(f.steps_depth_first());
    f.set_depth_first(false);
    assert!(!f.steps_depth_first());
    let mut cfg = config(g, KinematicsMode::Paper, Method::Rk4, 0);
    cfg.faults = FaultConfig {
        wind: Some(Wind {
            constant: [0.5, 0.0, 0.0],
            gust_amplitude: 0.0,
            gust_components: 0,
            gust_frequency: [0.1, 1.0],
            leader: false,
        }),
        ..FaultConfig::default()
    };
    let mut f = Formation::new(cfg).unwrap();
    f.set_depth_first(true);
    assert!(!f.steps_depth_first());
}

/// A failing step leaves the states as they were and names the follower, both ways.
#[test]
fn depth_first_error_names_the_follower_and_keeps_the_states() {
    let g = layered(9, 3, 3, 2).unwrap();
    for depth_first in [true, false] {
        let mut cfg = config(g.clone(), KinematicsMode::Paper, Method::Rk4, 1);
        // Follower 5 spins at 1000 rad/s: ‖Θ‖ = 5 rad at dt = 10 ms, beyond π.
        cfg.followers[4].angular_velocity = Vector3::new(0.0, 0.0, 1000.0);
        let mut f = Formation::new(cfg).unwrap();
        f.set_depth_first(depth_first);
        let before = bits(&f);
        match f.step(0.01) {
            Err(FormationError::Dynamics {
                vehicle: Some(5),
                source: DynamicsError::StepTooLarge { vehicle: 5, .. },
            }) => {}
            other => panic!("depth_first = {depth_first}: {other:?}"),
        }
        assert_eq!(
            bits(&f),
            before,
            "states unchanged (depth_first = {depth_first})"
        );
        assert_eq!(f.time(), 0.0);
    }
}
