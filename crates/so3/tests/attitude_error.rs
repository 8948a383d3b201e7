//! The attitude error `e_E` (17) and Ψ (19): closed forms, domain, Ψ̇ = e_Eᵀ e_ω.

mod common;

use core::f64::consts::PI;

use common::*;
use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use vtol_so3::{So3Error, attitude_error, attitude_error_vector, exp};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn closed_form_in_axis_angle(n in unit_vector(), theta in 0.0..(PI - 1e-3)) {
        // For E = exp(θ n̂): tr E = 1 + 2 cos θ, (E − Eᵀ)^∨ = 2 sin θ n, hence
        // e_E = 2 sin θ n / (4 (1 + cos θ)) = tan(θ/2)/2 · n and Ψ = −ln cos(θ/2), an
        // independent evaluation.
        let a = attitude_error(&exp(&(n * theta))).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let expected = n * ((theta / 2.0).tan() / 2.0);
        // 1 + tr E = 4 cos²(θ/2) ≥ 1e-6 here, read from entries with ulp errors: relative
        // error ≤ ~1e-16/1e-6; 1e-9 relative leaves margin.
        prop_assert!((a.vector - expected).amax() <= 1e-9 * expected.norm() + 1e-16);
        prop_assert!((a.psi + (theta / 2.0).cos().ln()).abs() <= 1e-9 * (1.0 + a.psi.abs()));
        prop_assert!(a.psi >= 0.0);
        prop_assert!((a.trace - (1.0 + 2.0 * theta.cos())).abs() < 1e-14);
    }

    #[test]
    fn near_identity_is_small(r in near_identity()) {
        let a = attitude_error(&r).map_err(|e| TestCaseError::fail(e.to_string()))?;
        // θ ≤ 1e-8: e_E = tan(θ/2)/2 n ≈ ω/4 (error θ³/48); Ψ = −ln cos(θ/2) ≈ θ²/8 ≤ 1.3e-17
        // but computed as ln 2 − ½ ln(1 + tr E) with ulps of ln 2 (1e-16).
        let w = vtol_so3::log(&r);
        prop_assert!((a.vector - w / 4.0).amax() < 1e-15 * (1.0 + w.norm()) + 1e-24);
        prop_assert!(a.psi.abs() < 2e-16);
    }

    #[test]
    fn psi_rate_is_e_dot_omega(e in prop_oneof![
            rotation_vector(0.0..(PI - 0.1)), near_zero_vector()].prop_map(|w| exp(&w)),
        w in prop::array::uniform3(-2.0..2.0f64)) {
        // Along Ė = E ê_ω (E(t) = E exp(t ω)): Ψ̇ = e_Eᵀ ω, the identity behind eq. (20).
        let w = Vector3::from(w);
        let h = 1e-6;
        let psi = |t: f64| attitude_error(&(e * exp(&(w * t)))).map(|a| a.psi);
        let (p, m) = match (psi(h), psi(-h)) { (Ok(p), Ok(m)) => (p, m), _ => return Err(TestCaseError::fail("outside D")) };
        let fd = (p - m) / (2.0 * h);
        let a = attitude_error(&e).map_err(|e| TestCaseError::fail(e.to_string()))?;
        // θ ≤ π − 0.1: Ψ''' ≤ ~1e4 ‖ω‖³ ⇒ truncation h²/6·Ψ''' ≲ 2e-8; round-off
        // ε Ψ / h ≲ 1e-9. 1e-6 absolute.
        prop_assert!((fd - a.vector.dot(&w)).abs() < 1e-6, "fd {fd} vs {}", a.vector.dot(&w));
    }

    #[test]
    fn psi_rate_near_the_boundary(n in unit_vector(), log_delta in -3.0..-2.0f64,
                                   w in prop::array::uniform3(-2.0..2.0f64)) {
        // π − θ = δ ∈ [1e-3, 1e-2]: Ψ̇ ~ 1/(2δ) is large; step h = 1e-4 δ keeps truncation
        // ~1e-8 relative; round-off of 1 + tr E ≈ δ² is ε/δ² ≤ 2e-10 relative in Ψ, i.e.
        // ~1e-10/h absolute. Compare relatively: 1e-4.
        let delta = 10f64.powf(log_delta);
        let e = exp(&(n * (PI - delta)));
        let w = Vector3::from(w);
        let h = 1e-4 * delta;
        let psi = |t: f64| attitude_error(&(e * exp(&(w * t)))).map(|a| a.psi);
        let (p, m) = match (psi(h), psi(-h)) { (Ok(p), Ok(m)) => (p, m), _ => return Err(TestCaseError::fail("outside D")) };
        let fd = (p - m) / (2.0 * h);
        let a = attitude_error(&e).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let exact = a.vector.dot(&w);
        prop_assert!((fd - exact).abs() < 1e-4 * (a.vector.norm() * w.norm()) + 1e-6,
            "fd {fd} vs {exact}");
    }

    #[test]
    fn never_nan_near_pi(r in near_pi_rotation()) {
        // Within 1e-8 of π, 1 + tr E ≈ δ² ≤ 1e-16 is lost to round-off: the answer is either
        // OutsideDomain or finite, never inf/NaN.
        match attitude_error(&r) {
            Ok(a) => prop_assert!(a.vector.iter().all(|x| x.is_finite()) && a.psi.is_finite()),
            Err(So3Error::OutsideDomain { trace }) => prop_assert!(trace <= -1.0 && trace.is_finite()),
            Err(other) => prop_assert!(false, "{other:?}"),
        }
    }

    #[test]
    fn generic_rotations_are_in_the_domain(r in rotation()) {
        // tr E = −1 has measure zero; ulps-close calls have probability ~1e-14.
        let a = attitude_error(&r).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(a.psi.is_finite() && a.psi >= -1e-16 && a.vector.iter().all(|x| x.is_finite()));
    }
}

