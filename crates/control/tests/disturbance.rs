//! External forces: a known force fed forward keeps exact tracking and consistent ω_c;
//! the saturated integral action removes the steady error of a constant wind (with and
//! without rotor drag), keeps `‖d̂‖ < D` and the thrust bound (21); bad gains are refused;
//! the linear drag force `−R D Rᵀ v`.

use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use vtol_control::disturbance::{IntegralAction, with_external_force};
use vtol_control::presets::Preset;
use vtol_control::trajectory::{Circle, YawMode};
use vtol_control::{ControlError, Controller, Jet3, TrackingReference, Trajectory};
use vtol_dynamics::{Inputs, LinearDrag, Method, MultiStepper, VehicleState};

/// How a run modifies the reference: `(t, state, reference, z) ↦ reference`.
type Compensate<'a> = &'a dyn Fn(
    f64,
    &VehicleState<f64>,
    &TrackingReference<f64>,
    &Vector3<f64>,
) -> TrackingReference<f64>;

/// The external force of a run: constant wind (N) plus optional rotor drag.
#[derive(Clone, Copy)]
struct Outside {
    wind: Vector3<f64>,
    drag: Option<LinearDrag<f64>>,
}

fn small() -> (Preset<f64>, Controller<f64>) {
    let p = Preset::<f64>::small_quadrotor();
    let c = p.controller(p.params.mass() * p.params.gravity()).unwrap();
    (p, c)
}

/// A smooth known force (N) with its rates.
fn known_force(t: f64) -> Jet3<f64> {
    let (s, c) = (0.8 * t).sin_cos();
    Jet3::new(
        Vector3::new(0.4 * s, 0.3, 0.2 * c),
        Vector3::new(0.32 * c, 0.0, -0.16 * s),
        Vector3::new(-0.256 * s, 0.0, -0.128 * c),
    )
}

/// Runs the small quadrotor from `start` for `steps` of `dt` under the external force
/// `wind + drag`, the reference `reference(t)` modified by `compensate(t, state, z)`; `z`
/// (the integral state, if any) is updated after each step with `ż` at its start (Euler).
/// Returns the position errors at every step.
fn fly(
    c: &Controller<f64>,
    reference: &dyn Fn(f64) -> TrackingReference<f64>,
    compensate: Compensate,
    integral: Option<&IntegralAction<f64>>,
    outside: Outside,
    dt: f64,
    steps: usize,
) -> Vec<f64> {
    let p = *c.params();
    let mut s = [VehicleState::at_rest(
        reference(0.0).position + Vector3::new(0.3, -0.2, 0.1),
        Rotation3::identity(),
    )];
    let mut z = Vector3::zeros();
    let mut stepper = MultiStepper::new(1);
    let mut errors = Vec::with_capacity(steps);
    for k in 0..steps {
        let t = k as f64 * dt;
        let zk = z;
        stepper
            .with_force(|_, _, st| {
                outside.wind + outside.drag.map_or(Vector3::zeros(), |d| d.force(st))
            })
            .step(
                Method::Rk4,
                &[p],
                &mut s,
                t,
                dt,
                |t, st, u: &mut [Inputs<f64>]| {
                    let r = compensate(t, &st[0], &reference(t), &zk);
                    u[0] = c.evaluate_law(&st[0], &r)?.inputs;
                    Ok::<_, ControlError>(())
                },
            )
            .unwrap();
        let r = reference(t + dt);
        if let Some(ia) = integral {
            z += ia.rate(&s[0], &r) * dt;
        }
        errors.push((s[0].position - r.position).norm());
    }
    errors
}

fn hover_ref(p: &Preset<f64>) -> impl Fn(f64) -> TrackingReference<f64> {
    let params = p.params;
    move |_| {
        TrackingReference::from_flat(
            &params,
            &vtol_control::FlatOutputs::hover(Vector3::new(0.0, 0.0, -1.0), 0.3),
        )
        .unwrap()
    }
}

