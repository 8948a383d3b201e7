//! The inherited-thrust floor (`vtol_follower::thrust_floor`): the bound it guarantees,
//! the identity above it, and its closed-form rates against finite differences.

use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use vtol_follower::{ThrustFloor, VirtualLeader};
use vtol_so3::exp;

/// The paper's vehicle mass, kg.
const MASS: f64 = 4.34;
/// m(k1 + k2) = 34.72 N for the Section V gains; f_min = 43 N.
const FLOOR: ThrustFloor<f64> = ThrustFloor {
    lower: 38.86,
    upper: 43.0,
};

fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-r..r, -r..r, -r..r).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// A virtual leader whose attitude moves along `R(t) = R0 exp(t ω + t²/2 ω̇)` (body rate
/// `ω`, acceleration `ω̇` at t = 0) and whose feed-forward is the quadratic
/// `a(t) = a + t ȧ + t²/2 ä`: consistent jets at t = 0.
#[derive(Debug, Clone, Copy)]
struct Path {
    r0: Rotation3<f64>,
    w: Vector3<f64>,
    wd: Vector3<f64>,
    a: Vector3<f64>,
    a_dot: Vector3<f64>,
    a_ddot: Vector3<f64>,
}

impl Path {
    fn at(&self, t: f64) -> VirtualLeader<f64> {
        VirtualLeader {
            attitude: self.r0 * exp(&(self.w * t + self.wd * (0.5 * t * t))),
            angular_velocity: self.w,
            angular_acceleration: self.wd,
            torque: Vector3::zeros(),
            position: Vector3::zeros(),
            velocity: Vector3::zeros(),
            feedforward: self.a + self.a_dot * t + self.a_ddot * (0.5 * t * t),
            feedforward_dot: self.a_dot + self.a_ddot * t,
            feedforward_ddot: self.a_ddot,
        }
    }
}

fn path() -> impl Strategy<Value = Path> {
    (
        vec3(3.0),
        vec3(2.0),
        vec3(2.0),
        vec3(12.0),
        vec3(10.0),
        vec3(10.0),
    )
        .prop_map(|(r, w, wd, a, a_dot, a_ddot)| Path {
            r0: exp(&r),
            w,
            wd,
            a,
            a_dot,
            a_ddot,
        })
}

fn component(vl: &VirtualLeader<f64>) -> f64 {
    vl.feedforward
        .dot(&vl.attitude.matrix().column(2).into_owned())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// `a'ᵀ R e₃ ≥ lower/m` (so `‖a'‖ ≥ lower/m`) for every input, and above `upper/m` the
    /// virtual leader is returned unchanged.
    #[test]
    fn floor_holds_and_is_the_identity_above(p in path()) {
        let vl = p.at(0.0);
        let out = FLOOR.apply(&vl, MASS);
        let s = component(&vl);
        // Round-off of a 3-term dot product of O(10) numbers.
        prop_assert!(component(&out) >= FLOOR.lower / MASS - 1e-12);
        prop_assert!(out.feedforward.norm() >= FLOOR.lower / MASS - 1e-12);
        if s * MASS >= FLOOR.upper {
            prop_assert_eq!(out, vl);
        } else {
            // Only the feed-forward moves, and only along R e₃.
            let u = vl.attitude.matrix().column(2).into_owned();
            let d = out.feedforward - vl.feedforward;
            prop_assert!(d.cross(&u).norm() <= 1e-12 * (1.0 + d.norm()));
            prop_assert!(d.dot(&u) >= -1e-12);
            prop_assert_eq!(out.attitude, vl.attitude);
            prop_assert_eq!(out.velocity, vl.velocity);
        }
    }

    /// The closed-form `ȧ'`, `ä'` are the time derivatives of `a'` along a consistent
    /// path (central differences).
    #[test]
    fn rates_match_finite_differences(p in path()) {
        let h = 1e-4;
        let f = |t: f64| FLOOR.apply(&p.at(t), MASS).feedforward;
        let out = FLOOR.apply(&p.at(0.0), MASS);
        let (fm, f0, fp) = (f(-h), f(0.0), f(h));
        let d1 = (fp - fm) / (2.0 * h);
        let d2 = (fp - f0 * 2.0 + fm) / (h * h);
        // The saturation is C² with a jump of ψ''' at the two ends of its ramp: there
        // the second difference is off by O(h |ψ'''| ṡ³); elsewhere the errors are
        // O(h²) (first) and O(h²) + O(ε/h²) (second): tolerances 1e-5 and 1e-2 relative
        // to the scale of the jets, and such samples (ramp end within 2h) are skipped.
        let s = |t: f64| component(&p.at(t));
        let (lo, hi) = (FLOOR.lower / MASS, FLOOR.upper / MASS);
        let w = 2.0 * (hi - lo);
        let x = |t: f64| (hi - s(t)) / w;
        let near_end = [x(-h), x(0.0), x(h)]
            .windows(2)
            .any(|p| (p[0] - 0.0) * (p[1] - 0.0) <= 0.0 || (p[0] - 1.0) * (p[1] - 1.0) <= 0.0);
        prop_assume!(!near_end);
        let scale = 1.0 + out.feedforward_dot.norm() + out.feedforward_ddot.norm();
        prop_assert!((d1 - out.feedforward_dot).norm() <= 1e-5 * scale,
            "ȧ' {} vs {}", out.feedforward_dot, d1);
        prop_assert!((d2 - out.feedforward_ddot).norm() <= 1e-2 * scale,
            "ä' {} vs {}", out.feedforward_ddot, d2);
    }
}

