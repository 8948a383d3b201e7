//! The virtual leader (26)–(32): Lemma 5, the geodesic property of (27), left invariance,
//! and the analytic derivatives (Exact mode, feed-forward, heading) against finite
//! differences.

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use vtol_control::TrackingReference;
use vtol_dynamics::{LeaderInputs, VehicleParams, VehicleState};
use vtol_formation::{KinematicsMode, Message, VirtualLeaderError, gamma_row, virtual_leader};
use vtol_so3::{distance, exp, vee_antisymmetric};

fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-r..r).prop_map(Vector3::from)
}

fn rotation(max_angle: f64) -> impl Strategy<Value = Rotation3<f64>> {
    // exp of a vector of norm < max_angle (the cube's corner is √3 r).
    vec3(max_angle / 3f64.sqrt()).prop_map(|u| exp(&u))
}

fn message() -> impl Strategy<Value = Message<f64>> {
    (
        vec3(50.0),
        vec3(5.0),
        rotation(1.0),
        vec3(1.0),
        vec3(30.0),
        (30.0..60.0f64, -5.0..5.0f64, -5.0..5.0f64),
        vec3(0.5),
    )
        .prop_map(|(p, v, r, w, d, (f, fd, fdd), tau)| Message {
            state: VehicleState {
                position: p,
                velocity: v,
                attitude: r,
                angular_velocity: w,
            },
            offset: d,
            thrust: f,
            thrust_dot: fd,
            thrust_ddot: fdd,
            torque: tau,
        })
}

/// `λ = (1, λ_2, …)` and the matching `γ` of (30).
fn weights(rest: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut lambda = vec![1.0];
    lambda.extend_from_slice(rest);
    let mut gamma = vec![0.0; lambda.len()];
    gamma_row(&lambda, &mut gamma);
    (lambda, gamma)
}

fn params() -> VehicleParams<f64> {
    VehicleParams::paper()
}

/// Moves a parent's message to time `t` along its own dynamics to second order:
/// `R(t) = R exp(tω + t²/2 ω̇)` (body rate ω and rate derivative ω̇ at t = 0),
/// `f(t) = f + ḟ t + f̈ t²/2`.
fn advance(m: &Message<f64>, t: f64) -> Message<f64> {
    let p = params();
    let w = m.state.angular_velocity;
    let w_dot = p.angular_acceleration(&w, &m.torque);
    let mut out = *m;
    out.state.attitude = m.state.attitude * exp(&(w * t + w_dot * (0.5 * t * t)));
    out.thrust = m.thrust + m.thrust_dot * t + 0.5 * m.thrust_ddot * t * t;
    out
}

