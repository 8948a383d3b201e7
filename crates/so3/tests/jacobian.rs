//! Jacobians of exp (`exp(u + δ) ≈ exp(u) exp(J_r(u) δ)`), their inverses and
//! `d/dt J_r`, against central finite differences.

mod common;

use core::f64::consts::PI;

use common::*;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use vtol_so3::{
    exp, left_jacobian, left_jacobian_inv, log, right_jacobian, right_jacobian_derivative,
    right_jacobian_inv, right_jacobian_inv_mul,
};

/// Central-difference step.
const H: f64 = 1e-5;
/// Central differences: truncation `h²/6 ‖∂³‖ ≈ 2e-11` (third derivatives are O(1) for
/// ‖u‖ ≤ π), round-off `ε / h ≈ 2e-11` per log of an O(h) rotation; 1e-8 is a ≥100×
/// margin that still catches any wrong coefficient (the Taylor terms at 0.3 are ≥ 1e-8).
const FD_TOL: f64 = 1e-8;

/// Column i of J_r(u) by `log(exp(u)ᵀ exp(u ± h eᵢ)) / 2h`.
fn fd_right(u: &Vector3<f64>) -> Matrix3<f64> {
    let r = exp(u);
    Matrix3::from_fn(|row, i| {
        let e = Vector3::ith(i, H);
        let d = log(&(r.transpose() * exp(&(u + e)))) - log(&(r.transpose() * exp(&(u - e))));
        d[row] / (2.0 * H)
    })
}

/// Column i of J_l(u) by `log(exp(u ± h eᵢ) exp(u)ᵀ) / 2h`.
fn fd_left(u: &Vector3<f64>) -> Matrix3<f64> {
    let r = exp(u);
    Matrix3::from_fn(|row, i| {
        let e = Vector3::ith(i, H);
        let d = log(&(exp(&(u + e)) * r.transpose())) - log(&(exp(&(u - e)) * r.transpose()));
        d[row] / (2.0 * H)
    })
}

/// Column i of J_r⁻¹(u) by `(log(exp(u) exp(±h eᵢ)) − u) / 2h` (needs ‖u‖ < π − h).
fn fd_right_inv(u: &Vector3<f64>) -> Matrix3<f64> {
    let r = exp(u);
    Matrix3::from_fn(|row, i| {
        let e = Vector3::ith(i, H);
        let d = log(&(r * exp(&e))) - log(&(r * exp(&-e)));
        d[row] / (2.0 * H)
    })
}

/// Column i of J_l⁻¹(u) by `(log(exp(±h eᵢ) exp(u)) − u) / 2h`.
fn fd_left_inv(u: &Vector3<f64>) -> Matrix3<f64> {
    let r = exp(u);
    Matrix3::from_fn(|row, i| {
        let e = Vector3::ith(i, H);
        let d = log(&(exp(&e) * r)) - log(&(exp(&-e) * r));
        d[row] / (2.0 * H)
    })
}

/// Generic, near-zero, near-π, and around the series switch θ = 0.3.
fn any_u() -> impl Strategy<Value = Vector3<f64>> {
    prop_oneof![
        generic_vector(),
        near_zero_vector(),
        near_pi_vector(),
        rotation_vector(0.0..0.3), // the whole series branch
        rotation_vector(0.3 - 1e-6..0.3 + 1e-6),
    ]
}

