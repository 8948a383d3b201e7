//! Accuracy and structure of the Lie-group integrators.

mod common;

use core::convert::Infallible;

use common::{asymmetric, distance, orthogonality_defect, paper, thrusting_law, tumbling};
use nalgebra::{Matrix3, Rotation3, Vector3};
use vtol_dynamics::{
    AdaptiveStepper, Inputs, Method, MultiStepper, VehicleParams, VehicleState, step, step_zoh,
};

fn zero_inputs() -> Inputs<f64> {
    Inputs {
        thrust: 0.0,
        torque: Vector3::zeros(),
    }
}

/// Integrates `n` fixed steps of the continuous-time `thrusting_law`.
fn run(
    method: Method,
    params: &VehicleParams<f64>,
    x0: &VehicleState<f64>,
    dt: f64,
    n: usize,
) -> VehicleState<f64> {
    let mut x = *x0;
    for i in 0..n {
        x = step(method, params, &x, i as f64 * dt, dt, thrusting_law).unwrap();
    }
    x
}

#[test]
fn torque_free_body_conserves_energy_and_momentum() {
    // 10⁵ RK4 steps of 1 ms (100 s, about 15 tumbling periods). RK4's local error is
    // O((|ω| dt)⁵) ≈ 1e-15 per step relative; accumulated over 10⁵ steps (plus round-off,
    // ~1e-16 per step) the drift is ≲ 1e-10 relative: assert 1e-9.
    let params = asymmetric();
    let j = *params.inertia();
    let mut x = tumbling();
    x.angular_velocity = Vector3::new(1.2, -0.7, 0.9);
    let energy = |x: &VehicleState<f64>| 0.5 * x.angular_velocity.dot(&(j * x.angular_velocity));
    let body_momentum = |x: &VehicleState<f64>| (j * x.angular_velocity).norm();
    let inertial_momentum = |x: &VehicleState<f64>| x.attitude * (j * x.angular_velocity);
    let (e0, m0, h0) = (energy(&x), body_momentum(&x), inertial_momentum(&x));
    let u = zero_inputs();
    for _ in 0..100_000 {
        x = step_zoh(Method::Rk4, &params, &x, 1e-3, &u).unwrap();
    }
    let rel = |a: f64, b: f64| ((a - b) / b).abs();
    assert!(
        rel(energy(&x), e0) < 1e-9,
        "energy drift {}",
        rel(energy(&x), e0)
    );
    assert!(
        rel(body_momentum(&x), m0) < 1e-9,
        "‖Jω‖ drift {}",
        rel(body_momentum(&x), m0)
    );
    let dh = (inertial_momentum(&x) - h0).norm() / h0.norm();
    assert!(dh < 1e-9, "inertial momentum drift {dh}");
    // The body really tumbled: ω changed direction substantially.
    assert!((x.angular_velocity - Vector3::new(1.2, -0.7, 0.9)).norm() > 0.1);
}

#[test]
fn rk4_keeps_rotation_orthogonal_over_a_million_steps() {
    // No re-projection anywhere: each step multiplies by exp(Θ), orthogonal to round-off,
    // so the defect random-walks at ~1e-16 √n ≈ 1e-13 after 10⁶ steps.
    let params = asymmetric();
    let mut x = tumbling();
    x.angular_velocity = Vector3::new(2.0, -1.5, 3.0);
    let u = zero_inputs();
    for _ in 0..1_000_000 {
        x = step_zoh(Method::Rk4, &params, &x, 1e-3, &u).unwrap();
    }
    let defect = orthogonality_defect(&x.attitude);
    assert!(defect < 1e-12, "‖RᵀR − I‖ = {defect}");
    assert!((x.attitude.matrix().determinant() - 1.0).abs() < 1e-12);
}

