//! A step whose attitude increment reaches `‖Θ‖ = π` is refused with
//! `DynamicsError::StepTooLarge` naming the vehicle and `‖Θ‖`, in every integrator; the
//! states are left unchanged.
//!
//! Set-up: an isotropic body without torque keeps `ω` constant (`(Jω) × ω = 0`), and every
//! stage increment of RK4 is `Θ = c dt ω` (`J_r⁻¹(Θ) ω = ω` for `Θ ∥ ω`), so the largest
//! one (stage 3, `c = 1`, and the step's own) is `dt ‖ω‖` up to round-off.

mod common;

use core::convert::Infallible;
use core::f64::consts::PI;

use common::{paper, tumbling};
use nalgebra::{Matrix3, Vector3};
use vtol_dynamics::{
    AdaptiveStepper, DynamicsError, Inputs, Method, MultiStepper, StepError, VehicleParams,
    VehicleState, step, step_zoh,
};

fn iso() -> VehicleParams<f64> {
    VehicleParams::new(2.0, Matrix3::identity() * 0.2, 9.81).unwrap()
}

/// No thrust, no torque: ω stays constant and v̇ = g e₃ (exact for any Runge–Kutta step).
fn no_torque() -> Inputs<f64> {
    Inputs {
        thrust: 0.0,
        torque: Vector3::zeros(),
    }
}

/// A state spinning at `rate` rad/s about a fixed, non-principal-looking axis.
fn spinning(rate: f64) -> VehicleState<f64> {
    let mut x = tumbling();
    x.angular_velocity = Vector3::new(2.0, -1.0, 2.0) / 3.0 * rate;
    x
}

/// `(vehicle, angle_rad, dt)` of a `StepTooLarge`, panicking on anything else.
fn too_large(e: DynamicsError) -> (usize, f64, f64) {
    match e {
        DynamicsError::StepTooLarge {
            vehicle,
            angle_rad,
            dt,
        } => (vehicle, angle_rad, dt),
        other => panic!("expected StepTooLarge, got {other:?}"),
    }
}

#[test]
fn fast_spin_is_refused_by_step_and_step_zoh() {
    // 400 rad/s · 10 ms = 4 rad > π. RK4 stops at stage 3 (Θ = dt ω, 4 rad); Lie–Euler
    // at its only increment (also dt ω). Tolerance: a few ulps of 4 from the combination.
    let (p, x, dt) = (iso(), spinning(400.0), 0.01);
    for method in [Method::Rk4, Method::LieEuler] {
        let e = step_zoh(method, &p, &x, dt, &no_torque()).unwrap_err();
        let msg = e.to_string();
        let (vehicle, angle, edt) = too_large(e);
        assert_eq!((vehicle, edt), (0, dt), "{method:?}");
        assert!((angle - 4.0).abs() < 1e-12, "{method:?}: |Θ| = {angle}");
        assert!(
            msg.contains("reduce the step") && msg.contains("vehicle 0"),
            "{msg}"
        );
        let e = step(method, &p, &x, 0.0, dt, |_, _| {
            Ok::<_, Infallible>(no_torque())
        });
        assert!(
            matches!(
                e,
                Err(StepError::Dynamics(DynamicsError::StepTooLarge {
                    vehicle: 0,
                    ..
                }))
            ),
            "{e:?}"
        );
    }
    // The same spin is fine at 5 ms (2 rad), and the control law is never asked for the
    // refused stage (RK4 at 10 ms: stages 0–2 only, stage 3's Θ is refused first).
    assert!(step_zoh(Method::Rk4, &p, &x, 0.005, &no_torque()).is_ok());
    let mut calls = 0;
    let _ = step(Method::Rk4, &p, &x, 0.0, dt, |_, _| {
        calls += 1;
        Ok::<_, Infallible>(no_torque())
    });
    assert_eq!(calls, 3);
}

#[test]
fn just_below_pi_steps_and_just_above_is_refused() {
    // dt ‖ω‖ = π (1 ∓ 1e-9): the margin, ~3e-9 rad, is far above the round-off of Θ
    // (~1e-15 rad). Below, the step is the exact rotation R0 exp(dt ω) (ω constant; the
    // stage rates equal ω up to round-off, amplified near π by exp's conditioning:
    // 1e-10 is generous).
    let (p, dt) = (iso(), 0.01);
    for method in [Method::Rk4, Method::LieEuler] {
        let x = spinning(PI * (1.0 - 1e-9) / dt);
        let next = step_zoh(method, &p, &x, dt, &no_torque()).unwrap();
        let exact = x.attitude * vtol_so3::exp(&(x.angular_velocity * dt));
        let err = (next.attitude.matrix() - exact.matrix()).norm();
        assert!(err < 1e-10, "{method:?}: ‖R − R0 exp(dt ω)‖ = {err}");
        let x = spinning(PI * (1.0 + 1e-9) / dt);
        let (_, angle, _) = too_large(step_zoh(method, &p, &x, dt, &no_torque()).unwrap_err());
        assert!(
            (PI..PI * (1.0 + 2e-9)).contains(&angle),
            "{method:?}: {angle}"
        );
    }
}

