//! Building the virtual leader (eqs. (26)–(33)): the weighted sums (30)–(33) and the
//! geodesic iteration (27) over the parents, with the single-parent straight line of
//! Lemma 5.

use nalgebra::{RealField, Rotation3, Vector3};
use vtol_dynamics::{VehicleParams, VehicleState, all_finite_parts};
use vtol_so3::geodesic;

use super::jet::AttitudeJet;
use super::parent::{ParentTerms, ParentView};
use super::{KinematicsMode, VirtualLeader, VirtualLeaderError};
use crate::message::Message;

/// Builds the virtual leader of a follower from its parents' messages (eqs. (26)–(32)).
///
/// `parents`, `lambda` (eq. (28), `lambda[0] = 1`) and `gamma` (eq. (30)) are in ascending
/// parent order. The fleet shares `params` (`m`, `J`). Allocation-free.
///
/// # Errors
/// [`VirtualLeaderError::NoParents`], [`VirtualLeaderError::LengthMismatch`] (parents, `λ`,
/// `γ`), [`VirtualLeaderError::FirstLambda`] (`λ_0 ≠ 1`),
/// [`VirtualLeaderError::NonFiniteMessage`], or [`VirtualLeaderError::NonFinite`] when the
/// result overflows.
///
/// # Example
/// ```
/// # use vtol_control::{Controller, Gains};
/// # use vtol_dynamics::{VehicleParams, VehicleState};
/// # use vtol_follower::{Follower, KinematicsMode, Message};
/// # use vtol_so3::{Rotation3, Vector3};
/// # let params = VehicleParams::<f64>::paper();
/// # let hover = params.mass() * params.gravity();
/// # // A hovering sender at `p` with yaw `yaw` and formation offset `p` (so its leader
/// # // estimate p − d is the origin).
/// # let msg = |p: Vector3<f64>, yaw: f64| Message {
/// #     state: VehicleState::at_rest(p, Rotation3::from_axis_angle(&Vector3::z_axis(), yaw)),
/// #     offset: p,
/// #     thrust: hover,
/// #     thrust_dot: 0.0,
/// #     thrust_ddot: 0.0,
/// #     torque: Vector3::zeros(),
/// # };
/// # // Two parents, the leader (node 0, at the origin) and a follower 2 m north yawed 0.4 rad;
/// # // λ (28) = (1, 0.5), γ (30) = (0.5, 0.5).
/// # let parents = [msg(Vector3::zeros(), 0.0), msg(Vector3::new(2.0, 0.0, 0.0), 0.4)];
/// # let (lambda, gamma) = ([1.0, 0.5], [0.5, 0.5]);
/// let vl = vtol_follower::virtual_leader(&params, &parents, &lambda, &gamma, KinematicsMode::Paper)?;
/// assert!(vl.position.norm() < 1e-12);
/// // γ (30) weights the parents' feed-forwards (32): both hover, so a_ff = g e3.
/// assert!((vl.feedforward - Vector3::new(0.0, 0.0, 10.0)).norm() < 1e-12);
/// // λ must start at 1 (28).
/// assert!(vtol_follower::virtual_leader(&params, &parents, &[0.5, 0.5], &gamma, KinematicsMode::Paper).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn virtual_leader<T: RealField + Copy>(
    params: &VehicleParams<T>,
    parents: &[Message<T>],
    lambda: &[T],
    gamma: &[T],
    mode: KinematicsMode,
) -> Result<VirtualLeader<T>, VirtualLeaderError> {
    virtual_leader_from(params, parents.iter(), lambda, gamma, mode)
}

