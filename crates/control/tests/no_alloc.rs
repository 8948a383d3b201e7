//! `Controller::evaluate`, `Controller::evaluate_law` (and `TrackingReference::from_leader`) allocate nothing.

use nalgebra::Vector3;
use vtol_control::{Controller, Gains, TrackingReference};
use vtol_dynamics::{LeaderInputs, VehicleParams, VehicleState};

#[global_allocator]
static GLOBAL: vtol_testkit::CountingAllocator = vtol_testkit::CountingAllocator;

#[test]
fn evaluate_does_not_allocate() {
    let p = VehicleParams::<f64>::paper();
    let c = Controller::new(p, Gains::paper(), 43.3).unwrap();
    let leader = VehicleState::at_rest(Vector3::zeros(), vtol_so3::from_euler(0.0, 0.0, 1.0));
    let inputs = LeaderInputs {
        thrust: 43.3,
        thrust_dot: 0.1,
        thrust_ddot: 0.0,
        torque: Vector3::new(1e-4, 0.0, 1e-4),
    };
    let mut s = VehicleState::at_rest(
        Vector3::new(3.0, -4.0, 5.0),
        vtol_so3::from_euler(0.3, 0.2, -0.5),
    );
    let mut acc = 0.0;
    // Warm-up.
    acc += c
        .evaluate(&s, &TrackingReference::from_leader(&p, &leader, &inputs))
        .unwrap()
        .inputs
        .thrust;
    let ((), n) = vtol_testkit::allocations_during(|| {
        for k in 0..1000 {
            s.position.x = k as f64 * 0.01;
            let r = TrackingReference::from_leader(&p, &leader, &inputs);
            acc += c.evaluate(&s, &r).unwrap().inputs.thrust;
            acc += c.evaluate_law(&s, &r).unwrap().inputs.thrust;
        }
    });
    assert!(acc > 0.0);
    assert_eq!(n, 0, "evaluate or evaluate_law allocated");
}