/// Body rate of `R(t)` at 0 from a central difference of the matrix: `(Rᵀ Ṙ)^∨`.
fn body_rate(r: impl Fn(f64) -> Matrix3<f64>, t: f64, d: f64) -> Vector3<f64> {
    let r_dot = (r(t + d) - r(t - d)) / (2.0 * d);
    vee_antisymmetric(&(r(t).transpose() * r_dot)) / 2.0
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Lemma 5: if every parent carries the leader's state and inputs (each parent at its
    /// own offset, i.e. converged: `p_j = p_0 + d_j0`), the virtual leader is the leader:
    /// its tracking reference equals the leader's (2).
    #[test]
    fn lemma5_parents_equal_leader(
        leader in message(),
        offsets in prop::collection::vec(vec3(30.0), 1..5),
        rest in prop::collection::vec(0.05..0.95f64, 4),
        exact in any::<bool>(),
    ) {
        let mut leader = leader;
        leader.offset = Vector3::zeros();
        let parents: Vec<_> = offsets
            .iter()
            .map(|d| {
                let mut m = leader;
                m.state.position += d;
                m.offset = *d;
                m
            })
            .collect();
        let (lambda, gamma) = weights(&rest[..parents.len() - 1]);
        let mode = if exact { KinematicsMode::Exact } else { KinematicsMode::Paper };
        let vl = virtual_leader(&params(), &parents, &lambda, &gamma, mode).unwrap();
        let inputs = LeaderInputs {
            thrust: leader.thrust,
            thrust_dot: leader.thrust_dot,
            thrust_ddot: leader.thrust_ddot,
            torque: leader.torque,
        };
        let expected = TrackingReference::from_leader(&params(), &leader.state, &inputs);
        let got = vl.reference(&Vector3::zeros());
        // Sums of ≤ 5 terms of magnitude ≤ ~100 (positions ~80 m, ä_ff ~ 10): a few
        // 1e-14 absolute; the geodesic steps between equal rotations are exact up to
        // rounding of log(I) (~1e-16).
        let tol = 1e-11;
        prop_assert!(distance(&vl.attitude, &leader.state.attitude) < 1e-12);
        prop_assert!((vl.angular_velocity - leader.state.angular_velocity).norm() < tol);
        prop_assert!((vl.torque - leader.torque).norm() < tol);
        for (a, b) in [
            (got.position, expected.position),
            (got.velocity, expected.velocity),
            (got.feedforward, expected.feedforward),
            (got.feedforward_dot, expected.feedforward_dot),
            (got.feedforward_ddot, expected.feedforward_ddot),
            (got.heading, expected.heading),
            (got.heading_dot, expected.heading_dot),
            (got.heading_ddot, expected.heading_ddot),
        ] {
            prop_assert!((a - b).norm() < tol, "{a} vs {b}");
        }
    }

    /// Two parents: R_vt lies on the geodesic from R_1 to R_2, at the fraction λ (27).
    #[test]
    fn two_parents_on_geodesic(a in message(), b in message(), lam in 0.01..0.99f64) {
        let (lambda, gamma) = weights(&[lam]);
        let vl = virtual_leader(&params(), &[a, b], &lambda, &gamma, KinematicsMode::Paper).unwrap();
        let (r1, r2) = (a.state.attitude, b.state.attitude);
        let d12 = distance(&r1, &r2);
        let (d1, d2) = (distance(&r1, &vl.attitude), distance(&vl.attitude, &r2));
        // Angles < 2 rad; acos-free `angle` is accurate to ~1e-15.
        prop_assert!((d1 + d2 - d12).abs() < 1e-12, "{d1} + {d2} ≠ {d12}");
        prop_assert!((d1 - lam * d12).abs() < 1e-12);
    }

    /// A common left rotation Q of all parents rotates R_vt by Q, leaves the body rates
    /// unchanged (both modes) and rotates the inertial quantities by Q.
    #[test]
    fn left_invariance(
        parents in prop::collection::vec(message(), 1..5),
        rest in prop::collection::vec(0.05..0.95f64, 4),
        q in rotation(3.0),
        exact in any::<bool>(),
    ) {
        let (lambda, gamma) = weights(&rest[..parents.len() - 1]);
        let mode = if exact { KinematicsMode::Exact } else { KinematicsMode::Paper };
        let rotated: Vec<_> = parents
            .iter()
            .map(|m| {
                let mut m = *m;
                m.state.attitude = q * m.state.attitude;
                m.state.position = q * m.state.position;
                m.state.velocity = q * m.state.velocity;
                m.offset = q * m.offset;
                m
            })
            .collect();
        let a = virtual_leader(&params(), &parents, &lambda, &gamma, mode).unwrap();
        let b = virtual_leader(&params(), &rotated, &lambda, &gamma, mode).unwrap();
        // Rounding of up to 4 geodesic steps and sums of magnitude ≤ ~100.
        prop_assert!(distance(&(q * a.attitude), &b.attitude) < 1e-12);
        prop_assert!((a.angular_velocity - b.angular_velocity).norm() < 1e-10);
        prop_assert!((a.angular_acceleration - b.angular_acceleration).norm() < 1e-9);
        prop_assert!((q * a.position - b.position).norm() < 1e-10);
        prop_assert!((q * a.feedforward_ddot - b.feedforward_ddot).norm() < 1e-9);
    }

    /// Exact mode: ω_vt and ω̇_vt are the true first and second derivatives of (27) along
    /// the parents' motion; the feed-forward's and the heading's derivatives likewise.
    #[test]
    fn exact_mode_matches_finite_differences(
        parents in prop::collection::vec(message(), 2..5),
        rest in prop::collection::vec(0.05..0.95f64, 4),
    ) {
        let p = params();
        let (lambda, gamma) = weights(&rest[..parents.len() - 1]);
        let at = |t: f64| {
            let moved: Vec<_> = parents.iter().map(|m| advance(m, t)).collect();
            virtual_leader(&p, &moved, &lambda, &gamma, KinematicsMode::Paper).unwrap()
        };
        let vl = virtual_leader(&p, &parents, &lambda, &gamma, KinematicsMode::Exact).unwrap();
        let r = |t: f64| *at(t).attitude.matrix();
        // Central differences: truncation O(d²·|R'''|) ~ 1e-10 · 10, rounding
        // 1e-16/d ~ 1e-11 for d = 1e-5.
        let (d, h) = (1e-5, 1e-3);
        let w_fd = body_rate(r, 0.0, d);
        prop_assert!((w_fd - vl.angular_velocity).norm() < 1e-7 * (1.0 + w_fd.norm()),
            "ω_vt {} vs fd {}", vl.angular_velocity, w_fd);
        // ω̇ from central differences of the rate at ±h: truncation O(h²·|ω'''|) ~ 1e-6·10,
        // rounding 1e-11/h ~ 1e-8.
        let w_dot_fd = (body_rate(r, h, d) - body_rate(r, -h, d)) / (2.0 * h);
        prop_assert!((w_dot_fd - vl.angular_acceleration).norm() < 1e-4 * (1.0 + w_dot_fd.norm()),
            "ω̇_vt {} vs fd {}", vl.angular_acceleration, w_dot_fd);

        // Feed-forward and heading, exact in Exact mode: central differences with h.
        let (ap, am) = (at(h), at(-h));
        let ff_dot = (ap.feedforward - am.feedforward) / (2.0 * h);
        let ff_ddot = (ap.feedforward - vl.feedforward * 2.0 + am.feedforward) / (h * h);
        prop_assert!((ff_dot - vl.feedforward_dot).norm() < 1e-4 * (1.0 + ff_dot.norm()));
        prop_assert!((ff_ddot - vl.feedforward_ddot).norm() < 1e-3 * (1.0 + ff_ddot.norm()));
        let [b, b_dot, b_ddot] = vl.heading();
        let (bp, bm) = (ap.attitude * Vector3::x(), am.attitude * Vector3::x());
        prop_assert!((b - vl.attitude * Vector3::x()).norm() < 1e-15);
        prop_assert!(((bp - bm) / (2.0 * h) - b_dot).norm() < 1e-4);
        prop_assert!(((bp - b * 2.0 + bm) / (h * h) - b_ddot).norm() < 1e-3);
    }
}

