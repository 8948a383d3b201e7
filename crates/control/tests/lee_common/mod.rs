//! Fixtures of the Lee 2010 tests: the vehicle and references of Lee, Leok & McClamroch's
//! numerical example, a `TrackingReference` from analytic flat outputs, random initial
//! conditions and a closed-loop runner (RKMK4, law evaluated at every stage).
#![allow(dead_code)]

use core::f64::consts::PI;

use nalgebra::{Matrix3, Rotation3, Vector3};
use vtol_control::{ControlError, LeeController, LeeGains, LeeOutput, TrackingReference};
use vtol_dynamics::{Method, StepError, VehicleParams, VehicleState};

/// Lee 2010, Section V: `m = 4.34 kg`, `J = diag(0.0820, 0.0845, 0.1377) kg·m²`,
/// `g = 9.81 m/s²`.
pub fn lee_params() -> VehicleParams<f64> {
    VehicleParams::new(
        4.34,
        Matrix3::from_diagonal(&Vector3::new(0.0820, 0.0845, 0.1377)),
        9.81,
    )
    .unwrap()
}

/// Lee 2010's gains `kx = 16 m`, `kv = 5.6 m`, `kR = 8.81`, `kΩ = 2.54`.
pub fn lee_controller() -> LeeController<f64> {
    let p = lee_params();
    LeeController::new(p, LeeGains::lee2010(p.mass())).unwrap()
}

/// A flat output `x_d` with four derivatives and the heading `b1d` with two.
pub struct Flat {
    pub x: [Vector3<f64>; 5],
    pub b1: [Vector3<f64>; 3],
}

/// The project's reference from a flat output: `a_ff = g e3 − ẍ_d`, `ȧ_ff = −x⃛_d`,
/// `ä_ff = −x⁗_d` (so that `v̇_d = g e3 − a_ff`, the leader's (2a)).
pub fn reference_from_flat(g: f64, flat: &Flat) -> TrackingReference<f64> {
    let [x, v, a, j, s] = flat.x;
    TrackingReference {
        position: x,
        velocity: v,
        feedforward: Vector3::z() * g - a,
        feedforward_dot: -j,
        feedforward_ddot: -s,
        heading: flat.b1[0],
        heading_dot: flat.b1[1],
        heading_ddot: flat.b1[2],
    }
}

/// Lee 2010's first case: `x_d = [0.4 t, 0.4 sin πt, 0.6 cos πt]`,
/// `b1d = [cos πt, sin πt, 0]`.
pub fn case1_flat(t: f64) -> Flat {
    let (s, c) = (PI * t).sin_cos();
    let (p1, p2, p3, p4) = (PI, PI * PI, PI.powi(3), PI.powi(4));
    Flat {
        x: [
            Vector3::new(0.4 * t, 0.4 * s, 0.6 * c),
            Vector3::new(0.4, 0.4 * p1 * c, -0.6 * p1 * s),
            Vector3::new(0.0, -0.4 * p2 * s, -0.6 * p2 * c),
            Vector3::new(0.0, -0.4 * p3 * c, 0.6 * p3 * s),
            Vector3::new(0.0, 0.4 * p4 * s, 0.6 * p4 * c),
        ],
        b1: [
            Vector3::new(c, s, 0.0),
            Vector3::new(-s, c, 0.0) * p1,
            Vector3::new(-c, -s, 0.0) * p2,
        ],
    }
}

pub fn case1_reference(t: f64) -> TrackingReference<f64> {
    reference_from_flat(lee_params().gravity(), &case1_flat(t))
}

/// Lee 2010's second case: hover at the origin with `b1d = e1`.
pub fn case2_reference(_t: f64) -> TrackingReference<f64> {
    let z = Vector3::zeros();
    let flat = Flat {
        x: [z; 5],
        b1: [Vector3::x(), z, z],
    };
    reference_from_flat(lee_params().gravity(), &flat)
}

