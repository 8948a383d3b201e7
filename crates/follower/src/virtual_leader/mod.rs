//! The virtual leader of follower `i` (eqs. (26)–(32)), built from its parents' messages.
//!
//! - Attitude: the iterated geodesic combination (27), `R ← R exp(λ_ij log(Rᵀ R_j))` over
//!   the parents in ascending order. The smallest-index parent has `λ = 1` (28), so the
//!   iteration starts exactly at that parent.
//! - Position and velocity (32) with erratum 8: `p_vt = Σ γ_ij (p_j − d_j0)`,
//!   `v_vt = Σ γ_ij v_j`, `γ` from (30).
//! - Feed-forward `a_ff = Σ γ_ij (f_j/m) R_j e₃` (33) with its first two time derivatives,
//!   from each parent's `f, ḟ, f̈, ω_j` and `ω̇_j = J⁻¹((Jω_j)^∧ω_j + τ_j)` (the fleet
//!   shares `m` and `J`, Section V).
//! - Heading `b1d = R_vt e₁` (Algorithm 1, step 5) with `ḃ1d`, `b̈1d` from the virtual
//!   leader's body rate and its derivative, which [`KinematicsMode`] selects.

use nalgebra::{RealField, Rotation3, Vector3};
use vtol_control::TrackingReference;
use vtol_dynamics::{VehicleParams, VehicleState, all_finite_parts};
use vtol_so3::{exp, geodesic, log, right_jacobian, right_jacobian_derivative, right_jacobian_inv};

use crate::message::Message;

/// How the virtual leader's body rate `ω_vt` and its derivative are obtained (erratum 4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum KinematicsMode {
    /// The paper's choice: `ω_vt = Σ γ_ij ω_j` (30) and `ω̇_vt = Σ γ_ij ω̇_j` (26). Exact
    /// when all parents share one attitude (Lemma 5), an approximation of the true rate of
    /// (27) during transients.
    #[default]
    Paper,
    /// The true first and second time derivatives of (27), propagated through every
    /// geodesic step with the exp/log Jacobians.
    Exact,
}

/// Why a virtual leader could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum VirtualLeaderError {
    /// No parents: `N_i = ∅`.
    #[error("the virtual leader needs at least one parent")]
    NoParents,
    /// The slices of parents, `λ` and `γ` differ in length.
    #[error("{parents} parents but {lambda} λ and {gamma} γ")]
    LengthMismatch {
        /// Number of parent messages.
        parents: usize,
        /// Number of `λ`.
        lambda: usize,
        /// Number of `γ`.
        gamma: usize,
    },
    /// The first parent's `λ` is not 1 (eq. (28)).
    #[error("λ of the first parent must be 1 (eq. (28)), got {value}")]
    FirstLambda {
        /// The value given.
        value: f64,
    },
    /// A parent's message holds NaN or ±∞.
    #[error("message of parent #{index} (in ascending parent order) is not finite")]
    NonFiniteMessage {
        /// The parent's position in the parent list.
        index: usize,
    },
    /// The result is not finite (e.g. `λ` or `γ` not finite).
    #[error("virtual leader is not finite")]
    NonFinite,
}

/// The virtual leader `vt_i` of one follower (eqs. (26)–(32)): what its tracking
/// reference is built from, kept for logging.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: RealField + Copy + serde::Serialize",
        deserialize = "T: RealField + Copy + serde::Deserialize<'de>"
    ))
)]
pub struct VirtualLeader<T: RealField + Copy> {
    /// `R_vt` from the geodesic iteration (27).
    pub attitude: Rotation3<T>,
    /// `ω_vt` (body frame of `R_vt`): (30) in `Paper` mode, the true rate of (27) in
    /// `Exact` mode.
    pub angular_velocity: Vector3<T>,
    /// `ω̇_vt`: `Σ γ_ij ω̇_j` in `Paper` mode, the true one in `Exact` mode.
    pub angular_acceleration: Vector3<T>,
    /// `τ_vt = Σ γ_ij τ_j` (31), for logging.
    pub torque: Vector3<T>,
    /// The virtual leader's position, the parents' leader estimate
    /// `p_vt = Σ γ_ij (p_j − d_j0)` (32) with erratum 8.
    pub position: Vector3<T>,
    /// `v_vt = Σ γ_ij v_j` (32).
    pub velocity: Vector3<T>,
    /// `a_ff = Σ γ_ij (f_j/m) R_j e₃` (32), (33), m/s²; `v̇_vt = g e₃ − a_ff`.
    pub feedforward: Vector3<T>,
    /// `ȧ_ff`.
    pub feedforward_dot: Vector3<T>,
    /// `ä_ff`.
    pub feedforward_ddot: Vector3<T>,
}

impl<T: RealField + Copy> VirtualLeader<T> {
    /// The tracking reference of a follower with offset `d_i0`: the law's position error
    /// `e_p = p_i − reference.position` is then `p_i − d_i0 − p_vt` (Algorithm 1, step 3),
    /// with `v_vt`, the feed-forward of (33) and `b1d = R_vt e₁` (step 5) with derivatives.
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
    /// let d = Vector3::new(0.0, 2.0, 0.0);
    /// let r = vl.reference(&d);
    /// // The law's e_p = p_i − r.position = p_i − d − p_vt (Algorithm 1, step 3).
    /// assert_eq!(r.position, vl.position + d);
    /// assert_eq!(r.heading, vl.heading()[0]);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[inline(always)]
    pub fn reference(&self, offset: &Vector3<T>) -> TrackingReference<T> {
        let [heading, heading_dot, heading_ddot] = self.heading();
        TrackingReference {
            position: self.position + offset,
            velocity: self.velocity,
            feedforward: self.feedforward,
            feedforward_dot: self.feedforward_dot,
            feedforward_ddot: self.feedforward_ddot,
            heading,
            heading_dot,
            heading_ddot,
        }
    }

