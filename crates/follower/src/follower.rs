//! One follower of Algorithm 1 (Section IV), steps 2–7, without a fleet's scheduling:
//! what flight software runs on one vehicle each control period.
//!
//! - Step 1, the parents `N_i`, is the caller's: it passes their latest [`Message`]s (or
//!   [`ParentView`]s of them) with the `λ` (28) and `γ` (30) of those edges.
//! - Step 2: the virtual leader (26)–(32), [`Follower::virtual_leader`].
//! - Steps 3–7: `F_i` (33), `f_i` (34), `R_c^i` (35), `ω_c^i`, `ω̇_c^i` and `τ_i` (36), by
//!   the single-vehicle law behind [`TrackingLaw`] on the virtual leader's reference
//!   ([`VirtualLeader::reference`]), [`Follower::track`].
//! - Then the follower publishes its own [`Message`] for its children,
//!   [`Follower::message`].
//!
//! [`Follower::step`] chains the three.

use nalgebra::{RealField, Vector3};
use vtol_control::{ControlError, Controller, LawOutput, TrackingLaw, TrackingReference};
use vtol_dynamics::VehicleState;
use vtol_so3::all_finite;

use crate::message::Message;
use crate::virtual_leader::{
    KinematicsMode, ParentView, VirtualLeader, VirtualLeaderError, virtual_leader_from,
};

/// Why a follower could not be built or stepped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FollowerError {
    /// The offset `d_i0` is not finite.
    #[error("the offset d_i0 must be finite")]
    NonFiniteOffset,
    /// Step 2: the virtual leader could not be built.
    #[error("virtual leader: {0}")]
    VirtualLeader(#[from] VirtualLeaderError),
    /// Steps 3–7: the tracking law refused the state or the reference.
    #[error("control: {0}")]
    Control(#[from] ControlError),
}

/// What one step of a follower gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowerOutput<T: RealField + Copy> {
    /// The virtual leader `vt_i` (26)–(32) (step 2).
    pub virtual_leader: VirtualLeader<T>,
    /// The tracking reference built from it with the offset `d_i0`.
    pub reference: TrackingReference<T>,
    /// The law's output: `(f_i, τ_i)` and `ḟ_i`, `f̈_i` (steps 3–7).
    pub law: LawOutput<T>,
}

/// One follower: its tracking law (any [`TrackingLaw`], the paper's [`Controller`] by
/// default), its formation offset `d_i0` and how its virtual leader's body rate is
/// obtained ([`KinematicsMode`]). Allocation-free; `no_std`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Follower<T: RealField + Copy, L = Controller<T>> {
    law: L,
    offset: Vector3<T>,
    kinematics: KinematicsMode,
}