/// The finite-difference property above must see the ramp of the saturation (where the
/// correction's rates are not trivial) often enough to mean something.
#[test]
fn the_ramp_is_sampled() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::TestRunner;
    let mut runner = TestRunner::deterministic();
    let (lo, hi) = (FLOOR.lower / MASS, FLOOR.upper / MASS);
    let (mut ramp, mut below, total) = (0, 0, 2000);
    for _ in 0..total {
        let p = path().new_tree(&mut runner).unwrap().current();
        let s = component(&p.at(0.0));
        if s < hi && s > lo {
            ramp += 1;
        }
        if s <= lo {
            below += 1;
        }
    }
    assert!(ramp >= 20, "only {ramp} of {total} on the ramp");
    assert!(below >= 200, "only {below} of {total} below the floor");
}

/// ψ is continuous with its first two derivatives at both ends of the ramp, and
/// non-decreasing with values in `[lower/m, ∞)`.
#[test]
fn saturation_is_c2_and_monotone() {
    let (lo, hi) = (FLOOR.lower / MASS, FLOOR.upper / MASS);
    let w = 2.0 * (hi - lo);
    let eps = 1e-9;
    for end in [hi, hi - w] {
        let (a, b) = (
            FLOOR.saturation(end - eps, MASS),
            FLOOR.saturation(end + eps, MASS),
        );
        // Values O(10), slopes O(1), curvature O(1/w): differences over 2ε of size
        // ψ'·2ε, ψ''·2ε, ψ'''·2ε.
        assert!((a.0 - b.0).abs() < 1e-8, "{end}: ψ {a:?} {b:?}");
        assert!((a.1 - b.1).abs() < 1e-7, "{end}: ψ' {a:?} {b:?}");
        assert!((a.2 - b.2).abs() < 1e-6, "{end}: ψ'' {a:?} {b:?}");
    }
    let mut prev = f64::NEG_INFINITY;
    for k in 0..=2000 {
        let s = lo - 5.0 + 10.0 * k as f64 / 2000.0;
        let (psi, dpsi, _) = FLOOR.saturation(s, MASS);
        assert!(psi >= lo - 1e-12 && psi >= prev - 1e-12 && (0.0..=1.0).contains(&dpsi));
        prev = psi;
    }
    assert_eq!(FLOOR.saturation(hi + 0.1, MASS).0, hi + 0.1);
}
