//! The right-hand side of eq. (1).

mod common;

use common::{asymmetric, tumbling};
use nalgebra::Matrix3;
use nalgebra::Vector3;
use vtol_dynamics::{Inputs, VehicleParams, VehicleState, rhs, rhs_with_force};

#[test]
fn rhs_matches_eq_1_by_hand() {
    let p = asymmetric();
    let x = tumbling();
    let u = Inputs {
        thrust: 12.0,
        torque: Vector3::new(0.1, -0.05, 0.02),
    };
    let d = rhs(&p, &x, &u);
    let j = *p.inertia();
    let w = x.angular_velocity;
    // Independent evaluation: ṗ = v, v̇ = g e3 − (f/m) R e3, J ω̇ = Jω × ω + τ.
    assert_eq!(d.position_dot, x.velocity);
    let v_dot = Vector3::new(0.0, 0.0, 9.81) - x.attitude.matrix().column(2) * (12.0 / 1.7);
    assert!((d.velocity_dot - v_dot).norm() < 1e-13);
    let residual = j * d.angular_acceleration - ((j * w).cross(&w) + u.torque);
    assert!(residual.norm() < 1e-14, "{residual}");
    assert_eq!(d.body_rate, w);
}

#[test]
fn external_force_adds_force_over_mass() {
    let p = asymmetric();
    let x = tumbling();
    let u = Inputs {
        thrust: 5.0,
        torque: Vector3::zeros(),
    };
    let f = Vector3::new(1.7, -3.4, 0.85);
    let a = rhs(&p, &x, &u);
    let b = rhs_with_force(&p, &x, &u, &f);
    assert!((b.velocity_dot - a.velocity_dot - f / 1.7).norm() < 1e-14);
    assert_eq!(
        (a.position_dot, a.angular_acceleration),
        (b.position_dot, b.angular_acceleration)
    );
}

/// `VehicleState::is_finite` (the integrators' fast path for non-finite states): every one
/// of the 18 entries set to NaN, +∞ or −∞ must be caught, and huge finite entries must not
/// be.
#[test]
fn state_is_finite_checks_every_entry() {
    fn entries(x: &mut VehicleState<f64>) -> Vec<&mut f64> {
        let mut v: Vec<&mut f64> = Vec::new();
        v.extend(x.position.iter_mut());
        v.extend(x.velocity.iter_mut());
        v.extend(x.angular_velocity.iter_mut());
        v.extend(x.attitude.matrix_mut_unchecked().iter_mut());
        v
    }
    let x0 = tumbling();
    assert!(x0.is_finite());
    let n = entries(&mut x0.clone()).len();
    assert_eq!(n, 18);
    for i in 0..n {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut x = x0;
            *entries(&mut x).remove(i) = bad;
            assert!(!x.is_finite(), "entry {i} = {bad} not caught");
        }
    }
    let mut huge = x0;
    for e in entries(&mut huge) {
        *e = f64::MAX;
    }
    assert!(huge.is_finite());
}

proptest::proptest! {
    #![proptest_config(proptest::test_runner::Config::with_cases(256))]

    /// `inertia_mul` and `inertia_inv_mul` are `J v` and `J⁻¹ v`. For a diagonal `J`
    /// (3 products instead of 9) the result equals the full matrix product bit for bit:
    /// the skipped terms are exact zeros. For a full `J` the fallback is the product
    /// itself.
    #[test]
    fn inertia_products_match_the_matrices(
        d in proptest::array::uniform3(0.01f64..10.0),
        v in proptest::array::uniform3(-1e3f64..1e3),
        off in -0.2f64..0.2,
    ) {
        let v = Vector3::from(v);
        let diagonal = VehicleParams::new(
            2.0,
            Matrix3::from_diagonal(&Vector3::from(d)),
            9.81,
        )
        .unwrap();
        let (j, j_inv) = (*diagonal.inertia(), *diagonal.inertia_inv());
        // J⁻¹ of a diagonal J is diagonal to the bit, so the 3-product path is the one
        // taken (it requires both J and J⁻¹ to be diagonal).
        for (r, c) in [(0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1)] {
            proptest::prop_assert_eq!(j_inv[(r, c)], 0.0);
        }
        proptest::prop_assert_eq!(diagonal.inertia_mul(&v), j * v);
        proptest::prop_assert_eq!(diagonal.inertia_inv_mul(&v), j_inv * v);
        // A full J: the diagonal plus 0.5 keeps it positive definite with |off| ≤ 0.2.
        let mut full = Matrix3::from_diagonal(&Vector3::from(d).add_scalar(0.5));
        full[(0, 1)] = off;
        full[(1, 0)] = off;
        let p = VehicleParams::new(2.0, full, 9.81).unwrap();
        proptest::prop_assert_eq!(p.inertia_mul(&v), full * v);
        proptest::prop_assert_eq!(p.inertia_inv_mul(&v), *p.inertia_inv() * v);
    }
}