#[test]
fn a_known_force_fed_forward_is_tracked_exactly() {
    let (p, c) = small();
    let m = p.params.mass();
    let dt = 2e-3;
    let steps = 10_000;
    let circle = Circle::new(
        Vector3::new(0.0, 0.0, -1.0),
        1.0,
        1.0,
        0.0,
        YawMode::AlongVelocity,
    )
    .unwrap();
    let params = p.params;
    let reference = move |t: f64| TrackingReference::from_flat(&params, &circle.sample(t)).unwrap();
    let none = |_: f64, _: &VehicleState<f64>, r: &TrackingReference<f64>, _: &Vector3<f64>| *r;
    let known = |t: f64, _: &VehicleState<f64>, r: &TrackingReference<f64>, _: &Vector3<f64>| {
        with_external_force(r, m, &known_force(t))
    };
    // The same time-varying force acts in both runs; only `known` feeds it forward.
    let run = |comp: Compensate| {
        let mut s = [VehicleState::at_rest(
            Vector3::new(1.3, -0.2, -0.9),
            Rotation3::identity(),
        )];
        let mut stepper = MultiStepper::new(1);
        let mut last = 0.0;
        for k in 0..steps {
            let t = k as f64 * dt;
            stepper
                .with_force(|t, _, _| known_force(t).value)
                .step(
                    Method::Rk4,
                    &[params],
                    &mut s,
                    t,
                    dt,
                    |t, st, u: &mut [Inputs<f64>]| {
                        let r = comp(t, &st[0], &reference(t), &Vector3::zeros());
                        u[0] = c.evaluate_law(&st[0], &r)?.inputs;
                        Ok::<_, ControlError>(())
                    },
                )
                .unwrap();
            last = (s[0].position - reference(t + dt).position).norm();
        }
        last
    };
    let compensated = run(&known);
    let uncompensated = run(&none);
    // 20 s at 2 rad/s, ζ = 0.9: the transient is gone (e^-36); what is left is RK4 error
    // (~1e-10 at 2 ms). Uncompensated, the 0.4–0.5 N on 0.5 kg leaves ~d/k1 ~ 0.2 m.
    assert!(compensated < 1e-6, "compensated {compensated:e}");
    assert!(uncompensated > 0.05, "uncompensated {uncompensated:e}");
}

#[test]
fn integral_action_removes_the_steady_error_of_a_constant_wind() {
    let (p, c) = small();
    let ia = IntegralAction::new(&c, 4.0, 1.5).unwrap();
    let reference = hover_ref(&p);
    let wind = Vector3::new(0.4, -0.25, 0.1); // N: 0.95 m/s² on 0.5 kg, below D = 1.5
    let drag = Some(LinearDrag::new(Vector3::new(0.1, 0.1, 0.05)).unwrap());
    let with = |_: f64, s: &VehicleState<f64>, r: &TrackingReference<f64>, z: &Vector3<f64>| {
        ia.compensate(z, s, r)
    };
    let without = |_: f64, _: &VehicleState<f64>, r: &TrackingReference<f64>, _: &Vector3<f64>| *r;
    let dt = 2e-3;
    let outside = Outside { wind, drag };
    let e_with = fly(&c, &reference, &with, Some(&ia), outside, dt, 20_000);
    let e_without = fly(&c, &reference, &without, None, outside, dt, 20_000);
    let last = |e: &[f64]| *e.last().unwrap();
    // Without: e_p ≈ d/k1 = 0.95/4 ≈ 0.24 m (σ makes it a bit larger). With: the slowest
    // poles of s³ + 3.6 s² + 4 s + 4 (stable: γ = 4 < k1 k2 = 14.4) have decayed over 40 s.
    assert!(last(&e_without) > 0.2, "without {}", last(&e_without));
    assert!(last(&e_with) < 1e-6, "with {:e}", last(&e_with));
}

#[test]
fn integral_action_refuses_gains_breaking_theorem_1() {
    let (_, c) = small();
    // m(k1 + k2 + D) = 0.5 (7.6 + 2) = 4.8 < 4.905: fine; D = 2.5 gives 5.05 > 4.905.
    assert!(IntegralAction::new(&c, 4.0, 2.0).is_ok());
    assert!(matches!(
        IntegralAction::new(&c, 4.0, 2.5),
        Err(ControlError::ThrustCondition { .. })
    ));
    assert!(matches!(
        IntegralAction::new(&c, 14.4, 1.0),
        Err(ControlError::IntegralGainTooLarge { .. })
    ));
    assert!(matches!(
        IntegralAction::new(&c, f64::NAN, 1.0),
        Err(ControlError::InvalidGain {
            name: "integral_gain",
            ..
        })
    ));
}

