//! From raw 3×3 matrices to rotations: the nearest rotation (SVD projection) and a checked
//! constructor.

use nalgebra::{Matrix3, RealField, Rotation3};

use crate::error::So3Error;
use crate::scalar::{all_finite, to_f64};

/// The rotation nearest to `m` in the Frobenius norm: `U diag(1, 1, det(U Vᵀ)) Vᵀ` from
/// the SVD `m = U Σ Vᵀ` (orthogonal Procrustes).
///
/// For a rank-deficient `m` the nearest rotation is not unique; one of them is returned.
///
/// # Errors
/// [`So3Error::NonFinite`] for a non-finite entry, [`So3Error::SvdFailed`] if the SVD
/// does not converge.
///
/// ```
/// use vtol_so3::{Matrix3, Vector3, exp, nearest_rotation};
///
/// // A rotation with a little noise on its entries is projected back onto SO(3).
/// let r = exp(&Vector3::new(0.1, 0.2, 0.3));
/// let noisy = r.matrix() + Matrix3::from_element(1e-6);
/// let p = nearest_rotation(&noisy).unwrap();
/// assert!((p.matrix().transpose() * p.matrix() - Matrix3::identity()).amax() < 1e-14);
/// assert!((p.matrix() - r.matrix()).amax() < 1e-5);
/// assert!(nearest_rotation(&Matrix3::from_element(f64::NAN)).is_err());
/// ```
pub fn nearest_rotation<T: RealField + Copy>(m: &Matrix3<T>) -> Result<Rotation3<T>, So3Error> {
    if !all_finite(m) {
        return Err(So3Error::NonFinite { what: "matrix" });
    }
    // The polar factor is scale invariant: normalise so that forming MᵀM inside the 3×3
    // SVD can neither overflow nor underflow.
    let scale = m.amax();
    let m = if scale > T::zero() { m / scale } else { *m };
    let svd = m
        .try_svd(true, true, T::default_epsilon(), 200)
        .ok_or(So3Error::SvdFailed)?;
    let (u, v_t) = match (svd.u, svd.v_t) {
        (Some(u), Some(v_t)) => (u, v_t),
        _ => return Err(So3Error::SvdFailed),
    };
    let mut d = Matrix3::identity();
    d[(2, 2)] = (u * v_t).determinant().signum();
    // Singular values come sorted in decreasing order, so the sign flip lands on the
    // smallest one, as the Procrustes solution requires.
    Ok(Rotation3::from_matrix_unchecked(u * d * v_t))
}

/// Checks that `m` is a rotation: finite, `max |mᵀm − I| ≤ tolerance`, `det m > 0`.
/// Returns it unchanged (not re-projected) as a [`Rotation3`]; use [`nearest_rotation`] to
/// project a matrix that is only approximately orthonormal.
///
/// # Errors
/// In this order: [`So3Error::NonFinite`] (entries, then a non-finite `tolerance`),
/// [`So3Error::NotOrthonormal`], [`So3Error::Reflection`].
///
/// ```
/// use vtol_so3::{Matrix3, So3Error, Vector3, exp, rotation_from_matrix};
///
/// let r = exp(&Vector3::new(0.1, 0.2, 0.3));
/// assert_eq!(rotation_from_matrix(r.matrix(), 1e-12).unwrap(), r);
/// let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
/// assert!(matches!(rotation_from_matrix(&mirror, 1e-12), Err(So3Error::Reflection { .. })));
/// ```
pub fn rotation_from_matrix<T: RealField + Copy>(
    m: &Matrix3<T>,
    tolerance: T,
) -> Result<Rotation3<T>, So3Error> {
    if !all_finite(m) {
        return Err(So3Error::NonFinite { what: "matrix" });
    }
    if !tolerance.is_finite() {
        return Err(So3Error::NonFinite { what: "tolerance" });
    }
    let deviation = (m.transpose() * m - Matrix3::identity()).amax();
    if !deviation.is_finite() || deviation > tolerance {
        return Err(So3Error::NotOrthonormal {
            deviation: to_f64(deviation),
            tolerance: to_f64(tolerance),
        });
    }
    let det = m.determinant();
    if det < T::zero() {
        return Err(So3Error::Reflection { det: to_f64(det) });
    }
    Ok(Rotation3::from_matrix_unchecked(*m))
}

/// The tolerance of [`check_rotation`] for the scalar `T`: `√ε` (1.5e-8 for `f64`, 3.5e-4
/// for `f32`). Far above the drift of the Lie-group integrators (`‖RᵀR − I‖ < 1e-12`
/// after 10⁶ `f64` steps) and of a rotation parsed from 17 digits, far below any matrix
/// that is not meant as a rotation.
#[inline]
#[must_use]
pub fn rotation_tolerance<T: RealField + Copy>() -> T {
    T::default_epsilon().sqrt()
}

/// A cheap check that `m` is a rotation, for public entry points that take an attitude
/// from outside: `max |mᵀm − I| ≤ tolerance` from the six column dot products, and
/// `det m = b₃ · (b₁ × b₂) > 0` (for an orthonormal `m`, `det = ±1`). About 30
/// multiplications; NaN and ±∞ entries fail it.
///
/// # Errors
/// In this order: [`So3Error::NonFinite`] (`what` = "matrix"),
/// [`So3Error::NotOrthonormal`], [`So3Error::Reflection`]. `Ok` exactly when
/// [`rotation_from_matrix`] with the same tolerance is `Ok` (up to the rounding of the
/// deviation, which is computed from the same products).
#[inline]
pub fn check_rotation<T: RealField + Copy>(m: &Matrix3<T>, tolerance: T) -> Result<(), So3Error> {
    // Scalar code (nalgebra's generic `dot` is not inlined here and costs ~30
    // instructions a call).
    let col = |j: usize| [m[(0, j)], m[(1, j)], m[(2, j)]];
    let dot = |a: [T; 3], b: [T; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (b1, b2, b3) = (col(0), col(1), col(2));
    let one = T::one();
    let deviation = (dot(b1, b1) - one)
        .abs()
        .max((dot(b2, b2) - one).abs())
        .max((dot(b3, b3) - one).abs())
        .max(dot(b1, b2).abs())
        .max(dot(b1, b3).abs())
        .max(dot(b2, b3).abs());
    let cross = [
        b1[1] * b2[2] - b1[2] * b2[1],
        b1[2] * b2[0] - b1[0] * b2[2],
        b1[0] * b2[1] - b1[1] * b2[0],
    ];
    let det = dot(b3, cross);
    // `max` may drop a NaN operand, but a NaN entry anywhere makes `det` NaN (every entry
    // reaches it through a product), and an infinite one makes a column norm infinite:
    // both fail a comparison, so the entries need no separate test on the fast path.
    if deviation <= tolerance && det > T::zero() {
        return Ok(());
    }
    Err(rotation_failure(m, deviation, det, tolerance))
}

/// The error of a failed [`check_rotation`].
#[cold]
#[inline(never)]
fn rotation_failure<T: RealField + Copy>(
    m: &Matrix3<T>,
    deviation: T,
    det: T,
    tolerance: T,
) -> So3Error {
    if !all_finite(m) {
        So3Error::NonFinite { what: "matrix" }
    } else if deviation <= tolerance {
        So3Error::Reflection { det: to_f64(det) }
    } else {
        So3Error::NotOrthonormal {
            deviation: to_f64(deviation),
            tolerance: to_f64(tolerance),
        }
    }
}
