//! Costs of one right-hand-side evaluation and one step of each integrator.

use std::convert::Infallible;
use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Matrix3, Vector3};
use vtol_dynamics::{
    AdaptiveStepper, Inputs, Method, MultiStepper, VehicleParams, VehicleState, rhs, step, step_zoh,
};

fn setup() -> (VehicleParams<f64>, VehicleState<f64>, Inputs<f64>) {
    let j = Matrix3::new(0.12, 0.01, -0.02, 0.01, 0.2, 0.015, -0.02, 0.015, 0.31);
    let params = VehicleParams::new(1.7, j, 9.81).unwrap();
    let state = VehicleState {
        position: Vector3::new(1.0, -2.0, -3.0),
        velocity: Vector3::new(0.5, 0.2, -0.3),
        attitude: vtol_so3::from_euler(0.3, -0.2, 1.1),
        angular_velocity: Vector3::new(0.8, -0.5, 0.6),
    };
    let inputs = Inputs {
        thrust: 20.0,
        torque: Vector3::new(0.01, -0.02, 0.005),
    };
    (params, state, inputs)
}

fn single(c: &mut Criterion) {
    let (p, x, u) = setup();
    let dt = 1e-3;
    c.bench_function("rhs", |b| {
        b.iter(|| rhs(black_box(&p), black_box(&x), black_box(&u)))
    });
    c.bench_function("step_zoh rk4", |b| {
        b.iter(|| step_zoh(Method::Rk4, black_box(&p), black_box(&x), dt, &u))
    });
    c.bench_function("step_zoh lie_euler", |b| {
        b.iter(|| step_zoh(Method::LieEuler, black_box(&p), black_box(&x), dt, &u))
    });
    c.bench_function("step rk4 (closure)", |b| {
        b.iter(|| {
            step(
                Method::Rk4,
                black_box(&p),
                black_box(&x),
                0.0,
                dt,
                |_, s| {
                    Ok::<_, Infallible>(Inputs {
                        thrust: u.thrust,
                        torque: u.torque - s.angular_velocity * 0.01,
                    })
                },
            )
        })
    });
    let adaptive = AdaptiveStepper::new(1e-8, 1e-8, 1e-9, 0.1).unwrap();
    c.bench_function("adaptive step dp54", |b| {
        b.iter(|| adaptive.step_zoh(black_box(&p), black_box(&x), 0.01, &u))
    });
}

/// States advance every iteration (dt = 1 ms, damped rates): they stay finite and
/// representative for the length of a benchmark run.
fn multi(c: &mut Criterion) {
    let (p, x, u) = setup();
    let mut group = c.benchmark_group("multistepper rk4");
    for n in [4usize, 1000] {
        let params = vec![p; n];
        let mut states = vec![x; n];
        let mut stepper = MultiStepper::new(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(format!("n={n}"), |b| {
            b.iter(|| {
                stepper
                    .step(
                        Method::Rk4,
                        &params,
                        &mut states,
                        0.0,
                        1e-3,
                        |_, xs, us: &mut [Inputs<f64>]| {
                            for (s, v) in xs.iter().zip(us.iter_mut()) {
                                *v = Inputs {
                                    thrust: u.thrust,
                                    torque: u.torque - s.angular_velocity * 0.01,
                                };
                            }
                            Ok::<_, Infallible>(())
                        },
                    )
                    .unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, single, multi);
criterion_main!(benches);