#[test]
fn constant_body_rate_matches_the_exponential() {
    // Zero torque and ω̇ = 0 (isotropic J, or ω along a principal axis): R(t) = R0 exp(t ω).
    // Every step's Θ is dt ω up to round-off, so after 1000 steps the error is ~1000 ε.
    let iso = VehicleParams::new(2.0, Matrix3::identity() * 0.2, 9.81).unwrap();
    let cases = [
        (iso, Vector3::new(0.3, -0.4, 1.2)),
        (paper(), Vector3::new(0.0, 1.7, 0.0)),
    ];
    for (params, omega) in cases {
        for method in [Method::Rk4, Method::LieEuler] {
            let r0 = vtol_so3::from_euler(0.4, 0.1, -0.7);
            let mut x = VehicleState {
                position: Vector3::zeros(),
                velocity: Vector3::zeros(),
                attitude: r0,
                angular_velocity: omega,
            };
            let dt = 0.01;
            let u = zero_inputs();
            for _ in 0..1000 {
                x = step_zoh(method, &params, &x, dt, &u).unwrap();
            }
            let exact = r0 * vtol_so3::exp(&(omega * 10.0));
            let err = (x.attitude.matrix() - exact.matrix()).norm();
            assert!(err < 1e-12, "{method:?}: ‖R − R0 exp(tω)‖ = {err}");
            assert!((x.angular_velocity - omega).norm() < 1e-14);
        }
    }
}

/// Errors at dt, dt/2, dt/4 against a reference with a 100× finer step.
fn errors(method: Method, dts: [f64; 3], horizon: f64) -> [f64; 3] {
    let params = asymmetric();
    let x0 = tumbling();
    let fine = dts[2] / 100.0;
    let reference = run(
        Method::Rk4,
        &params,
        &x0,
        fine,
        (horizon / fine).round() as usize,
    );
    dts.map(|dt| {
        distance(
            &run(method, &params, &x0, dt, (horizon / dt).round() as usize),
            &reference,
        )
    })
}

#[test]
fn rk4_converges_with_order_four() {
    // Halving dt divides a 4th-order global error by 2⁴ = 16 asymptotically; the
    // reference (dt/400) is ~10⁻¹⁰ times as inaccurate as the coarsest run.
    let e = errors(Method::Rk4, [0.04, 0.02, 0.01], 2.0);
    for w in e.windows(2) {
        let ratio = w[0] / w[1];
        assert!(ratio >= 12.0, "RK4 ratio {ratio} (errors {e:?})");
        assert!(
            ratio <= 20.0,
            "RK4 ratio {ratio} suspiciously high (errors {e:?})"
        );
    }
}

#[test]
fn lie_euler_converges_with_order_one() {
    // First order: halving dt halves the error (ratio 2 ± 15 % at these step sizes).
    let e = errors(Method::LieEuler, [0.004, 0.002, 0.001], 2.0);
    for w in e.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (1.7..2.3).contains(&ratio),
            "Lie–Euler ratio {ratio} (errors {e:?})"
        );
    }
}

#[test]
fn adaptive_local_error_meets_the_tolerance() {
    // Each accepted step's true local error (against 200 RK4 sub-steps over the same
    // interval, error ~1e-16) measured in the stepper's own scaled norm must be ≤ 1: the
    // estimate bounds the 4th-order solution's error and the carried solution is 5th order.
    let params = asymmetric();
    let tol = 1e-8;
    let stepper = AdaptiveStepper::new(tol, tol, 1e-9, 0.5).unwrap();
    let (mut x, mut t, mut dt) = (tumbling(), 0.0, 0.1);
    let mut accepted_sizes = Vec::new();
    while t < 3.0 {
        let s = stepper.step(&params, &x, t, dt, thrusting_law).unwrap();
        assert!(s.error <= 1.0);
        let sub = s.dt / 200.0;
        let mut r = x;
        for i in 0..200 {
            r = step(
                Method::Rk4,
                &params,
                &r,
                t + i as f64 * sub,
                sub,
                thrusting_law,
            )
            .unwrap();
        }
        // Scaled RMS norm as documented on AdaptiveStepper.
        let theta = vtol_so3::log(&(r.attitude.transpose() * s.state.attitude));
        let mut sum = (theta / (tol + tol)).norm_squared();
        for (a, b, a0) in [
            (s.state.position, r.position, x.position),
            (s.state.velocity, r.velocity, x.velocity),
            (
                s.state.angular_velocity,
                r.angular_velocity,
                x.angular_velocity,
            ),
        ] {
            for i in 0..3 {
                let scale = tol + tol * a0[i].abs().max(b[i].abs());
                sum += ((a[i] - b[i]) / scale).powi(2);
            }
        }
        let true_err = (sum / 12.0).sqrt();
        assert!(
            true_err <= 1.0,
            "t = {t}: true scaled local error {true_err} > 1"
        );
        accepted_sizes.push(s.dt);
        t += s.dt;
        dt = s.next_dt;
        x = s.state;
    }
    // The controller adapted: steps are neither all at the bounds nor all equal.
    let (min, max) = accepted_sizes
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), &h| (a.min(h), b.max(h)));
    assert!(
        min > 1e-9 && max < 0.5 && max > 1.2 * min,
        "sizes {min}..{max}"
    );
}

