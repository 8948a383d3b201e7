//! Rotor allocation for real quadrotor airframes: the allocation matrix, its checked
//! inverse, speed ↔ thrust and prioritised saturation (documented on [`Allocator`]).

use nalgebra::{Matrix4, RealField, Vector3, Vector4};
use vtol_so3::to_f64;

use crate::error::DynamicsError;
use crate::model::Inputs;

/// Largest accepted condition estimate `‖B‖∞ ‖B⁻¹‖∞` of the allocation matrix.
pub const MAX_ALLOCATION_CONDITION: f64 = 1e10;

/// Rotation direction of a rotor, seen from above (from `−b3`, looking along `+b3`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Spin {
    /// Counter-clockwise: reaction moment `+κ f` about `b3`.
    Ccw,
    /// Clockwise: reaction moment `−κ f` about `b3`.
    Cw,
}

/// One rotor: body-frame position, spin, thrust coefficient `c_f` (`f = c_f ϖ²`,
/// N·s²/rad²) and torque coefficient `c_q` (`q = c_q ϖ²`, N·m·s²/rad²).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Rotor<T: RealField + Copy> {
    /// Position of the rotor hub in the body frame, m (`z` does not enter the moments).
    pub position: Vector3<T>,
    /// Spin direction.
    pub spin: Spin,
    /// `c_f`, N·s²/rad².
    pub thrust_coefficient: T,
    /// `c_q`, N·m·s²/rad².
    pub torque_coefficient: T,
}

/// Which axes prioritised saturation cut, with the scales applied.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Saturation<T: RealField + Copy> {
    /// The collective thrust was outside what the rotors give with zero moment.
    pub thrust: bool,
    /// The roll/pitch moment was scaled by `roll_pitch_scale < 1`.
    pub roll_pitch: bool,
    /// The yaw moment was scaled by `yaw_scale < 1`.
    pub yaw: bool,
    /// `λ ∈ [0, 1]`.
    pub roll_pitch_scale: T,
    /// `μ ∈ [0, 1]`.
    pub yaw_scale: T,
}

impl<T: RealField + Copy> Saturation<T> {
    /// True when any axis was cut.
    pub fn any(&self) -> bool {
        self.thrust || self.roll_pitch || self.yaw
    }
}

/// The result of [`Allocator::allocate`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Allocation<T: RealField + Copy> {
    /// Rotor thrusts `f_i`, N (within the limits, if any).
    pub thrusts: [T; 4],
    /// Rotor speeds `ϖ_i = √(f_i/c_f,i)`, rad/s.
    pub speeds: [T; 4],
    /// What the thrusts produce, `B f`.
    pub applied: Inputs<T>,
    /// The cuts (all false without limits).
    pub saturation: Saturation<T>,
}

/// The allocation of a four-rotor airframe, validated: `B`, `B⁻¹` and optional limits.
///
/// The allocation matrix of any four rotors from their positions, spin directions and thrust/torque coefficients, its checked
/// inverse, rotor speed ↔ thrust, and prioritised saturation (collective thrust first, then
/// roll/pitch moment, then yaw).
///
/// Frames as in the model (body z **down**, thrust `f_i ≥ 0` along `−b3`). A rotor at body
/// position `p = (p_x, p_y, ·)` with thrust `f_i` produces the moment
/// `p × (−f_i e3) = (−p_y f_i, p_x f_i, 0)` plus the reaction moment `s_i κ_i f_i` about
/// `b3`, `κ_i = c_q/c_f` (m), `s_i = +1` for a rotor turning counter-clockwise seen from
/// above (from `−b3`, looking along `+b3`), `−1` clockwise. So `[f, τ] = B [f_1 … f_4]`
/// with the columns `B_i = [1, −p_y, p_x, s_i κ_i]`. The paper's "+" mixer (Section II-A) is
/// [`Allocator::quad_plus`].
///
/// # Prioritised saturation
/// With per-rotor limits `[f_lo, f_hi]` and `u = B⁻¹`-directions `a = B⁻¹e₀`,
/// `r = B⁻¹[0, τ1, τ2, 0]`, `y = B⁻¹[0, 0, 0, τ3]` (`r`, `y` carry no collective thrust, as
/// `B B⁻¹ = I`):
/// 1. `f` is clamped to the thrust the rotors can give with zero moment,
///    `[max_i f_lo/a_i, min_i f_hi/a_i]` (cut: [`Saturation::thrust`]);
/// 2. the largest `λ ∈ [0, 1]` for which some `μ ∈ [0, 1]` puts `f a + λ r + μ y` inside
///    the limits (cut when `λ < 1`; the roll/pitch moment keeps its direction; yaw may
///    help roll/pitch fit, it is not simply dropped first);
/// 3. at that `λ`, the largest such `μ` (cut when `μ < 1`).
///
/// A lexicographic maximum of `(λ, μ)` over a polygon, computed in closed form (see
/// `lexicographic`), so a command feasible as a whole is allocated exactly, the collective
/// thrust is exact whenever it is feasible, and the moments are cut only as far as the
/// limits force. Scales are found on unit-normalised directions, so a huge
/// (finite) command never overflows: the thrusts are always finite and within the limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allocator<T: RealField + Copy> {
    rotors: [Rotor<T>; 4],
    matrix: Matrix4<T>,
    inverse: Matrix4<T>,
    thrust_limits: Option<(T, T)>,
}