/// Where the inverse Jacobians can be differenced through the principal log: off π by
/// more than the step (the log wraps at π).
fn inner_u() -> impl Strategy<Value = Vector3<f64>> {
    prop_oneof![
        rotation_vector(0.0..PI - 1e-2),
        near_zero_vector(),
        rotation_vector(0.3 - 1e-6..0.3 + 1e-6),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn right_jacobian_matches_fd(u in any_u()) {
        prop_assert!((right_jacobian(&u) - fd_right(&u)).amax() < FD_TOL);
    }

    #[test]
    fn left_jacobian_matches_fd(u in any_u()) {
        prop_assert!((left_jacobian(&u) - fd_left(&u)).amax() < FD_TOL);
    }

    #[test]
    fn right_jacobian_inv_matches_fd(u in inner_u()) {
        prop_assert!((right_jacobian_inv(&u) - fd_right_inv(&u)).amax() < FD_TOL);
    }

    #[test]
    fn left_jacobian_inv_matches_fd(u in inner_u()) {
        prop_assert!((left_jacobian_inv(&u) - fd_left_inv(&u)).amax() < FD_TOL);
    }

    #[test]
    fn right_jacobian_inv_mul_is_the_matrix_product(
        u in prop_oneof![inner_u(), rotation_vector(0.0..0.3)],
        v in prop::array::uniform3(-10.0..10.0f64),
    ) {
        // Same coefficient D, two cross products instead of û and û²: the sums differ by
        // round-off of O(1) terms times ‖v‖ (≤ 17), a few ulps each: 1e-14 (1 + ‖v‖).
        let v = Vector3::from(v);
        let tol = 1e-14 * (1.0 + v.norm());
        let direct = right_jacobian_inv_mul(&u, &v);
        prop_assert!((direct - right_jacobian_inv(&u) * v).amax() < tol);
        // And it inverts J_r: J_r(u) J_r⁻¹(u) v = v.
        prop_assert!((right_jacobian(&u) * direct - v).amax() < tol);
    }

    #[test]
    fn inverses_are_inverses(u in any_u()) {
        // Products of O(1) matrices with closed-form/series coefficients accurate to a few
        // ulps (the series are truncated below round-off at 0.3): 1e-14.
        let i = Matrix3::identity();
        prop_assert!((right_jacobian(&u) * right_jacobian_inv(&u) - i).amax() < 1e-14);
        prop_assert!((right_jacobian_inv(&u) * right_jacobian(&u) - i).amax() < 1e-14);
        prop_assert!((left_jacobian(&u) * left_jacobian_inv(&u) - i).amax() < 1e-14);
        // Identities of the convention: J_l = J_rᵀ = exp(u) J_r.
        prop_assert!((left_jacobian(&u) - right_jacobian(&u).transpose()).amax() < 1e-15);
        prop_assert!((left_jacobian(&u) - exp(&u).matrix() * right_jacobian(&u)).amax() < 1e-14);
        // J_r(u) u = u (the flow along u is a one-parameter subgroup).
        prop_assert!((right_jacobian(&u) * u - u).amax() < 1e-15 * (1.0 + u.norm()));
    }

    #[test]
    fn right_jacobian_derivative_matches_fd(u in any_u(), v in prop::array::uniform3(-2.0..2.0f64)) {
        let v = Vector3::from(v);
        let fd = (right_jacobian(&(u + v * H)) - right_jacobian(&(u - v * H))) / (2.0 * H);
        // Same error budget as FD_TOL, scaled by ‖u̇‖ ≤ 2√3.
        prop_assert!((right_jacobian_derivative(&u, &v) - fd).amax() < FD_TOL * 4.0);
    }

    #[test]
    fn body_rate_is_jr_u_dot(u in any_u(), v in prop::array::uniform3(-2.0..2.0f64)) {
        // Along R(t) = exp(u + t u̇): (RᵀṘ)^∨ = J_r(u) u̇, differenced on the group.
        let v = Vector3::from(v);
        let r = exp(&u);
        let fd = (log(&(r.transpose() * exp(&(u + v * H))))
            - log(&(r.transpose() * exp(&(u - v * H))))) / (2.0 * H);
        prop_assert!((right_jacobian(&u) * v - fd).amax() < FD_TOL * 4.0);
    }
}

/// Continuity across the series switch at θ = 0.3: samples 5 ulps either side of the
/// switch, so the true change is ≤ |dJ/dθ| · 6e-16 < 1e-15; any jump above a few ulps of 1
/// (here 3e-15) means the series and closed form disagree.
#[test]
fn continuous_across_series_threshold() {
    let n = Vector3::new(0.48, -0.6, 0.64);
    let v = Vector3::new(0.3, 1.1, -0.7);
    let (lo, hi) = (n * (0.3 - 3e-16), n * (0.3 + 3e-16));
    assert!(
        lo.norm() < 0.3 && hi.norm() > 0.3,
        "samples straddle the switch"
    );
    let tol = 3e-15;
    let jump = |f: &dyn Fn(&Vector3<f64>) -> Matrix3<f64>| (f(&lo) - f(&hi)).amax();
    assert!(jump(&|u| right_jacobian(u)) < tol);
    assert!(jump(&|u| right_jacobian_inv(u)) < tol);
    assert!(jump(&|u| right_jacobian_derivative(u, &v)) < tol);
}