/// Paper mode differs from the true rate when parents disagree (erratum 4), and agrees
/// with the true rate for a single parent.
#[test]
fn paper_mode_is_approximate_for_disagreeing_parents() {
    let p = params();
    let base = Message {
        state: VehicleState::at_rest(Vector3::zeros(), Rotation3::identity()),
        offset: Vector3::zeros(),
        thrust: 43.4,
        thrust_dot: 0.0,
        thrust_ddot: 0.0,
        torque: Vector3::zeros(),
    };
    let mut a = base;
    a.state.angular_velocity = Vector3::new(0.0, 0.0, 1.0);
    let mut b = base;
    b.state.attitude = exp(&Vector3::new(1.5, 0.0, 0.0));
    let (lambda, gamma) = weights(&[0.5]);
    let paper = virtual_leader(&p, &[a, b], &lambda, &gamma, KinematicsMode::Paper).unwrap();
    let exact = virtual_leader(&p, &[a, b], &lambda, &gamma, KinematicsMode::Exact).unwrap();
    assert!((paper.angular_velocity - exact.angular_velocity).norm() > 0.05);
    let single_p = virtual_leader(&p, &[a], &[1.0], &[1.0], KinematicsMode::Paper).unwrap();
    let single_e = virtual_leader(&p, &[a], &[1.0], &[1.0], KinematicsMode::Exact).unwrap();
    assert!((single_p.angular_velocity - single_e.angular_velocity).norm() < 1e-15);
}

#[test]
fn input_errors() {
    let p = params();
    let m = Message {
        state: VehicleState::at_rest(Vector3::zeros(), Rotation3::identity()),
        offset: Vector3::zeros(),
        thrust: 43.4,
        thrust_dot: 0.0,
        thrust_ddot: 0.0,
        torque: Vector3::zeros(),
    };
    let mode = KinematicsMode::Paper;
    assert_eq!(
        virtual_leader(&p, &[], &[], &[], mode),
        Err(VirtualLeaderError::NoParents)
    );
    assert!(matches!(
        virtual_leader(&p, &[m, m], &[1.0], &[1.0], mode),
        Err(VirtualLeaderError::LengthMismatch {
            parents: 2,
            lambda: 1,
            gamma: 1
        })
    ));
    assert_eq!(
        virtual_leader(&p, &[m], &[0.5], &[1.0], mode),
        Err(VirtualLeaderError::FirstLambda { value: 0.5 })
    );
    let mut bad = m;
    bad.thrust_dot = f64::NAN;
    assert_eq!(
        virtual_leader(&p, &[m, bad], &[1.0, 0.5], &[0.5, 0.5], mode),
        Err(VirtualLeaderError::NonFiniteMessage { index: 1 })
    );
    assert_eq!(
        virtual_leader(&p, &[m, m], &[1.0, f64::NAN], &[0.5, 0.5], mode),
        Err(VirtualLeaderError::NonFinite)
    );
}

#[test]
fn message_serde_round_trip() {
    let m = Message {
        state: VehicleState::at_rest(
            Vector3::new(1.0, 2.0, 3.0),
            exp(&Vector3::new(0.1, 0.2, 0.3)),
        ),
        offset: Vector3::new(-20.0, -20.0, -8.0),
        thrust: 43.3,
        thrust_dot: 0.25,
        thrust_ddot: -1.5,
        torque: Vector3::new(1e-4, 0.0, 1e-4),
    };
    let json = serde_json::to_string(&m).unwrap();
    let back: Message<f64> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, m);
}
