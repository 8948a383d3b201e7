//! `FlatOutputs::leader`: the closed-form leader (2) of flat outputs against central
//! finite differences along analytic and minimum-snap trajectories, and against
//! `TrackingReference::from_flat` through `from_leader`.

use nalgebra::{Matrix3, Vector3};
use vtol_control::trajectory::{Circle, Lemniscate, MinimumSnap, YawMode};
use vtol_control::{ControlError, FlatOutputs, TrackingReference, Trajectory};
use vtol_dynamics::VehicleParams;

fn params() -> VehicleParams<f64> {
    let j = Matrix3::new(0.1, 0.01, 0.0, 0.01, 0.2, 0.0, 0.0, 0.0, 0.3);
    VehicleParams::new(4.34, j, 10.0).expect("valid")
}

/// The worst relative mismatch of the closed-form rates against central differences of
/// step `h` at the times `ts` of `traj`.
fn fd_mismatch(traj: &dyn Trajectory<f64>, ts: &[f64]) -> f64 {
    let p = params();
    let h = 1e-4;
    let at = |t: f64| traj.sample(t).leader(&p).expect("flyable");
    let mut worst = 0.0_f64;
    let mut check = |fd: Vector3<f64>, exact: Vector3<f64>| {
        worst = worst.max((fd - exact).norm() / (1.0 + exact.norm()));
    };
    for &t in ts {
        let (s, u) = at(t);
        let (sp, up) = at(t + h);
        let (sm, um) = at(t - h);
        // Ṙ = R ω̂: the body rate of the attitude.
        let r_dot = (sp.attitude.matrix() - sm.attitude.matrix()) / (2.0 * h);
        let w_hat = s.attitude.matrix().transpose() * r_dot;
        check(
            Vector3::new(w_hat[(2, 1)], w_hat[(0, 2)], w_hat[(1, 0)]),
            s.angular_velocity,
        );
        // ω̇ of (1) under the closed-form torque.
        check(
            (sp.angular_velocity - sm.angular_velocity) / (2.0 * h),
            p.angular_acceleration(&s.angular_velocity, &u.torque),
        );
        // v̇ = g e3 − (f/m) R e3 (2).
        let b3 = s.attitude * Vector3::z();
        check(
            (sp.velocity - sm.velocity) / (2.0 * h),
            Vector3::z() * p.gravity() - b3 * (u.thrust / p.mass()),
        );
        check((sp.position - sm.position) / (2.0 * h), s.velocity);
        // ḟ, f̈.
        check(
            Vector3::new((up.thrust - um.thrust) / (2.0 * h), 0.0, 0.0),
            Vector3::new(u.thrust_dot, 0.0, 0.0),
        );
        check(
            Vector3::new((up.thrust_dot - um.thrust_dot) / (2.0 * h), 0.0, 0.0),
            Vector3::new(u.thrust_ddot, 0.0, 0.0),
        );
        // R is a rotation.
        let r = s.attitude.matrix();
        let orth = (r.transpose() * r - Matrix3::identity()).norm();
        check(
            Vector3::new(orth, r.determinant() - 1.0, 0.0),
            Vector3::zeros(),
        );
    }
    worst
}

fn times() -> Vec<f64> {
    (0..40).map(|k| 0.37 * k as f64 + 0.05).collect()
}

#[test]
fn circle_leader_matches_finite_differences() {
    let c = Circle::new(
        Vector3::new(1.0, 2.0, -5.0),
        3.0,
        0.8,
        0.3,
        YawMode::AlongVelocity,
    )
    .expect("valid");
    // Central differences of step 1e-4: truncation ~h²·(4th derivative) ≈ 1e-8·ω⁴r,
    // rounding ~1e-16/1e-4 = 1e-12; 1e-6 leaves a margin of 100.
    let e = fd_mismatch(&c, &times());
    assert!(e < 1e-6, "circle: {e:e}");
}

#[test]
fn lemniscate_and_fixed_yaw_leader_matches_finite_differences() {
    let l = Lemniscate::new(
        Vector3::new(0.0, 0.0, -3.0),
        4.0,
        0.6,
        0.0,
        YawMode::Fixed(0.7),
    )
    .expect("valid");
    let e = fd_mismatch(&l, &times());
    assert!(e < 1e-6, "lemniscate: {e:e}");
}

#[test]
fn minimum_snap_leader_matches_finite_differences() {
    let ts = [0.0, 2.0, 4.5, 7.0, 9.0, 12.0];
    let ps = [
        Vector3::new(0.0, 0.0, -2.0),
        Vector3::new(3.0, 1.0, -3.0),
        Vector3::new(5.0, -2.0, -3.5),
        Vector3::new(2.0, -4.0, -2.5),
        Vector3::new(-1.0, -1.0, -3.0),
        Vector3::new(0.0, 0.0, -2.0),
    ];
    let yaws = [0.0, 0.5, 1.5, 2.5, -2.8, 0.0];
    let m = MinimumSnap::new(&ts, &ps, Some(&yaws)).expect("valid");
    // Away from the knots (the septic pieces are C⁶ there too, but keep h inside one).
    let t: Vec<f64> = (0..60).map(|k| 0.2 * k as f64 + 0.07).collect();
    let e = fd_mismatch(&m, &t);
    assert!(e < 1e-6, "minimum snap: {e:e}");
}

#[test]
fn leader_reference_is_the_flat_reference() {
    let p = params();
    let c = Circle::new(
        Vector3::new(0.0, 0.0, -2.0),
        2.0,
        1.3,
        0.0,
        YawMode::AlongVelocity,
    )
    .expect("valid");
    let mut worst = 0.0_f64;
    for t in times() {
        let flat = c.sample(t);
        let (s, u) = flat.leader(&p).expect("flyable");
        let a = TrackingReference::from_leader(&p, &s, &u);
        let b = TrackingReference::from_flat(&p, &flat).expect("valid");
        for (x, y) in [
            (a.position, b.position),
            (a.velocity, b.velocity),
            (a.feedforward, b.feedforward),
            (a.feedforward_dot, b.feedforward_dot),
            (a.feedforward_ddot, b.feedforward_ddot),
            (a.heading, b.heading),
            (a.heading_dot, b.heading_dot),
            (a.heading_ddot, b.heading_ddot),
        ] {
            worst = worst.max((x - y).norm() / (1.0 + y.norm()));
        }
    }
    // Two routes through the same jets: rounding only (entries of order 10).
    assert!(worst < 1e-12, "{worst:e}");
}

#[test]
fn leader_refuses_free_fall_and_non_finite_outputs() {
    let p = params();
    let mut flat = FlatOutputs::hover(Vector3::zeros(), 0.0);
    flat.acceleration = Vector3::new(0.0, 0.0, p.gravity());
    assert!(matches!(
        flat.leader(&p),
        Err(ControlError::DegenerateFlatOutputs { .. })
    ));
    flat.acceleration.z = f64::NAN;
    assert!(matches!(
        flat.leader(&p),
        Err(ControlError::NonFinite { .. })
    ));
}
