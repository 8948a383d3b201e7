//! Geodesic (eq. (27)'s step) and geodesic distance.

mod common;

use core::f64::consts::PI;

use common::*;
use nalgebra::Rotation3;
use proptest::prelude::*;
use vtol_so3::{distance, exp, geodesic, log};

/// Second endpoint: generic, within 1e-8 of `a`, and (almost) antipodal to `a`.
fn pair() -> impl Strategy<Value = (Rotation3<f64>, Rotation3<f64>)> {
    (rotation(), any_rotation()).prop_map(|(a, d)| (a, a * d))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn endpoints((a, b) in pair()) {
        // λ = 0: a · exp(0) = a exactly (exp(0) = I, products with exact 0/1).
        prop_assert!(max_diff(geodesic(&a, &b, 0.0).matrix(), a.matrix()) < 1e-15);
        // λ = 1: a · exp(log(aᵀb)) = b up to the exp∘log round trip (1e-12 near π, see
        // exp_log.rs) plus two products.
        prop_assert!(max_diff(geodesic(&a, &b, 1.0).matrix(), b.matrix()) < 1e-12);
    }

    #[test]
    fn distance_scales_with_lambda((a, b) in pair(), lambda in 0.0..=1.0f64) {
        let g = geodesic(&a, &b, lambda);
        let d = distance(&a, &b);
        // Angles from atan2 are accurate to ulps of π absolute; products add a few ulps.
        prop_assert!((distance(&a, &g) - lambda * d).abs() < 1e-13);
        // ... and g lies on the geodesic: the rest of the way is (1 − λ) d.
        prop_assert!((distance(&g, &b) - (1.0 - lambda) * d).abs() < 1e-13);
        let (o, det) = orthonormality_defect(g.matrix());
        // A product of two rotations each a few ulps from orthonormal.
        prop_assert!(o < 1e-14 && det < 1e-14);
    }

    #[test]
    fn distance_is_a_metric((a, b) in pair(), c in rotation()) {
        let d = distance(&a, &b);
        prop_assert!((0.0..=PI).contains(&d));
        // Bi-invariance and symmetry: transposes and products are exact up to ulps.
        prop_assert!((distance(&b, &a) - d).abs() < 1e-13);
        prop_assert!((distance(&(c * a), &(c * b)) - d).abs() < 1e-13);
        prop_assert!((distance(&(a * c), &(b * c)) - d).abs() < 1e-13);
        prop_assert!(distance(&a, &c) <= distance(&a, &b) + distance(&b, &c) + 1e-13);
        prop_assert!(distance(&a, &a) < 1e-15);
        // It is the norm of the relative log (independent formula through log).
        prop_assert!((log(&(a.transpose() * b)).norm() - d).abs() < 1e-13);
    }

    #[test]
    fn geodesic_is_one_parameter_subgroup(a in rotation(), w in generic_vector(),
                                          lambda in 0.0..=1.0f64) {
        // With b = a exp(ω), ‖ω‖ < π: geodesic(a, b, λ) = a exp(λ ω) (eq. (27)'s step).
        let b = a * exp(&w);
        let g = geodesic(&a, &b, lambda);
        prop_assert!(max_diff(g.matrix(), (a * exp(&(w * lambda))).matrix()) < 1e-13);
    }
}
