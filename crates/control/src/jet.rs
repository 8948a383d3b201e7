//! Second-order jets of vectors: a value with its first and second time derivatives, and
//! the exact derivatives of the operations the intermediate attitude (5)–(7) and the
//! virtual control (11) are built from (sum, scaling, cross product, normalisation,
//! saturation `σ`). Used to get `ω_c`, `ω̇_c` in closed form (docs/errata.md, "Closed-form ω_c and ω̇_c"; "What the paper
//! leaves open"); public so that other crates (the formation's virtual leader) can reuse it.

use core::ops::{Add, Mul, Neg, Sub};

use nalgebra::{RealField, Vector3};

/// `(x, ẋ, ẍ)` of a time-dependent vector `x(t) ∈ ℝ³`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Jet3<T: RealField + Copy> {
    /// `x`.
    pub value: Vector3<T>,
    /// `ẋ`.
    pub dot: Vector3<T>,
    /// `ẍ`.
    pub ddot: Vector3<T>,
}

/// `(s, ṡ, s̈)` of a time-dependent scalar.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ScalarJet<T: RealField + Copy> {
    /// `s`.
    pub value: T,
    /// `ṡ`.
    pub dot: T,
    /// `s̈`.
    pub ddot: T,
}

/// A unit vector `n = x/‖x‖` with its derivatives and those of the norm `r = ‖x‖`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Normalized<T: RealField + Copy> {
    /// `(n, ṅ, n̈)`.
    pub unit: Jet3<T>,
    /// `(r, ṙ, r̈)`.
    pub norm: ScalarJet<T>,
}

impl<T: RealField + Copy> Jet3<T> {
    /// A jet from its three parts.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use vtol_control::Jet3;
    ///
    /// // x(t) = (t, t², 0) at t = 1: x = (1, 1, 0), ẋ = (1, 2, 0), ẍ = (0, 2, 0).
    /// let x = Jet3::new(Vector3::new(1.0, 1.0, 0.0), Vector3::new(1.0, 2.0, 0.0), Vector3::new(0.0, 2.0, 0.0));
    /// assert_eq!(x.dot.y, 2.0);
    /// ```
    #[must_use]
    #[inline]
    pub fn new(value: Vector3<T>, dot: Vector3<T>, ddot: Vector3<T>) -> Self {
        Self { value, dot, ddot }
    }

    /// A constant vector (zero derivatives).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use vtol_control::Jet3;
    ///
    /// let e3 = Jet3::constant(Vector3::<f64>::z());
    /// assert_eq!((e3.dot, e3.ddot), (Vector3::zeros(), Vector3::zeros()));
    /// ```
    #[must_use]
    #[inline]
    pub fn constant(value: Vector3<T>) -> Self {
        Self::new(value, Vector3::zeros(), Vector3::zeros())
    }

    /// True when every entry of the value and both derivatives is finite.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use vtol_control::Jet3;
    ///
    /// assert!(Jet3::constant(Vector3::new(1.0, 2.0, 3.0)).is_finite());
    /// assert!(!Jet3::constant(Vector3::new(f64::NAN, 0.0, 0.0)).is_finite());
    /// ```
    #[must_use]
    pub fn is_finite(&self) -> bool {
        vtol_so3::all_finite(&self.value)
            && vtol_so3::all_finite(&self.dot)
            && vtol_so3::all_finite(&self.ddot)
    }

    /// `x × y` with `(x × y)˙ = ẋ × y + x × ẏ`, `(x × y)¨ = ẍ × y + 2 ẋ × ẏ + x × ÿ`.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use vtol_control::Jet3;
    ///
    /// // x(t) = (cos t, sin t, 0) at t = 0 crossed with the constant e3: the product rule.
    /// let x = Jet3::<f64>::new(Vector3::x(), Vector3::y(), -Vector3::x());
    /// let z = x.cross(&Jet3::constant(Vector3::z()));
    /// assert_eq!((z.value, z.dot, z.ddot), (-Vector3::y(), Vector3::x(), Vector3::y()));
    /// ```
    #[must_use]
    #[inline]
    pub fn cross(&self, other: &Self) -> Self {
        let two = T::one() + T::one();
        Self::new(
            self.value.cross(&other.value),
            self.dot.cross(&other.value) + self.value.cross(&other.dot),
            self.ddot.cross(&other.value)
                + self.dot.cross(&other.dot) * two
                + self.value.cross(&other.ddot),
        )
    }