const CF: [&str; 4] = [
    "rotors[0].thrust_coefficient",
    "rotors[1].thrust_coefficient",
    "rotors[2].thrust_coefficient",
    "rotors[3].thrust_coefficient",
];
const CQ: [&str; 4] = [
    "rotors[0].torque_coefficient",
    "rotors[1].torque_coefficient",
    "rotors[2].torque_coefficient",
    "rotors[3].torque_coefficient",
];
const POS: [&str; 4] = [
    "rotors[0].position",
    "rotors[1].position",
    "rotors[2].position",
    "rotors[3].position",
];

fn check(field: &'static str, value: f64, ok: bool) -> Result<(), DynamicsError> {
    if ok {
        Ok(())
    } else {
        Err(DynamicsError::InvalidParameter {
            field,
            reason: "must be finite and > 0 (position: finite)",
            value,
        })
    }
}

/// `max_i |row_i|₁`.
fn inf_norm<T: RealField + Copy>(m: &Matrix4<T>) -> T {
    (0..4).fold(T::zero(), |acc, r| {
        acc.max((0..4).fold(T::zero(), |s, c| s + m[(r, c)].abs()))
    })
}

impl<T: RealField + Copy> Allocator<T> {
    /// The allocation of `rotors`; refuses non-finite positions, non-positive or
    /// non-finite coefficients ([`DynamicsError::InvalidParameter`], naming the field) and
    /// a singular or ill-conditioned `B` ([`DynamicsError::SingularAllocation`], condition
    /// estimate above [`MAX_ALLOCATION_CONDITION`]; e.g. collinear rotors). No limits.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] and [`DynamicsError::SingularAllocation`] as above.
    pub fn new(rotors: [Rotor<T>; 4]) -> Result<Self, DynamicsError> {
        let mut matrix = Matrix4::zeros();
        for (i, r) in rotors.iter().enumerate() {
            let (cf, cq) = (r.thrust_coefficient, r.torque_coefficient);
            check(CF[i], to_f64(cf), cf.is_finite() && cf > T::zero())?;
            check(CQ[i], to_f64(cq), cq.is_finite() && cq > T::zero())?;
            let p = r.position;
            check(POS[i], f64::NAN, vtol_so3::all_finite(&p))?;
            let s = match r.spin {
                Spin::Ccw => T::one(),
                Spin::Cw => -T::one(),
            };
            matrix.set_column(i, &Vector4::new(T::one(), -p.y, p.x, s * cq / cf));
        }
        let singular = |condition: f64| DynamicsError::SingularAllocation { condition };
        let inverse = matrix.try_inverse().ok_or(singular(f64::INFINITY))?;
        let condition = inf_norm(&matrix) * inf_norm(&inverse);
        if !(condition.is_finite()
            && condition <= nalgebra::convert::<f64, T>(MAX_ALLOCATION_CONDITION))
        {
            return Err(singular(to_f64(condition)));
        }
        Ok(Self {
            rotors,
            matrix,
            inverse,
            thrust_limits: None,
        })
    }

