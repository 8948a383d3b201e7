//! The hybrid heading's synergistic jump (`vtol_control::heading`, "Synergy"): above the
//! threshold angle `θ_s` the active reference's `V_R/ᾱ1` (19) is within `κ` of every
//! admissible reference's, a jump never raises `V_R`, and below `θ_s` the selection is the
//! margin rule's alone.
mod common;

use common::*;
use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use vtol_control::heading::margin;
use vtol_control::{
    ControlError, Controller, HeadingMode, HeadingReference, HeadingState, HybridHeading,
    TrackingReference,
};
use vtol_dynamics::VehicleState;

fn hybrid() -> Controller<f64> {
    controller()
        .with_heading(HeadingMode::Hybrid(HybridHeading::default()))
        .unwrap()
}

/// The candidate `k`'s heading vector `±b1d, ±n, ±m` (`n ∝ a_ff × b1d`, `m = b1d × n`),
/// written out from the module docs.
fn candidate(reference: &TrackingReference<f64>, k: HeadingReference) -> Vector3<f64> {
    let b1d = reference.heading;
    let n = reference.feedforward.cross(&b1d).normalize();
    let m = b1d.cross(&n);
    match k {
        HeadingReference::B1d => b1d,
        HeadingReference::MinusB1d => -b1d,
        HeadingReference::N => n,
        HeadingReference::MinusN => -n,
        HeadingReference::M => m,
        HeadingReference::MinusM => -m,
    }
}

/// `(θ, V_R/ᾱ1)` of the law with `k` held: the angle of `E = R_cᵀR` and (19) scaled.
fn evaluate(
    law: &Controller<f64>,
    state: &VehicleState<f64>,
    reference: &TrackingReference<f64>,
    k: HeadingReference,
) -> Option<(f64, f64)> {
    let held = HeadingState {
        active: k,
        switches: 0,
    };
    let out = law.evaluate_with(state, reference, held).ok()?;
    let d = out.diagnostics;
    Some((d.attitude_error.angle(), d.v_r / law.gains().alpha1))
}

static ABOVE: AtomicUsize = AtomicUsize::new(0);
static JUMPED: AtomicUsize = AtomicUsize::new(0);
const CASES: u32 = 512;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    /// Random states (any attitude, rates up to 3 rad/s) against random references
    /// (feed-forward 9–12 m/s² in any direction, any heading rates), from every logic state:
    /// - the selection never has a higher `V_R` than the margin rule's choice alone;
    /// - it is that choice, unchanged, whenever that choice's error is `≤ θ_s`;
    /// - above `θ_s` the chosen reference's `V_R/ᾱ1` exceeds no admissible reference's
    ///   by more than `κ` (the invariant of the module docs).
    #[test]
    fn synergy_invariant(
        state in state(30.0, 3.0, 3.0),
        ff_dir in vec3(1.0).prop_filter_map("non-zero", |v| v.try_normalize(1e-3)),
        ff_norm in 9.0..12.0f64,
        ff_rates in (vec3(10.0), vec3(30.0)),
        heading in rotation(),
        w_h in (vec3(2.0), vec3(4.0)),
        prev in 0..6usize,
    ) {
        let law = hybrid();
        let hy = HybridHeading::<f64>::default();
        let b = heading.matrix().column(0).into_owned();
        let reference = TrackingReference {
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            feedforward: ff_dir * ff_norm,
            feedforward_dot: ff_rates.0,
            feedforward_ddot: ff_rates.1,
            heading: b,
            heading_dot: w_h.0.cross(&b),
            heading_ddot: w_h.0.cross(&w_h.0.cross(&b)) + w_h.1.cross(&b),
        };
        let prev = HeadingState { active: HeadingReference::ALL[prev], switches: 3 };
        let f = law.virtual_control(&state.position, &state.velocity, &reference);
        let b3c = f / f.norm();
        let margin_rule = hy.select(prev, &b3c, state.attitude.matrix(), &b, &reference.feedforward);
        let chosen = law.select_heading(&state, &reference, prev);
        let (margin_rule, chosen) = match (margin_rule, chosen) {
            (Ok(a), Ok(b)) => (a, b),
            // Both refuse the same singular data, or neither does.
            (Err(ControlError::HeadingSingular { .. }), Err(_)) => return Ok(()),
            other => panic!("{other:?}"),
        };
        let Some((theta_m, w_m)) = evaluate(&law, &state, &reference, margin_rule.active) else {
            // Outside D with the margin rule's reference: the synergy keeps it (it cannot
            // evaluate it), and so does the selection.
            prop_assert_eq!(chosen, margin_rule);
            return Ok(());
        };
        if theta_m <= hy.synergy_above {
            prop_assert_eq!(chosen, margin_rule);
            return Ok(());
        }
        ABOVE.fetch_add(1, Ordering::Relaxed);
        let (_, w_c) = evaluate(&law, &state, &reference, chosen.active).expect("chosen is evaluable");
        // Never higher (exactly the same numbers when there is no jump).
        prop_assert!(w_c <= w_m, "{w_c} > {w_m}");
        if chosen != margin_rule {
            JUMPED.fetch_add(1, Ordering::Relaxed);
            prop_assert!(w_m - w_c > hy.synergy_gap);
            prop_assert_eq!(chosen.switches, margin_rule.switches + 1);
            prop_assert!(margin(&b3c, &candidate(&reference, chosen.active)) >= hy.admit_above);
        }
        for k in HeadingReference::ALL {
            if margin(&b3c, &candidate(&reference, k)) < hy.admit_above {
                continue;
            }
            if let Some((_, w_k)) = evaluate(&law, &state, &reference, k) {
                // The synergy's own comparison, in the same floating-point numbers.
                prop_assert!(w_c <= w_k + hy.synergy_gap, "{k:?}: {w_c} > {w_k} + κ");
            }
        }
    }
}

