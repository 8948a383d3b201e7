//! Every public constructor and entry point of vtol-dynamics refuses non-finite,
//! out-of-range and non-rotation inputs with a typed error naming the field, and no step
//! returns `Ok` with a non-finite state.

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use vtol_dynamics::{
    AdaptiveStepper, DynamicsError, Inputs, MIN_INERTIA_EIGEN_RATIO, Method, VehicleParams,
    VehicleState, step_zoh,
};

fn field_of(e: &DynamicsError) -> &'static str {
    match e {
        DynamicsError::InvalidParameter { field, .. } => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

fn paper_inertia() -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.3))
}

/// Non-finite, zero, negative and reciprocal-overflowing values.
fn bad_scalar() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-0.0),
        Just(5e-324),
        Just(1e-310),
        -1e300..0.0f64,
    ]
}

/// Any finite magnitude, log-uniform.
fn magnitude() -> impl Strategy<Value = f64> {
    (-300.0..300.0f64).prop_map(|k| 10f64.powf(k))
}

/// The paper's vehicle in `attitude`, with body rates `omega`.
fn state(attitude: Matrix3<f64>, omega: Vector3<f64>) -> VehicleState<f64> {
    VehicleState {
        position: Vector3::new(1.0, -2.0, 3.0),
        velocity: Vector3::new(0.5, 0.0, -0.5),
        attitude: Rotation3::from_matrix_unchecked(attitude),
        angular_velocity: omega,
    }
}

