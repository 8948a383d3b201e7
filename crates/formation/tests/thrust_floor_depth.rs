//! The thrust bound at every depth with the inherited-thrust floor: on random layered
//! DAGs (depth 2–6, width 2–3, random λ, initial errors up to 40 m and 60°) every
//! follower's certified margin is positive, and the observed reference thrust never falls
//! below the certified one at any step.

use nalgebra::Vector3;
use proptest::prelude::*;
use vtol_dynamics::VehicleState;
use vtol_formation::certify::CertifyConfig;
use vtol_formation::{
    Formation, ThrustFloor, certify, flying_leader, gamma_weights, lambda_weights, layered,
};
use vtol_so3::exp;

mod common;
use common::{grid_offsets, random_lambda};

fn unit_box() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..1.0, -1.0..1.0, -1.0..1.0).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn floor_certifies_every_depth(
        depth in 2usize..=6,
        width in 2usize..=3,
        seed in any::<u64>(),
        lambdas in proptest::collection::vec(0.2f64..0.8, 64),
        errors in proptest::collection::vec((unit_box(), unit_box()), 18),
    ) {
        let n = depth * width;
        let graph = layered(n, width, 3, seed).unwrap();
        prop_assert_eq!(graph.level_count() - 1, depth);
        let lambda = random_lambda(&graph, &lambdas);
        let offsets = grid_offsets(n, width);
        // Position errors in a box of half-side 40/√3 m (≤ 40 m), attitudes within 60° of
        // the leader's. Within 90° two parents could be 180° apart and a follower start
        // outside Lemma 4's domain D (refused by `Formation::new`); within 60° the virtual
        // leader (a geodesic mean inside that convex ball) is within 120° of its follower,
        // and σ tilts `b3c` by at most asin((k1 + k2)/‖a_ff‖) ≈ 53°: 173° < 180°.
        let states = offsets
            .iter()
            .zip(&errors)
            .map(|(d, (dp, axis))| {
                let angle = axis.norm().min(1.0) * std::f64::consts::FRAC_PI_3;
                let rot = exp(&(axis.normalize() * angle));
                VehicleState::at_rest(d + dp * (40.0 / 3f64.sqrt()), rot)
            })
            .collect();
        let mut config = flying_leader(graph.clone(), states, offsets);
        config.lambda = lambda.clone();
        let m = config.params.mass();
        let bound = m * (config.gains.k1 + config.gains.k2);
        let floor = ThrustFloor { lower: bound + 0.25 * (config.f_min - bound), upper: config.f_min };
        config.thrust_floor = Some(floor);
        let gamma = gamma_weights(&lambda_weights(&graph, &lambda).unwrap());
        let cfg = CertifyConfig {
            mass: m,
            leader_thrust: (43.3, 43.3),
            attitude_error: std::f64::consts::FRAC_PI_2,
            gain_sum: vec![config.gains.k1 + config.gains.k2; 2],
        };
        let paper = certify(&graph, &gamma, &cfg).unwrap();
        let cert = paper.with_thrust_floor(floor.lower);
        prop_assert!(cert.certified(), "{:?}", cert.warnings());
        prop_assert_eq!(cert.followers.len(), n);
        // The floor only raises the guarantee.
        for (a, b) in paper.followers.iter().zip(&cert.followers) {
            prop_assert!(b.margin >= a.margin && b.margin >= floor.lower - bound);
        }
        let mut f = Formation::new(config).unwrap();
        // 0.3 s at 1 ms: the inherited thrust's transient (the parents' first reactions).
        for _ in 0..300 {
            for (c, vl) in cert.followers.iter().zip(f.virtual_leaders()) {
                let u = vl.attitude.matrix().column(2).into_owned();
                // ‖a'‖ ≥ a'ᵀu ≥ lower/m; round-off of a dot product of O(10) numbers.
                prop_assert!(m * vl.feedforward.dot(&u) >= floor.lower - 1e-9);
                prop_assert!(m * vl.feedforward.norm() - bound >= c.margin - 1e-9);
            }
            f.step(1e-3).unwrap();
        }
        prop_assert!((f.time() - 0.3).abs() < 1e-9, "the whole window ran");
    }
}
