//! Geodesics on SO(3): the step of the virtual leader's attitude (27) and the geodesic
//! distance.

use nalgebra::{RealField, Rotation3};

use crate::exp_log::{angle, exp, log};

/// `a · exp(λ · log(aᵀ b))`: the point a fraction `λ` of the way along the shortest
/// geodesic from `a` (λ = 0) to `b` (λ = 1). This is one step of eq. (27).
pub fn geodesic<T: RealField + Copy>(
    a: &Rotation3<T>,
    b: &Rotation3<T>,
    lambda: T,
) -> Rotation3<T> {
    let u = log(&(a.transpose() * b));
    a * exp(&(u * lambda))
}

/// The geodesic (bi-invariant) distance: the angle of `aᵀ b`, in `[0, π]` rad.
pub fn distance<T: RealField + Copy>(a: &Rotation3<T>, b: &Rotation3<T>) -> T {
    angle(&(a.transpose() * b))
}
