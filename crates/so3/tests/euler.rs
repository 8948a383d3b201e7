//! Euler Z-Y-X angles (eq. (8)): round trips, gimbal lock, independent references.

mod common;

use core::f64::consts::{FRAC_PI_2, PI};

use common::*;
use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use vtol_so3::{exp, from_euler, is_gimbal_lock, to_euler};

/// Pitch at least 1e-3 rad from ±π/2: roll/yaw are then read from entries ≥ 1e-3, so the
/// angles are accurate to ~ε/1e-3 ≈ 2e-13; 1e-11 leaves margin.
const ANGLE_TOL: f64 = 1e-11;
/// `from_euler ∘ to_euler` reproduces R to a few ulps (the roll is read after removing the
/// yaw, so no 1/cos θ amplification): 1e-14.
const MATRIX_TOL: f64 = 1e-14;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn matches_eq_8_and_nalgebra(phi in -PI..PI, theta in -FRAC_PI_2..FRAC_PI_2, psi in -PI..PI) {
        let r = from_euler(phi, theta, psi);
        // Independent references: exp(ψ e3) exp(θ e2) exp(φ e1), and nalgebra's
        // roll-pitch-yaw constructor (same Z-Y-X convention). A few ulps each.
        let reference = exp(&(Vector3::z() * psi)) * exp(&(Vector3::y() * theta))
            * exp(&(Vector3::x() * phi));
        prop_assert!(max_diff(r.matrix(), reference.matrix()) < MATRIX_TOL);
        let na = Rotation3::from_euler_angles(phi, theta, psi);
        prop_assert!(max_diff(r.matrix(), na.matrix()) < MATRIX_TOL);
        let (o, d) = orthonormality_defect(r.matrix());
        prop_assert!(o < 1e-14 && d < 1e-14);
    }

    #[test]
    fn angles_round_trip_away_from_lock(phi in -PI..PI, theta in -(FRAC_PI_2 - 1e-3)..(FRAC_PI_2 - 1e-3),
                                        psi in -PI..PI) {
        let e = to_euler(&from_euler(phi, theta, psi));
        prop_assert!(angle_diff(e.x, phi) < ANGLE_TOL, "phi {} vs {}", e.x, phi);
        prop_assert!((e.y - theta).abs() < ANGLE_TOL);
        prop_assert!(angle_diff(e.z, psi) < ANGLE_TOL);
    }

    #[test]
    fn matrix_round_trip(r in any_rotation()) {
        let e = to_euler(&r);
        prop_assert!(e.x.abs() <= PI && e.z.abs() <= PI && e.y.abs() <= FRAC_PI_2);
        prop_assert!(max_diff(from_euler(e.x, e.y, e.z).matrix(), r.matrix()) < MATRIX_TOL);
    }

    #[test]
    fn matrix_round_trip_near_lock(phi in -PI..PI, delta in 0.0..1e-8f64, up in any::<bool>(),
                                   psi in -PI..PI) {
        // Pitch within 1e-8 of ±π/2 (exact lock at δ = 0): roll and yaw are individually
        // ill-conditioned there, but their composition must be reproduced.
        let theta = if up { FRAC_PI_2 - delta } else { delta - FRAC_PI_2 };
        let r = from_euler(phi, theta, psi);
        let e = to_euler(&r);
        prop_assert!(max_diff(from_euler(e.x, e.y, e.z).matrix(), r.matrix()) < MATRIX_TOL);
        // Pitch is read from R₃₁ and ‖(R₁₁, R₂₁)‖ by atan2: ulps.
        prop_assert!((e.y - theta).abs() < 1e-15);
    }

    #[test]
    fn defined_answer_at_gimbal_lock(phi in -PI..PI, psi in -PI..PI, up in any::<bool>()) {
        let theta = if up { FRAC_PI_2 } else { -FRAC_PI_2 };
        let r = from_euler(phi, theta, psi);
        prop_assert!(is_gimbal_lock(&r));
        let e = to_euler(&r);
        // The documented answer: φ = 0, θ = ±π/2, ψ = ψ ∓ φ (the only defined combination).
        // φ is zero up to the residual cos θ ≈ 6e-17 of the rounded π/2: 1e-15.
        prop_assert!(e.x.abs() < 1e-15, "phi {}", e.x);
        prop_assert!((e.y - theta).abs() < 1e-15);
        let expected = if up { psi - phi } else { psi + phi };
        prop_assert!(angle_diff(e.z, expected) < 1e-14, "psi {} vs {}", e.z, expected);
        prop_assert!(max_diff(from_euler(e.x, e.y, e.z).matrix(), r.matrix()) < MATRIX_TOL);
    }

    #[test]
    fn not_locked_off_vertical(r in rotation()) {
        // A uniform rotation has |cos θ| < 4ε with probability ~1e-15.
        let e = to_euler(&r);
        prop_assert_eq!(is_gimbal_lock(&r), e.y.cos() < 4.0 * f64::EPSILON);
    }
}
