//! Geodesics on SO(3): the step of the virtual leader's attitude (27) and the geodesic
//! distance.

use nalgebra::{RealField, Rotation3};

use crate::exp_log::{LogParts, angle, exp, exp_axis_angle, log_parts};

/// `a · exp(λ · log(aᵀ b))`: the point a fraction `λ` of the way along the shortest
/// geodesic from `a` (λ = 0) to `b` (λ = 1). This is one step of eq. (27).
#[inline]
pub fn geodesic<T: RealField + Copy>(
    a: &Rotation3<T>,
    b: &Rotation3<T>,
    lambda: T,
) -> Rotation3<T> {
    // `aᵀ b` without materialising the transpose.
    let q = a.matrix().tr_mul(b.matrix());
    let step = match log_parts(&q) {
        LogParts::Small(u) => exp(&(u * lambda)),
        // Rebuild exp(λθ n̂) from the log's own axis and angle (no renormalisation).
        LogParts::AxisAngle(n, theta) => exp_axis_angle(&n, theta * lambda),
    };
    a * step
}

/// The geodesic (bi-invariant) distance: the angle of `aᵀ b`, in `[0, π]` rad.
#[inline]
pub fn distance<T: RealField + Copy>(a: &Rotation3<T>, b: &Rotation3<T>) -> T {
    angle(&Rotation3::from_matrix_unchecked(
        a.matrix().tr_mul(b.matrix()),
    ))
}