/// [`virtual_leader`] over any (cloneable) sequence of parent messages, so that a
/// formation can read its parents' messages in place instead of copying them into an
/// inbox first. Same checks, same arithmetic, same result.
///
/// One parent (the common case of a tree, and any follower left with one live parent)
/// takes a straight-line path: with `γ = λ = 1` (28), (30) the sums have one term and the
/// iteration (27) stops at the parent, so the virtual leader is the parent's own attitude,
/// rates, leader estimate and feed-forward (Lemma 5), bit for bit what the loop gives.
///
/// # Errors
/// As [`virtual_leader`].
///
/// # Example
/// ```
/// # use vtol_control::{Controller, Gains};
/// # use vtol_dynamics::{VehicleParams, VehicleState};
/// # use vtol_follower::{Follower, KinematicsMode, Message};
/// # use vtol_so3::{Rotation3, Vector3};
/// # let params = VehicleParams::<f64>::paper();
/// # let hover = params.mass() * params.gravity();
/// # // A hovering sender at `p` with yaw `yaw` and formation offset `p` (so its leader
/// # // estimate p − d is the origin).
/// # let msg = |p: Vector3<f64>, yaw: f64| Message {
/// #     state: VehicleState::at_rest(p, Rotation3::from_axis_angle(&Vector3::z_axis(), yaw)),
/// #     offset: p,
/// #     thrust: hover,
/// #     thrust_dot: 0.0,
/// #     thrust_ddot: 0.0,
/// #     torque: Vector3::zeros(),
/// # };
/// # // Two parents, the leader (node 0, at the origin) and a follower 2 m north yawed 0.4 rad;
/// # // λ (28) = (1, 0.5), γ (30) = (0.5, 0.5).
/// # let parents = [msg(Vector3::zeros(), 0.0), msg(Vector3::new(2.0, 0.0, 0.0), 0.4)];
/// # let (lambda, gamma) = ([1.0, 0.5], [0.5, 0.5]);
/// let from_slice = vtol_follower::virtual_leader(&params, &parents, &lambda, &gamma, KinematicsMode::Exact)?;
/// let from_iter = vtol_follower::virtual_leader_from(&params, parents.iter(), &lambda, &gamma, KinematicsMode::Exact)?;
/// assert_eq!(from_slice, from_iter);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[inline(always)]
pub fn virtual_leader_from<'a, T, P, I>(
    params: &VehicleParams<T>,
    parents: I,
    lambda: &[T],
    gamma: &[T],
    mode: KinematicsMode,
) -> Result<VirtualLeader<T>, VirtualLeaderError>
where
    T: RealField + Copy + 'a,
    P: ParentView<'a, T>,
    I: ExactSizeIterator<Item = P> + Clone,
{
    if parents.len() != lambda.len() || parents.len() != gamma.len() {
        return Err(VirtualLeaderError::LengthMismatch {
            parents: parents.len(),
            lambda: lambda.len(),
            gamma: gamma.len(),
        });
    }
    let (Some(first), Some(&lambda0)) = (parents.clone().next(), lambda.first()) else {
        return Err(VirtualLeaderError::NoParents);
    };
    if lambda0 != T::one() {
        return Err(VirtualLeaderError::FirstLambda {
            value: vtol_so3::to_f64(lambda0),
        });
    }
    match gamma {
        [g] => single_parent(params, &first, *g, mode),
        _ => several_parents(params, parents, lambda, gamma, mode),
    }
}

/// The sums (30)–(33) for one parent with weight `g`, added to `out` (all but the
/// attitude and, in `Exact` mode, the rates).
#[inline(always)]
fn accumulate<T: RealField + Copy>(
    out: &mut VirtualLeader<T>,
    s: &VehicleState<T>,
    m: &Message<T>,
    terms: &ParentTerms<T>,
    g: T,
    inv_m: T,
    mode: KinematicsMode,
) {
    out.position += (s.position - m.offset) * g;
    out.velocity += s.velocity * g;
    out.feedforward += terms.a * (g * inv_m);
    out.feedforward_dot += terms.a_dot * (g * inv_m);
    out.feedforward_ddot += terms.a_ddot * (g * inv_m);
    out.torque += m.torque * g;
    if mode == KinematicsMode::Paper {
        out.angular_velocity += s.angular_velocity * g;
        out.angular_acceleration += terms.w_dot * g;
    }
}

/// A virtual leader with the attitude `r` and every sum at zero.
#[inline(always)]
fn zero_leader<T: RealField + Copy>(r: Rotation3<T>) -> VirtualLeader<T> {
    let zero = Vector3::zeros();
    VirtualLeader {
        attitude: r,
        angular_velocity: zero,
        angular_acceleration: zero,
        torque: zero,
        position: zero,
        velocity: zero,
        feedforward: zero,
        feedforward_dot: zero,
        feedforward_ddot: zero,
    }
}

