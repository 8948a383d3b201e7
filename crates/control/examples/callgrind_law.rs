//! A fixed-work driver for instruction-count A/B of `evaluate_law` (100 000 evaluations
//! at the control bench's operating point):
//! `cargo build --release -p vtol-control --example callgrind_law` then
//! `valgrind --tool=callgrind target/release/examples/callgrind_law [LAW]`, `LAW` one of
//! `peng2018` (default), `lee2010`, `lee2010-sat` (the Lee 2010 baseline, linear or
//! saturated feedback, gains matched to the paper's), all through `TrackingLaw` on the
//! law's own type (no `AnyLaw` dispatch: the count is the law's).

use nalgebra::Vector3;
use std::hint::black_box;
use vtol_control::{
    Controller, Gains, LeeController, LeeFeedback, LeeGains, TrackingLaw, TrackingReference,
};
use vtol_dynamics::{LeaderInputs, VehicleParams, VehicleState};
fn main() {
    let params = VehicleParams::<f64>::paper();
    let g = Gains::paper();
    let m = params.mass();
    let lee = LeeController::new(
        params,
        LeeGains::uniform(m * g.k1, m * g.k2, g.alpha1 / 4.0, g.alpha2),
    )
    .unwrap();
    let law = std::env::args().nth(1).unwrap_or_else(|| "peng2018".into());
    let acc = match law.as_str() {
        "peng2018" => run(&Controller::new(params, g, 43.3).unwrap(), &params),
        "lee2010" => run(&lee, &params),
        "lee2010-sat" => run(&lee.with_feedback(LeeFeedback::Saturated), &params),
        other => panic!("unknown law {other:?}"),
    };
    println!("{acc}");
}

/// 100 000 evaluations of `controller` (monomorphised per law).
fn run<L: TrackingLaw<f64>>(controller: &L, params: &VehicleParams<f64>) -> f64 {
    let params = *params;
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
    let mut state = VehicleState {
        position: Vector3::new(5.0, 3.0, -4.0),
        velocity: Vector3::new(-1.0, 0.5, 0.2),
        attitude: vtol_so3::from_euler(0.3, -0.2, 0.5),
        angular_velocity: Vector3::new(0.1, 0.2, -0.3),
    };
    let mut acc = 0.0;
    for k in 0..100_000 {
        state.position.x = 5.0 + (k % 7) as f64 * 1e-3;
        acc += controller
            .evaluate_law(black_box(&state), black_box(&reference))
            .unwrap()
            .inputs
            .torque
            .x;
    }
    acc
}
