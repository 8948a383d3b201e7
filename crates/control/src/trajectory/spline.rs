//! The septic spline of minimum snap through timed knots: the piecewise polynomial of
//! degree 7 that minimises `∫ ‖x⁗‖² dt` among all C³ interpolants, hence continuous up to
//! the 6th derivative at interior knots (its Euler–Lagrange condition), and in particular
//! up to snap, as the law's `ä_ff = −x⁗_d` needs.
//!
//! # Construction
//! Each segment `k` (duration `h`) is the septic Hermite interpolant of the knot values
//! `(p, ẋ, ẍ, x⃛)` at both ends; its snap cost is a quadratic form `yᵀQ_k y` in those
//! 8 values (`Q_k = h⁻⁷ D M⁻ᵀ Q̂ M⁻¹ D`, `M` the Hermite conditions on `[0, 1]`, `Q̂` the
//! Gram matrix of the monomials' 4th derivatives, `D = diag(1, h, h², h³, 1, h, h², h³)`).
//! With the positions fixed, the cost's stationarity in the free knot derivatives is a
//! symmetric positive-definite block-tridiagonal system (3×3 blocks, one right-hand side
//! per channel), solved by block elimination in `O(N)`. Times are scaled by the mean
//! segment duration first, so the blocks are `O(1)` for any time unit.
//!
//! Ends: [`EndCondition::Rest`] fixes `ẋ = ẍ = x⃛ = 0` at both ends (waypoints flown from
//! rest to rest); [`EndCondition::Natural`] leaves them free (the variational natural
//! conditions `x⁽⁴⁾ = x⁽⁵⁾ = x⁽⁶⁾ = 0`, for samples of a trajectory already in motion).

use alloc::vec::Vec;

use nalgebra::{Matrix3, Matrix3x4, RealField, RowVector4, SMatrix, Vector3};
use vtol_so3::to_f64;

use super::TrajectoryError;

/// The number of channels (x, y, z, ψ).
pub(crate) const CHANNELS: usize = 4;

/// Knot derivatives at the two ends of a [`SepticSpline`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EndCondition {
    /// `ẋ = ẍ = x⃛ = 0` at both ends.
    Rest,
    /// Free end derivatives (natural septic spline).
    Natural,
}

/// One segment: start time, duration and the monomial coefficients in `τ = (t − t0)/h`.
#[derive(Debug, Clone, PartialEq)]
struct Segment<T: RealField + Copy> {
    t0: T,
    inv_h: T,
    coeffs: [[T; 8]; CHANNELS],
}

/// A septic spline of minimum snap in 4 channels, C⁶ at interior knots.
#[derive(Debug, Clone, PartialEq)]
pub struct SepticSpline<T: RealField + Copy> {
    segments: Vec<Segment<T>>,
    first: [T; CHANNELS],
    last: [T; CHANNELS],
    t_end: T,
}

/// `k!/(k−n)!` (0 for `k < n`).
fn falling(k: usize, n: usize) -> f64 {
    if k < n {
        0.0
    } else {
        ((k - n + 1)..=k).map(|i| i as f64).product()
    }
}

/// `M⁻¹` (monomial coefficients from the scaled Hermite data) and
/// `K = M⁻ᵀ Q̂ M⁻¹` (snap cost in the scaled data), on `[0, 1]`.
fn hermite<T: RealField + Copy>() -> Option<(SMatrix<T, 8, 8>, SMatrix<T, 8, 8>)> {
    let c = |x: f64| nalgebra::convert::<f64, T>(x);
    let mut m = SMatrix::<T, 8, 8>::zeros();
    let mut q = SMatrix::<T, 8, 8>::zeros();
    for n in 0..4 {
        m[(n, n)] = c(falling(n, n));
        for k in n..8 {
            m[(4 + n, k)] = c(falling(k, n));
        }
    }
    for k in 4..8 {
        for l in 4..8 {
            q[(k, l)] = c(falling(k, 4) * falling(l, 4) / (k + l - 7) as f64);
        }
    }
    let m_inv = m.try_inverse()?;
    let cost = m_inv.transpose() * q * m_inv;
    Some((m_inv, cost))
}