/// The proptest above must have exercised the rule: with Haar-like attitudes about a third
/// of the cases start above θ_s = 150° (the (1 − cos θ)/π density), and some of those jump.
#[test]
fn synergy_invariant_kept_enough_cases() {
    synergy_invariant();
    let (above, jumped) = (
        ABOVE.load(Ordering::Relaxed),
        JUMPED.load(Ordering::Relaxed),
    );
    assert!(above >= CASES as usize / 10, "only {above} cases above θ_s");
    assert!(jumped >= above / 10, "only {jumped} of {above} jumped");
}

/// A 170° yaw error about `b3c` (no tilt, at rest, on the reference's position): the
/// opposite heading `−b1d` leaves 10°, and the selection takes it; a vehicle at 100° is
/// left alone (below θ_s), and with `θ_s = 180°` the rule is off.
#[test]
fn yaw_error_near_boundary_jumps_to_the_opposite_heading() {
    let law = hybrid();
    // Hover reference: a_ff = g e3 (z down), b1d = e1; F = a_ff, b3c = e3, R_c(b1d) = I.
    let reference =
        TrackingReference::set_point(&params(), Vector3::zeros(), Rotation3::identity()).unwrap();
    let yawed = |deg: f64| {
        VehicleState::at_rest(
            Vector3::zeros(),
            Rotation3::from_axis_angle(&Vector3::z_axis(), deg.to_radians()),
        )
    };
    let s = law
        .select_heading(&yawed(170.0), &reference, HeadingState::PRIMARY)
        .unwrap();
    assert_eq!(s.active, HeadingReference::MinusB1d);
    assert_eq!(s.switches, 1);
    let (theta, _) = evaluate(&law, &yawed(170.0), &reference, s.active).unwrap();
    // 10° left, to rounding of the rotations (1e-9 rad is far above it, far below 1°).
    assert!(
        (theta - 10f64.to_radians()).abs() < 1e-9,
        "{}",
        theta.to_degrees()
    );
    assert_eq!(
        law.select_heading(&yawed(100.0), &reference, HeadingState::PRIMARY),
        Ok(HeadingState::PRIMARY)
    );
    let off = controller()
        .with_heading(HeadingMode::Hybrid(HybridHeading {
            synergy_above: core::f64::consts::PI,
            ..HybridHeading::default()
        }))
        .unwrap();
    assert_eq!(
        off.select_heading(&yawed(170.0), &reference, HeadingState::PRIMARY),
        Ok(HeadingState::PRIMARY)
    );
}

/// Bad thresholds are refused naming the field.
#[test]
fn bad_synergy_thresholds_name_the_field() {
    for (field, hy) in [
        (
            "synergy_above",
            HybridHeading {
                synergy_above: 100f64.to_radians(),
                ..HybridHeading::default()
            },
        ),
        (
            "synergy_above",
            HybridHeading {
                synergy_above: f64::NAN,
                ..HybridHeading::default()
            },
        ),
        (
            "synergy_gap",
            HybridHeading {
                synergy_gap: 0.0,
                ..HybridHeading::default()
            },
        ),
        (
            "synergy_gap",
            HybridHeading {
                synergy_gap: f64::INFINITY,
                ..HybridHeading::default()
            },
        ),
    ] {
        match hy.validate() {
            Err(ControlError::InvalidHeadingMode { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        }
    }
}
