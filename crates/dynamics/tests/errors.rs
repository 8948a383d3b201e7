//! Every error path returns a typed error naming the offending field or value.

mod common;

use core::convert::Infallible;

use common::{paper, tumbling};
use nalgebra::{Matrix3, Rotation3, Vector3};
use vtol_dynamics::{
    AdaptiveStepper, DynamicsError, Inputs, Method, MultiStepper, StepError, VehicleParams,
    VehicleState, step, step_zoh,
};

fn hover_inputs() -> Inputs<f64> {
    Inputs {
        thrust: 43.4,
        torque: Vector3::zeros(),
    }
}

fn field_of(e: DynamicsError) -> &'static str {
    match e {
        DynamicsError::InvalidParameter { field, .. } => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn bad_vehicle_params_name_the_field() {
    let j = Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.3));
    for m in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert_eq!(
            field_of(VehicleParams::new(m, j, 10.0).unwrap_err()),
            "mass"
        );
    }
    let mut asym = j;
    asym[(0, 1)] = 0.05;
    let not_pd = Matrix3::from_diagonal(&Vector3::new(0.1, -0.2, 0.3));
    let mut nan = j;
    nan[(2, 2)] = f64::NAN;
    for bad in [asym, not_pd, nan] {
        assert_eq!(
            field_of(VehicleParams::new(1.0, bad, 10.0).unwrap_err()),
            "inertia"
        );
    }
    match VehicleParams::new(1.0, not_pd, 10.0).unwrap_err() {
        DynamicsError::InvalidParameter { value, .. } => assert!((value + 0.2).abs() < 1e-12),
        e => panic!("{e:?}"),
    }
    for g in [f64::NAN, f64::NEG_INFINITY] {
        assert_eq!(
            field_of(VehicleParams::new(1.0, j, g).unwrap_err()),
            "gravity"
        );
    }
}

#[test]
fn bad_time_steps_are_refused() {
    let (p, x, u) = (paper(), tumbling(), hover_inputs());
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        for method in [Method::Rk4, Method::LieEuler] {
            match step_zoh(method, &p, &x, dt, &u) {
                Err(DynamicsError::InvalidTimeStep { dt: got }) => {
                    assert!(got == dt || (got.is_nan() && dt.is_nan()))
                }
                other => panic!("dt = {dt}: {other:?}"),
            }
        }
    }
    let r = step(Method::Rk4, &p, &x, f64::NAN, 0.01, |_, _| {
        Ok::<_, Infallible>(u)
    });
    assert!(matches!(
        r,
        Err(StepError::Dynamics(DynamicsError::InvalidTime { .. }))
    ));
}

#[test]
fn non_finite_states_name_the_field() {
    let (p, u) = (paper(), hover_inputs());
    type Corrupt = fn(&mut VehicleState<f64>);
    let cases: [(Corrupt, &str); 4] = [
        (|x| x.position.y = f64::NAN, "state.position"),
        (|x| x.velocity.z = f64::INFINITY, "state.velocity"),
        (
            |x| x.attitude = Rotation3::from_matrix_unchecked(Matrix3::from_element(f64::NAN)),
            "state.attitude",
        ),
        (
            |x| x.angular_velocity.x = f64::NAN,
            "state.angular_velocity",
        ),
    ];
    for (corrupt, name) in cases {
        let mut x = tumbling();
        corrupt(&mut x);
        assert_eq!(
            step_zoh(Method::Rk4, &p, &x, 0.01, &u),
            Err(DynamicsError::NonFinite { what: name })
        );
    }
}

#[test]
fn non_finite_inputs_name_the_field() {
    let (p, x) = (paper(), tumbling());
    let bad_thrust = Inputs {
        thrust: f64::NAN,
        torque: Vector3::zeros(),
    };
    let bad_torque = Inputs {
        thrust: 1.0,
        torque: Vector3::new(0.0, f64::INFINITY, 0.0),
    };
    for (u, name) in [(bad_thrust, "inputs.thrust"), (bad_torque, "inputs.torque")] {
        assert_eq!(
            step_zoh(Method::LieEuler, &p, &x, 0.01, &u),
            Err(DynamicsError::NonFinite { what: name })
        );
        // From a control law, at a later stage only.
        let mut calls = 0;
        let r = step(Method::Rk4, &p, &x, 0.0, 0.01, |_, _| {
            calls += 1;
            Ok::<_, Infallible>(if calls < 3 { hover_inputs() } else { u })
        });
        assert_eq!(
            r,
            Err(StepError::Dynamics(DynamicsError::NonFinite { what: name }))
        );
        assert_eq!(calls, 3);
    }
}

#[test]
fn control_errors_propagate() {
    #[derive(Debug, PartialEq)]
    struct Refused(u8);
    impl core::fmt::Display for Refused {
        fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            write!(f, "refused {}", self.0)
        }
    }
    impl std::error::Error for Refused {}
    let r = step(Method::Rk4, &paper(), &tumbling(), 0.0, 0.01, |_, _| {
        Err(Refused(7))
    });
    let e = r.unwrap_err();
    assert_eq!(e, StepError::Control(Refused(7)));
    assert_eq!(e.to_string(), "control: refused 7");
    assert!(std::error::Error::source(&e).is_some());
    let d: StepError<Refused> = DynamicsError::InvalidTimeStep { dt: 0.0 }.into();
    assert!(d.to_string().contains("dt = 0"));
}

