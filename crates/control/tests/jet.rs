//! The jet helpers' derivatives against central differences of their values along smooth
//! analytic curves (h = 1e-4, O(h²) truncation ≈ 1e-8 relative; tolerance 1e-6).
use nalgebra::Vector3;
use proptest::prelude::*;
use vtol_control::Jet3;

/// `x(t) = a + b sin(ω t) + c t²`, with exact derivatives.
fn curve(a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, w: f64, t: f64) -> Jet3<f64> {
    let (s, co) = (w * t).sin_cos();
    Jet3::new(
        a + b * s + c * t * t,
        b * (w * co) + c * (2.0 * t),
        -b * (w * w * s) + c * 2.0,
    )
}

fn check(f: impl Fn(f64) -> Jet3<f64>) -> Result<(), TestCaseError> {
    let h = 1e-4;
    let (m, z, p) = (f(-h), f(0.0), f(h));
    let fd1 = (p.value - m.value) / (2.0 * h);
    let fd2 = (p.dot - m.dot) / (2.0 * h);
    prop_assert!(
        (fd1 - z.dot).norm() <= 1e-6 * (1.0 + z.dot.norm()),
        "{fd1:?} vs {:?}",
        z.dot
    );
    prop_assert!(
        (fd2 - z.ddot).norm() <= 1e-6 * (1.0 + z.ddot.norm()),
        "{fd2:?} vs {:?}",
        z.ddot
    );
    Ok(())
}

fn v(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-r..r).prop_map(Vector3::from)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn jet_operations_have_exact_derivatives(
        a in v(3.0), b in v(1.0), c in v(0.5), w in 0.1f64..3.0,
        a2 in v(3.0), b2 in v(1.0), c2 in v(0.5), w2 in 0.1f64..3.0,
    ) {
        let x = |t| curve(a, b, c, w, t);
        let y = |t| curve(a2, b2, c2, w2, t);
        prop_assume!(a.norm() > 1.5 * (b.norm() + 1.0)); // keep ‖x‖ away from 0 near t = 0
        check(|t| x(t).cross(&y(t)))?;
        check(|t| x(t).saturate())?;
        check(|t| x(t).normalize(1e-9).unwrap().unit)?;
        check(|t| y(t).scale(&x(t).dot_product(&y(t))))?;
        check(|t| x(t) + y(t) * 2.0 - (-x(t)))?;
        // The norm's derivatives, and ‖n‖ = 1.
        let n = |t: f64| x(t).normalize(1e-9).unwrap().norm;
        let h = 1e-4;
        let (m, z, p) = (n(-h), n(0.0), n(h));
        prop_assert!(((p.value - m.value) / (2.0 * h) - z.dot).abs() <= 1e-6 * (1.0 + z.dot.abs()));
        prop_assert!(((p.dot - m.dot) / (2.0 * h) - z.ddot).abs() <= 1e-6 * (1.0 + z.ddot.abs()));
        prop_assert!((x(0.0).normalize(1e-9).unwrap().unit.value.norm() - 1.0).abs() < 1e-15);
        // σ(x) = x/√(1 + xᵀx) is bounded by 1.
        prop_assert!(x(0.0).saturate().value.norm() < 1.0);
    }
}

#[test]
fn normalize_refuses_small_vectors() {
    let j = Jet3::constant(Vector3::new(1e-12, 0.0, 0.0));
    assert!(j.normalize(1e-9).is_none());
    assert!(
        Jet3::constant(Vector3::new(f64::NAN, 0.0, 0.0))
            .normalize(1e-9)
            .is_none()
    );
    assert!(j.normalize(0.0).is_some());
}