    /// The paper's "+" layout (Section II-A, rotors 1–4 at `(d, 0)`, `(0, −d)`, `(−d, 0)`,
    /// `(0, d)`; 1, 3 counter-clockwise), so that `τ1 = d(f2 − f4)`, `τ2 = d(f1 − f3)`,
    /// `τ3 = c_τ(f1 − f2 + f3 − f4)` with `c_τ = c_q/c_f` ([`crate::QuadMixer`]'s `mix`).
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] naming a length or coefficient that is not finite
    /// and `> 0`.
    pub fn quad_plus(
        arm_length: T,
        thrust_coefficient: T,
        torque_coefficient: T,
    ) -> Result<Self, DynamicsError> {
        let (d, z) = (arm_length, T::zero());
        Self::symmetric(
            [(d, z), (z, -d), (-d, z), (z, d)],
            [Spin::Ccw, Spin::Cw, Spin::Ccw, Spin::Cw],
            arm_length,
            thrust_coefficient,
            torque_coefficient,
        )
    }

    /// The "X" layout, numbered as PX4's quadrotor X: 1 front-right and 2 rear-left
    /// counter-clockwise, 3 front-left and 4 rear-right clockwise, at `d/√2` from each
    /// body axis (x forward, y right, z down).
    ///
    /// # Errors
    /// As [`Allocator::quad_plus`].
    pub fn quad_x(
        arm_length: T,
        thrust_coefficient: T,
        torque_coefficient: T,
    ) -> Result<Self, DynamicsError> {
        let a = arm_length / nalgebra::convert::<f64, T>(2.0).sqrt();
        Self::symmetric(
            [(a, a), (-a, -a), (a, -a), (-a, a)],
            [Spin::Ccw, Spin::Ccw, Spin::Cw, Spin::Cw],
            arm_length,
            thrust_coefficient,
            torque_coefficient,
        )
    }

    fn symmetric(
        xy: [(T, T); 4],
        spins: [Spin; 4],
        arm_length: T,
        thrust_coefficient: T,
        torque_coefficient: T,
    ) -> Result<Self, DynamicsError> {
        if !(arm_length.is_finite() && arm_length > T::zero()) {
            return Err(DynamicsError::InvalidParameter {
                field: "arm_length",
                reason: "must be finite and > 0",
                value: to_f64(arm_length),
            });
        }
        let mut rotors = [Rotor {
            position: Vector3::zeros(),
            spin: Spin::Ccw,
            thrust_coefficient,
            torque_coefficient,
        }; 4];
        for ((r, (x, y)), s) in rotors.iter_mut().zip(xy).zip(spins) {
            r.position = Vector3::new(x, y, T::zero());
            r.spin = s;
        }
        Self::new(rotors)
    }

    /// The same allocator with per-rotor thrust limits `0 ≤ min < max` (N, finite):
    /// [`Allocator::allocate`] then saturates with priorities instead of failing.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] unless `0 ≤ min < max` (finite).
    pub fn with_thrust_limits(self, min: T, max: T) -> Result<Self, DynamicsError> {
        check_thrust_limits(min, max)?;
        Ok(Self {
            thrust_limits: Some((min, max)),
            ..self
        })
    }

    /// The same allocator with rotor speed limits `0 ≤ ϖ_min < ϖ_max` (rad/s), as thrust
    /// limits `c_f ϖ²` (rotors must share `c_f`, else the tightest thrust range is used).
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] unless `0 ≤ ϖ_min < ϖ_max` (finite).
    pub fn with_speed_limits(self, min: T, max: T) -> Result<Self, DynamicsError> {
        if !(min.is_finite() && min >= T::zero() && max.is_finite() && max > min) {
            return Err(DynamicsError::InvalidParameter {
                field: "speed_limits",
                reason: "need finite 0 ≤ min < max (value: min)",
                value: to_f64(min),
            });
        }
        let (mut lo, mut hi) = (T::zero(), T::max_value().unwrap_or(max * max));
        for r in &self.rotors {
            let cf = r.thrust_coefficient;
            lo = lo.max(cf * min * min);
            hi = hi.min(cf * max * max);
        }
        self.with_thrust_limits(lo, hi)
    }

    /// The rotors.
    pub fn rotors(&self) -> &[Rotor<T>; 4] {
        &self.rotors
    }
    /// The allocation matrix `B`: `[f, τ1, τ2, τ3] = B [f_1 … f_4]`.
    pub fn matrix(&self) -> &Matrix4<T> {
        &self.matrix
    }
    /// `B⁻¹`.
    pub fn inverse(&self) -> &Matrix4<T> {
        &self.inverse
    }
    /// Per-rotor thrust limits `(min, max)`, N, if any.
    pub fn thrust_limits(&self) -> Option<(T, T)> {
        self.thrust_limits
    }

    /// `[f, τ] = B f_rotors`.
    pub fn mix(&self, thrusts: &[T; 4]) -> Inputs<T> {
        let u = self.matrix * Vector4::from(*thrusts);
        Inputs {
            thrust: u[0],
            torque: Vector3::new(u[1], u[2], u[3]),
        }
    }

    /// Thrust of rotor `i` at speed `ϖ` (rad/s): `c_f ϖ²`.
    pub fn thrust_from_speed(&self, rotor: usize, speed: T) -> T {
        self.rotors[rotor % 4].thrust_coefficient * speed * speed
    }

    /// Speed of rotor `i` giving the thrust `f ≥ 0`: `√(f/c_f)`; `None` for a negative or
    /// non-finite thrust.
    pub fn speed_from_thrust(&self, rotor: usize, thrust: T) -> Option<T> {
        (thrust.is_finite() && thrust >= T::zero())
            .then(|| (thrust / self.rotors[rotor % 4].thrust_coefficient).sqrt())
    }

    /// The rotor thrusts for `inputs`: exact (`B⁻¹u`) without limits, prioritised
    /// saturation with limits (see [`Allocator`]).
    ///
    /// # Errors
    /// [`DynamicsError::NonFinite`] for non-finite inputs (or, without limits, an
    /// exact allocation that overflows); without limits,
    /// [`DynamicsError::NegativeRotorThrust`] for a rotor below `−8 ε` times the scale of
    /// the command (round-off negatives become 0).
    pub fn allocate(&self, inputs: &Inputs<T>) -> Result<Allocation<T>, DynamicsError> {
        if !inputs.thrust.is_finite() {
            return Err(DynamicsError::NonFinite {
                what: "inputs.thrust",
            });
        }
        if !vtol_so3::all_finite(&inputs.torque) {
            return Err(DynamicsError::NonFinite {
                what: "inputs.torque",
            });
        }
        let (thrusts, saturation) = match self.thrust_limits {
            None => (self.exact(inputs)?, self.no_saturation()),
            Some((lo, hi)) => self.prioritised(inputs, lo, hi),
        };
        let mut speeds = [T::zero(); 4];
        for (i, (w, f)) in speeds.iter_mut().zip(thrusts).enumerate() {
            *w = (f / self.rotors[i].thrust_coefficient).sqrt();
        }
        Ok(Allocation {
            thrusts,
            speeds,
            applied: self.mix(&thrusts),
            saturation,
        })
    }

    fn no_saturation(&self) -> Saturation<T> {
        Saturation {
            thrust: false,
            roll_pitch: false,
            yaw: false,
            roll_pitch_scale: T::one(),
            yaw_scale: T::one(),
        }
    }

    fn exact(&self, inputs: &Inputs<T>) -> Result<[T; 4], DynamicsError> {
        let t = inputs.torque;
        let u = Vector4::new(inputs.thrust, t.x, t.y, t.z);
        let f = self.inverse * u;
        if !vtol_so3::all_finite(&f) {
            return Err(DynamicsError::NonFinite {
                what: "rotor thrusts (inputs too large)",
            });
        }
        // Each f_i sums terms of size ≤ ‖B⁻¹‖∞ Σ|u_j|: its round-off is ~ε times that.
        let scale = u.abs().sum() * inf_norm(&self.inverse);
        let tol = scale * T::default_epsilon() * nalgebra::convert::<f64, T>(8.0);
        let mut out = [T::zero(); 4];
        for (i, (o, fi)) in out.iter_mut().zip(f.iter()).enumerate() {
            if *fi < -tol {
                return Err(DynamicsError::NegativeRotorThrust {
                    rotor: i + 1,
                    value: to_f64(*fi),
                });
            }
            *o = fi.max(T::zero());
        }
        Ok(out)
    }

    fn prioritised(&self, inputs: &Inputs<T>, lo: T, hi: T) -> ([T; 4], Saturation<T>) {
        let a = self.inverse.column(0).into_owned();
        // 1. Collective thrust with zero moment: f a_i ∈ [lo, hi] for all i (a_i > 0 for
        //    any airframe that can hover; a_i ≤ 0 rotors give no upper bound).
        let (mut f_lo, mut f_hi) = (T::zero(), T::max_value().unwrap_or(hi));
        for &ai in a.iter() {
            if ai > T::zero() {
                f_lo = f_lo.max(lo / ai);
                f_hi = f_hi.min(hi / ai);
            }
        }
        // (For a non-symmetric airframe with f_lo > f_hi no thrust is feasible with zero
        // moment; then f = f_hi and the final guard keeps the rotors in the limits.)
        let f = inputs.thrust.max(f_lo).min(f_hi);
        let thrust_cut = f != inputs.thrust;
        let base = a * f;
        // 2. Roll/pitch, 3. yaw: lexicographic maximum of (λ, μ), on unit-normalised
        //    directions.
        let t = inputs.torque;
        let (r, nr) = self.direction(&Vector4::new(T::zero(), t.x, t.y, T::zero()));
        let (y, ny) = self.direction(&Vector4::new(T::zero(), T::zero(), T::zero(), t.z));
        let (sr, sy) = lexicographic(&base, (&r, nr), (&y, ny), lo, hi);
        let base = base + r * sr + y * sy;
        let ratio = |s: T, n: T| {
            if n > T::zero() {
                (s / n).min(T::one())
            } else {
                T::one()
            }
        };
        let (lambda, mu) = (ratio(sr, nr), ratio(sy, ny));
        let mut thrusts = [T::zero(); 4];
        for (o, b) in thrusts.iter_mut().zip(base.iter()) {
            // Round-off guard only: the scales keep every rotor inside [lo, hi].
            *o = b.max(lo).min(hi);
        }
        let one = T::one();
        (
            thrusts,
            Saturation {
                thrust: thrust_cut,
                roll_pitch: lambda < one,
                yaw: mu < one,
                roll_pitch_scale: lambda,
                yaw_scale: mu,
            },
        )
    }

    /// `(B⁻¹u/‖u‖∞, ‖u‖∞)`, with entries below round-off (`8 ε` of the largest) set to
    /// zero; `(0, 0)` for `u = 0`.
    fn direction(&self, u: &Vector4<T>) -> (Vector4<T>, T) {
        let norm = u.amax();
        if norm == T::zero() {
            return (Vector4::zeros(), T::zero());
        }
        let dir = self.inverse * (u / norm);
        let tiny = dir.amax() * T::default_epsilon() * nalgebra::convert::<f64, T>(8.0);
        (
            dir.map(|d| if d.abs() <= tiny { T::zero() } else { d }),
            norm,
        )
    }
}

