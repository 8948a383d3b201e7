//! Every public constructor of vtol-dynamics refuses non-finite and out-of-range inputs
//! with a typed error naming the field, and accepts the same call with the field in range
//! (so each refusal is the field's). `VehicleParams::new` is covered in `boundary.rs` and
//! `inertia_condition.rs`.

use nalgebra::Vector3;
use proptest::prelude::*;
use vtol_dynamics::{
    AdaptiveStepper, Allocator, DynamicsError, LinearDrag, MotorLag, QuadMixer, Rotor, Spin,
};

/// Non-finite, zero or negative: out of range for a quantity that must be `> 0`.
fn not_positive() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        -1e300..0.0f64,
    ]
}

/// Non-finite or negative: out of range for a quantity that must be `≥ 0`.
fn negative_or_non_finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        -1e300..-1e-300f64,
    ]
}

/// A valid positive value, log-uniform over the finite range.
fn positive() -> impl Strategy<Value = f64> {
    (-300.0..300.0f64).prop_map(|k| 10f64.powf(k))
}

/// The field an `InvalidParameter` error names (any other error fails the test).
fn field(e: DynamicsError) -> &'static str {
    assert!(
        matches!(e, DynamicsError::InvalidParameter { .. }),
        "not InvalidParameter: {e:?}"
    );
    match e {
        DynamicsError::InvalidParameter { field, .. } => field,
        _ => "",
    }
}

fn quad_x_rotors(cf: [f64; 4], cq: [f64; 4], pos: [Vector3<f64>; 4]) -> [Rotor<f64>; 4] {
    let spins = [Spin::Ccw, Spin::Ccw, Spin::Cw, Spin::Cw];
    core::array::from_fn(|i| Rotor {
        position: pos[i],
        spin: spins[i],
        thrust_coefficient: cf[i],
        torque_coefficient: cq[i],
    })
}

const X: [[f64; 2]; 4] = [[0.2, 0.2], [-0.2, -0.2], [0.2, -0.2], [-0.2, 0.2]];

proptest! {
    #[test]
    fn quad_mixer_names_the_bad_coefficient(bad in not_positive(), good in positive(),
                                            which in 0..3usize) {
        let mut args = [good; 3];
        QuadMixer::new(args[0], args[1], args[2]).expect("all in range");
        args[which] = bad;
        let e = QuadMixer::new(args[0], args[1], args[2]).expect_err("out of range");
        let names = ["arm_length", "torque_coefficient", "thrust_coefficient"];
        prop_assert_eq!(field(e), names[which]);
    }

    #[test]
    fn mixer_thrust_limits_refuse_bad_bounds(lo in 0.0..10.0f64, bad in prop_oneof![
        Just(f64::NAN), Just(f64::INFINITY), -1e3..0.0f64]) {
        let m = QuadMixer::new(0.2, 0.01, 1e-5).expect("mixer");
        m.with_thrust_limits(lo, lo + 1.0).expect("0 ≤ min < max");
        prop_assert!(m.with_thrust_limits(bad, lo + 1.0).is_err());
        prop_assert!(m.with_thrust_limits(lo, bad).is_err());
        prop_assert!(m.with_thrust_limits(lo + 1.0, lo).is_err());
    }

    #[test]
    fn drag_refuses_negative_or_non_finite(bad in negative_or_non_finite(), axis in 0..3usize,
                                           good in 0.0..1e6f64) {
        let mut c = Vector3::repeat(good);
        LinearDrag::new(c).expect("finite ≥ 0");
        c[axis] = bad;
        prop_assert_eq!(field(LinearDrag::new(c).expect_err("bad")), "drag coefficients");
    }

    #[test]
    fn motor_lag_refuses_bad_time_constants(bad in not_positive(), good in positive()) {
        MotorLag::new(good).expect("> 0");
        prop_assert_eq!(field(MotorLag::new(bad).expect_err("bad")), "motor.time_constant");
    }

    /// abs_tol > 0, rel_tol ≥ 0, min_step > 0, max_step ≥ min_step, all finite.
    #[test]
    fn adaptive_stepper_names_the_bad_tolerance(bad in not_positive(), which in 0..4usize) {
        let mut a = [1e-9, 1e-9, 1e-6, 0.1];
        AdaptiveStepper::new(a[0], a[1], a[2], a[3]).expect("in range");
        // rel_tol = 0 is allowed (a pure absolute tolerance): use a negative one there.
        a[which] = if which == 1 && bad == 0.0 { -1.0 } else { bad };
        let e = AdaptiveStepper::new(a[0], a[1], a[2], a[3]).expect_err("bad");
        let names = ["abs_tol", "rel_tol", "min_step", "max_step"];
        prop_assert_eq!(field(e), names[which]);
    }

    #[test]
    fn adaptive_stepper_refuses_max_below_min(min in 1e-9..1.0f64, f in 0.0..0.999f64) {
        let e = AdaptiveStepper::new(1e-9, 1e-9, min, min * f).expect_err("max < min");
        prop_assert_eq!(field(e), "max_step");
    }

    #[test]
    fn allocator_names_the_bad_rotor_field(bad in not_positive(), rotor in 0..4usize,
                                           kind in 0..3usize) {
        let pos = X.map(|[x, y]| Vector3::new(x, y, 0.0));
        let (mut cf, mut cq, mut p) = ([1e-5; 4], [1e-7; 4], pos);
        Allocator::new(quad_x_rotors(cf, cq, p)).expect("a quad-x");
        match kind {
            0 => cf[rotor] = bad,
            1 => cq[rotor] = bad,
            // A position must only be finite (any sign): NaN or ±∞ only.
            _ => p[rotor].y = if bad.is_finite() { f64::NAN } else { bad },
        }
        let e = Allocator::new(quad_x_rotors(cf, cq, p)).expect_err("bad rotor");
        let suffix = ["thrust_coefficient", "torque_coefficient", "position"][kind];
        let want = format!("rotors[{rotor}].{suffix}");
        prop_assert_eq!(field(e), want.as_str());
    }

    /// Collinear rotors leave `B` singular: a typed `SingularAllocation`, not a NaN inverse.
    #[test]
    fn allocator_refuses_collinear_rotors(spacing in 0.01..1.0f64, angle in 0.0..std::f64::consts::TAU) {
        let (c, s) = (angle.cos(), angle.sin());
        let pos: [Vector3<f64>; 4] =
            core::array::from_fn(|i| Vector3::new(c, s, 0.0) * (spacing * i as f64 - 0.5));
        let r = Allocator::new(quad_x_rotors([1e-5; 4], [1e-7; 4], pos));
        prop_assert!(matches!(r, Err(DynamicsError::SingularAllocation { .. })), "{r:?}");
    }
}
