//! `IntermediateAttitude`: `from_axis` (the controller's path, rates from dot products)
//! against an independent evaluation with derivative jets of unit vectors (`Jet3::normalize`,
//! `Jet3::cross`, as (5)–(7) are written), and `new` against `from_axis`.
mod common;

use common::*;
use nalgebra::Vector3;
use proptest::prelude::*;
use vtol_control::{ControlError, IntermediateAttitude, Jet3};

fn jet(range: f64) -> impl Strategy<Value = Jet3<f64>> {
    (vec3(range), vec3(range), vec3(range)).prop_map(|(a, b, c)| Jet3::new(a, b, c))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Outside the Remark 4 zone, `b3c = F/‖F‖`, `b2c = (b3c × b1d)/‖·‖`, `b1c = b2c × b3c`
    /// as jets give `ω_c = [b3cᵀḃ2c, b1cᵀḃ3c, b2cᵀḃ1c]` and
    /// `ω̇_c = [ḃ3cᵀḃ2c + b3cᵀb̈2c, ḃ1cᵀḃ3c + b1cᵀb̈3c, ḃ2cᵀḃ1c + b2cᵀb̈1c]` directly; the
    /// column jets must match too. Data of order 1–10 with ‖b3c × b1d‖ ≥ 0.1: the
    /// quotients amplify round-off by at most ~1e2, so 1e-11 (relative to 1 + the value)
    /// is ~500 ε of margin while any wrong term is O(1).
    #[test]
    fn from_axis_matches_unit_vector_jets(
        f in jet(10.0),
        heading in jet(1.0),
        ff in jet(10.0),
    ) {
        let Some(b3c) = f.normalize(1e-3) else { return Ok(()) };
        let Some(b2c) = b3c.unit.cross(&heading).normalize(0.1) else { return Ok(()) };
        let (b3c, b2c) = (b3c.unit, b2c.unit);
        let b1c = b2c.cross(&b3c);
        let omega = Vector3::new(b3c.value.dot(&b2c.dot), b1c.value.dot(&b3c.dot), b2c.value.dot(&b1c.dot));
        let omega_dot = Vector3::new(
            b3c.dot.dot(&b2c.dot) + b3c.value.dot(&b2c.ddot),
            b1c.dot.dot(&b3c.dot) + b1c.value.dot(&b3c.ddot),
            b2c.dot.dot(&b1c.dot) + b2c.value.dot(&b1c.ddot),
        );
        let r = f.value.norm();
        let n = f.value / r;
        let rc = IntermediateAttitude::from_axis(&f, r, n, n.dot(&f.dot), &heading, &ff).unwrap();
        prop_assert!(!rc.heading_fallback);
        let close = |a: Vector3<f64>, b: Vector3<f64>| (a - b).amax() <= 1e-11 * (1.0 + b.amax());
        prop_assert!(close(rc.omega_c, omega), "{:?} vs {omega:?}", rc.omega_c);
        prop_assert!(close(rc.omega_c_dot, omega_dot), "{:?} vs {omega_dot:?}", rc.omega_c_dot);
        for (got, want) in [(rc.b1c, b1c), (rc.b2c, b2c), (rc.b3c, b3c)] {
            prop_assert!(close(got.value, want.value) && close(got.dot, want.dot) && close(got.ddot, want.ddot),
                "{got:?} vs {want:?}");
        }
        prop_assert!(close(rc.rotation * Vector3::z(), b3c.value));
        // `new` from the unit jet is the same R_c (b2c does not depend on ‖F‖).
        let rc1 = IntermediateAttitude::new(b3c, &heading, &ff).unwrap();
        prop_assert!(close(rc1.omega_c, rc.omega_c) && close(rc1.omega_c_dot, rc.omega_c_dot));
        prop_assert!((rc1.rotation.matrix() - rc.rotation.matrix()).amax() < 1e-12);
    }
}

#[test]
fn from_axis_refuses_a_vanishing_or_non_finite_axis_norm() {
    let x = Jet3::constant(Vector3::z());
    let h = Jet3::constant(Vector3::x());
    for r in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            IntermediateAttitude::from_axis(&x, r, Vector3::z(), 0.0, &h, &x),
            Err(ControlError::VanishingVirtualControl { .. })
        ));
    }
    assert!(IntermediateAttitude::from_axis(&x, 1.0, Vector3::z(), 0.0, &h, &x).is_ok());
}
