//! exp / log / angle / hat / vee properties (generic, near the identity, near π, and
//! across the branch thresholds).

mod common;

use core::f64::consts::PI;

use common::*;
use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use vtol_so3::{angle, exp, hat, log, vee, vee_antisymmetric};

/// Every produced rotation: Rodrigues' formula evaluates each entry with a handful of
/// roundings, so `RᵀR − I` and `det R − 1` are a few ulps; 1e-14 is ~50 ulps.
const ORTHO_TOL: f64 = 1e-14;
/// `exp ∘ log` composes two maps each accurate to a few ulps of O(1) entries (angle up to π
/// scales the log error): 1e-13 leaves a ~100× margin.
const ROUND_TRIP_TOL: f64 = 1e-13;

fn assert_rotation(r: &Rotation3<f64>) -> Result<(), TestCaseError> {
    let (o, d) = orthonormality_defect(r.matrix());
    prop_assert!(
        o < ORTHO_TOL && d < ORTHO_TOL,
        "orthonormality {o:e}, det {d:e}"
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn hat_is_cross_product(x in prop::array::uniform3(-10.0..10.0f64),
                            y in prop::array::uniform3(-10.0..10.0f64)) {
        let (x, y) = (Vector3::from(x), Vector3::from(y));
        // Both sides are the same 6 products and 3 differences, rounded alike except for
        // ordering: 1e-13 is a few ulps of entries up to 200.
        prop_assert!((hat(&x) * y - x.cross(&y)).amax() < 1e-13);
        // hat is skew-symmetric, exactly.
        prop_assert_eq!(hat(&x).transpose(), -hat(&x));
    }

    #[test]
    fn vee_inverts_hat(x in prop::array::uniform3(-10.0..10.0f64)) {
        let x = Vector3::from(x);
        // Pure copies: exact.
        prop_assert_eq!(vee(&hat(&x)), x);
        prop_assert_eq!(vee_antisymmetric(&hat(&x)), x * 2.0);
        // vee_antisymmetric only sees the skew part: adding a symmetric matrix is invisible.
        let s = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 5.0, 3.0, 5.0, 6.0);
        prop_assert!((vee_antisymmetric(&(hat(&x) + s)) - x * 2.0).amax() < 1e-13);
    }

    #[test]
    fn exp_log_round_trip_generic(r in rotation()) {
        let back = exp(&log(&r));
        prop_assert!(max_diff(back.matrix(), r.matrix()) < ROUND_TRIP_TOL);
        prop_assert!(log(&r).norm() <= PI);
    }

    #[test]
    fn exp_log_round_trip_near_identity(r in near_identity()) {
        let back = exp(&log(&r));
        // Near I both maps are I + O(θ) with exact-ish small terms: a few ulps of 1.
        prop_assert!(max_diff(back.matrix(), r.matrix()) < 1e-15);
    }

    #[test]
    fn exp_log_round_trip_near_pi(r in near_pi_rotation()) {
        let back = exp(&log(&r));
        // The bar near π: 1e-12 (the symmetric-part axis is backward stable).
        prop_assert!(max_diff(back.matrix(), r.matrix()) < 1e-12);
        prop_assert!(log(&r).norm() <= PI + 1e-15);
    }

    #[test]
    fn log_exp_round_trip_generic(w in generic_vector()) {
        // log is backward stable: ‖Δω‖ ≈ few ulps × π away from exactly π.
        prop_assert!((log(&exp(&w)) - w).amax() < 1e-13);
    }

    #[test]
    fn log_exp_round_trip_near_zero(w in near_zero_vector()) {
        // Taylor branches: relative accuracy ~ulps of θ ≤ 1e-8, so 1e-22 absolute is
        // ~100 ulps of the largest sample; it catches any O(θ) sign error.
        prop_assert!((log(&exp(&w)) - w).amax() < 1e-22 + 1e-14 * w.amax());
    }

    #[test]
    fn log_exp_round_trip_near_pi(w in near_pi_vector()) {
        // Within 1e-8 of π: the axis and angle are read to ulps, but for π − θ below the
        // ~1e-16 round-off of the skew part the sign of the axis is ambiguous (exactly π).
        let l = log(&exp(&w));
        let direct = (l - w).amax();
        let flipped = (l + w).amax();
        let delta = PI - w.norm();
        prop_assert!(direct < 1e-12 || (delta < 1e-14 && flipped < 1e-12),
            "delta {delta:e}: direct {direct:e}, flipped {flipped:e}");
    }

    #[test]
    fn log_exp_round_trip_near_pi_band(w in near_pi_band_vector()) {
        // π − θ in [1e-8, 1e-2]: the issue asks for 1e-9; the near-π branch gives ulps.
        let l = log(&exp(&w));
        prop_assert!((l - w).amax() < 1e-12, "err {:e}", (l - w).amax());
        prop_assert!(max_diff(exp(&l).matrix(), exp(&w).matrix()) < 1e-12);
    }

    #[test]
    fn exp_is_a_rotation(w in prop_oneof![generic_vector(), near_zero_vector(), near_pi_vector(),
                                          rotation_vector(PI..20.0)]) {
        assert_rotation(&exp(&w))?;
    }

    #[test]
    fn exp_matches_exponential_series(w in generic_vector()) {
        // Independent reference: the matrix exponential by scaling and squaring of the
        // Taylor series of hat(ω)/2^8 (20 terms, far past round-off for ‖·‖ < π/256).
        let mut e = Matrix3::identity();
        let a = hat(&w) / 256.0;
        let mut term = Matrix3::identity();
        for k in 1..20 {
            term = term * a / k as f64;
            e += term;
        }
        for _ in 0..8 {
            e = e * e;
        }
        // 8 squarings amplify round-off ~2^8 ulps: 1e-13.
        prop_assert!(max_diff(exp(&w).matrix(), &e) < 1e-13);
    }

    #[test]
    fn angle_is_norm_of_log(w in prop_oneof![generic_vector(), near_zero_vector(), near_pi_vector()]) {
        let r = exp(&w);
        // atan2 is well conditioned over [0, π]: ulps of π absolute, ulps relative near 0.
        prop_assert!((angle(&r) - w.norm()).abs() < 1e-15 + 1e-14 * w.norm());
        prop_assert!((angle(&r) - log(&r).norm()).abs() < 1e-15 + 1e-14 * w.norm());
    }

    #[test]
    fn log_of_inverse_is_minus_log(r in prop_oneof![rotation(), near_identity()]) {
        // log(Rᵀ) = −log R off π; transpose is exact, so only log's ulps remain.
        prop_assert!((log(&r.transpose()) + log(&r)).amax() < 1e-13);
    }
}