#[test]
fn adaptive_global_error_tracks_the_tolerance() {
    // Over 3 s the global error is a modest multiple of the local tolerance (≤ 100 tol
    // here), and tightening the tolerance 1000× reduces it by at least 100×.
    let params = asymmetric();
    let x0 = tumbling();
    let reference = run(Method::Rk4, &params, &x0, 1e-4, 30_000);
    let mut errs = Vec::new();
    for tol in [1e-6, 1e-9] {
        let stepper = AdaptiveStepper::new(tol, tol, 1e-10, 0.5).unwrap();
        let sol = stepper
            .integrate(&params, &x0, 0.0, 3.0, 0.01, thrusting_law)
            .unwrap();
        let err = distance(&sol.state, &reference);
        assert!(err < 100.0 * tol, "tol {tol}: global error {err}");
        assert!(sol.steps > 1);
        errs.push(err);
    }
    assert!(errs[0] / errs[1] > 100.0, "errors {errs:?}");
}

#[test]
fn hover_stays_put_exactly() {
    // f = m g with R = I: v̇ = g e3 − (mg/m) e3 = 0 exactly in floating point for the
    // paper's values (43.4 / 4.34 = 10 exactly), ω̇ = 0, Θ = 0: nothing moves, bitwise.
    let params = paper();
    let x0 = VehicleState::at_rest(Vector3::new(1.0, 2.0, -10.0), Rotation3::identity());
    let u = Inputs {
        thrust: params.mass() * params.gravity(),
        torque: Vector3::zeros(),
    };
    for method in [Method::Rk4, Method::LieEuler] {
        let mut x = x0;
        for _ in 0..1000 {
            x = step_zoh(method, &params, &x, 0.01, &u).unwrap();
        }
        assert_eq!(x, x0, "{method:?}");
    }
}

#[test]
fn free_fall_is_exact_for_rk4() {
    // Zero thrust: p(t) = p0 + v0 t + ½ g t² e3, a quadratic RK4 integrates exactly
    // (up to round-off over 100 steps).
    let params = paper();
    let mut x = VehicleState::at_rest(Vector3::zeros(), Rotation3::identity());
    x.velocity = Vector3::new(1.0, -2.0, 0.5);
    let x0 = x;
    let u = zero_inputs();
    for _ in 0..100 {
        x = step_zoh(Method::Rk4, &params, &x, 0.01, &u).unwrap();
    }
    let expected = x0.velocity * 1.0 + Vector3::z() * (0.5 * 10.0);
    assert!(
        (x.position - expected).norm() < 1e-12,
        "{}",
        (x.position - expected).norm()
    );
}

#[test]
fn step_and_step_zoh_agree_for_constant_inputs() {
    let params = asymmetric();
    let u = Inputs {
        thrust: 17.0,
        torque: Vector3::new(0.01, -0.02, 0.005),
    };
    for method in [Method::Rk4, Method::LieEuler] {
        let x = tumbling();
        let a = step(method, &params, &x, 3.0, 0.01, |_, _| {
            Ok::<_, Infallible>(u)
        })
        .unwrap();
        let b = step_zoh(method, &params, &x, 0.01, &u).unwrap();
        assert_eq!(a, b, "{method:?}");
        assert_ne!(a, x);
    }
}

