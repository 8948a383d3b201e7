//! The closed-form `Ω_d`, `Ω̇_d`, `ḟ`, `f̈` of the Lee 2010 law against central finite
//! differences of `R_d`, `Ω_d`, `f`, `ḟ` along short closed-loop trajectories (the
//! derivatives are taken along the true dynamics, so only a flown trajectory checks them).
mod lee_common;

use lee_common::*;
use nalgebra::Vector3;
use proptest::prelude::*;
use vtol_dynamics::VehicleState;

/// Step of the differences; Richardson extrapolation of h and 2h, `(4 D_h − D_2h)/3`,
/// leaves an `O(h⁴)` truncation error and `~ε‖·‖/h ≈ 1e-11` relative round-off. RK4's
/// local error `O(h⁵)` on the flown trajectory is far below that. Tolerance 1e-6 relative
/// (scaled by `1 + ‖·‖`): measured errors are ≤ 3e-11 (see the printed worst case).
/// Mutation check: dropping `(f/m) ḃ3` from `ë_v` in the law makes both tests fail
/// (`Ω̇_d` errors 1.4e-3 on the helix, 2.2 upside down).
const H: f64 = 2.5e-5;
const TOL: f64 = 1e-6;

fn check(
    s0: VehicleState<f64>,
    t0: f64,
    reference: fn(f64) -> vtol_control::TrackingReference<f64>,
) -> [f64; 4] {
    let mut outs = Vec::new();
    fly(
        &lee_controller(),
        |t| reference(t0 + t),
        s0,
        H,
        12,
        |_, _, o| outs.push(*o),
    )
    .unwrap();
    fd_errors(&outs, H)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Along Lee 2010's helix (case 1), from random states and times.
    #[test]
    fn rates_match_finite_differences_on_the_helix(
        p in prop::array::uniform3(-3.0f64..3.0),
        v in prop::array::uniform3(-3.0f64..3.0),
        u in prop::array::uniform3(-1.8f64..1.8),
        w in prop::array::uniform3(-3.0f64..3.0),
        t0 in 0.0f64..4.0,
    ) {
        let s0 = VehicleState {
            position: Vector3::from(p),
            velocity: Vector3::from(v),
            attitude: vtol_so3::exp(&Vector3::from(u)),
            angular_velocity: Vector3::from(w),
        };
        let e = check(s0, t0, case1_reference);
        for (name, e) in ["Omega_d", "Omega_d_dot", "f_dot", "f_ddot"].iter().zip(e) {
            prop_assert!(e < TOL, "{name} error {e:e}");
        }
    }
}

/// The upside-down start of case 2, where the thrust is negative and `R_d` turns fast.
#[test]
fn rates_match_finite_differences_upside_down() {
    let mut s0 = VehicleState::at_rest(Vector3::new(0.3, -0.2, 0.1), case2_initial_attitude());
    s0.angular_velocity = Vector3::new(0.5, -1.0, 2.0);
    let e = check(s0, 0.0, case2_reference);
    println!("upside down: worst relative errors {e:?}");
    for (name, e) in ["Omega_d", "Omega_d_dot", "f_dot", "f_ddot"].iter().zip(e) {
        assert!(e < TOL, "{name} error {e:e}");
    }
}
