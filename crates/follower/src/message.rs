//! What a parent publishes to its children each evaluation (Algorithm 1, step 2).
//!
//! The virtual leader of eqs. (26)–(32) needs the parents' states, their leader
//! estimates (through the offsets, erratum 8), and for the derivatives of the
//! feed-forward `Σ γ_ij (f_j/m) R_j e₃` and of `b1d = R_vt e₁` also `f_j, ḟ_j, f̈_j, τ_j`
//! (docs/errata.md, "What a parent publishes"). One serde type so it maps onto a real
//! inter-vehicle link.

use nalgebra::{RealField, Vector3};
use vtol_control::LawOutput;
use vtol_dynamics::{LeaderInputs, VehicleState, all_finite_parts};

/// The message a node `j` publishes to its children.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: RealField + Copy + serde::Serialize",
        deserialize = "T: RealField + Copy + serde::Deserialize<'de>"
    ))
)]
pub struct Message<T: RealField + Copy> {
    /// `(p_j, v_j, R_j, ω_j)`.
    pub state: VehicleState<T>,
    /// The sender's formation offset `d_j0` (zero for the leader), so that the child uses
    /// the sender's leader estimate `p_j − d_j0` in `p_vt` (erratum 8).
    pub offset: Vector3<T>,
    /// `f_j`, N.
    pub thrust: T,
    /// `ḟ_j`, N/s.
    pub thrust_dot: T,
    /// `f̈_j`, N/s².
    pub thrust_ddot: T,
    /// `τ_j`, N·m, body frame (gives `ω̇_j = J⁻¹((Jω_j)^∧ω_j + τ_j)`).
    pub torque: Vector3<T>,
}

impl<T: RealField + Copy> Message<T> {
    /// True when every field is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        let s = &self.state;
        all_finite_parts(&[
            s.position.as_slice(),
            s.velocity.as_slice(),
            s.attitude.matrix().as_slice(),
            s.angular_velocity.as_slice(),
            self.offset.as_slice(),
            &[self.thrust, self.thrust_dot, self.thrust_ddot],
            self.torque.as_slice(),
        ])
    }

    /// Writes a follower's law output: `f`, `ḟ`, `f̈` and `τ` (Algorithm 1, steps 4, 7).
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
    /// let out = f.step(&parents[0].state, parents.iter(), &lambda, &gamma)?;
    /// let mut m = parents[0];
    /// m.set_law_output(&out.law);
    /// assert_eq!((m.thrust, m.torque), (out.law.inputs.thrust, out.law.inputs.torque));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[inline]
    pub fn set_law_output(&mut self, law: &LawOutput<T>) {
        self.thrust = law.inputs.thrust;
        self.thrust_dot = law.thrust_dot;
        self.thrust_ddot = law.thrust_ddot;
        self.torque = law.inputs.torque;
    }

    /// Writes the leader's scheduled inputs (2) and their thrust rates.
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
    /// let mut m = parents[0];
    /// let li = vtol_dynamics::LeaderInputs { thrust: 44.0, thrust_dot: 0.5, thrust_ddot: 0.0, torque: Vector3::zeros() };
    /// m.set_leader_inputs(&li);
    /// assert_eq!((m.thrust, m.thrust_dot), (44.0, 0.5));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    #[inline]
    pub fn set_leader_inputs(&mut self, li: &LeaderInputs<T>) {
        self.thrust = li.thrust;
        self.thrust_dot = li.thrust_dot;
        self.thrust_ddot = li.thrust_ddot;
        self.torque = li.torque;
    }
}