/// The lexicographic maximum over `s ∈ [0, n_r]`, then `t ∈ [0, n_y]`, of
/// `lo ≤ base + s r + t y ≤ hi` (`base` inside the limits, so `(0, 0)` is feasible).
///
/// For a given `s`, each rotor with `y_k ≠ 0` bounds `t` from below and above by affine
/// functions of `s`; with `t ≥ 0`, `t ≤ n_y` these are `t ≥ α + β s`, `t ≤ γ + δ s`, and an
/// `s` is feasible iff every lower bound is below every upper bound,
/// `(β − δ) s ≤ γ − α` for all pairs, and the rotors with `y_k = 0` allow it. So the largest
/// `s` is the least of those bounds, and then `t = min(γ + δ s)`.
fn lexicographic<T: RealField + Copy>(
    base: &Vector4<T>,
    (r, nr): (&Vector4<T>, T),
    (y, ny): (&Vector4<T>, T),
    lo: T,
    hi: T,
) -> (T, T) {
    let zero = T::zero();
    // (α, β) of t ≥ α + β s and (γ, δ) of t ≤ γ + δ s.
    let mut lower = [(zero, zero); 5];
    let mut upper = [(ny, zero); 5];
    let mut s_max = nr;
    for k in 0..4 {
        let (b, rk, yk) = (base[k], r[k], y[k]);
        if yk == zero {
            if rk > zero {
                s_max = s_max.min(((hi - b) / rk).max(zero));
            } else if rk < zero {
                s_max = s_max.min(((lo - b) / rk).max(zero));
            }
            continue;
        }
        let (t_lo, t_hi) = if yk > zero { (lo, hi) } else { (hi, lo) };
        let slope = -rk / yk;
        lower[k + 1] = ((t_lo - b) / yk, slope);
        upper[k + 1] = ((t_hi - b) / yk, slope);
    }
    for &(alpha, beta) in &lower {
        for &(gamma, delta) in &upper {
            let k = beta - delta;
            if k > zero {
                s_max = s_max.min(((gamma - alpha) / k).max(zero));
            }
        }
    }
    let s = s_max;
    let t_up = upper.iter().fold(ny, |m, &(g, d)| m.min(g + d * s));
    let t_low = lower.iter().fold(zero, |m, &(a, b)| m.max(a + b * s));
    // t_low ≤ t_up up to round-off; prefer the upper (closest to the request).
    (s, t_up.max(t_low).max(zero).min(ny))
}

/// Per-rotor thrust limits `0 ≤ min < max`, both finite (N); the error names the bound.
pub(crate) fn check_thrust_limits<T: RealField + Copy>(
    min: T,
    max: T,
) -> Result<(), DynamicsError> {
    if !(min.is_finite() && min >= T::zero()) {
        return Err(DynamicsError::InvalidParameter {
            field: "thrust_limits.min",
            reason: "must be finite and ≥ 0",
            value: to_f64(min),
        });
    }
    if !(max.is_finite() && max > min) {
        return Err(DynamicsError::InvalidParameter {
            field: "thrust_limits.max",
            reason: "must be finite and > min",
            value: to_f64(max),
        });
    }
    Ok(())
}