/// Lee 2010's second case's initial attitude, "initially upside down": the matrix printed
/// in the paper, `[[1, 0, 0], [0, −0.9995, −0.0314], [0, 0.0314, −0.9995]]` (a rotation by
/// ≈178.2° about e1; the printed entries are rounded, so it is re-orthonormalised).
pub fn case2_initial_attitude() -> Rotation3<f64> {
    let m = Matrix3::new(1.0, 0.0, 0.0, 0.0, -0.9995, -0.0314, 0.0, 0.0314, -0.9995);
    vtol_so3::nearest_rotation(&m).unwrap()
}

/// Flies `law` against `reference(t)` from `state`, `steps` RK4 steps of `dt`; calls
/// `sample` before every step and at the end.
pub fn fly(
    law: &LeeController<f64>,
    reference: impl Fn(f64) -> TrackingReference<f64>,
    state: VehicleState<f64>,
    dt: f64,
    steps: usize,
    mut sample: impl FnMut(f64, &VehicleState<f64>, &LeeOutput<f64>),
) -> Result<VehicleState<f64>, StepError<ControlError>> {
    let p = *law.params();
    let mut s = state;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let out = law
            .evaluate(&s, &reference(t))
            .map_err(StepError::Control)?;
        sample(t, &s, &out);
        if k == steps {
            break;
        }
        s = vtol_dynamics::step(Method::Rk4, &p, &s, t, dt, |t, s| {
            law.evaluate(s, &reference(t)).map(|o| o.inputs)
        })?;
    }
    Ok(s)
}

/// A small deterministic generator (xorshift64*) for the sampled-IC tests.
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    pub fn vec3(&mut self, r: f64) -> Vector3<f64> {
        Vector3::new(self.range(-r, r), self.range(-r, r), self.range(-r, r))
    }
    /// A uniformly distributed unit vector.
    pub fn unit(&mut self) -> Vector3<f64> {
        loop {
            let v = self.vec3(1.0);
            let n = v.norm();
            if n > 0.1 && n <= 1.0 {
                return v / n;
            }
        }
    }
}

/// Worst relative errors of `(Ω_d, Ω̇_d, ḟ, f̈)` over the 5-sample windows of `outs`
/// (samples `h` apart): central differences with Richardson extrapolation of `h`, `2h`.
pub fn fd_errors(outs: &[LeeOutput<f64>], h: f64) -> [f64; 4] {
    let mut worst = [0.0f64; 4];
    for w in outs.windows(5) {
        let d: Vec<_> = w.iter().map(|o| o.diagnostics).collect();
        let rich = |f: &dyn Fn(usize, usize, f64) -> Vector3<f64>| {
            (f(1, 3, 1.0) * 4.0 - f(0, 4, 2.0)) / 3.0
        };
        let rot = |a: usize, b: usize, k: f64| {
            vtol_so3::log(&(d[a].desired_attitude.transpose() * d[b].desired_attitude))
                / (2.0 * k * h)
        };
        let rate = |a: usize, b: usize, k: f64| (d[b].omega_d - d[a].omega_d) / (2.0 * k * h);
        let scalar = |g: &dyn Fn(&LeeOutput<f64>) -> f64| {
            let c = |a: usize, b: usize, k: f64| (g(&w[b]) - g(&w[a])) / (2.0 * k * h);
            (c(1, 3, 1.0) * 4.0 - c(0, 4, 2.0)) / 3.0
        };
        let mid = &w[2];
        let rel_v = |fd: Vector3<f64>, an: Vector3<f64>| (fd - an).norm() / (1.0 + an.norm());
        let rel_s = |fd: f64, an: f64| (fd - an).abs() / (1.0 + an.abs());
        let e = [
            rel_v(rich(&rot), mid.diagnostics.omega_d),
            rel_v(rich(&rate), mid.diagnostics.omega_d_dot),
            rel_s(scalar(&|o| o.inputs.thrust), mid.thrust_dot),
            rel_s(scalar(&|o| o.thrust_dot), mid.thrust_ddot),
        ];
        for (w, e) in worst.iter_mut().zip(e) {
            *w = w.max(e);
        }
    }
    worst
}