#[test]
fn blow_up_is_an_error_not_nan() {
    // A step so large that the state overflows is reported, never returned as NaN. A
    // rotation that large is refused before it overflows (its Θ reaches π: ‖Θ‖² is +∞);
    // a translational overflow is caught by the finiteness check of the result.
    let p = paper();
    let mut x = tumbling();
    x.angular_velocity = Vector3::new(1e200, 1e200, 1e200);
    let r = step_zoh(Method::Rk4, &p, &x, 1e100, &hover_inputs());
    assert!(
        matches!(r, Err(DynamicsError::StepTooLarge { vehicle: 0, angle_rad, .. }) if angle_rad == f64::INFINITY),
        "{r:?}"
    );
    let mut x = tumbling();
    x.angular_velocity = Vector3::zeros();
    x.velocity = Vector3::new(1e300, 0.0, 0.0);
    let r = step_zoh(Method::Rk4, &p, &x, 1e10, &hover_inputs());
    assert!(matches!(r, Err(DynamicsError::NonFinite { .. })), "{r:?}");
}

#[test]
fn multistepper_length_mismatch_and_bad_vehicle() {
    let params = [paper(), paper()];
    let mut stepper = MultiStepper::new(2);
    let mut three = [tumbling(); 3];
    let r = stepper.step_zoh(Method::Rk4, &params, &mut three, 0.01, &[hover_inputs(); 2]);
    assert_eq!(
        r,
        Err(DynamicsError::LengthMismatch {
            what: "states",
            expected: 2,
            found: 3
        })
    );
    let mut two = [tumbling(); 2];
    let r = stepper.step_zoh(
        Method::Rk4,
        &params[..1],
        &mut two,
        0.01,
        &[hover_inputs(); 2],
    );
    assert!(matches!(
        r,
        Err(DynamicsError::LengthMismatch { what: "params", .. })
    ));
    let r = stepper.step_zoh(Method::Rk4, &params, &mut two, 0.01, &[hover_inputs(); 1]);
    assert!(matches!(
        r,
        Err(DynamicsError::LengthMismatch { what: "inputs", .. })
    ));

    // A NaN state or input names the vehicle; the states are left untouched on error.
    two[1].velocity.x = f64::NAN;
    let before = two;
    let r = stepper.step_zoh(Method::Rk4, &params, &mut two, 0.01, &[hover_inputs(); 2]);
    assert_eq!(
        r,
        Err(DynamicsError::VehicleNonFinite {
            vehicle: 1,
            what: "state.velocity"
        })
    );
    assert_eq!(format!("{two:?}"), format!("{before:?}"));
    let mut two = [tumbling(); 2];
    let before = two;
    let r = stepper.step(
        Method::Rk4,
        &params,
        &mut two,
        0.0,
        0.01,
        |t, _, us: &mut [Inputs<f64>]| {
            us.fill(hover_inputs());
            if t > 0.0 {
                us[0].torque.z = f64::NAN;
            }
            Ok::<_, Infallible>(())
        },
    );
    assert_eq!(
        r,
        Err(StepError::Dynamics(DynamicsError::VehicleNonFinite {
            vehicle: 0,
            what: "inputs.torque"
        }))
    );
    assert_eq!(two, before);
    assert_eq!(
        stepper.step_zoh(Method::Rk4, &params, &mut two, -1.0, &[hover_inputs(); 2]),
        Err(DynamicsError::InvalidTimeStep { dt: -1.0 })
    );
}

#[test]
fn adaptive_parameters_and_step_too_small() {
    let ok = (1e-6, 1e-6, 1e-6, 0.1);
    let cases = [
        ((0.0, 1e-6, 1e-6, 0.1), "abs_tol"),
        ((f64::NAN, 1e-6, 1e-6, 0.1), "abs_tol"),
        ((1e-6, -1.0, 1e-6, 0.1), "rel_tol"),
        ((1e-6, 1e-6, 0.0, 0.1), "min_step"),
        ((1e-6, 1e-6, 0.2, 0.1), "max_step"),
        ((1e-6, 1e-6, 1e-6, f64::INFINITY), "max_step"),
    ];
    for ((a, r, lo, hi), name) in cases {
        assert_eq!(
            field_of(AdaptiveStepper::new(a, r, lo, hi).unwrap_err()),
            name
        );
    }
    assert!(AdaptiveStepper::new(ok.0, ok.1, ok.2, ok.3).is_ok());

    // A tolerance far below what a 0.1 s minimum step can reach on a fast tumble.
    let stepper = AdaptiveStepper::new(1e-14, 1e-14, 0.1, 0.2).unwrap();
    let mut x = tumbling();
    x.angular_velocity = Vector3::new(3.0, -2.0, 4.0);
    match stepper.step_zoh(&paper(), &x, 0.2, &hover_inputs()) {
        Err(DynamicsError::StepTooSmall { min_step, dt, .. }) => {
            assert_eq!(min_step, 0.1);
            assert!(dt < 0.1);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        stepper.step_zoh(&paper(), &x, 0.0, &hover_inputs()),
        Err(DynamicsError::InvalidTimeStep { .. })
    ));
    assert!(matches!(
        stepper.integrate(&paper(), &x, 1.0, 0.5, 0.1, |_, _| Ok::<_, Infallible>(
            hover_inputs()
        )),
        Err(StepError::Dynamics(DynamicsError::InvalidTimeStep { .. }))
    ));
}