#[test]
fn control_is_evaluated_at_every_stage_time() {
    let params = paper();
    let x = tumbling();
    let mut times = Vec::new();
    step(Method::Rk4, &params, &x, 1.0, 0.2, |t, _| {
        times.push(t);
        Ok::<_, Infallible>(zero_inputs())
    })
    .unwrap();
    assert_eq!(times, vec![1.0, 1.1, 1.1, 1.2]);
}

#[test]
fn multistepper_equals_independent_single_steps() {
    // Uncoupled vehicles: the multi stepper does the same arithmetic as single steps.
    let params = [paper(), asymmetric(), paper()];
    let initial = [
        tumbling(),
        VehicleState::at_rest(Vector3::x(), Rotation3::identity()),
        {
            let mut s = tumbling();
            s.angular_velocity = Vector3::new(-1.0, 2.0, 0.1);
            s
        },
    ];
    let mut stepper = MultiStepper::new(3);
    for method in [Method::Rk4, Method::LieEuler] {
        let mut multi = initial;
        let mut single = initial;
        for i in 0..50 {
            let t = i as f64 * 0.01;
            stepper
                .step(
                    method,
                    &params,
                    &mut multi,
                    t,
                    0.01,
                    |t, xs, us: &mut [Inputs<f64>]| {
                        for (x, u) in xs.iter().zip(us.iter_mut()) {
                            *u = thrusting_law(t, x)?;
                        }
                        Ok::<_, Infallible>(())
                    },
                )
                .unwrap();
            for (x, p) in single.iter_mut().zip(&params) {
                *x = step(method, p, x, t, 0.01, thrusting_law).unwrap();
            }
        }
        assert_eq!(multi, single, "{method:?}");
        // ZOH variant.
        let mut states = initial;
        let held: Vec<_> = states
            .iter()
            .map(|x| thrusting_law(0.0, x).unwrap())
            .collect();
        let expected: Vec<_> = states
            .iter()
            .zip(&params)
            .zip(&held)
            .map(|((x, p), u)| step_zoh(method, p, x, 0.01, u).unwrap())
            .collect();
        stepper
            .step_zoh(method, &params, &mut states, 0.01, &held)
            .unwrap();
        assert_eq!(states.to_vec(), expected);
    }
}

#[test]
fn coupled_vehicles_keep_fourth_order() {
    // Vehicle 1's thrust and torque depend on vehicle 0's *stage* state. If the stepper fed
    // stale (start-of-step) states to the coupling, the error would be first order; with
    // per-stage coupling the pair is one ODE on (SO(3) × ℝ⁹)² and RK4 keeps ratio ≈ 16.
    let params = [asymmetric(), paper()];
    let x0 = [
        tumbling(),
        VehicleState::at_rest(Vector3::zeros(), Rotation3::identity()),
    ];
    let law = |t: f64, xs: &[VehicleState<f64>], us: &mut [Inputs<f64>]| {
        us[0] = thrusting_law(t, &xs[0])?;
        let lead = xs[0].angular_velocity;
        us[1] = Inputs {
            thrust: 40.0 + 10.0 * xs[0].velocity.z,
            torque: (lead - xs[1].angular_velocity) * 0.2,
        };
        Ok::<_, Infallible>(())
    };
    let run = |dt: f64| {
        let mut xs = x0;
        let mut stepper = MultiStepper::new(2);
        let n = (2.0 / dt).round() as usize;
        for i in 0..n {
            stepper
                .step(Method::Rk4, &params, &mut xs, i as f64 * dt, dt, law)
                .unwrap();
        }
        xs
    };
    let reference = run(1e-4);
    let e: Vec<f64> = [0.04, 0.02, 0.01]
        .iter()
        .map(|&dt| {
            let xs = run(dt);
            distance(&xs[0], &reference[0]) + distance(&xs[1], &reference[1])
        })
        .collect();
    for w in e.windows(2) {
        assert!(
            w[0] / w[1] >= 12.0,
            "coupled ratio {} (errors {e:?})",
            w[0] / w[1]
        );
    }
}