/// The single-parent case of [`virtual_leader_from`] (the loop of [`several_parents`]
/// with one pass and no geodesic step).
#[inline(always)]
pub(super) fn single_parent<'a, T, P>(
    params: &VehicleParams<T>,
    p: &P,
    g: T,
    mode: KinematicsMode,
) -> Result<VirtualLeader<T>, VirtualLeaderError>
where
    T: RealField + Copy + 'a,
    P: ParentView<'a, T>,
{
    if !p.is_finite() {
        return Err(VirtualLeaderError::NonFiniteMessage { index: 0 });
    }
    let (m, s) = (p.message(), p.state());
    let terms = p.terms(params);
    let inv_m = T::one() / params.mass();
    let mut out = zero_leader(s.attitude);
    accumulate(&mut out, s, m, &terms, g, inv_m, mode);
    if mode == KinematicsMode::Exact {
        // The jet of (27) is the parent's own: `R_j`, `ω_j`, `ω̇_j`.
        out.angular_velocity = s.angular_velocity;
        out.angular_acceleration = terms.w_dot;
    }
    finite_or_error(out)
}

/// Two or more parents: the sums (30)–(33) and the geodesic iteration (27).
#[inline(always)]
pub(super) fn several_parents<'a, T, P, I>(
    params: &VehicleParams<T>,
    parents: I,
    lambda: &[T],
    gamma: &[T],
    mode: KinematicsMode,
) -> Result<VirtualLeader<T>, VirtualLeaderError>
where
    T: RealField + Copy + 'a,
    P: ParentView<'a, T>,
    I: ExactSizeIterator<Item = P> + Clone,
{
    let inv_m = T::one() / params.mass();
    let mut edges = parents.zip(gamma).zip(lambda);
    let Some(((first, &g0), _)) = edges.next() else {
        return Err(VirtualLeaderError::NoParents);
    };
    // One pass: the sums (30)–(33) and the geodesic iteration (27) are independent, so
    // doing them together gives the same values as two passes. A non-finite message is
    // reported before anything is returned, with its index, as a separate check would.
    if !first.is_finite() {
        return Err(VirtualLeaderError::NonFiniteMessage { index: 0 });
    }
    let (m, s) = (first.message(), first.state());
    let terms = first.terms(params);
    // (27); the first parent has λ = 1: the iteration starts at it.
    let mut out = zero_leader(s.attitude);
    accumulate(&mut out, s, m, &terms, g0, inv_m, mode);
    // `Exact`: the attitude jet of (27), started at the first parent.
    let mut acc = AttitudeJet {
        r: s.attitude,
        w: s.angular_velocity,
        w_dot: terms.w_dot,
    };
    for (k, ((p, &g), &l)) in edges.enumerate() {
        if !p.is_finite() {
            return Err(VirtualLeaderError::NonFiniteMessage { index: k + 1 });
        }
        let (m, s) = (p.message(), p.state());
        let terms = p.terms(params);
        accumulate(&mut out, s, m, &terms, g, inv_m, mode);
        match mode {
            KinematicsMode::Paper => out.attitude = geodesic(&out.attitude, &s.attitude, l),
            KinematicsMode::Exact => {
                let jet = AttitudeJet {
                    r: s.attitude,
                    w: s.angular_velocity,
                    w_dot: terms.w_dot,
                };
                acc = acc.geodesic_step(&jet, l);
            }
        }
    }
    if mode == KinematicsMode::Exact {
        out.attitude = acc.r;
        out.angular_velocity = acc.w;
        out.angular_acceleration = acc.w_dot;
    }
    finite_or_error(out)
}

#[inline(always)]
fn finite_or_error<T: RealField + Copy>(
    out: VirtualLeader<T>,
) -> Result<VirtualLeader<T>, VirtualLeaderError> {
    let finite = all_finite_parts(&[
        out.attitude.matrix().as_slice(),
        out.angular_velocity.as_slice(),
        out.angular_acceleration.as_slice(),
        out.torque.as_slice(),
        out.position.as_slice(),
        out.velocity.as_slice(),
        out.feedforward.as_slice(),
        out.feedforward_dot.as_slice(),
        out.feedforward_ddot.as_slice(),
    ]);
    if finite {
        Ok(out)
    } else {
        Err(VirtualLeaderError::NonFinite)
    }
}
