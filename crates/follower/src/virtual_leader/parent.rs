//! What a virtual leader reads of one parent (eqs. (30)–(33)): the terms derived from its
//! message alone ([`ParentTerms`]), computed once per parent, and the views of a parent
//! ([`ParentView`]: a message, or what a formation's node [`Published`]).

use nalgebra::{RealField, Vector3};
use vtol_dynamics::{VehicleParams, VehicleState};

use crate::message::Message;

/// What every child's virtual leader derives from one parent's message alone: `ω̇_j` and
/// `f_j R_j e₃` with its first two time derivatives (see
/// [`virtual_leader`](super::virtual_leader)). A formation computes them once per parent
/// instead of once per edge.
#[derive(Debug, Clone, Copy)]
pub struct ParentTerms<T: RealField + Copy> {
    pub(super) w_dot: Vector3<T>,
    pub(super) a: Vector3<T>,
    pub(super) a_dot: Vector3<T>,
    pub(super) a_ddot: Vector3<T>,
}

impl<T: RealField + Copy> ParentTerms<T> {
    /// `ω̇_j = J⁻¹((Jω_j)^∧ω_j + τ_j)`; `(f R e₃)˙ = ḟ R e₃ + f R (ω × e₃)`;
    /// `(f R e₃)¨ = f̈ R e₃ + 2 ḟ R (ω × e₃) + f R (ω × (ω × e₃) + ω̇ × e₃)`.
    #[inline]
    pub fn new(params: &VehicleParams<T>, m: &Message<T>) -> Self {
        Self::of(params, &m.state, m)
    }

    /// [`ParentTerms::new`] with the sender's state `s` given apart (`m.state` unread).
    #[inline]
    pub fn of(params: &VehicleParams<T>, s: &VehicleState<T>, m: &Message<T>) -> Self {
        let two = T::one() + T::one();
        let w = s.angular_velocity;
        let w_dot = params.angular_acceleration(&w, &m.torque);
        let r = s.attitude.matrix();
        let b3 = r.column(2);
        // In components, without products with the zeros of e₃: R (ω × e₃) = ω_y R e₁ −
        // ω_x R e₂; ω × (ω × e₃) + ω̇ × e₃ = (ω_x ω_z + ω̇_y, ω_y ω_z − ω̇_x, −(ω_x² + ω_y²)).
        let r_we3 = r.column(0) * w.y - r.column(1) * w.x;
        let c = Vector3::new(
            w.x * w.z + w_dot.y,
            w.y * w.z - w_dot.x,
            -(w.x * w.x + w.y * w.y),
        );
        Self {
            w_dot,
            a: b3 * m.thrust,
            a_dot: b3 * m.thrust_dot + r_we3 * m.thrust,
            a_ddot: b3 * m.thrust_ddot + r_we3 * (two * m.thrust_dot) + (r * c) * m.thrust,
        }
    }
}

/// A parent as [`virtual_leader_from`](super::virtual_leader_from) sees it: its message,
/// its [`ParentTerms`] (computed from the message, or precomputed by the sender) and
/// whether the message is finite (checked here, or once by the sender).
pub trait ParentView<'a, T: RealField + Copy> {
    /// The message.
    fn message(&self) -> &'a Message<T>;
    /// The sender's state (`message().state`, or the same state read in place).
    fn state(&self) -> &'a VehicleState<T> {
        &self.message().state
    }
    /// The terms derived from it.
    fn terms(&self, params: &VehicleParams<T>) -> ParentTerms<T>;
    /// [`Message::is_finite`].
    fn is_finite(&self) -> bool {
        self.message().is_finite()
    }
}

impl<'a, T: RealField + Copy> ParentView<'a, T> for &'a Message<T> {
    #[inline]
    fn message(&self) -> &'a Message<T> {
        self
    }
    #[inline]
    fn terms(&self, params: &VehicleParams<T>) -> ParentTerms<T> {
        ParentTerms::new(params, self)
    }
}

/// What a formation's node publishes in place: its message, the message's
/// [`ParentTerms`] and its finiteness, both computed once by the sender for all children.
/// The state is read from `state`: the message's own, or (without sensor noise) the
/// integrator's stage state it would be a copy of.
#[derive(Clone, Copy)]
pub struct Published<'a, T: RealField + Copy> {
    /// The message.
    pub message: &'a Message<T>,
    /// The sender's state: `message.state`, or the integrator's state it is a copy of.
    pub state: &'a VehicleState<T>,
    /// The message's [`ParentTerms`], computed once by the sender.
    pub terms: &'a ParentTerms<T>,
    /// [`Message::is_finite`], checked once by the sender.
    pub finite: bool,
}

impl<'a, T: RealField + Copy> ParentView<'a, T> for Published<'a, T> {
    #[inline]
    fn message(&self) -> &'a Message<T> {
        self.message
    }
    #[inline]
    fn state(&self) -> &'a VehicleState<T> {
        self.state
    }
    #[inline]
    fn terms(&self, _: &VehicleParams<T>) -> ParentTerms<T> {
        *self.terms
    }
    #[inline]
    fn is_finite(&self) -> bool {
        self.finite
    }
}