#[test]
fn f32_steps_work() {
    // Genericity: the f32 path runs and stays a rotation to f32 round-off.
    let params = VehicleParams::<f32>::paper();
    let mut x = VehicleState::<f32>::at_rest(Vector3::zeros(), Rotation3::identity());
    x.angular_velocity = Vector3::new(0.5, -0.2, 0.3);
    let u = Inputs {
        thrust: 43.4f32,
        torque: Vector3::zeros(),
    };
    for _ in 0..1000 {
        x = step_zoh(Method::Rk4, &params, &x, 0.01, &u).unwrap();
    }
    let m = x.attitude.matrix();
    let defect = (m.transpose() * m - Matrix3::identity()).norm();
    // Bound: one f32 ε (1.2e-7) of orthogonality lost per step, 1.2e-4 after 1000 steps.
    assert!(defect < 1.2e-4, "f32 defect {defect}");
}

mod random_states {
    use super::*;
    use proptest::prelude::*;

    fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
        prop::array::uniform3(-r..r).prop_map(Vector3::from)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        /// One step from any state keeps R a rotation to round-off (a few ε; 1e-14 is
        /// ~50 ε) and matches Lie–Euler to first order in dt (both are consistent).
        #[test]
        fn one_step_stays_on_the_group(
            euler in vec3(3.0), w in vec3(5.0), v in vec3(10.0), tau in vec3(1.0),
            thrust in 0.0..80.0f64, dt in 1e-4..0.05f64,
        ) {
            let params = asymmetric();
            let x = VehicleState {
                position: Vector3::zeros(),
                velocity: v,
                attitude: vtol_so3::from_euler(euler.x, euler.y, euler.z),
                angular_velocity: w,
            };
            let u = Inputs { thrust, torque: tau };
            let a = step_zoh(Method::Rk4, &params, &x, dt, &u).unwrap();
            let b = step_zoh(Method::LieEuler, &params, &x, dt, &u).unwrap();
            prop_assert!(orthogonality_defect(&a.attitude) < 1e-14);
            prop_assert!(orthogonality_defect(&b.attitude) < 1e-14);
            // Local error of Lie–Euler is O(dt²) with constants set by |ω̇|, |ω|², |v̇|
            // (≤ ~300 for these ranges): the two agree to within 1e3 dt².
            prop_assert!(distance(&a, &b) < 1e3 * dt * dt, "{}", distance(&a, &b));
        }
    }
}