const HOVER: Inputs<f64> = Inputs {
    thrust: 43.4,
    torque: Vector3::new(0.0, 0.0, 0.0),
};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn params_refuse_bad_mass(m in bad_scalar()) {
        let e = VehicleParams::new(m, paper_inertia(), 10.0).unwrap_err();
        prop_assert_eq!(field_of(&e), "mass");
    }

    /// A subnormal or zero or non-finite diagonal entry (the infinite-inverse
    /// example is the subnormal one) is refused and blamed on `inertia`.
    #[test]
    fn params_refuse_bad_inertia_entry(x in bad_scalar(), i in 0..3usize) {
        let mut j = paper_inertia();
        j[(i, i)] = x;
        let e = VehicleParams::new(4.34, j, 10.0).unwrap_err();
        prop_assert_eq!(field_of(&e), "inertia");
    }

    #[test]
    fn params_refuse_bad_gravity(g in prop_oneof![Just(f64::NAN), Just(f64::INFINITY),
                                                  Just(f64::NEG_INFINITY)]) {
        let e = VehicleParams::new(4.34, paper_inertia(), g).unwrap_err();
        prop_assert_eq!(field_of(&e), "gravity");
    }

    /// Every accepted parameter set has a finite `J⁻¹` with `J J⁻¹ = I` (to the
    /// conditioning, ≤ 1e6 here: 1e-9) and a finite `1/m`, over all magnitudes.
    #[test]
    fn params_accepted_have_finite_inverses(m in magnitude(), d in prop::array::uniform3(magnitude())) {
        let j = Matrix3::from_diagonal(&Vector3::from(d));
        match VehicleParams::new(m, j, 10.0) {
            Ok(p) => {
                prop_assert!(p.inertia_inv().iter().all(|x| x.is_finite()));
                prop_assert!((1.0 / p.mass()).is_finite());
                let scale = d.iter().cloned().fold(0.0, f64::max) / d.iter().cloned().fold(f64::MAX, f64::min);
                if scale < 1e6 {
                    prop_assert!((j * p.inertia_inv() - Matrix3::identity()).amax() < 1e-9);
                }
            }
            Err(e) => {
                // Refused only where an inverse really overflows or J is nearly singular.
                let f = field_of(&e);
                let ratio = d.iter().cloned().fold(f64::MAX, f64::min)
                    / d.iter().cloned().fold(0.0, f64::max);
                prop_assert!(
                    (f == "mass" && !(1.0 / m).is_finite())
                        || (f == "inertia" && d.iter().any(|x| !(1.0 / x).is_finite()))
                        || (f == "inertia" && ratio < MIN_INERTIA_EIGEN_RATIO),
                    "{e} for m {m:e}, J {d:?}");
            }
        }
    }

    /// A matrix that is not a rotation — scaled, sheared, or a reflection — is refused
    /// by the public steps, naming `state.attitude`; the same attitude re-orthonormalised
    /// steps fine.
    #[test]
    fn steps_refuse_non_rotations(kind in 0..3usize, size in -8.0..0.0f64,
                                  axis in prop::array::uniform3(-1.0..1.0f64)) {
        let r = *Rotation3::new(Vector3::from(axis)).matrix();
        let eps = 10f64.powf(size).max(1e-6);
        let bad = match kind {
            0 => r * (1.0 + eps),
            1 => r * Matrix3::new(1.0, eps, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
            _ => r * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)),
        };
        let params = VehicleParams::<f64>::paper();
        let zero = Vector3::zeros();
        for result in [
            step_zoh(Method::Rk4, &params, &state(bad, zero), 0.01, &HOVER).map(|_| ()),
            AdaptiveStepper::new(1e-9, 1e-9, 1e-6, 0.01).unwrap()
                .step_zoh(&params, &state(bad, zero), 0.01, &HOVER).map(|_| ()),
        ] {
            match result {
                Err(DynamicsError::NotRotation { what, .. }) => prop_assert_eq!(what, "state.attitude"),
                other => prop_assert!(false, "kind {kind}: {other:?}"),
            }
        }
        prop_assert!(step_zoh(Method::Rk4, &params, &state(r, zero), 0.01, &HOVER).is_ok());
    }

    /// No `Ok` with a non-finite state: log-uniform rates, thrusts and torques up to 1e300
    /// either step to a finite state or are refused.
    #[test]
    fn no_ok_with_non_finite_state(w in magnitude(), f in magnitude(), tau in magnitude(),
                                   dt in (-6.0..2.0f64).prop_map(|k| 10f64.powf(k)),
                                   axis in prop::array::uniform3(-1.0..1.0f64)) {
        let params = VehicleParams::<f64>::paper();
        let n = Vector3::from(axis).normalize();
        let inputs = Inputs { thrust: f, torque: n * tau };
        let s = state(Matrix3::identity(), n * w);
        for method in [Method::LieEuler, Method::Rk4] {
            if let Ok(next) = step_zoh(method, &params, &s, dt, &inputs) {
                prop_assert!(next.is_finite(), "{method:?}: {next:?}");
            }
        }
        let adaptive = AdaptiveStepper::new(1e-6, 1e-6, 1e-9, 1.0).unwrap();
        if let Ok(next) = adaptive.step_zoh(&params, &s, dt, &inputs) {
            prop_assert!(next.state.is_finite(), "adaptive: {next:?}");
        }
    }
}

/// Just inside the tolerance (integrator drift is far below it) passes.
#[test]
fn step_accepts_drifted_rotations() {
    let params = VehicleParams::<f64>::paper();
    let r = *Rotation3::new(Vector3::new(0.3, -0.2, 1.0)).matrix() * (1.0 + 1e-10);
    assert!(
        step_zoh(
            Method::Rk4,
            &params,
            &state(r, Vector3::zeros()),
            0.01,
            &HOVER
        )
        .is_ok()
    );
}

/// The example: a subnormal inertia entry used to give an infinite `J⁻¹`.
#[test]
fn subnormal_inertia_is_refused() {
    let j = Matrix3::from_diagonal(&Vector3::new(0.1, 1e-310, 0.3));
    let e = VehicleParams::new(4.34, j, 10.0).unwrap_err();
    assert_eq!(field_of(&e), "inertia");
    assert!(e.to_string().contains("inertia"), "{e}");
}
