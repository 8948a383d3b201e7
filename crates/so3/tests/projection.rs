//! `nearest_rotation` (SVD projection) and the checked constructor `rotation_from_matrix`.

mod common;

use common::*;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use vtol_so3::{So3Error, nearest_rotation, rotation_from_matrix};

/// A symmetric positive-definite factor `Q diag(σ) Qᵀ`, σ ∈ [0.5, 2].
fn spd() -> impl Strategy<Value = (Matrix3<f64>, Matrix3<f64>, Vector3<f64>)> {
    (rotation(), prop::array::uniform3(0.5..2.0f64)).prop_map(|(q, s)| {
        let s = Vector3::from(s);
        (
            q.matrix() * Matrix3::from_diagonal(&s) * q.matrix().transpose(),
            *q.matrix(),
            s,
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn rotation_is_its_own_projection(r in any_rotation()) {
        let p = nearest_rotation(r.matrix()).map_err(|e| TestCaseError::fail(e.to_string()))?;
        // A rotation's SVD is well conditioned (σ = 1,1,1); a few ulps.
        prop_assert!(max_diff(p.matrix(), r.matrix()) < 1e-14);
    }

    #[test]
    fn polar_factor_of_r_times_spd(r in any_rotation(), (s, _, _) in spd()) {
        // Polar decomposition M = R S with S SPD: the nearest rotation is R exactly
        // (independent of any SVD). σ ≥ 0.5 keeps the problem conditioned: 1e-13.
        let m = r.matrix() * s;
        let p = nearest_rotation(&m).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(max_diff(p.matrix(), r.matrix()) < 1e-13);
        let (o, d) = orthonormality_defect(p.matrix());
        prop_assert!(o < 1e-14 && d < 1e-14);
    }

    #[test]
    fn reflection_flips_the_smallest_singular_direction(r in rotation(), q in rotation(),
                                                         s in prop::array::uniform3(0.5..2.0f64)) {
        // M = R Q diag(σ₁, σ₂, −σ₃) Qᵀ with σ₃ the smallest (det M < 0): the Procrustes
        // solution flips the smallest singular direction, giving R.
        let mut s = s;
        s.sort_by(|a, b| b.total_cmp(a));
        prop_assume!(s[1] - s[2] > 1e-3); // a unique answer
        let d = Vector3::new(s[0], s[1], -s[2]);
        let m = r.matrix() * q.matrix() * Matrix3::from_diagonal(&d) * q.matrix().transpose();
        prop_assert!(m.determinant() < 0.0);
        let p = nearest_rotation(&m).map_err(|e| TestCaseError::fail(e.to_string()))?;
        // With the flip the error is ~ε/(σ₂ − σ₃) ≤ 2e-13 for the gap ≥ 1e-3: 1e-11.
        prop_assert!(max_diff(p.matrix(), r.matrix()) < 1e-11);
    }

    #[test]
    fn noisy_rotation_projects_back(r in any_rotation(), noise in prop::array::uniform9(-1e-6..1e-6f64)) {
        let m = r.matrix() + Matrix3::from_column_slice(&noise);
        let p = nearest_rotation(&m).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let (o, d) = orthonormality_defect(p.matrix());
        prop_assert!(o < 1e-14 && d < 1e-14);
        // The projection moves at most ~‖noise‖ (≤ 3e-6 in Frobenius norm, entries 1e-6),
        // and is at least as close to M as R is.
        prop_assert!(max_diff(p.matrix(), r.matrix()) < 3e-6);
        prop_assert!((p.matrix() - m).norm() <= (r.matrix() - m).norm() + 1e-15);
        // And the checked constructor accepts the result at tight tolerance.
        prop_assert!(rotation_from_matrix(p.matrix(), 1e-14).is_ok());
        // ... but rejects the noisy matrix at a tolerance far below the noise's effect
        // (max |MᵀM − I| ~ 1e-6; below 1e-9 would need all nine draws to nearly cancel).
        let rejected = matches!(rotation_from_matrix(&m, 1e-9), Err(So3Error::NotOrthonormal { .. }));
        prop_assert!(rejected);
    }

    #[test]
    fn checked_constructor_accepts_rotations(r in any_rotation()) {
        // Uniform samples come from unit quaternions: orthonormal to a few ulps.
        let got = rotation_from_matrix(r.matrix(), 1e-12).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(got.matrix(), r.matrix()); // returned unchanged
    }

    #[test]
    fn checked_constructor_rejects_reflections(r in rotation()) {
        let m = -r.matrix();
        match rotation_from_matrix(&m, 1e-12) {
            // det = −1 up to ulps.
            Err(So3Error::Reflection { det }) => prop_assert!((det + 1.0).abs() < 1e-14),
            other => prop_assert!(false, "{other:?}"),
        }
        // The nearest rotation of a reflection is still a rotation.
        let p = nearest_rotation(&m).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!((p.matrix().determinant() - 1.0).abs() < 1e-14);
    }
}

#[test]
fn checked_constructor_rejects_non_orthonormal() {
    let mut m = Matrix3::identity();
    m[(0, 1)] = 1e-3;
    // MᵀM − I has off-diagonal entries 1e-3 and (1,1) entry 1e-6: the report is 1e-3.
    match rotation_from_matrix(&m, 1e-6) {
        Err(So3Error::NotOrthonormal {
            deviation,
            tolerance,
        }) => {
            assert!((deviation - 1e-3).abs() < 1e-15);
            assert_eq!(tolerance, 1e-6);
        }
        other => panic!("{other:?}"),
    }
    // Within a loose tolerance it is accepted as is.
    assert!(rotation_from_matrix(&m, 1e-2).is_ok());
    // A scaled rotation is not orthonormal either.
    assert!(matches!(
        rotation_from_matrix(&(Matrix3::identity() * 2.0), 1e-6),
        Err(So3Error::NotOrthonormal { .. })
    ));
    // The zero matrix: not orthonormal (checked before the determinant).
    assert!(matches!(
        rotation_from_matrix(&Matrix3::zeros(), 1e-6),
        Err(So3Error::NotOrthonormal { .. })
    ));
}

#[test]
fn non_finite_inputs_are_rejected() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let mut m = Matrix3::identity();
        m[(2, 1)] = bad;
        assert!(matches!(
            rotation_from_matrix(&m, 1e-6),
            Err(So3Error::NonFinite { what: "matrix" })
        ));
        assert!(matches!(
            nearest_rotation(&m),
            Err(So3Error::NonFinite { what: "matrix" })
        ));
        // A non-finite tolerance is rejected rather than silently accepting anything.
        assert!(matches!(
            rotation_from_matrix(&Matrix3::identity(), bad),
            Err(So3Error::NonFinite { what: "tolerance" })
        ));
    }
}

#[test]
fn nearest_rotation_of_extreme_scales() {
    // Scaling M does not change its polar factor; entries near f64::MAX must not
    // overflow inside the decomposition, and tiny ones must not underflow.
    let r = common::rotation_from_uniforms(0.3, 0.6, 0.9);
    for scale in [1e300, 1e-300, 1.0] {
        let p = nearest_rotation(&(r.matrix() * scale)).expect("finite input");
        assert!(max_diff(p.matrix(), r.matrix()) < 1e-14, "scale {scale:e}");
    }
    // Rank-deficient input: not unique, but the answer is a rotation.
    let p = nearest_rotation(&Matrix3::zeros()).expect("finite input");
    let (o, d) = orthonormality_defect(p.matrix());
    assert!(o < 1e-14 && d < 1e-14);
}
