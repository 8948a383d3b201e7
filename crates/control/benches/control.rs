//! One full control evaluation (thrust, `R_c`, closed-form `ω_c`, `ω̇_c`, torque, Lyapunov
//! values), the same law without diagnostics (`evaluate_law`, the per-step path) and one
//! dynamics right-hand side (1), in the same run; and one evaluation of the Lee 2010
//! baseline (`LeeController::evaluate`) beside them; the references from flat outputs
//! (`from_flat`) and the closed-form flat leader (`FlatOutputs::leader`).

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use nalgebra::Vector3;
use vtol_control::trajectory::{Circle, YawMode};
use vtol_control::{Controller, Gains, LeeController, LeeGains, TrackingReference, Trajectory};
use vtol_dynamics::{Inputs, LeaderInputs, VehicleParams, VehicleState, rhs};

fn bench(c: &mut Criterion) {
    let params = VehicleParams::<f64>::paper();
    let controller = Controller::new(params, Gains::paper(), 43.3).expect("paper gains are valid");
    let leader = VehicleState {
        position: Vector3::new(1.0, -2.0, -10.0),
        velocity: Vector3::new(0.45, 0.55, 0.5),
        attitude: vtol_so3::from_euler(0.0, 0.0, core::f64::consts::FRAC_PI_3),
        angular_velocity: Vector3::new(0.01, -0.02, 0.03),
    };
    let inputs = LeaderInputs {
        thrust: 43.3,
        thrust_dot: 0.0,
        thrust_ddot: 0.0,
        torque: Vector3::new(0.0, 0.0, 1e-4),
    };
    let reference = TrackingReference::from_leader(&params, &leader, &inputs);
    let state = VehicleState {
        position: Vector3::new(5.0, 3.0, -4.0),
        velocity: Vector3::new(-1.0, 0.5, 0.2),
        attitude: vtol_so3::from_euler(0.3, -0.2, 0.5),
        angular_velocity: Vector3::new(0.1, 0.2, -0.3),
    };
    let mut group = c.benchmark_group("control");
    group.bench_function("evaluate", |b| {
        b.iter(|| controller.evaluate(black_box(&state), black_box(&reference)))
    });
    group.bench_function("evaluate_law", |b| {
        b.iter(|| controller.evaluate_law(black_box(&state), black_box(&reference)))
    });
    // The Lee 2010 baseline on the same state and reference (paper's vehicle, Lee's gains
    // scaled by its mass).
    let lee = LeeController::new(params, LeeGains::lee2010(params.mass()))
        .expect("Lee 2010 gains are valid");
    group.bench_function("lee2010_evaluate", |b| {
        b.iter(|| lee.evaluate(black_box(&state), black_box(&reference)))
    });
    let lee_sat = lee.with_feedback(vtol_control::LeeFeedback::Saturated);
    group.bench_function("lee2010_saturated_evaluate", |b| {
        b.iter(|| lee_sat.evaluate(black_box(&state), black_box(&reference)))
    });
    group.bench_function("from_leader", |b| {
        b.iter(|| {
            TrackingReference::from_leader(
                black_box(&params),
                black_box(&leader),
                black_box(&inputs),
            )
        })
    });
    let circle = Circle::new(
        Vector3::new(0.0, 0.0, -5.0),
        2.0,
        0.8,
        0.0,
        YawMode::AlongVelocity,
    )
    .expect("valid circle");
    let flat = circle.sample(1.3);
    group.bench_function("from_flat", |b| {
        b.iter(|| TrackingReference::from_flat(black_box(&params), black_box(&flat)))
    });
    group.bench_function("circle_sample_from_flat", |b| {
        b.iter(|| TrackingReference::from_flat(&params, &circle.sample(black_box(1.3))))
    });
    // The closed-form flat leader (state and inputs) a trajectory leader evaluates at
    // every integrator stage of a formation.
    group.bench_function("flat_leader", |b| {
        b.iter(|| black_box(&flat).leader(black_box(&params)))
    });
    group.bench_function("circle_sample_flat_leader", |b| {
        b.iter(|| circle.sample(black_box(1.3)).leader(&params))
    });
    let u = Inputs {
        thrust: 40.0,
        torque: Vector3::new(0.1, -0.2, 0.05),
    };
    group.bench_function("dynamics_rhs", |b| {
        b.iter(|| rhs(black_box(&params), black_box(&state), black_box(&u)))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
