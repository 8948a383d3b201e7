//! Leader input schedules (eq. (2)).

use nalgebra::Vector3;
use vtol_dynamics::{
    ConstantSchedule, FnSchedule, InputSchedule, LeaderInputs, SinusoidalTorque, VehicleParams,
};

#[test]
fn constant_schedule_has_zero_derivatives() {
    let s = ConstantSchedule::new(12.0, Vector3::new(0.1, 0.0, -0.2));
    for t in [0.0, 1.5, 1e4] {
        let u = s.inputs(t);
        assert_eq!((u.thrust, u.thrust_dot, u.thrust_ddot), (12.0, 0.0, 0.0));
        assert_eq!(u.torque, Vector3::new(0.1, 0.0, -0.2));
    }
    let hover = ConstantSchedule::hover(&VehicleParams::<f64>::paper());
    assert!((hover.thrust - 43.4).abs() < 1e-12);
}

#[test]
fn sinusoidal_torque_is_the_section_vb_leader() {
    let s = SinusoidalTorque::<f64>::paper();
    assert_eq!((s.thrust, s.amplitude, s.frequency), (43.3, 1e-4, 0.01));
    // At w t = π/2: τ = [a, 0, 0] (cos(π/2) ≈ 6e-17, times a).
    let u = s.inputs(core::f64::consts::FRAC_PI_2 / 0.01);
    assert!((u.torque - Vector3::new(1e-4, 0.0, 0.0)).norm() < 1e-18);
    let u0 = s.inputs(0.0);
    assert_eq!(u0.torque, Vector3::new(0.0, 0.0, 1e-4));
    assert_eq!((u0.thrust_dot, u0.thrust_ddot), (0.0, 0.0));
    assert_eq!(u0.inputs().thrust, 43.3);
}

#[test]
fn user_schedules_and_indirections() {
    let ramp = FnSchedule(|t: f64| LeaderInputs {
        thrust: 40.0 + t * t,
        thrust_dot: 2.0 * t,
        thrust_ddot: 2.0,
        torque: Vector3::zeros(),
    });
    assert_eq!(ramp.inputs(3.0).thrust, 49.0);
    // Finite-difference check that this closure's ḟ is consistent (a user contract, but
    // it documents the meaning of the fields): central difference of f² is exact.
    let h = 1e-3;
    let fd = (ramp.inputs(3.0 + h).thrust - ramp.inputs(3.0 - h).thrust) / (2.0 * h);
    assert!((fd - ramp.inputs(3.0).thrust_dot).abs() < 1e-9);
    // By reference and boxed behind the trait object.
    fn at_one<S: InputSchedule<f64>>(s: S) -> f64 {
        s.inputs(1.0).thrust
    }
    let by_ref = &ramp;
    assert_eq!(at_one(by_ref), 41.0);
    let boxed: Box<dyn InputSchedule<f64>> = Box::new(SinusoidalTorque::paper());
    let boxed_ref = &boxed;
    assert_eq!(at_one(boxed_ref), 43.3);
    assert_eq!(at_one(boxed), 43.3);
    assert!(ramp.inputs(0.0).is_finite());
}
