//! The quadrotor mixer of Section II-A and its inverse.

use nalgebra::Vector3;
use proptest::prelude::*;
use vtol_dynamics::{DynamicsError, Inputs, QuadMixer};

fn mixer() -> QuadMixer<f64> {
    QuadMixer::new(0.25, 0.016, 8.5e-6).unwrap()
}

/// Relative closeness; all quantities are O(1–100), the algebra is a handful of flops,
/// so 1e-12 relative is ~10⁴ ε of headroom.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn mix_follows_section_2a() {
    // Hand-evaluated: f = 10, τ1 = d(2 − 4) = −0.5, τ2 = d(1 − 3) = −0.5,
    // τ3 = c_τ(1 − 2 + 3 − 4) = −0.032.
    let u = mixer().mix(&[1.0, 2.0, 3.0, 4.0]);
    assert!(close(u.thrust, 10.0));
    assert!(close(u.torque.x, -0.5) && close(u.torque.y, -0.5) && close(u.torque.z, -0.032));
}

#[test]
fn speeds_square_to_thrusts() {
    let m = mixer();
    let cmd = m
        .allocate(&Inputs {
            thrust: 40.0,
            torque: Vector3::new(0.1, -0.2, 0.01),
        })
        .unwrap();
    for (f, w) in cmd.thrusts.iter().zip(cmd.speeds) {
        assert!(close(m.thrust_from_speed(w), *f));
    }
    assert!(!cmd.saturated);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn allocate_inverts_mix(f in prop::array::uniform4(0.0..30.0f64)) {
        let m = mixer();
        let u = m.mix(&f);
        let cmd = m.allocate(&u).unwrap();
        for (a, b) in cmd.thrusts.iter().zip(f) {
            // Round-off is relative to the largest rotor thrust, not to each one.
            prop_assert!((a - b).abs() <= 1e-12 * (1.0 + u.thrust), "{a} vs {b}");
        }
        prop_assert!(!cmd.saturated);
        prop_assert!(close(cmd.applied.thrust, u.thrust));
        prop_assert!((cmd.applied.torque - u.torque).norm() <= 1e-12 * (1.0 + u.thrust));
    }

    #[test]
    fn saturation_is_reported_when_limits_bind(f in prop::array::uniform4(-5.0..35.0f64)) {
        // Any rotor thrust, even negative, can be requested through `mix`.
        let (lo, hi) = (1.0, 25.0);
        let m = mixer().with_thrust_limits(lo, hi).unwrap();
        let cmd = m.allocate(&m.mix(&f)).unwrap();
        let binds: Vec<bool> = f.iter().map(|&x| x < lo - 1e-9 || x > hi + 1e-9).collect();
        let inside: Vec<bool> = f.iter().map(|&x| x > lo + 1e-9 && x < hi - 1e-9).collect();
        for i in 0..4 {
            prop_assert!(cmd.thrusts[i] >= lo && cmd.thrusts[i] <= hi);
            if binds[i] { prop_assert!(cmd.saturated_rotors[i]); }
            if inside[i] { prop_assert!(!cmd.saturated_rotors[i]); }
        }
        prop_assert_eq!(cmd.saturated, cmd.saturated_rotors.iter().any(|&s| s));
        // `applied` is what the clamped rotors produce.
        let back = m.mix(&cmd.thrusts);
        prop_assert!(close(back.thrust, cmd.applied.thrust));
        prop_assert!((back.torque - cmd.applied.torque).norm() < 1e-12);
    }
}

#[test]
fn negative_rotor_thrust_without_limits_names_the_rotor() {
    let m = mixer();
    // Rotor 3 asked for −2 N.
    let u = m.mix(&[5.0, 5.0, -2.0, 5.0]);
    match m.allocate(&u) {
        Err(DynamicsError::NegativeRotorThrust { rotor, value }) => {
            assert_eq!(rotor, 3);
            assert!(close(value, -2.0));
        }
        other => panic!("{other:?}"),
    }
    // Exactly zero rotor thrust is fine (round-off negatives are absorbed).
    let cmd = m.allocate(&m.mix(&[0.0, 3.0, 0.0, 3.0])).unwrap();
    assert!(cmd.thrusts.iter().all(|&f| f >= 0.0));
    assert_eq!(cmd.speeds[0], 0.0);
}

#[test]
fn bad_mixer_parameters_and_inputs() {
    let field = |e: DynamicsError| match e {
        DynamicsError::InvalidParameter { field, .. } => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(
        field(QuadMixer::new(0.0, 0.01, 1e-5).unwrap_err()),
        "arm_length"
    );
    assert_eq!(
        field(QuadMixer::new(0.2, -0.01, 1e-5).unwrap_err()),
        "torque_coefficient"
    );
    assert_eq!(
        field(QuadMixer::new(0.2, 0.01, f64::NAN).unwrap_err()),
        "thrust_coefficient"
    );
    assert_eq!(
        field(mixer().with_thrust_limits(-1.0, 5.0).unwrap_err()),
        "thrust_limits.min"
    );
    assert_eq!(
        field(mixer().with_thrust_limits(5.0, 5.0).unwrap_err()),
        "thrust_limits.max"
    );
    let m = mixer();
    assert_eq!(
        m.allocate(&Inputs {
            thrust: f64::NAN,
            torque: Vector3::zeros()
        }),
        Err(DynamicsError::NonFinite {
            what: "inputs.thrust"
        })
    );
    assert_eq!(
        m.allocate(&Inputs {
            thrust: 1.0,
            torque: Vector3::new(0.0, 0.0, f64::INFINITY)
        }),
        Err(DynamicsError::NonFinite {
            what: "inputs.torque"
        })
    );
    assert!(matches!(
        m.allocate(&Inputs {
            thrust: f64::MAX,
            torque: Vector3::new(f64::MAX, 0.0, f64::MAX)
        }),
        Err(DynamicsError::NonFinite { .. })
    ));
}
