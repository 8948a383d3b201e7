//! The issue-14 test flight at library level: the 0.5 kg preset on a 2 m circle
//! (1 rad/s, nose along the velocity), drag-free and with linear rotor drag on the airspeed
//! plus a 2.5 m/s wind, with and without the saturated integral action and the drag feed-forward (the model's
//! drag along the reference, with exact rates). Prints the RMS and
//! max position error over the second half of a 40 s run (RK4, 2 ms).
//!
//! `cargo run --release -p vtol-control --example circle_errors`

use nalgebra::{Rotation3, Vector3};
use vtol_control::disturbance::{IntegralAction, drag_feedforward, with_external_force};
use vtol_control::presets::Preset;
use vtol_control::trajectory::{Circle, YawMode};
use vtol_control::{ControlError, TrackingReference, Trajectory};
use vtol_dynamics::{Inputs, LinearDrag, Method, MultiStepper, VehicleState};

fn main() {
    let preset = Preset::<f64>::small_quadrotor();
    let p = preset.params;
    let c = preset
        .controller(p.mass() * p.gravity())
        .expect("valid preset");
    let circle = Circle::new(
        Vector3::new(0.0, 0.0, -2.0),
        2.0,
        1.0,
        0.0,
        YawMode::AlongVelocity,
    )
    .expect("valid circle");
    let reference = |t: f64| TrackingReference::from_flat(&p, &circle.sample(t)).expect("flyable");
    let ia = IntegralAction::new(&c, 4.0, 1.5).expect("valid integral action");
    let drag = LinearDrag::new(Vector3::new(0.15, 0.15, 0.05)).expect("valid drag");
    let wind = Vector3::new(2.5, 0.0, 0.0);
    println!("| model | compensation | RMS 2nd half (m) | max 2nd half (m) |");
    println!("|---|---|---|---|");
    for (model, disturbed) in [("drag-free", false), ("drag + 2.5 m/s wind", true)] {
        for (name, integral, feedforward) in [
            ("none", false, false),
            ("integral", true, false),
            ("drag feed-forward", false, true),
            ("drag feed-forward + integral", true, true),
        ] {
            let dt = 2e-3;
            let steps = 20_000;
            let mut s = [VehicleState::at_rest(
                reference(0.0).position,
                Rotation3::identity(),
            )];
            let mut z = Vector3::zeros();
            let mut stepper = MultiStepper::new(1);
            let (mut sum, mut max, mut n) = (0.0, 0.0_f64, 0);
            for k in 0..steps {
                let t = k as f64 * dt;
                let zk = z;
                stepper
                    .with_force(|_, _, st| {
                        if disturbed {
                            let mut air = *st;
                            air.velocity -= wind;
                            drag.force(&air)
                        } else {
                            Vector3::zeros()
                        }
                    })
                    .step(
                        Method::Rk4,
                        &[p],
                        &mut s,
                        t,
                        dt,
                        |t, st, u: &mut [Inputs<f64>]| {
                            let mut r = reference(t);
                            if feedforward && disturbed {
                                let f =
                                    drag_feedforward(&r, p.gravity(), drag.coefficients(), &wind)
                                        .expect("thrust never vanishes");
                                r = with_external_force(&r, p.mass(), &f);
                            }
                            let r = if integral {
                                ia.compensate(&zk, &st[0], &r)
                            } else {
                                r
                            };
                            u[0] = c.evaluate_law(&st[0], &r)?.inputs;
                            Ok::<_, ControlError>(())
                        },
                    )
                    .expect("the run stays flyable");
                let r = reference(t + dt);
                if integral {
                    z += ia.rate(&s[0], &r) * dt;
                }
                if k >= steps / 2 {
                    let e = (s[0].position - r.position).norm();
                    sum += e * e;
                    max = max.max(e);
                    n += 1;
                }
            }
            println!(
                "| {model} | {name} | {:.2e} | {:.2e} |",
                (sum / n as f64).sqrt(),
                max
            );
        }
    }
}