#[test]
fn zero_at_identity() {
    let a = attitude_error(&Rotation3::<f64>::identity()).expect("I is in D");
    // Exact: (I − Iᵀ)^∨ = 0 and ln 2 − ½ ln 4 = 0 (½ ln 4 rounds to ln 2 exactly).
    assert_eq!(a.vector, Vector3::zeros());
    assert!(a.psi.abs() < 1e-16);
    assert_eq!(a.trace, 3.0);
}

#[test]
fn outside_domain_at_the_undesired_equilibria() {
    // The three undesired equilibria of Lemma 4 (rotations by π): tr E = −1.
    for d in [
        Vector3::new(1.0, -1.0, -1.0),
        Vector3::new(-1.0, 1.0, -1.0),
        Vector3::new(-1.0, -1.0, 1.0),
    ] {
        let e = Rotation3::from_matrix_unchecked(Matrix3::from_diagonal(&d));
        assert_eq!(
            attitude_error(&e),
            Err(So3Error::OutsideDomain { trace: -1.0 })
        );
    }
}

#[test]
fn non_finite_is_rejected() {
    let mut m = Matrix3::identity();
    m[(0, 1)] = f64::NAN; // off the diagonal: the trace alone would not see it
    let e = Rotation3::from_matrix_unchecked(m);
    assert!(matches!(
        attitude_error(&e),
        Err(So3Error::NonFinite { .. })
    ));
    // A non-rotation with tr < −1 (e.g. −I) is outside D too, not NaN.
    let e = Rotation3::from_matrix_unchecked(-Matrix3::<f64>::identity());
    assert!(matches!(
        attitude_error(&e),
        Err(So3Error::OutsideDomain { .. })
    ));
}

/// A 3×3 matrix with entries of `M` replaced by special values at random positions: NaN,
/// ±∞ and huge entries whose trace or `e_E` overflows.
fn perturbed(r: Rotation3<f64>, picks: Vec<(usize, u8)>) -> Rotation3<f64> {
    let mut m = *r.matrix();
    for (k, which) in picks {
        m[k % 9] = match which % 5 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => f64::MAX,
            _ => -1.0 - m[k % 9], // may push tr E to or below −1
        };
    }
    Rotation3::from_matrix_unchecked(m)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// `attitude_error_vector` is `attitude_error` without Ψ: the same `e_E` bit for bit and
    /// the same error, on rotations, near-π rotations and matrices with NaN/∞/huge entries.
    #[test]
    fn vector_alone_agrees_with_attitude_error(
        r in prop_oneof![rotation(), near_pi_rotation()],
        picks in prop::collection::vec((0usize..9, any::<u8>()), 0..3),
    ) {
        let e = perturbed(r, picks);
        match (attitude_error(&e), attitude_error_vector(&e)) {
            (Ok(a), Ok(v)) => {
                prop_assert_eq!(a.vector, v);
                // Ok also means Ψ is finite (the domain check covers ln).
                prop_assert!(a.psi.is_finite());
            }
            (Err(a), Err(v)) => prop_assert_eq!(a, v),
            (a, v) => prop_assert!(false, "{a:?} vs {v:?}"),
        }
    }
}