/// `with_force`: a hovering vehicle (`f = m g`, level, `τ = 0`) under a force
/// `F(t) = F₀ + F₁ t` has `v(t) = (F₀ t + F₁ t²/2)/m`, `p(t) = (F₀ t²/2 + F₁ t³/6)/m`,
/// polynomials of degree ≤ 3 that RK4 integrates exactly (round-off only: 1e-12). A zero
/// force reproduces `step`; a non-finite force is an error naming the vehicle.
#[test]
fn multi_step_with_force() {
    let params = VehicleParams::paper();
    let m = params.mass();
    let hover = Inputs {
        thrust: m * params.gravity(),
        torque: Vector3::zeros(),
    };
    let f0 = Vector3::new(1.5, -2.0, 0.5);
    let f1 = Vector3::new(-0.3, 0.2, 0.1);
    let mut states = [VehicleState::at_rest(Vector3::zeros(), Rotation3::identity()); 2];
    let mut stepper = MultiStepper::new(2);
    let dt = 0.01;
    for k in 0..200 {
        stepper
            .with_force(
                // Vehicle 1 feels no force.
                |t, i, _| {
                    if i == 0 {
                        f0 + f1 * t
                    } else {
                        Vector3::zeros()
                    }
                },
            )
            .step(
                Method::Rk4,
                &[params; 2],
                &mut states,
                k as f64 * dt,
                dt,
                |_, _, out: &mut [Inputs<f64>]| {
                    out.fill(hover);
                    Ok::<_, Infallible>(())
                },
            )
            .unwrap();
    }
    let t: f64 = 2.0;
    let v = (f0 * t + f1 * (t * t / 2.0)) / m;
    let p = (f0 * (t * t / 2.0) + f1 * (t * t * t / 6.0)) / m;
    assert!((states[0].velocity - v).norm() < 1e-12);
    assert!((states[0].position - p).norm() < 1e-12);
    assert!(states[1].velocity.norm() < 1e-12 && states[1].position.norm() < 1e-12);

    // Zero force is bit-identical to `step` for a tumbling vehicle.
    let x0 = tumbling();
    let (mut a, mut b) = ([x0], [x0]);
    let law = |t: f64, s: &[VehicleState<f64>], out: &mut [Inputs<f64>]| {
        out[0] = thrusting_law(t, &s[0])?;
        Ok::<_, Infallible>(())
    };
    let mut sa = MultiStepper::new(1);
    let mut sb = MultiStepper::new(1);
    for k in 0..50 {
        let t = k as f64 * 0.01;
        sa.step(Method::Rk4, &[params], &mut a, t, 0.01, law)
            .unwrap();
        sb.with_force(|_, _, _| Vector3::zeros())
            .step(Method::Rk4, &[params], &mut b, t, 0.01, law)
            .unwrap();
    }
    assert_eq!(a[0].position, b[0].position);
    assert_eq!(a[0].velocity, b[0].velocity);
    assert_eq!(a[0].attitude, b[0].attitude);
    assert_eq!(a[0].angular_velocity, b[0].angular_velocity);

    let err = sa
        .with_force(|_, _, _| Vector3::new(f64::NAN, 0.0, 0.0))
        .step(Method::Rk4, &[params], &mut a, 0.0, 0.01, law)
        .unwrap_err();
    assert!(format!("{err}").contains("vehicle 0"), "{err}");
}

/// The rayon path of `MultiStepper::step` (n ≥ 128 vehicles) does each vehicle's
/// arithmetic exactly as the sequential path: bit-identical states after 20 coupled RK4
/// steps (each vehicle's law also reads vehicle 0's stage state), and a non-finite input
/// is reported for the same vehicle with the states left unchanged.
#[cfg(feature = "parallel")]
#[test]
fn parallel_multistepper_is_bit_identical() {
    let n = 300;
    let params: Vec<_> = (0..n)
        .map(|i| if i % 2 == 0 { paper() } else { asymmetric() })
        .collect();
    let initial: Vec<_> = (0..n)
        .map(|i| {
            let mut s = tumbling();
            s.position.x += i as f64;
            s.angular_velocity.z += 0.01 * i as f64;
            s
        })
        .collect();
    let law = |t: f64, xs: &[VehicleState<f64>], us: &mut [Inputs<f64>]| {
        let lead = xs[0].position.z;
        for (x, u) in xs.iter().zip(us.iter_mut()) {
            *u = thrusting_law(t, x)?;
            u.thrust += 0.1 * (lead - x.position.z);
        }
        Ok::<_, Infallible>(())
    };
    let (mut seq, mut par) = (initial.clone(), initial.clone());
    let mut a = MultiStepper::new(n);
    let mut b = MultiStepper::new(n);
    b.set_parallel(true);
    for i in 0..20 {
        let t = i as f64 * 0.01;
        a.step(Method::Rk4, &params, &mut seq, t, 0.01, law)
            .unwrap();
        b.step(Method::Rk4, &params, &mut par, t, 0.01, law)
            .unwrap();
    }
    assert_eq!(seq, par);
    assert_ne!(seq, initial);
    let before = par.clone();
    let err = b
        .step(
            Method::Rk4,
            &params,
            &mut par,
            0.2,
            0.01,
            |t, xs, us: &mut [Inputs<f64>]| {
                law(t, xs, us)?;
                us[201].torque.y = f64::NAN;
                Ok::<_, Infallible>(())
            },
        )
        .unwrap_err();
    assert!(
        matches!(
            err,
            vtol_dynamics::StepError::Dynamics(vtol_dynamics::DynamicsError::VehicleNonFinite {
                vehicle: 201,
                what: "inputs.torque"
            })
        ),
        "{err:?}"
    );
    assert_eq!(par, before);
}
