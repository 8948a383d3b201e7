//! What a formation is built from: the fleet, the leader, the graph, the followers and
//! how the law is sampled (Algorithm 1's inputs), and the set-point leader of Remark 5.

use nalgebra::{RealField, Rotation3, Vector3};
use vtol_control::{Gains, Trajectory};
use vtol_dynamics::{
    ConstantSchedule, InputSchedule, LinearDrag, Method, VehicleParams, VehicleState,
};

use crate::compensation::Compensation;

use crate::faults::FaultConfig;
use crate::graph::Graph;
use crate::virtual_leader::KinematicsMode;
use crate::weights::LambdaConfig;
use vtol_follower::ThrustFloor;

/// When the followers' control law is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ControlMode<T> {
    /// Continuous time: the law is evaluated at every integrator stage, from the stage
    /// states of all vehicles (the formation is one big ODE).
    #[default]
    Continuous,
    /// Zero-order hold: the followers' law is evaluated at the sample instants
    /// `t0 + k·period` and held in between (steps are split at sample instants). The
    /// leader's schedule is still evaluated at every stage.
    ZeroOrderHold {
        /// The control period, s (finite, `> 0`).
        period: T,
    },
}

/// Everything a formation is built from.
pub struct FormationConfig<T: RealField + Copy> {
    /// The fleet's shared vehicle parameters (`m`, `J`, `g`).
    pub params: VehicleParams<T>,
    /// The gains `k1, k2, α1, α2` of (33) and (36), shared by all followers.
    pub gains: Gains<T>,
    /// Assumption 1's lower bound on the leader's thrust, N (checked against
    /// `m(k1 + k2)` by `Controller::new`).
    pub f_min: T,
    /// The leader's initial state.
    pub leader: VehicleState<T>,
    /// The leader's input schedule (eq. (2)).
    pub schedule: Box<dyn InputSchedule<T> + Send>,
    /// The communication graph (node 0 the leader).
    pub graph: Graph,
    /// The `λ` of eq. (28).
    pub lambda: LambdaConfig,
    /// The followers' initial states, follower `i` at index `i − 1`.
    pub followers: Vec<VehicleState<T>>,
    /// The offsets `d_i0`, follower `i` at index `i − 1` (the target is `p_0 + d_i0`).
    pub offsets: Vec<Vector3<T>>,
    /// How the virtual leader's body rate is obtained.
    pub kinematics: KinematicsMode,
    /// The integrator.
    pub method: Method,
    /// Continuous or sampled control.
    pub control: ControlMode<T>,
    /// The initial time, s.
    pub t0: T,
    /// Faults and disturbances (default: none).
    pub faults: FaultConfig,
    /// A trajectory for the leader to fly exactly instead of `leader` and `schedule`
    /// (default: `None`, the open-loop leader): its flat leader at every evaluation time,
    /// starting from the trajectory's state at `t0` (see `crate::leader`).
    pub leader_trajectory: Option<Box<dyn Trajectory<T> + Send>>,
    /// Linear rotor drag on every follower's plant (default: none; the leader (2) is
    /// drag-free). Added to the wind force of `faults`.
    pub drag: Option<LinearDrag<T>>,
    /// How every follower compensates external forces (default: not at all; see
    /// `crate::compensation`).
    pub compensation: Compensation<T>,
    /// A lower bound on the feed-forward each follower inherits from its parents
    /// (`vtol_follower::thrust_floor`; default `None`: (33) as printed).
    pub thrust_floor: Option<ThrustFloor<T>>,
}

impl<T: RealField + Copy> FormationConfig<T> {
    /// A configuration with the defaults: `λ = 0.5` for non-first parents, `Paper`
    /// kinematics, RK4, continuous control, `t0 = 0`.
    ///
    /// `leader` is the leader's initial state and its input schedule (eq. (2)), as
    /// [`hover_leader`] returns them for a set point.
    ///
    /// # Example
    /// Three followers hovering behind a set-point leader, all on the leader's row:
    /// ```
    /// use vtol_formation::{Edge, Formation, FormationConfig, Graph, hover_leader};
    /// use vtol_control::Gains;
    /// use vtol_dynamics::{VehicleParams, VehicleState};
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = VehicleParams::<f64>::paper();
    /// let (leader, schedule) = hover_leader(&params, Vector3::new(0.0, 0.0, -10.0), 0.0);
    /// let graph = Graph::new(3, &[Edge::new(1, 0), Edge::new(2, 0), Edge::new(3, 0)])?;
    /// let offsets: Vec<_> = (1..=3).map(|i| Vector3::new(-2.0 * f64::from(i), 0.0, 0.0)).collect();
    /// let followers = offsets
    ///     .iter()
    ///     .map(|d| VehicleState::at_rest(leader.position + d, Rotation3::identity()))
    ///     .collect();
    /// let config = FormationConfig::new(params, Gains::paper(), 43.0, (leader, Box::new(schedule)), graph, followers, offsets);
    /// let mut formation = Formation::new(config)?;
    /// formation.step(0.01)?;
    /// // Every follower starts on its slot, so it stays there (the leader hovers).
    /// for (i, s) in formation.states().iter().enumerate().skip(1) {
    ///     assert!((s.position - formation.leader().position - formation.offsets()[i]).norm() < 1e-9);
    /// }
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(
        params: VehicleParams<T>,
        gains: Gains<T>,
        f_min: T,
        (leader, schedule): (VehicleState<T>, Box<dyn InputSchedule<T> + Send>),
        graph: Graph,
        followers: Vec<VehicleState<T>>,
        offsets: Vec<Vector3<T>>,
    ) -> Self {
        Self {
            params,
            gains,
            f_min,
            leader,
            schedule,
            graph,
            lambda: LambdaConfig::default(),
            followers,
            offsets,
            kinematics: KinematicsMode::default(),
            method: Method::Rk4,
            control: ControlMode::Continuous,
            t0: T::zero(),
            faults: FaultConfig::default(),
            leader_trajectory: None,
            drag: None,
            compensation: Compensation::default(),
            thrust_floor: None,
        }
    }
}

/// A set-point leader (Remark 5, Section III-C): at rest at `position` with yaw `yaw`
/// (level attitude, `R e₃ = e₃`) under `f = m g`, `τ = 0`, so it never moves.
///
/// # Example
/// ```
/// use vtol_dynamics::{InputSchedule, VehicleParams};
/// use vtol_so3::Vector3;
///
/// let params = VehicleParams::<f64>::paper();
/// let (state, schedule) = vtol_formation::hover_leader(&params, Vector3::zeros(), 0.5);
/// assert_eq!(state.velocity, Vector3::zeros());
/// assert!((vtol_so3::to_euler(&state.attitude).z - 0.5).abs() < 1e-15);
/// assert_eq!(schedule.inputs(3.0).thrust, params.mass() * params.gravity());
/// ```
pub fn hover_leader<T: RealField + Copy>(
    params: &VehicleParams<T>,
    position: Vector3<T>,
    yaw: T,
) -> (VehicleState<T>, ConstantSchedule<T>) {
    let attitude = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
    (
        VehicleState::at_rest(position, attitude),
        ConstantSchedule::hover(params),
    )
}
