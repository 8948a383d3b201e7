//! A nearly singular inertia (λ_min / λ_max below `MIN_INERTIA_EIGEN_RATIO`) is refused by
//! `VehicleParams::new`, naming `inertia` and the limit, at every scale and orientation;
//! one above the limit is accepted with `J J⁻¹ = I`.

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use vtol_dynamics::{DynamicsError, MIN_INERTIA_EIGEN_RATIO, VehicleParams};

/// `s · Q diag(1, r, mid) Qᵀ`: eigenvalues `s`, `s r`, `s mid` with `r ≤ mid ≤ 1`.
fn inertia(s: f64, r: f64, mid: f64, axis: [f64; 3]) -> Matrix3<f64> {
    let q = *Rotation3::new(Vector3::from(axis)).matrix();
    let d = Matrix3::from_diagonal(&Vector3::new(1.0, r, mid.max(r)));
    let j = q * d * q.transpose() * s;
    // Symmetric to the bit (the product is symmetric only to rounding).
    (j + j.transpose()) * 0.5
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Refused iff the ratio is below the limit (away from the limit by 1 %: the computed
    /// eigenvalues of a rotated J carry a relative error ~1e-16 · cond ≤ 1e-4 here).
    #[test]
    fn refused_exactly_when_nearly_singular(
        scale_exp in -100.0..100.0f64,
        r_exp in -12.0..0.0f64,
        mid in 0.0..1.0f64,
        axis in prop::array::uniform3(-3.0..3.0f64),
    ) {
        let r = 10f64.powf(r_exp);
        prop_assume!((r / MIN_INERTIA_EIGEN_RATIO).ln().abs() > 0.01);
        let j = inertia(10f64.powf(scale_exp), r, mid, axis);
        match VehicleParams::new(2.0, j, 9.81) {
            Ok(p) => {
                prop_assert!(r > MIN_INERTIA_EIGEN_RATIO, "accepted at ratio {r:e}");
                // cond ≤ 1e6: J J⁻¹ = I to 1e-6 (1e-16 rounding times the condition).
                prop_assert!((j * p.inertia_inv() - Matrix3::identity()).amax() < 1e-6);
            }
            Err(DynamicsError::InvalidParameter { field, reason, .. }) => {
                prop_assert_eq!(field, "inertia");
                prop_assert!(r < MIN_INERTIA_EIGEN_RATIO, "refused at ratio {r:e}: {reason}");
            }
            Err(e) => prop_assert!(false, "unexpected {e}"),
        }
    }
}

#[test]
fn the_message_names_the_limit_and_the_ratio() {
    let j = Matrix3::from_diagonal(&Vector3::new(1.0, 1e-8, 0.5));
    let e = VehicleParams::new(2.0, j, 9.81).expect_err("nearly singular");
    let text = e.to_string();
    assert!(text.contains("`inertia`"), "{text}");
    // The message's limit is the constant's value.
    assert!(
        text.contains(&format!(
            "MIN_INERTIA_EIGEN_RATIO = {MIN_INERTIA_EIGEN_RATIO:e}"
        )),
        "{text}"
    );
    match e {
        DynamicsError::InvalidParameter { value, .. } => {
            assert!((value - 1e-8).abs() < 1e-20, "ratio {value}")
        }
        other => panic!("{other}"),
    }
    // Just above the limit: accepted.
    let j = Matrix3::from_diagonal(&Vector3::new(1.0, 2e-6, 0.5));
    VehicleParams::new(2.0, j, 9.81).expect("ratio 2e-6");
}