proptest! {
    /// Boundedness: for any integral state, ‖d̂‖ < D, its rates match central differences
    /// of `d̂` along `ż`, and the thrust obeys (21) with D:
    /// `m(‖a_ff‖ − k1 − k2 − D) ≤ f ≤ m(‖a_ff‖ + k1 + k2 + D)`.
    #[test]
    fn estimate_and_thrust_stay_bounded(
        z in prop::array::uniform3(-1e3..1e3f64),
        p0 in prop::array::uniform3(-20.0..20.0f64),
        v0 in prop::array::uniform3(-5.0..5.0f64),
        t in 0.0..10.0f64,
    ) {
        let (p, c) = small();
        let ia = IntegralAction::new(&c, 4.0, 1.5).unwrap();
        let circle = Circle::new(Vector3::zeros(), 1.0, 1.0, 0.0, YawMode::Fixed(0.0)).unwrap();
        let r = TrackingReference::from_flat(&p.params, &circle.sample(t)).unwrap();
        let s = VehicleState { position: Vector3::from(p0), velocity: Vector3::from(v0),
            attitude: Rotation3::identity(), angular_velocity: Vector3::zeros() };
        let z = Vector3::from(z);
        let d = ia.estimate(&z, &s, &r);
        prop_assert!(d.value.norm() < 1.5);
        let rc = ia.compensate(&z, &s, &r);
        if let Ok(out) = c.evaluate_law(&s, &rc) {
            let g = c.gains();
            let m = p.params.mass();
            let a = r.feedforward.norm();
            // 1e-12 relative: the bound is met with round-off only.
            prop_assert!(out.inputs.thrust <= m * (a + g.k1 + g.k2 + 1.5) * (1.0 + 1e-12));
            prop_assert!(out.inputs.thrust >= m * (a - g.k1 - g.k2 - 1.5) * (1.0 - 1e-12));
            prop_assert!(out.inputs.thrust > 0.0);
        } else {
            prop_assert!(false, "the compensated reference must be flyable");
        }
        // Rates along ż = γσ(e_p) with the state moving at e_v (reference frozen: the
        // reference's own motion is not part of d̂'s rates' definition — use one at rest).
        let hover = TrackingReference::from_flat(&p.params, &vtol_control::FlatOutputs::hover(Vector3::zeros(), 0.0)).unwrap();
        let h = 1e-5;
        let at = |dt: f64| {
            let mut sd = s;
            sd.position += s.velocity * dt;
            // z along its rate (d̂ depends on the state only through z, so a first-order
            // path of z gives the first derivative to O(h²)).
            let zd = z + ia.rate(&s, &hover) * dt;
            (ia.estimate(&zd, &sd, &hover), sd, zd)
        };
        let (dm, _, _) = at(-h);
        let (dp, _, _) = at(h);
        let d0 = ia.estimate(&z, &s, &hover);
        let fd = (dp.value - dm.value) / (2.0 * h);
        // Central differences at h = 1e-5 of a smooth O(1) function: ~1e-10; 1e-4 leaves
        // room for the large-z draws where σ(z/D) is flat.
        prop_assert!((fd - d0.dot).amax() < 1e-4 * (1.0 + d0.dot.amax()), "{fd:?} vs {:?}", d0.dot);
    }
}

#[test]
fn linear_drag_force() {
    let d = LinearDrag::new(Vector3::new(0.1, 0.2, 0.3)).unwrap();
    let v = Vector3::new(1.0, 2.0, 3.0);
    let mut s = VehicleState::at_rest(Vector3::zeros(), Rotation3::identity());
    s.velocity = v;
    assert!((d.force(&s) - Vector3::new(-0.1, -0.4, -0.9)).amax() < 1e-15);
    // Yawed by 90°: inertial x is body −y (d_y = 0.2), inertial y is body x (d_x = 0.1).
    s.attitude = vtol_so3::from_euler(0.0, 0.0, core::f64::consts::FRAC_PI_2);
    let f = d.force(&s);
    assert!((f - Vector3::new(-0.2, -0.2, -0.9)).amax() < 1e-12, "{f:?}");
    assert!(LinearDrag::new(Vector3::new(0.1, -0.1, 0.0)).is_err());
    assert_eq!(
        LinearDrag::new(Vector3::zeros()).unwrap().force(&s),
        Vector3::zeros()
    );
}

/// `drag_feedforward`'s rates against central differences along a circle reference, and
/// its value against `LinearDrag::force` at a vehicle exactly on the reference attitude.
#[test]
fn drag_feedforward_rates_and_value() {
    use vtol_control::disturbance::drag_feedforward;
    let (p, _) = small();
    let circle = Circle::new(Vector3::zeros(), 2.0, 1.0, 0.3, YawMode::AlongVelocity).unwrap();
    let drag = Vector3::new(0.15, 0.12, 0.05);
    let wind = Vector3::new(2.5, -1.0, 0.0);
    let f = |t: f64| {
        let r = TrackingReference::from_flat(&p.params, &circle.sample(t)).unwrap();
        drag_feedforward(&r, p.params.gravity(), &drag, &wind).unwrap()
    };
    let h = 1e-5;
    let mut worst = 0.0_f64;
    for k in 0..20 {
        let t = 0.37 * k as f64;
        let (a, b, c) = (f(t - h), f(t), f(t + h));
        worst = worst
            .max(((c.value - a.value) / (2.0 * h) - b.dot).amax())
            .max(((c.dot - a.dot) / (2.0 * h) - b.ddot).amax());
        // R_d rebuilt from the reference's columns; LinearDrag on the airspeed.
        let r = TrackingReference::from_flat(&p.params, &circle.sample(t)).unwrap();
        let b3 = r.feedforward.normalize();
        let rd = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[
            r.heading,
            b3.cross(&r.heading),
            b3,
        ]));
        let mut s = VehicleState::at_rest(Vector3::zeros(), rd);
        s.velocity = r.velocity - wind;
        let direct = LinearDrag::new(drag).unwrap().force(&s);
        worst = worst.max((direct - b.value).amax());
    }
    // Central differences at h = 1e-5 of O(1) smooth signals: ~1e-9; a missing term is O(0.1).
    assert!(worst < 1e-6, "{worst:e}");
}
