//! f32 smoke test: the law runs in single precision and agrees with f64.
use nalgebra::Vector3;
use vtol_control::{Controller, Gains, TrackingReference};
use vtol_dynamics::{LeaderInputs, Method, VehicleParams, VehicleState};

fn setup<T: nalgebra::RealField + Copy>() -> (Controller<T>, VehicleState<T>, TrackingReference<T>)
{
    let c = |x: f64| nalgebra::convert::<f64, T>(x);
    let p = VehicleParams::<T>::paper();
    let ctl = Controller::new(p, Gains::paper(), c(43.3)).unwrap();
    let leader = VehicleState {
        position: Vector3::new(c(1.0), c(2.0), c(-3.0)),
        velocity: Vector3::new(c(0.45), c(0.55), c(0.5)),
        attitude: vtol_so3::from_euler(c(0.0), c(0.0), c(1.047)),
        angular_velocity: Vector3::new(c(0.01), c(0.0), c(0.02)),
    };
    let inputs = LeaderInputs {
        thrust: c(43.3),
        thrust_dot: c(0.0),
        thrust_ddot: c(0.0),
        torque: Vector3::new(c(0.0), c(0.0), c(1e-4)),
    };
    let follower = VehicleState {
        position: Vector3::new(c(6.0), c(-2.0), c(1.0)),
        velocity: Vector3::new(c(1.0), c(0.0), c(-0.5)),
        attitude: vtol_so3::from_euler(c(0.2), c(-0.1), c(0.4)),
        angular_velocity: Vector3::new(c(0.1), c(-0.2), c(0.3)),
    };
    (
        ctl,
        follower,
        TrackingReference::from_leader(&p, &leader, &inputs),
    )
}

#[test]
fn f32_agrees_with_f64_and_runs_closed_loop() {
    let (c32, s32, r32) = setup::<f32>();
    let (c64, s64, r64) = setup::<f64>();
    let o32 = c32.evaluate(&s32, &r32).unwrap();
    let o64 = c64.evaluate(&s64, &r64).unwrap();
    // f32 carries ~7 digits; the law has a few dozen flops per output: 1e-4 relative.
    let rel = |a: f32, b: f64| ((a as f64) - b).abs() <= 1e-4 * (1.0 + b.abs());
    assert!(rel(o32.inputs.thrust, o64.inputs.thrust));
    for i in 0..3 {
        assert!(rel(o32.inputs.torque[i], o64.inputs.torque[i]));
        assert!(rel(o32.diagnostics.omega_c[i], o64.diagnostics.omega_c[i]));
        assert!(
            rel(
                o32.diagnostics.omega_c_dot[i],
                o64.diagnostics.omega_c_dot[i]
            ),
            "{i}"
        );
    }
    // A short f32 closed loop against the (frozen) reference stays finite and reduces V_R.
    let p = VehicleParams::<f32>::paper();
    let mut s = s32;
    for k in 0..400 {
        s = vtol_dynamics::step(Method::Rk4, &p, &s, k as f32 * 0.005, 0.005, |_, s| {
            c32.evaluate(s, &r32).map(|o| o.inputs)
        })
        .unwrap();
    }
    let end = c32.evaluate(&s, &r32).unwrap();
    assert!(end.diagnostics.v_r < o32.diagnostics.v_r);
}
