//! The right-hand side of eq. (1).

mod common;

use common::{asymmetric, tumbling};
use nalgebra::Vector3;
use vtol_dynamics::{Inputs, rhs, rhs_with_force};

#[test]
fn rhs_matches_eq_1_by_hand() {
    let p = asymmetric();
    let x = tumbling();
    let u = Inputs {
        thrust: 12.0,
        torque: Vector3::new(0.1, -0.05, 0.02),
    };
    let d = rhs(&p, &x, &u);
    let j = *p.inertia();
    let w = x.angular_velocity;
    // Independent evaluation: ṗ = v, v̇ = g e3 − (f/m) R e3, J ω̇ = Jω × ω + τ.
    assert_eq!(d.position_dot, x.velocity);
    let v_dot = Vector3::new(0.0, 0.0, 9.81) - x.attitude.matrix().column(2) * (12.0 / 1.7);
    assert!((d.velocity_dot - v_dot).norm() < 1e-13);
    let residual = j * d.angular_acceleration - ((j * w).cross(&w) + u.torque);
    assert!(residual.norm() < 1e-14, "{residual}");
    assert_eq!(d.body_rate, w);
}

#[test]
fn external_force_adds_force_over_mass() {
    let p = asymmetric();
    let x = tumbling();
    let u = Inputs {
        thrust: 5.0,
        torque: Vector3::zeros(),
    };
    let f = Vector3::new(1.7, -3.4, 0.85);
    let a = rhs(&p, &x, &u);
    let b = rhs_with_force(&p, &x, &u, &f);
    assert!((b.velocity_dot - a.velocity_dot - f / 1.7).norm() < 1e-14);
    assert_eq!(
        (a.position_dot, a.angular_acceleration),
        (b.position_dot, b.angular_acceleration)
    );
}
