//! The formation's public constructors refuse what is not a formation with a typed error
//! naming the field: `Formation::new` an attitude that is not a rotation (scaled, sheared
//! or reflected: a `Rotation3` can be built unchecked from any matrix), and
//! `LambdaConfig::new` / `with_override` a λ outside (0, 1) or not finite.

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use vtol_control::Gains;
use vtol_dynamics::{VehicleParams, VehicleState};
use vtol_formation::{
    Edge, Formation, FormationConfig, FormationError, Graph, LambdaConfig, WeightError,
    hover_leader,
};

/// Fig. 4's three followers around a hovering leader; follower attitudes `attitudes`.
fn config(leader_attitude: Rotation3<f64>, attitudes: [Rotation3<f64>; 3]) -> FormationConfig<f64> {
    let params = VehicleParams::paper();
    let (mut leader, schedule) = hover_leader(&params, Vector3::zeros(), 0.0);
    leader.attitude = leader_attitude;
    let graph = Graph::new(
        3,
        &[
            Edge::new(1, 0),
            Edge::new(2, 0),
            Edge::new(3, 1),
            Edge::new(3, 2),
        ],
    )
    .expect("fig. 4");
    let positions = [
        Vector3::new(5.0, 6.0, -8.0),
        Vector3::new(-10.0, 5.0, -20.0),
        Vector3::new(-5.0, 8.0, -15.0),
    ];
    let followers = (0..3)
        .map(|k| VehicleState::at_rest(positions[k], attitudes[k]))
        .collect();
    let offsets = vec![
        Vector3::new(20.0, -20.0, -15.0),
        Vector3::new(-20.0, -20.0, -15.0),
        Vector3::new(-20.0, 20.0, -15.0),
    ];
    FormationConfig::new(
        params,
        Gains::paper(),
        params.mass() * params.gravity(),
        (leader, Box::new(schedule)),
        graph,
        followers,
        offsets,
    )
}

/// A rotation spoilt by `kind`: scaled by 1 + ε, sheared by ε, or reflected (det −1).
fn spoilt(r: Rotation3<f64>, kind: usize, eps: f64) -> Rotation3<f64> {
    let m = *r.matrix();
    let bad = match kind {
        0 => m * (1.0 + eps),
        1 => m + Matrix3::new(0.0, eps, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        _ => m * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)),
    };
    Rotation3::from_matrix_unchecked(bad)
}

proptest! {
    /// Spoilt by ε ≥ 1e-6 (above `rotation_tolerance` ≈ 1.5e-8 for f64), the leader or
    /// follower `k` is refused naming `leader` / `followers` (value: the follower); the
    /// same configuration with the rotation unspoilt is accepted.
    #[test]
    fn formation_refuses_attitudes_that_are_not_rotations(
        // |axis| ≤ 1.5·√3 ≈ 2.6 rad < π: the unspoilt attitudes stay inside Lemma 4's
        // domain D (tr E > −1), so only the spoiling can be refused.
        axis in prop::array::uniform3(-1.5..1.5f64),
        kind in 0..3usize,
        size in -6.0..-1.0f64,
        who in 0..4usize,
    ) {
        let r = Rotation3::new(Vector3::from(axis));
        let mut attitudes = [r; 3];
        let mut leader = Rotation3::identity();
        Formation::new(config(leader, attitudes)).expect("rotations");
        let bad = spoilt(r, kind, 10f64.powf(size));
        if who == 0 {
            leader = bad;
        } else {
            attitudes[who - 1] = bad;
        }
        match Formation::new(config(leader, attitudes)) {
            Err(FormationError::InvalidConfig { field, value, .. }) => {
                prop_assert_eq!(field, if who == 0 { "leader" } else { "followers" });
                if who > 0 {
                    prop_assert_eq!(value, who as f64);
                }
            }
            Err(e) => prop_assert!(false, "unexpected {e}"),
            Ok(_) => prop_assert!(false, "accepted a non-rotation ({kind}, 1e{size})"),
        }
    }

    /// λ outside (0, 1), or not finite, is refused by both λ constructors; inside it is kept.
    #[test]
    fn lambda_outside_the_open_unit_interval_is_refused(
        bad in prop_oneof![
            Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY),
            Just(0.0), Just(1.0), -1e300..0.0f64, 1.0000001..1e300f64,
        ],
        good in 1e-9..0.999999f64,
    ) {
        LambdaConfig::new(good).expect("inside (0, 1)");
        // The default is tied to no edge: its message names none (no "edge 0 ← 0").
        let e = LambdaConfig::new(bad).expect_err("outside").to_string();
        prop_assert!(e.contains("default_lambda") && !e.contains("edge"), "{e}");
        LambdaConfig::default().with_override(3, 2, good).expect("inside (0, 1)");
        prop_assert!(matches!(LambdaConfig::new(bad), Err(WeightError::LambdaOutOfRange { .. })),
                     "{:?}", LambdaConfig::new(bad));
        let o = LambdaConfig::default().with_override(3, 2, bad);
        prop_assert!(matches!(o, Err(WeightError::LambdaOutOfRange { .. })), "{o:?}");
    }
}