impl<T: RealField + Copy, L: TrackingLaw<T>> Follower<T, L> {
    /// A follower flying `law` at offset `d_i0 = offset` from the leader.
    ///
    /// # Errors
    /// [`FollowerError::NonFiniteOffset`] when the offset is not finite.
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
    /// let law = Controller::new(params, Gains::paper(), 43.0)?;
    /// let f = Follower::new(law, Vector3::new(-3.0, 0.0, 0.0), KinematicsMode::Paper)?;
    /// assert_eq!((f.offset().x, f.kinematics()), (-3.0, KinematicsMode::Paper));
    /// assert!(Follower::new(law, Vector3::new(f64::NAN, 0.0, 0.0), KinematicsMode::Paper).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(
        law: L,
        offset: Vector3<T>,
        kinematics: KinematicsMode,
    ) -> Result<Self, FollowerError> {
        if !all_finite(&offset) {
            return Err(FollowerError::NonFiniteOffset);
        }
        Ok(Self {
            law,
            offset,
            kinematics,
        })
    }

    /// The tracking law.
    pub fn law(&self) -> &L {
        &self.law
    }

    /// The offset `d_i0`.
    pub fn offset(&self) -> &Vector3<T> {
        &self.offset
    }

    /// The kinematics mode of the virtual leader.
    pub fn kinematics(&self) -> KinematicsMode {
        self.kinematics
    }

    /// Step 2: the virtual leader (26)–(32) from the parents (ascending index order) with
    /// their `λ` (28) and `γ` (30). The fleet shares the law's `m`, `J`.
    ///
    /// # Errors
    /// As [`virtual_leader_from`].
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
    /// let f = Follower::new(Controller::new(params, Gains::paper(), 43.0)?, Vector3::zeros(), KinematicsMode::Paper)?;
    /// let vl = f.virtual_leader(parents.iter(), &lambda, &gamma)?;
    /// // Both parents estimate the leader at the origin; the attitude is half way along the
    /// // geodesic (27) from yaw 0 to yaw 0.4.
    /// assert!(vl.position.norm() < 1e-12);
    /// assert!((vtol_so3::to_euler(&vl.attitude).z - 0.2).abs() < 1e-12);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[inline]
    pub fn virtual_leader<'a, P, I>(
        &self,
        parents: I,
        lambda: &[T],
        gamma: &[T],
    ) -> Result<VirtualLeader<T>, VirtualLeaderError>
    where
        T: 'a,
        P: ParentView<'a, T>,
        I: ExactSizeIterator<Item = P> + Clone,
    {
        virtual_leader_from(self.law.params(), parents, lambda, gamma, self.kinematics)
    }

    /// Steps 3–7: the law on `reference` from the measured state.
    ///
    /// # Errors
    /// The law's [`ControlError`].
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
    /// let f = Follower::new(Controller::new(params, Gains::paper(), 43.0)?, Vector3::new(0.0, 2.0, 0.0), KinematicsMode::Paper)?;
    /// let vl = f.virtual_leader(parents.iter(), &lambda, &gamma)?;
    /// let reference = vl.reference(f.offset());
    /// let me = VehicleState::at_rest(Vector3::new(0.0, 2.0, 0.0), vl.attitude);
    /// let out = f.track(&me, &reference)?;
    /// // On its slot with the virtual leader's attitude: hover thrust.
    /// assert!((out.inputs.thrust - hover).abs() < 1e-9);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[inline]
    pub fn track(
        &self,
        measured: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Result<LawOutput<T>, ControlError> {
        self.law.evaluate_law(measured, reference)
    }

    /// Steps 2–7: the virtual leader, its reference for this follower's offset, and the
    /// law on it.
    ///
    /// # Errors
    /// [`FollowerError::VirtualLeader`] (step 2) or [`FollowerError::Control`] (3–7).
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
    /// let f = Follower::new(Controller::new(params, Gains::paper(), 43.0)?, Vector3::new(0.0, 2.0, 0.0), KinematicsMode::Paper)?;
    /// let me = VehicleState::at_rest(Vector3::new(0.5, 2.0, 0.0), Rotation3::identity());
    /// let out = f.step(&me, parents.iter(), &lambda, &gamma)?;
    /// // Step 2 then steps 3–7: the same as virtual_leader followed by track.
    /// let vl = f.virtual_leader(parents.iter(), &lambda, &gamma)?;
    /// assert_eq!(out.virtual_leader, vl);
    /// assert_eq!(out.law, f.track(&me, &vl.reference(f.offset()))?);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[inline]
    pub fn step<'a, P, I>(
        &self,
        measured: &VehicleState<T>,
        parents: I,
        lambda: &[T],
        gamma: &[T],
    ) -> Result<FollowerOutput<T>, FollowerError>
    where
        T: 'a,
        P: ParentView<'a, T>,
        I: ExactSizeIterator<Item = P> + Clone,
    {
        let virtual_leader = self.virtual_leader(parents, lambda, gamma)?;
        let reference = virtual_leader.reference(&self.offset);
        let law = self.track(measured, &reference)?;
        Ok(FollowerOutput {
            virtual_leader,
            reference,
            law,
        })
    }

    /// What this follower publishes to its children after a step: its measured state,
    /// its offset and the law's `f`, `ḟ`, `f̈`, `τ`.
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
    /// let f = Follower::new(Controller::new(params, Gains::paper(), 43.0)?, Vector3::new(0.0, 2.0, 0.0), KinematicsMode::Paper)?;
    /// let me = VehicleState::at_rest(Vector3::new(0.5, 2.0, 0.0), Rotation3::identity());
    /// let out = f.step(&me, parents.iter(), &lambda, &gamma)?;
    /// let sent = f.message(&me, &out.law);
    /// assert_eq!((sent.state, sent.offset, sent.thrust), (me, *f.offset(), out.law.inputs.thrust));
    /// assert!(sent.is_finite());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn message(&self, measured: &VehicleState<T>, law: &LawOutput<T>) -> Message<T> {
        Message {
            state: *measured,
            offset: self.offset,
            thrust: law.inputs.thrust,
            thrust_dot: law.thrust_dot,
            thrust_ddot: law.thrust_ddot,
            torque: law.inputs.torque,
        }
    }
}
