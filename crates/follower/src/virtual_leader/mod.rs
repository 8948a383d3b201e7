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
//!
//! The module's parts: [`virtual_leader`] and [`virtual_leader_from`] (the sums and the
//! iteration), [`ParentTerms`], [`ParentView`] and [`Published`] (what is derived from one
//! parent's message, once per parent), and the exact attitude jet of (27) (crate-private).

mod build;
mod jet;
mod parent;

use nalgebra::{RealField, Rotation3, Vector3};
use vtol_control::TrackingReference;

pub use build::{virtual_leader, virtual_leader_from};
pub use parent::{ParentTerms, ParentView, Published};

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

#[cfg(test)]
mod tests;