    /// `b1d = R_vt e₁` (Algorithm 1, step 5) and its first two time derivatives:
    /// `ḃ1d = R_vt (ω_vt × e₁)`, `b̈1d = R_vt (ω_vt × (ω_vt × e₁) + ω̇_vt × e₁)`.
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
    /// let [b1d, b1d_dot, _] = vl.heading();
    /// assert_eq!(b1d, vl.attitude * Vector3::x());
    /// assert_eq!(b1d_dot, Vector3::zeros()); // no rotation rate
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[inline(always)]
    pub fn heading(&self) -> [Vector3<T>; 3] {
        let w = self.angular_velocity;
        let wd = self.angular_acceleration;
        let r = self.attitude.matrix();
        // ω × (ω × e₁) = (ω·e₁) ω − |ω|² e₁ = (−(ω_y² + ω_z²), ω_x ω_y, ω_x ω_z) and
        // ω̇ × e₁ = (0, ω̇_z, −ω̇_y), in components (no products with the zeros of e₁).
        let c = Vector3::new(-(w.y * w.y + w.z * w.z), w.x * w.y + wd.z, w.x * w.z - wd.y);
        [
            // R e₁ is the first column; R (ω × e₁) = ω_z R e₂ − ω_y R e₃.
            r.column(0).into_owned(),
            r.column(1) * w.z - r.column(2) * w.y,
            r * c,
        ]
    }
}

/// A rotation with its body rate and the rate's derivative: `Ṙ = R ŵ`.
#[derive(Debug, Clone, Copy)]
struct AttitudeJet<T: RealField + Copy> {
    r: Rotation3<T>,
    w: Vector3<T>,
    w_dot: Vector3<T>,
}

impl<T: RealField + Copy> AttitudeJet<T> {
    /// `Rᵀ`: `d/dt Rᵀ = −ŵ Rᵀ = Rᵀ (−R w)^∧`, so the body rate is `−R w` and its
    /// derivative `−R ẇ` (the `Ṙ w = R ŵ w` term vanishes).
    fn transpose(&self) -> Self {
        Self {
            r: self.r.transpose(),
            w: -(self.r * self.w),
            w_dot: -(self.r * self.w_dot),
        }
    }

    /// `A B`: body rate `Bᵀa + b`, derivative `Bᵀȧ − b̂ Bᵀa + ḃ` (product rule with
    /// `d/dt Bᵀ = −b̂ Bᵀ`).
    fn compose(&self, b: &Self) -> Self {
        let bt = b.r.transpose();
        let bta = bt * self.w;
        Self {
            r: self.r * b.r,
            w: bta + b.w,
            w_dot: bt * self.w_dot - b.w.cross(&bta) + b.w_dot,
        }
    }

    /// One geodesic step of (27), `A exp(λ log(AᵀB))`, with exact derivatives:
    /// `u = log Q`, `Q = AᵀB`: `u̇ = J_r⁻¹(u) ω_Q`, `ü = J_r⁻¹(u)(ω̇_Q − J̇_r u̇)`; then
    /// `S = exp(λu)` has body rate `J_r(λu) λu̇` and derivative
    /// `J̇_r(λu)[λu̇] λu̇ + J_r(λu) λü`.
    fn geodesic_step(&self, b: &Self, lambda: T) -> Self {
        let q = self.transpose().compose(b);
        let u = log(&q.r);
        let j_inv = right_jacobian_inv(&u);
        let u_dot = j_inv * q.w;
        let u_ddot = j_inv * (q.w_dot - right_jacobian_derivative(&u, &u_dot) * u_dot);
        let (lu, lu_dot, lu_ddot) = (u * lambda, u_dot * lambda, u_ddot * lambda);
        let jr = right_jacobian(&lu);
        let s = Self {
            r: exp(&lu),
            w: jr * lu_dot,
            w_dot: right_jacobian_derivative(&lu, &lu_dot) * lu_dot + jr * lu_ddot,
        };
        self.compose(&s)
    }
}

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

/// What every child's virtual leader derives from one parent's message alone: `ω̇_j` and
/// `f_j R_j e₃` with its first two time derivatives (see [`virtual_leader`]). A formation
/// computes them once per parent instead of once per edge.
#[derive(Debug, Clone, Copy)]
pub struct ParentTerms<T: RealField + Copy> {
    w_dot: Vector3<T>,
    a: Vector3<T>,
    a_dot: Vector3<T>,
    a_ddot: Vector3<T>,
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

/// A parent as [`virtual_leader_from`] sees it: its message, its [`ParentTerms`]
/// (computed from the message, or precomputed by the sender) and whether the message is
/// finite (checked here, or once by the sender).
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
fn single_parent<'a, T, P>(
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
fn several_parents<'a, T, P, I>(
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

#[cfg(test)]
mod tests;
