//! `AnyLaw` forwards every `TrackingLaw` method to the law it holds, bit for bit: the
//! paper's controller with the hybrid heading (so that a forgotten `select_heading` or
//! `evaluate_law_with`, which would fall back to the trait's defaults, shows) and both
//! feedbacks of the Lee law; and evaluating it allocates nothing.

use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use vtol_control::{
    AnyLaw, AnyOutput, Controller, Gains, HeadingMode, HeadingReference, HeadingState,
    HybridHeading, LeeController, LeeFeedback, LeeGains, TrackingLaw, TrackingReference,
};
use vtol_dynamics::{LeaderInputs, VehicleParams, VehicleState};

#[global_allocator]
static GLOBAL: vtol_testkit::CountingAllocator = vtol_testkit::CountingAllocator;

fn peng() -> Controller<f64> {
    Controller::new(VehicleParams::paper(), Gains::paper(), 43.3)
        .unwrap()
        .with_heading(HeadingMode::Hybrid(HybridHeading::default()))
        .unwrap()
}

fn lee(feedback: LeeFeedback) -> LeeController<f64> {
    let p = VehicleParams::paper();
    LeeController::new(p, LeeGains::lee2010(p.mass()))
        .unwrap()
        .with_feedback(feedback)
}

fn reference(yaw: f64) -> TrackingReference<f64> {
    let leader = VehicleState::at_rest(Vector3::zeros(), vtol_so3::from_euler(0.0, 0.0, yaw));
    let inputs = LeaderInputs {
        thrust: 43.3,
        thrust_dot: 0.2,
        thrust_ddot: -0.1,
        torque: Vector3::new(1e-3, -2e-3, 1e-3),
    };
    TrackingReference::from_leader(&VehicleParams::paper(), &leader, &inputs)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn forwards_every_method(
        p in prop::array::uniform3(-5.0f64..5.0),
        v in prop::array::uniform3(-2.0f64..2.0),
        // Attitudes within 0.87 rad of identity and |yaw| < 1 keep the attitude error below
        // 107°, under the synergistic jump's 150° (heading.rs): there `evaluate_law`, which
        // selects from the primary, keeps the primary, so the held non-primary differs.
        u in prop::array::uniform3(-0.5f64..0.5),
        w in prop::array::uniform3(-1.0f64..1.0),
        yaw in -1.0f64..1.0,
        k in 1usize..6,
    ) {
        let s = VehicleState {
            position: Vector3::from(p),
            velocity: Vector3::from(v),
            attitude: vtol_so3::exp(&Vector3::from(u)),
            angular_velocity: Vector3::from(w),
        };
        let r = reference(yaw);
        let prev = HeadingState { active: HeadingReference::ALL[k], switches: 2 };
        let c = peng();
        let any = AnyLaw::from(c);
        prop_assert_eq!(TrackingLaw::params(&any), Controller::params(&c));
        prop_assert_eq!(any.evaluate_law(&s, &r), c.evaluate_law(&s, &r));
        prop_assert_eq!(any.select_heading(&s, &r, prev), c.select_heading(&s, &r, prev));
        prop_assert_eq!(any.evaluate_law_with(&s, &r, prev), c.evaluate_law_with(&s, &r, prev));
        prop_assert_eq!(any.evaluate_with(&s, &r, prev).unwrap(), AnyOutput::Peng(c.evaluate_with(&s, &r, prev).unwrap()));
        // The hybrid heading really is exercised: a non-primary heading changes the output
        // (a forwarding to the trait's default `evaluate_law_with` would not).
        prop_assert_ne!(c.evaluate_law_with(&s, &r, prev), c.evaluate_law(&s, &r));
        for fb in [LeeFeedback::Linear, LeeFeedback::Saturated] {
            let l = lee(fb);
            let any = AnyLaw::from(l);
            prop_assert_eq!(any.evaluate_law(&s, &r), l.evaluate_law(&s, &r));
            prop_assert_eq!(any.select_heading(&s, &r, prev), Ok(prev));
            prop_assert_eq!(any.evaluate_law_with(&s, &r, prev), l.evaluate_law(&s, &r));
            let out = any.evaluate(&s, &r).unwrap();
            prop_assert_eq!(out, AnyOutput::Lee(l.evaluate(&s, &r).unwrap()));
            prop_assert_eq!(out.law(), l.evaluate_law(&s, &r).unwrap());
        }
    }
}

/// `select_heading` is forwarded: from a non-primary state at a nominal attitude the
/// paper's hybrid selection moves (returns towards `b1d`), which the default would not.
#[test]
fn select_heading_is_the_controllers() {
    let s = VehicleState::at_rest(Vector3::new(1.0, 2.0, -1.0), Rotation3::identity());
    let r = reference(0.3);
    let prev = HeadingState {
        active: HeadingReference::ALL[1],
        switches: 2,
    };
    let any = AnyLaw::from(peng());
    let next = any.select_heading(&s, &r, prev).unwrap();
    assert_eq!(next, peng().select_heading(&s, &r, prev).unwrap());
    assert_ne!(next, prev);
}

#[test]
fn evaluating_allocates_nothing() {
    let laws = [
        AnyLaw::from(peng()),
        AnyLaw::from(lee(LeeFeedback::Linear)),
        AnyLaw::from(lee(LeeFeedback::Saturated)),
    ];
    let mut s = VehicleState::at_rest(
        Vector3::new(3.0, -4.0, 5.0),
        vtol_so3::from_euler(0.3, 0.2, -0.5),
    );
    let r = reference(1.0);
    let mut acc = 0.0;
    let ((), n) = vtol_testkit::allocations_during(|| {
        for k in 0..300 {
            s.position.x = k as f64 * 0.01;
            for law in &laws {
                acc += law.evaluate_law(&s, &r).unwrap().inputs.thrust;
                acc += law.evaluate(&s, &r).unwrap().law().thrust_dot;
            }
        }
    });
    assert!(acc.is_finite() && acc != 0.0);
    assert_eq!(n, 0, "AnyLaw allocated");
}