/// At exactly π (the diagonal rotations by π) the log must be ±π times the axis; nalgebra's
/// `scaled_axis` returns zero there.
#[test]
fn log_at_exactly_pi() {
    for (k, axis) in [Vector3::x(), Vector3::y(), Vector3::z()]
        .iter()
        .enumerate()
    {
        let mut d = Vector3::from_element(-1.0);
        d[k] = 1.0;
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_diagonal(&d));
        let l = log(&r);
        // Exact inputs, exact π from atan2(0, −1): the only error is the sign choice.
        assert!(
            (l - axis * PI).amax() < 1e-15 || (l + axis * PI).amax() < 1e-15,
            "{l:?}"
        );
        assert!(max_diff(exp(&l).matrix(), r.matrix()) < 1e-15);
        assert_eq!(r.scaled_axis(), Vector3::zeros()); // nalgebra's answer (documented gap)
    }
    // A generic axis at exactly π: R = 2nnᵀ − I.
    let n = Vector3::new(1.0, -2.0, 2.0) / 3.0;
    let r = Rotation3::from_matrix_unchecked(n * n.transpose() * 2.0 - Matrix3::identity());
    let l = log(&r);
    assert!(
        (l - n * PI).amax() < 1e-15 || (l + n * PI).amax() < 1e-15,
        "{l:?}"
    );
}

/// Continuity across the branch switches: θ = 1e-4 (log's Taylor branch), θ = 0.12
/// (exp's series branch) and θ = 5π/6 (log's switch to the symmetric-part axis).
#[test]
fn continuous_across_branch_thresholds() {
    let n = Vector3::new(0.48, -0.6, 0.64); // unit
    for &eps in &[1e-15, 1e-12, 1e-8] {
        let t = 0.12;
        let (lo, hi) = (n * (t * (1.0 - eps)), n * (t * (1.0 + eps)));
        // As below: the true change ≤ 2 eps t, plus a few ulps of 1 for rounding.
        let step = 2.0 * eps * t;
        assert!(max_diff(exp(&lo).matrix(), exp(&hi).matrix()) <= step + 1e-15);
    }
    for &t in &[1e-4, 5.0 * PI / 6.0] {
        for &eps in &[1e-12, 1e-10, 1e-8] {
            let (lo, hi) = (n * (t * (1.0 - eps)), n * (t * (1.0 + eps)));
            let (rlo, rhi) = (exp(&lo), exp(&hi));
            // The true change is ≤ ‖Δω‖ = 2 eps t (exp is 1-Lipschitz in the Frobenius-ish
            // sense per entry); allow 4 ulps of 1 on top for the branch's own rounding.
            let step = 2.0 * eps * t;
            assert!(max_diff(rlo.matrix(), rhi.matrix()) <= step + 1e-15);
            assert!(
                (log(&rlo) - lo).amax() < 1e-15 * t + 1e-19,
                "t {t} eps {eps}: {:e}",
                (log(&rlo) - lo).amax()
            );
            assert!((log(&rhi) - hi).amax() < 1e-15 * t + 1e-19);
        }
    }
}
