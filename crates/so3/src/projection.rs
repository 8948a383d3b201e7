//! From raw 3×3 matrices to rotations: the nearest rotation (SVD projection) and a checked
//! constructor.

use nalgebra::{Matrix3, RealField, Rotation3};

use crate::error::So3Error;
use crate::scalar::{all_finite, to_f64};

/// The rotation nearest to `m` in the Frobenius norm: `U diag(1, 1, det(U Vᵀ)) Vᵀ` from
/// the SVD `m = U Σ Vᵀ` (orthogonal Procrustes).
///
/// Errors on non-finite entries or if the SVD does not converge. For a rank-deficient
/// `m` the nearest rotation is not unique; one of them is returned.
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
/// Errors, in this order: [`So3Error::NonFinite`] (entries, then a non-finite `tolerance`),
/// [`So3Error::NotOrthonormal`], [`So3Error::Reflection`].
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
