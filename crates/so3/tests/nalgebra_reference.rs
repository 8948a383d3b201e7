//! Agreement with nalgebra's `Rotation3::from_scaled_axis` / `scaled_axis` as an
//! independent reference, away from π (and, for `scaled_axis`, away from 0).

mod common;

use core::f64::consts::PI;

use common::*;
use nalgebra::Rotation3;
use proptest::prelude::*;
use vtol_so3::{exp, log};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn exp_matches_from_scaled_axis(w in prop_oneof![generic_vector(), near_zero_vector(),
                                                     rotation_vector(0.0..1e-4), near_pi_vector()]) {
        // (0..1e-4 is the whole Taylor branch of exp.)
        // Both are Rodrigues' formula with differently rounded coefficients: a few ulps.
        let na = Rotation3::from_scaled_axis(w);
        prop_assert!(max_diff(exp(&w).matrix(), na.matrix()) < 1e-15 * 4.0);
    }

    #[test]
    fn log_matches_scaled_axis(r in rotation()) {
        // nalgebra's angle is acos((tr R − 1)/2): its error is ~ε / sin θ, so compare only
        // for θ ∈ [1e-3, π − 1e-3], where that is ≤ 2e-13; 1e-11 leaves margin.
        let theta = vtol_so3::angle(&r);
        prop_assume!((1e-3..PI - 1e-3).contains(&theta));
        prop_assert!((log(&r) - r.scaled_axis()).amax() < 1e-11);
    }
}
