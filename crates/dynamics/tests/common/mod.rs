//! Shared set-ups for the integration tests.
#![allow(dead_code)]

use core::convert::Infallible;

use nalgebra::{Matrix3, Rotation3, Vector3};
use vtol_dynamics::{Inputs, VehicleParams, VehicleState};

/// The paper's vehicle (Section V).
pub fn paper() -> VehicleParams<f64> {
    VehicleParams::paper()
}

/// An asymmetric body with a full (non-diagonal) inertia, so that no axis is special.
pub fn asymmetric() -> VehicleParams<f64> {
    let j = Matrix3::new(0.12, 0.01, -0.02, 0.01, 0.2, 0.015, -0.02, 0.015, 0.31);
    VehicleParams::new(1.7, j, 9.81).unwrap()
}

/// A tumbling state: rotated, moving, spinning about no principal axis.
pub fn tumbling() -> VehicleState<f64> {
    VehicleState {
        position: Vector3::new(1.0, -2.0, -3.0),
        velocity: Vector3::new(0.5, 0.2, -0.3),
        attitude: vtol_so3::from_euler(0.3, -0.2, 1.1),
        angular_velocity: Vector3::new(0.8, -0.5, 0.6),
    }
}

/// A continuous-time law for a tumbling, thrusting body: time-varying torque plus rate
/// damping, thrust varying with time and tilt (so every state component couples).
pub fn thrusting_law(t: f64, x: &VehicleState<f64>) -> Result<Inputs<f64>, Infallible> {
    let tilt = (x.attitude * Vector3::z()).z;
    Ok(Inputs {
        thrust: 20.0 + 5.0 * (2.0 * t).sin() + 3.0 * tilt,
        torque: Vector3::new(0.02 * t.sin(), 0.03 * (2.0 * t).cos(), -0.01)
            - x.angular_velocity * 0.01,
    })
}

/// Distance between states: ‖Δp‖ + ‖Δv‖ + ‖log(R_aᵀ R_b)‖ + ‖Δω‖.
pub fn distance(a: &VehicleState<f64>, b: &VehicleState<f64>) -> f64 {
    (a.position - b.position).norm()
        + (a.velocity - b.velocity).norm()
        + vtol_so3::distance(&a.attitude, &b.attitude)
        + (a.angular_velocity - b.angular_velocity).norm()
}

/// ‖RᵀR − I‖ (Frobenius).
pub fn orthogonality_defect(r: &Rotation3<f64>) -> f64 {
    (r.matrix().transpose() * r.matrix() - Matrix3::identity()).norm()
}
