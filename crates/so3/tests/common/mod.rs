//! Shared sampling strategies and checks for the `vtol-so3` integration tests.
//!
//! Rotations are drawn uniformly (Haar measure) on SO(3) from uniform unit quaternions
//! (Shoemake's subgroup algorithm), independently of the code under test. Each property is
//! also run on samples within 1e-8 of the identity and of a rotation by π, because the
//! small-angle and near-π branches are never reached by generic samples.
#![allow(dead_code)]

use core::f64::consts::PI;

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// Uniform unit quaternion from three uniforms in [0, 1) (Shoemake 1992), as a rotation.
pub fn rotation_from_uniforms(u1: f64, u2: f64, u3: f64) -> Rotation3<f64> {
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let (t2, t3) = (2.0 * PI * u2, 2.0 * PI * u3);
    let q = Quaternion::new(b * t3.cos(), a * t2.sin(), a * t2.cos(), b * t3.sin());
    UnitQuaternion::from_quaternion(q).to_rotation_matrix()
}

/// A rotation drawn uniformly on SO(3).
pub fn rotation() -> impl Strategy<Value = Rotation3<f64>> {
    (0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64).prop_map(|(a, b, c)| rotation_from_uniforms(a, b, c))
}

/// A unit vector drawn uniformly on S².
pub fn unit_vector() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..=1.0f64, 0.0..(2.0 * PI)).prop_map(|(z, phi)| {
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vector3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

/// A rotation vector with uniform axis and angle in `range`.
pub fn rotation_vector(range: core::ops::Range<f64>) -> impl Strategy<Value = Vector3<f64>> {
    (unit_vector(), range).prop_map(|(n, t)| n * t)
}

/// Generic rotation vectors, angle uniform in [0, π).
pub fn generic_vector() -> impl Strategy<Value = Vector3<f64>> {
    rotation_vector(0.0..PI)
}

/// Rotation vectors within 1e-8 of zero (the small-angle branches), zero included.
pub fn near_zero_vector() -> impl Strategy<Value = Vector3<f64>> {
    prop_oneof![
        1 => unit_vector().prop_map(|n| n * 0.0),
        9 => rotation_vector(0.0..1e-8),
    ]
}

/// Rotation vectors whose angle is within 1e-8 of π (below π: a unique principal log).
pub fn near_pi_vector() -> impl Strategy<Value = Vector3<f64>> {
    (unit_vector(), 0.0..1e-8f64).prop_map(|(n, d)| n * (PI - d))
}

/// Angles `π − δ` with δ log-uniform in [1e-8, 1e-2] (the near-π accuracy band).
pub fn near_pi_band_vector() -> impl Strategy<Value = Vector3<f64>> {
    (unit_vector(), -8.0..-2.0f64).prop_map(|(n, e)| n * (PI - 10f64.powf(e)))
}

/// Rotations within 1e-8 of the identity (built by nalgebra, independently of `vtol_so3`).
pub fn near_identity() -> impl Strategy<Value = Rotation3<f64>> {
    near_zero_vector().prop_map(Rotation3::from_scaled_axis)
}

/// Rotations within 1e-8 (in angle) of a rotation by π (built by nalgebra).
pub fn near_pi_rotation() -> impl Strategy<Value = Rotation3<f64>> {
    near_pi_vector().prop_map(Rotation3::from_scaled_axis)
}

/// Generic, near-identity and near-π rotations, for properties that must hold on all.
pub fn any_rotation() -> impl Strategy<Value = Rotation3<f64>> {
    prop_oneof![rotation(), near_identity(), near_pi_rotation()]
}

/// Largest absolute entry of `a − b`.
pub fn max_diff(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    (a - b).amax()
}

/// `max |RᵀR − I|` and `|det R − 1|`.
pub fn orthonormality_defect(r: &Matrix3<f64>) -> (f64, f64) {
    (
        (r.transpose() * r - Matrix3::identity()).amax(),
        (r.determinant() - 1.0).abs(),
    )
}

/// Wraps an angle into (−π, π].
pub fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI { w + 2.0 * PI } else { w }
}

/// Distance between two angles modulo 2π.
pub fn angle_diff(a: f64, b: f64) -> f64 {
    wrap(a - b).abs()
}