#[test]
fn multistepper_names_the_fast_vehicle_and_keeps_the_states() {
    let n = 5;
    let params = vec![iso(); n];
    let mut stepper = MultiStepper::new(n);
    for method in [Method::Rk4, Method::LieEuler] {
        for (fast, expected) in [(&[3][..], 3), (&[4, 1][..], 1)] {
            let mut states: Vec<_> = (0..n)
                .map(|i| {
                    if fast.contains(&i) {
                        spinning(400.0)
                    } else {
                        tumbling()
                    }
                })
                .collect();
            let before = states.clone();
            let e = stepper
                .step_zoh(method, &params, &mut states, 0.01, &vec![no_torque(); n])
                .unwrap_err();
            assert!(
                e.to_string().contains(&format!("vehicle {expected}")),
                "{e}"
            );
            assert_eq!(e.vehicle(), Some(expected));
            let (vehicle, angle, _) = too_large(e);
            assert_eq!(vehicle, expected, "{method:?}, fast {fast:?}");
            assert!((angle - 4.0).abs() < 1e-12);
            assert_eq!(states, before, "states must be left unchanged");
            // The coupled (closure) path, whose law reads every stage state.
            let e = stepper
                .step(
                    method,
                    &params,
                    &mut states,
                    0.0,
                    0.01,
                    |_, _, us: &mut [Inputs<f64>]| {
                        us.fill(no_torque());
                        Ok::<_, Infallible>(())
                    },
                )
                .unwrap_err();
            assert!(
                matches!(
                    e,
                    StepError::Dynamics(DynamicsError::StepTooLarge { vehicle, .. })
                        if vehicle == expected
                ),
                "{e:?}"
            );
            assert_eq!(states, before);
        }
    }
    // Without the fast vehicle the same stepper steps on.
    let mut states = vec![tumbling(); n];
    stepper
        .step_zoh(
            Method::Rk4,
            &params,
            &mut states,
            0.01,
            &vec![no_torque(); n],
        )
        .unwrap();
    assert_ne!(states, vec![tumbling(); n]);
}

#[test]
fn adaptive_shrinks_instead_of_failing() {
    // 400 rad/s: a 10 ms trial (Θ = 4 rad) is rejected and retried 5× shorter (2 ms,
    // 0.8 rad), which meets the tolerance (ω is constant, so the error estimate is tiny).
    let (p, x) = (iso(), spinning(400.0));
    let stepper = AdaptiveStepper::new(1e-9, 1e-9, 1e-6, 0.1).unwrap();
    let s = stepper.step_zoh(&p, &x, 0.01, &no_torque()).unwrap();
    assert_eq!(s.rejected, 1);
    assert!((s.dt - 0.002).abs() < 1e-15, "dt = {}", s.dt);
    assert!(s.dt * 400.0 < PI);
    // Integrating over 0.1 s from a 10 ms first step never takes a step ≥ π/400.
    let sol = stepper
        .integrate(&p, &x, 0.0, 0.1, 0.01, |_, _| {
            Ok::<_, Infallible>(no_torque())
        })
        .unwrap();
    let exact = x.attitude * vtol_so3::exp(&(x.angular_velocity * 0.1));
    assert!((sol.state.attitude.matrix() - exact.matrix()).norm() < 1e-7);
    // With a minimum step of 10 ms it cannot shrink: StepTooSmall, as for any failure.
    let stiff = AdaptiveStepper::new(1e-9, 1e-9, 0.01, 0.1).unwrap();
    match stiff.step_zoh(&p, &x, 0.01, &no_torque()) {
        Err(DynamicsError::StepTooSmall { min_step, .. }) => assert_eq!(min_step, 0.01),
        other => panic!("{other:?}"),
    }
}

#[test]
fn vehicle_accessor_names_only_vehicle_errors() {
    let e = DynamicsError::VehicleNonFinite {
        vehicle: 7,
        what: "state.position",
    };
    assert_eq!(e.vehicle(), Some(7));
    assert_eq!(DynamicsError::InvalidTimeStep { dt: 0.0 }.vehicle(), None);
    // A single-vehicle step names vehicle 0.
    let e = step_zoh(Method::Rk4, &paper(), &spinning(1e3), 0.01, &no_torque()).unwrap_err();
    assert_eq!(e.vehicle(), Some(0));
}

/// The rayon path reports the same (lowest) vehicle as the sequential one and leaves the
/// states unchanged.
#[cfg(feature = "parallel")]
#[test]
fn parallel_path_reports_the_same_vehicle() {
    let n = 300;
    let params = vec![iso(); n];
    for method in [Method::Rk4, Method::LieEuler] {
        for (fast, expected) in [(&[201][..], 201), (&[250, 150][..], 150)] {
            let initial: Vec<_> = (0..n)
                .map(|i| {
                    if fast.contains(&i) {
                        spinning(400.0)
                    } else {
                        tumbling()
                    }
                })
                .collect();
            let mut errors = Vec::new();
            for parallel in [false, true] {
                let mut stepper = MultiStepper::new(n);
                stepper.set_parallel(parallel);
                let mut states = initial.clone();
                let e = stepper
                    .step_zoh(method, &params, &mut states, 0.01, &vec![no_torque(); n])
                    .unwrap_err();
                assert_eq!(states, initial);
                errors.push(e);
            }
            assert_eq!(errors[0], errors[1], "{method:?}");
            assert_eq!(too_large(errors[1].clone()).0, expected);
        }
    }
}
