//! A subset of the properties in `f32`, with `f32` tolerances (ε = 1.2e-7).

mod common;

use core::f32::consts::{FRAC_PI_2, PI};

use common::*;
use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use vtol_so3::{
    attitude_error, distance, exp, from_euler, geodesic, hat, log, nearest_rotation,
    right_jacobian, right_jacobian_inv, to_euler, vee,
};

fn to32(r: &Rotation3<f64>) -> Rotation3<f32> {
    Rotation3::from_matrix_unchecked(r.matrix().cast::<f32>())
}

fn diff(a: &Matrix3<f32>, b: &Matrix3<f32>) -> f32 {
    (a - b).amax()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn hat_vee(x in prop::array::uniform3(-10.0..10.0f32), y in prop::array::uniform3(-10.0..10.0f32)) {
        let (x, y) = (Vector3::from(x), Vector3::from(y));
        prop_assert_eq!(vee(&hat(&x)), x);
        // A few ulps of entries up to 200: 1e-4.
        prop_assert!((hat(&x) * y - x.cross(&y)).amax() < 1e-4);
    }

    #[test]
    fn exp_log_round_trip(r in any_rotation()) {
        let r = to32(&r);
        // The f64 samples rounded to f32 are orthonormal to ~ε; exp∘log adds a few ε:
        // 2e-6 (~16 ε).
        prop_assert!(diff(exp(&log(&r)).matrix(), r.matrix()) < 2e-6);
    }

    #[test]
    fn log_exp_round_trip(w in prop_oneof![rotation_vector(0.0..3.1), near_zero_vector()]) {
        let w = w.cast::<f32>();
        // Away from π (π − θ ≥ 0.04) the log is backward stable: a few ε of θ ≤ π.
        prop_assert!((log(&exp(&w)) - w).amax() < 2e-6, "{:e}", (log(&exp(&w)) - w).amax());
    }

    #[test]
    fn log_exp_near_pi(w in near_pi_band_vector()) {
        let w = w.cast::<f32>();
        // π − θ down to the f32 resolution of π: the near-π branch still reads the axis to
        // a few ε (the sign is ambiguous only within ~ε of π, where ±ω are ε apart in
        // rotation but 2π apart as vectors: accept either, and check exp of the answer).
        let l = log(&exp(&w));
        let ok = (l - w).amax() < 2e-6 || (PI - w.norm() < 1e-6 && (l + w).amax() < 2e-6);
        prop_assert!(ok, "{l:?} vs {w:?}");
        prop_assert!(diff(exp(&l).matrix(), exp(&w).matrix()) < 2e-6);
    }

    #[test]
    fn exp_is_a_rotation(w in prop_oneof![generic_vector(), near_zero_vector(), near_pi_vector()]) {
        let r = exp(&w.cast::<f32>());
        let m = r.matrix();
        // Near π the diagonal is 1 − (O(2) terms): ~8 ε of rounding is observed and
        // expected; 2e-6 is ~16 ε.
        prop_assert!((m.transpose() * m - Matrix3::identity()).amax() < 2e-6);
        prop_assert!((m.determinant() - 1.0).abs() < 2e-6);
    }

    #[test]
    fn geodesic_distance(a in rotation(), b in any_rotation(), lambda in 0.0..=1.0f32) {
        let (a, b) = (to32(&a), to32(&(a * b)));
        let g = geodesic(&a, &b, lambda);
        // Angles to a few ε of π absolute.
        prop_assert!((distance(&a, &g) - lambda * distance(&a, &b)).abs() < 5e-6);
        prop_assert!(diff(geodesic(&a, &b, 1.0).matrix(), b.matrix()) < 5e-6);
    }

    #[test]
    fn euler_round_trip(phi in -PI..PI, theta in -(FRAC_PI_2 - 0.1)..(FRAC_PI_2 - 0.1), psi in -PI..PI) {
        let e = to_euler(&from_euler(phi, theta, psi));
        // cos θ ≥ 0.1: angles to ~ε/0.1; 1e-5.
        prop_assert!(angle_diff(e.x as f64, phi as f64) < 1e-5);
        prop_assert!((e.y - theta).abs() < 1e-5);
        prop_assert!(angle_diff(e.z as f64, psi as f64) < 1e-5);
    }

    #[test]
    fn euler_matrix_round_trip_at_lock(phi in -PI..PI, psi in -PI..PI, up in any::<bool>()) {
        // f32's π/2 has cos ≈ −4.4e-8 < 4ε: locked, and the round trip holds to a few ε.
        let theta = if up { FRAC_PI_2 } else { -FRAC_PI_2 };
        let r = from_euler(phi, theta, psi);
        prop_assert!(vtol_so3::is_gimbal_lock(&r));
        let e = to_euler(&r);
        prop_assert!(e.x.abs() < 1e-6);
        prop_assert!(diff(from_euler(e.x, e.y, e.z).matrix(), r.matrix()) < 2e-6);
    }

    #[test]
    fn jacobian_inverse(u in prop_oneof![generic_vector(), near_zero_vector(),
                                          rotation_vector(0.299..0.301)]) {
        let u = u.cast::<f32>();
        // O(1) products with coefficients accurate to ~100 ε just above the 0.3 switch
        // (closed-form cancellation), which multiply û² ≤ 0.09: 1e-5.
        prop_assert!((right_jacobian(&u) * right_jacobian_inv(&u) - Matrix3::identity()).amax() < 1e-5);
    }

    #[test]
    fn projection(r in rotation(), noise in prop::array::uniform9(-1e-3..1e-3f32)) {
        let r = to32(&r);
        let m = r.matrix() + Matrix3::from_column_slice(&noise);
        let p = nearest_rotation(&m).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let pm = p.matrix();
        // Orthonormal to a few ε; moved by at most ~‖noise‖.
        prop_assert!((pm.transpose() * pm - Matrix3::identity()).amax() < 2e-6);
        prop_assert!(diff(pm, r.matrix()) < 3e-3);
    }

    #[test]
    fn attitude_error_rate(e in rotation_vector(0.0..2.5), w in prop::array::uniform3(-2.0..2.0f32)) {
        let e = exp(&e.cast::<f32>());
        let w = Vector3::from(w);
        // Coarse central difference in f32: h = 1e-2 gives truncation ~h²Ψ'''/6 ≲ 1e-3 for
        // θ ≤ 2.5, round-off ε/h ≈ 1e-5.
        let h = 1e-2f32;
        let p = attitude_error(&(e * exp(&(w * h)))).map_err(|e| TestCaseError::fail(e.to_string()))?.psi;
        let m = attitude_error(&(e * exp(&(w * -h)))).map_err(|e| TestCaseError::fail(e.to_string()))?.psi;
        let a = attitude_error(&e).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(((p - m) / (2.0 * h) - a.vector.dot(&w)).abs() < 5e-3);
    }
}

#[test]
fn attitude_error_domain_f32() {
    let a = attitude_error(&Rotation3::<f32>::identity()).expect("I is in D");
    assert_eq!(a.vector, Vector3::zeros());
    assert!(a.psi.abs() < 1e-7);
    let e =
        Rotation3::from_matrix_unchecked(Matrix3::from_diagonal(&Vector3::new(1.0f32, -1.0, -1.0)));
    assert!(attitude_error(&e).is_err());
}