/// Validates `times` (finite, strictly increasing, at least 2) and `values` (finite, one per
/// time), naming `field`.
fn validate<T: RealField + Copy>(
    times: &[T],
    values: &[[T; CHANNELS]],
    field: &'static str,
) -> Result<(), TrajectoryError> {
    if times.len() < 2 {
        return Err(TrajectoryError::TooFewPoints {
            field,
            got: times.len(),
            need: 2,
        });
    }
    if values.len() != times.len() {
        return Err(TrajectoryError::LengthMismatch {
            field,
            got: values.len(),
            expected: times.len(),
        });
    }
    for (i, t) in times.iter().enumerate() {
        if !t.is_finite() {
            return Err(TrajectoryError::NonFinite {
                field: "times",
                index: i,
            });
        }
        if i > 0 && *t <= times[i - 1] {
            return Err(TrajectoryError::NonIncreasingTimes {
                index: i,
                previous: to_f64(times[i - 1]),
                time: to_f64(*t),
            });
        }
    }
    for (i, v) in values.iter().enumerate() {
        if !v.iter().all(|x| x.is_finite()) {
            return Err(TrajectoryError::NonFinite { field, index: i });
        }
    }
    Ok(())
}

impl<T: RealField + Copy> SepticSpline<T> {
    /// The spline of minimum snap through `values[i]` at `times[i]` (strictly increasing,
    /// at least 2), with the end condition `ends`; `field` names `values` in errors.
    ///
    /// # Errors
    /// [`TrajectoryError`] for fewer than 2 knots, mismatched lengths, non-finite entries or
    /// non-increasing times.
    pub fn new(
        times: &[T],
        values: &[[T; CHANNELS]],
        ends: EndCondition,
        field: &'static str,
    ) -> Result<Self, TrajectoryError> {
        validate(times, values, field)?;
        let n = times.len() - 1;
        let (m_inv, k_hat) = hermite::<T>().ok_or(TrajectoryError::Singular { knot: 0 })?;
        let scale = (times[n] - times[0]) / nalgebra::convert::<f64, T>(n as f64);
        let h: Vec<T> = times.windows(2).map(|w| (w[1] - w[0]) / scale).collect();
        let p = |i: usize| RowVector4::from_row_slice(&values[i]);
        // Diagonal blocks, super-diagonal blocks, right-hand sides.
        let mut a = alloc::vec![Matrix3::<T>::zeros(); n + 1];
        let mut b = alloc::vec![Matrix3::<T>::zeros(); n];
        let mut r = alloc::vec![Matrix3x4::<T>::zeros(); n + 1];
        for (k, &hk) in h.iter().enumerate() {
            let d = [T::one(), hk, hk * hk, hk * hk * hk];
            let inv7 = T::one() / (hk * hk * hk * hk * hk * hk * hk);
            let q = SMatrix::<T, 8, 8>::from_fn(|i, j| k_hat[(i, j)] * d[i % 4] * d[j % 4] * inv7);
            let (pk, pk1) = (p(k), p(k + 1));
            a[k] += q.fixed_view::<3, 3>(1, 1);
            a[k + 1] += q.fixed_view::<3, 3>(5, 5);
            b[k] += q.fixed_view::<3, 3>(1, 5);
            r[k] -= q.fixed_view::<3, 1>(1, 0) * pk + q.fixed_view::<3, 1>(1, 4) * pk1;
            r[k + 1] -= q.fixed_view::<3, 1>(5, 0) * pk + q.fixed_view::<3, 1>(5, 4) * pk1;
        }
        if ends == EndCondition::Rest {
            // Fixed zero derivatives: identity rows, no coupling (the known zeros add
            // nothing to the neighbours' right-hand sides).
            for i in [0, n] {
                a[i] = Matrix3::identity();
                r[i] = Matrix3x4::zeros();
            }
            b[0] = Matrix3::zeros();
            b[n - 1] = Matrix3::zeros();
        }
        // Block elimination (SPD: the Schur complements stay SPD, no pivoting needed).
        let mut a_inv = Vec::with_capacity(n + 1);
        a_inv.push(
            a[0].try_inverse()
                .ok_or(TrajectoryError::Singular { knot: 0 })?,
        );
        for i in 1..=n {
            let l = b[i - 1].transpose() * a_inv[i - 1];
            let schur = a[i] - l * b[i - 1];
            let prev = r[i - 1];
            r[i] -= l * prev;
            a_inv.push(
                schur
                    .try_inverse()
                    .ok_or(TrajectoryError::Singular { knot: i })?,
            );
        }
        let mut y = alloc::vec![Matrix3x4::<T>::zeros(); n + 1];
        y[n] = a_inv[n] * r[n];
        for i in (0..n).rev() {
            y[i] = a_inv[i] * (r[i] - b[i] * y[i + 1]);
        }
        let segments = (0..n)
            .map(|k| {
                let hk = h[k];
                let d = [hk, hk * hk, hk * hk * hk];
                let mut coeffs = [[T::zero(); 8]; CHANNELS];
                for (ch, out) in coeffs.iter_mut().enumerate() {
                    let mut s = SMatrix::<T, 8, 1>::zeros();
                    s[0] = values[k][ch];
                    s[4] = values[k + 1][ch];
                    for j in 0..3 {
                        s[1 + j] = y[k][(j, ch)] * d[j];
                        s[5 + j] = y[k + 1][(j, ch)] * d[j];
                    }
                    let c = m_inv * s;
                    out.copy_from_slice(c.as_slice());
                }
                Segment {
                    t0: times[k],
                    inv_h: T::one() / (hk * scale),
                    coeffs,
                }
            })
            .collect();
        Ok(Self {
            segments,
            first: values[0],
            last: values[n],
            t_end: times[n],
        })
    }