    /// `xᵀy` with its first and second derivatives.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use vtol_control::Jet3;
    ///
    /// // ‖x‖² of x(t) = (t, 0, 0) at t = 2: 4, with d/dt = 2 t ẋ = 4 and d²/dt² = 2.
    /// let x = Jet3::new(Vector3::new(2.0, 0.0, 0.0), Vector3::x(), Vector3::zeros());
    /// let s = x.dot_product(&x);
    /// assert_eq!((s.value, s.dot, s.ddot), (4.0, 4.0, 2.0));
    /// ```
    #[must_use]
    #[inline]
    pub fn dot_product(&self, other: &Self) -> ScalarJet<T> {
        let two = T::one() + T::one();
        ScalarJet {
            value: self.value.dot(&other.value),
            dot: self.dot.dot(&other.value) + self.value.dot(&other.dot),
            ddot: self.ddot.dot(&other.value)
                + self.dot.dot(&other.dot) * two
                + self.value.dot(&other.ddot),
        }
    }

    /// `s x` for a scalar jet `s`: `(s x)˙ = ṡ x + s ẋ`, `(s x)¨ = s̈ x + 2 ṡ ẋ + s ẍ`.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use vtol_control::{Jet3, ScalarJet};
    ///
    /// // s(t) = t at t = 1 times the constant e1: (1, 1, 0) times e1.
    /// let s = ScalarJet { value: 1.0, dot: 1.0, ddot: 0.0 };
    /// let y = Jet3::constant(Vector3::x()).scale(&s);
    /// assert_eq!((y.value.x, y.dot.x, y.ddot.x), (1.0, 1.0, 0.0));
    /// ```
    #[must_use]
    #[inline]
    pub fn scale(&self, s: &ScalarJet<T>) -> Self {
        let two = T::one() + T::one();
        Self::new(
            self.value * s.value,
            self.value * s.dot + self.dot * s.value,
            self.value * s.ddot + self.dot * (s.dot * two) + self.ddot * s.value,
        )
    }

    /// `n = x/‖x‖` (as in (5) and (6)) with `ṅ = (ẋ − n (nᵀẋ))/r` and
    /// `n̈ = (ẍ − r̈ n − 2 ṙ ṅ)/r`, where `r = ‖x‖`, `ṙ = nᵀẋ`, `r̈ = ṅᵀẋ + nᵀẍ`
    /// (from differentiating `x = r n` twice). `None` when `‖x‖ ≤ min_norm` (or not finite).
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use vtol_control::Jet3;
    ///
    /// // x(t) = (1, t, 0) at t = 0: n = e1, ṅ = e2 (the direction turns), ‖x‖˙ = 0.
    /// let x = Jet3::<f64>::new(Vector3::x(), Vector3::y(), Vector3::zeros());
    /// let n = x.normalize(1e-8).unwrap();
    /// assert!((n.unit.dot - Vector3::y()).norm() < 1e-15 && n.norm.dot.abs() < 1e-15);
    /// assert!(Jet3::constant(Vector3::<f64>::zeros()).normalize(1e-8).is_none());
    /// ```
    #[must_use]
    #[inline]
    pub fn normalize(&self, min_norm: T) -> Option<Normalized<T>> {
        let r = self.value.norm();
        if !(r.is_finite() && r > min_norm && r > T::zero()) {
            return None;
        }
        let n = self.value * (T::one() / r);
        Some(self.normalized_with(r, n, n.dot(&self.dot)))
    }

    /// [`Jet3::normalize`] given `r = ‖x‖ > 0`, `n = x/r` and `ṙ = nᵀẋ` already computed
    /// (the controller needs them before `ẍ` is known).
    #[inline]
    pub(crate) fn normalized_with(&self, r: T, n: Vector3<T>, r_dot: T) -> Normalized<T> {
        let two = T::one() + T::one();
        // One division, then products (a division per entry costs several products).
        let inv_r = T::one() / r;
        let n_dot = (self.dot - n * r_dot) * inv_r;
        let r_ddot = n_dot.dot(&self.dot) + n.dot(&self.ddot);
        let n_ddot = (self.ddot - n * r_ddot - n_dot * (r_dot * two)) * inv_r;
        Normalized {
            unit: Self::new(n, n_dot, n_ddot),
            norm: ScalarJet {
                value: r,
                dot: r_dot,
                ddot: r_ddot,
            },
        }
    }

    /// The saturation `σ(x) = x / √(1 + xᵀx)` of (11) and (13), with exact derivatives:
    /// with `u = (1 + xᵀx)^(−1/2)`, `u̇ = −(xᵀẋ) u³`, `ü = −(ẋᵀẋ + xᵀẍ) u³ + 3 (xᵀẋ)² u⁵`
    /// and `σ = u x`.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// use vtol_control::Jet3;
    ///
    /// // σ(x) = x / √(1 + xᵀx): (3, 4, 0) has norm 5, so σ = (3, 4, 0)/√26, inside the unit ball.
    /// let s = Jet3::constant(Vector3::new(3.0, 4.0, 0.0)).saturate();
    /// assert!((s.value - Vector3::new(3.0, 4.0, 0.0) / 26f64.sqrt()).norm() < 1e-15);
    /// assert_eq!(s.dot, Vector3::zeros());
    /// ```
    #[must_use]
    #[inline]
    pub fn saturate(&self) -> Self {
        let sat = Saturation::new(&self.value).with_rate(&self.value, &self.dot);
        sat.jet(&self.value, &self.dot, &self.ddot)
    }
}

/// The saturation `σ(x) = u x`, `u = (1 + xᵀx)^(−1/2)` of (11), built in stages so that a
/// caller can use `σ(x)` and `σ̇(x)` before `ẍ` is known (the controller's `ë_v` depends on
/// `ḟ`, which depends on `σ̇(e_v)`) without computing them twice.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Saturation<T: RealField + Copy> {
    /// `√(1 + xᵀx) = 1/u` (for `V_p` (14)).
    pub(crate) root: T,
    /// `u`.
    pub(crate) u: T,
    /// `u³`.
    u3: T,
    /// `xᵀẋ`.
    xd: T,
    /// `u̇ = −(xᵀẋ) u³`.
    pub(crate) u_dot: T,
}

/// Above this `xᵀx` (‖x‖ ≥ 1e50) [`Saturation`] rescales `x` by its largest entry before
/// squaring: otherwise `xᵀx` overflows from ‖x‖ ≈ 1.3e154 on (then `u = 0` and `σ(x) = 0`
/// instead of `x/‖x‖`), and `u³`, `u⁵` underflow long before that.
const LARGE_NORM_SQ: f64 = 1e100;

/// `√(1 + LARGE_NORM_SQ)`: `root` is below it exactly on the ordinary branch (so no flag
/// is stored: the struct and the hot path stay as they were).
const LARGE_ROOT: f64 = 1e50;

impl<T: RealField + Copy> Saturation<T> {
    /// `u` at `x` (rates not yet set).
    #[inline]
    pub(crate) fn new(x: &Vector3<T>) -> Self {
        Self::new_in::<true>(x)
    }

    /// True when `x` takes the ordinary branch, `xᵀx < 1e100`. Then `root < 1e50` too
    /// (`√(1 + xᵀx)` rounds below `1e50` for every `xᵀx` below `1e100`; for `f32` both
    /// bounds are `∞`), so every method below takes its ordinary branch as well.
    #[inline(always)]
    pub(crate) fn is_ordinary(x: &Vector3<T>) -> bool {
        x.norm_squared() < nalgebra::convert(LARGE_NORM_SQ)
    }

    /// [`Saturation::new`]; with `SCALED = false` the caller has checked
    /// [`Saturation::is_ordinary`] and the large branch is left out (the same formulas,
    /// bit for bit, without the tests). `SCALED` is the same in every call on one
    /// `Saturation`.
    #[inline]
    pub(crate) fn new_in<const SCALED: bool>(x: &Vector3<T>) -> Self {
        let one = T::one();
        let n2 = x.norm_squared();
        if !SCALED || n2 < nalgebra::convert(LARGE_NORM_SQ) {
            let root = (one + n2).sqrt();
            let u = one / root;
            return Self {
                root,
                u,
                u3: u * u * u,
                xd: T::zero(),
                u_dot: T::zero(),
            };
        }
        Self::large(x)
    }

    /// True on the large branch (see [`Saturation::large`]; a NaN root, from a non-finite
    /// `x`, takes the ordinary formulas, which stay NaN).
    #[inline(always)]
    fn is_large(&self) -> bool {
        self.root >= nalgebra::convert(LARGE_ROOT)
    }

    /// `‖x‖ ≥ 1e50`: with `s = max |xᵢ|`, `y = x/s`, `u_y = (1/s² + yᵀy)^(−1/2)`, so that
    /// `u = u_y/s` and `√(1 + xᵀx) = s/u_y`. The rates are carried scaled:
    /// `xd = yᵀẏ = xᵀẋ/s²` and `u3 = u_y³/s = s² u³`, so that `u̇ = −xd · u3` still.
    #[cold]
    #[inline(never)]
    fn large(x: &Vector3<T>) -> Self {
        let one = T::one();
        // A non-finite x gives a non-finite root (NaN, ∞): `is_large` then holds and the
        // rates are NaN, which the callers' finiteness checks report.
        let s = x.amax();
        let inv_s = one / s;
        let uy = one / (inv_s * inv_s + (x * inv_s).norm_squared()).sqrt();
        Self {
            root: s / uy,
            u: uy * inv_s,
            u3: uy * uy * uy * inv_s,
            xd: T::zero(),
            u_dot: T::zero(),
        }
    }