    /// The first knot's time.
    pub fn start_time(&self) -> T {
        self.segments[0].t0
    }

    /// The last knot's time.
    pub fn end_time(&self) -> T {
        self.t_end
    }

    /// `out[n][c]`: the `n`-th time derivative (`n = 0..4`) of channel `c` at `t`. Before
    /// the first knot and after the last, the end value with zero derivatives (a hover;
    /// continuous with [`EndCondition::Rest`]). A NaN `t` gives NaN.
    pub fn evaluate(&self, t: T) -> [[T; CHANNELS]; 5] {
        if t.partial_cmp(&t).is_none() {
            // NaN in, NaN out (caught by `from_flat`'s finiteness check).
            return [[t; CHANNELS]; 5];
        }
        let mut out = [[T::zero(); CHANNELS]; 5];
        if t < self.start_time() || t > self.t_end {
            out[0] = if t > self.t_end {
                self.last
            } else {
                self.first
            };
            return out;
        }
        let k = self.segments.partition_point(|s| s.t0 <= t).max(1) - 1;
        let seg = &self.segments[k];
        let tau = (t - seg.t0) * seg.inv_h;
        for (ch, c) in seg.coeffs.iter().enumerate() {
            let mut scale = T::one();
            for (n, row) in out.iter_mut().enumerate() {
                // Horner for the n-th derivative of Σ c_k τ^k.
                let mut acc = T::zero();
                for j in (n..8).rev() {
                    acc = acc * tau + c[j] * nalgebra::convert::<f64, T>(falling(j, n));
                }
                row[ch] = acc * scale;
                scale *= seg.inv_h;
            }
        }
        out
    }
}

/// `[x, y, z, ψ]` of a position and a yaw.
pub(crate) fn channels<T: RealField + Copy>(p: &Vector3<T>, yaw: T) -> [T; CHANNELS] {
    [p.x, p.y, p.z, yaw]
}