    /// Adds `u̇` for the rate `ẋ`.
    #[inline]
    pub(crate) fn with_rate(self, x: &Vector3<T>, x_dot: &Vector3<T>) -> Self {
        self.with_rate_in::<true>(x, x_dot)
    }

    /// [`Saturation::with_rate`] (`SCALED` as in [`Saturation::new_in`]).
    #[inline]
    pub(crate) fn with_rate_in<const SCALED: bool>(
        self,
        x: &Vector3<T>,
        x_dot: &Vector3<T>,
    ) -> Self {
        debug_assert!(SCALED || !self.is_large());
        let xd = if SCALED && self.is_large() {
            Self::scaled_dot(x, x_dot)
        } else {
            x.dot(x_dot)
        };
        Self {
            xd,
            u_dot: -xd * self.u3,
            ..self
        }
    }

    /// `xᵀẋ/s²` as `(x/s)ᵀ(ẋ/s)` (the large branch: no overflow).
    #[inline(always)]
    fn scaled_dot(x: &Vector3<T>, x_dot: &Vector3<T>) -> T {
        let inv_s = T::one() / x.amax();
        (x * inv_s).dot(&(x_dot * inv_s))
    }

    /// `ü = [−(ẏᵀẏ + yᵀÿ) u_y³ + 3 (yᵀẏ)² u_y⁵]/s` with `y = x/s`, `u_y = s u` and
    /// `u3 = u_y³/s` (the large branch, see [`Saturation::large`]).
    #[inline(always)]
    fn large_u_ddot(&self, x: &Vector3<T>, x_dot: &Vector3<T>, x_ddot: &Vector3<T>) -> T {
        let one = T::one();
        let three = one + one + one;
        let s = x.amax();
        let inv_s = one / s;
        let (y, yd, ydd) = (x * inv_s, x_dot * inv_s, x_ddot * inv_s);
        let uy = self.u * s;
        (-(yd.norm_squared() + y.dot(&ydd)) + three * self.xd * self.xd * uy * uy) * self.u3
    }

    /// `(u, u̇, ü)` with `ü = −(ẋᵀẋ + xᵀẍ) u³ + 3 (xᵀẋ)² u⁵` (needs
    /// [`Saturation::with_rate`]).
    #[inline]
    pub(crate) fn u_jet(
        &self,
        x: &Vector3<T>,
        x_dot: &Vector3<T>,
        x_ddot: &Vector3<T>,
    ) -> ScalarJet<T> {
        self.u_jet_in::<true>(x, x_dot, x_ddot)
    }

    /// [`Saturation::u_jet`] (`SCALED` as in [`Saturation::new_in`]).
    #[inline]
    pub(crate) fn u_jet_in<const SCALED: bool>(
        &self,
        x: &Vector3<T>,
        x_dot: &Vector3<T>,
        x_ddot: &Vector3<T>,
    ) -> ScalarJet<T> {
        let one = T::one();
        let three = one + one + one;
        let u = self.u;
        let u_ddot = if SCALED && self.is_large() {
            self.large_u_ddot(x, x_dot, x_ddot)
        } else {
            -(x_dot.norm_squared() + x.dot(x_ddot)) * self.u3
                + three * self.xd * self.xd * self.u3 * u * u
        };
        ScalarJet {
            value: u,
            dot: self.u_dot,
            ddot: u_ddot,
        }
    }

    /// The full jet `(σ, σ̇, σ̈)` (needs [`Saturation::with_rate`]).
    #[inline]
    pub(crate) fn jet(&self, x: &Vector3<T>, x_dot: &Vector3<T>, x_ddot: &Vector3<T>) -> Jet3<T> {
        Jet3::new(*x, *x_dot, *x_ddot).scale(&self.u_jet(x, x_dot, x_ddot))
    }
}

impl<T: RealField + Copy> Add for Jet3<T> {
    type Output = Self;
    #[inline]
    fn add(self, rhs: Self) -> Self {
        Self::new(
            self.value + rhs.value,
            self.dot + rhs.dot,
            self.ddot + rhs.ddot,
        )
    }
}

impl<T: RealField + Copy> Sub for Jet3<T> {
    type Output = Self;
    #[inline]
    fn sub(self, rhs: Self) -> Self {
        Self::new(
            self.value - rhs.value,
            self.dot - rhs.dot,
            self.ddot - rhs.ddot,
        )
    }
}

impl<T: RealField + Copy> Neg for Jet3<T> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Self::new(-self.value, -self.dot, -self.ddot)
    }
}

impl<T: RealField + Copy> Mul<T> for Jet3<T> {
    type Output = Self;
    #[inline]
    fn mul(self, k: T) -> Self {
        Self::new(self.value * k, self.dot * k, self.ddot * k)
    }
}
