//! Algorithm 1: formation tracking of a leader and `n` followers over a DAG.
//!
//! A [`Formation`] is built once from a [`FormationConfig`]; every buffer (states,
//! messages, inboxes, weights, integrator stages) is sized then, so [`Formation::step`]
//! does not allocate. One evaluation visits the nodes in topological order: the leader
//! publishes its state and scheduled inputs; each follower fills its inbox from its
//! parents' messages (through a [`Link`], ideal by default), builds its virtual leader
//! (26)–(32), and runs the single-vehicle law of `vtol-control` on it (steps 3–7: `F_i`
//! (33), `f_i` (34), `R_c^i` (35), `ω_c^i`, `ω̇_c^i`, `τ_i` (36) with errata 2, 5 and 7),
//! then publishes its own message. All vehicles are advanced together by
//! `vtol_dynamics::MultiStepper`.
//!
//! A set-point formation (Remark 5) is the same machinery with a hovering leader, see
//! [`hover_leader`].

use nalgebra::{RealField, Rotation3, Vector3};
use vtol_control::{
    ControlError, ControlOutput, Controller, Diagnostics, Gains, TrackingReference,
};
use vtol_dynamics::{
    ConstantSchedule, DynamicsError, InputSchedule, Inputs, LeaderInputs, Method, MultiStepper,
    StepError, VehicleParams, VehicleState,
};
use vtol_so3::{all_finite, to_f64};

use crate::graph::Graph;
use crate::message::Message;
use crate::virtual_leader::{KinematicsMode, VirtualLeader, VirtualLeaderError, virtual_leader};
use crate::weights::{LambdaConfig, WeightError, gamma_weights, lambda_weights};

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

/// What a follower receives from one parent: a hook for delays, losses and noise.
///
/// Called for every edge at every evaluation, in topological order, after the parent has
/// published. The ideal link copies `sent` into `received`. Must not allocate if the
/// formation step is to stay allocation-free.
pub trait Link<T: RealField + Copy> {
    /// Writes into `received` what `child` gets from `parent` at time `t`, given what the
    /// parent `sent`. `received` holds the previous delivery on this edge.
    fn transmit(
        &mut self,
        t: T,
        child: usize,
        parent: usize,
        sent: &Message<T>,
        received: &mut Message<T>,
    );
}

/// The lossless, delay-free link.
#[derive(Debug, Clone, Copy, Default)]
pub struct IdealLink;

impl<T: RealField + Copy> Link<T> for IdealLink {
    fn transmit(&mut self, _: T, _: usize, _: usize, sent: &Message<T>, received: &mut Message<T>) {
        *received = *sent;
    }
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
}

impl<T: RealField + Copy> FormationConfig<T> {
    /// A configuration with the defaults: `λ = 0.5` for non-first parents, `Paper`
    /// kinematics, RK4, continuous control, `t0 = 0`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        params: VehicleParams<T>,
        gains: Gains<T>,
        f_min: T,
        leader: VehicleState<T>,
        schedule: Box<dyn InputSchedule<T> + Send>,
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
        }
    }
}

/// A set-point leader (Remark 5, Section III-C): at rest at `position` with yaw `yaw`
/// (level attitude, `R e₃ = e₃`) under `f = m g`, `τ = 0`, so it never moves.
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

/// Why a formation could not be built or stepped. Followers are numbered `1..=n` as in
/// the graph; vehicle 0 is the leader.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FormationError {
    /// A configuration entry is invalid; `field` names it.
    #[error("invalid formation config `{field}`: {reason} (value {value})")]
    InvalidConfig {
        /// The field (`followers`, `offsets`, `leader`, `control.period`, `t0`, ...).
        field: &'static str,
        /// Why it was refused.
        reason: &'static str,
        /// The offending value (a count, an index or a number).
        value: f64,
    },
    /// The gains or `f_min` were refused by the controller (Theorem 1).
    #[error("invalid gains or f_min: {0}")]
    Controller(ControlError),
    /// The `λ` configuration was refused.
    #[error("invalid λ configuration: {0}")]
    Weights(#[from] WeightError),
    /// The time step is not finite and positive.
    #[error("invalid time step dt = {dt}")]
    InvalidTimeStep {
        /// The offending step, s.
        dt: f64,
    },
    /// The leader's schedule returned non-finite inputs.
    #[error("leader schedule is not finite at t = {t}")]
    LeaderInputs {
        /// The time, s.
        t: f64,
    },
    /// A follower's virtual leader could not be built.
    #[error("follower {follower}: virtual leader: {source}")]
    VirtualLeader {
        /// The follower.
        follower: usize,
        /// Why.
        source: VirtualLeaderError,
    },
    /// A follower's virtual control `F_i` (33) vanished (erratum 9: the feed-forward of a
    /// follower of followers has no lower bound during transients).
    #[error("follower {follower}: virtual control F vanished, ||F|| = {norm} m/s^2")]
    VanishingVirtualControl {
        /// The follower.
        follower: usize,
        /// `‖F_i‖`, m/s².
        norm: f64,
    },
    /// A follower's attitude error `E_i = R_c^{iT} R_i` left Lemma 4's domain
    /// `D = {tr E > −1}`.
    #[error("follower {follower}: attitude error outside D, tr E = {trace}")]
    OutsideDomain {
        /// The follower.
        follower: usize,
        /// `tr E_i`.
        trace: f64,
    },
    /// Any other failure of a follower's control law.
    #[error("follower {follower}: control: {source}")]
    Control {
        /// The follower.
        follower: usize,
        /// The controller's error.
        source: ControlError,
    },
    /// The integrator failed for `vehicle` (0 = leader), or for the whole step
    /// (`vehicle = None`, e.g. a bad step size).
    #[error("dynamics (vehicle {vehicle:?}): {source}")]
    Dynamics {
        /// The vehicle, if one is named.
        vehicle: Option<usize>,
        /// The integrator's error.
        source: DynamicsError,
    },
}

impl FormationError {
    fn control(follower: usize, e: ControlError) -> Self {
        match e {
            ControlError::VanishingVirtualControl { norm } => {
                Self::VanishingVirtualControl { follower, norm }
            }
            ControlError::OutsideDomain { trace } => Self::OutsideDomain { follower, trace },
            source => Self::Control { follower, source },
        }
    }

    fn dynamics(e: DynamicsError) -> Self {
        let vehicle = match e {
            DynamicsError::VehicleNonFinite { vehicle, .. } => Some(vehicle),
            _ => None,
        };
        Self::Dynamics { vehicle, source: e }
    }
}

/// Everything one evaluation of all agents reads and writes (kept apart from the states
/// and the stepper so the integrator can borrow them separately).
struct Agents<T: RealField + Copy> {
    params: VehicleParams<T>,
    controller: Controller<T>,
    schedule: Box<dyn InputSchedule<T> + Send>,
    link: Box<dyn Link<T> + Send>,
    kinematics: KinematicsMode,
    /// Follower nodes in topological order (the leader excluded).
    order: Vec<usize>,
    /// `offsets[i] = d_i0`, `offsets[0] = 0`.
    offsets: Vec<Vector3<T>>,
    /// Parent rows: `parent_list[parent_start[i]..parent_start[i + 1]] = N_i`.
    parent_start: Vec<usize>,
    parent_list: Vec<usize>,
    lambda: Vec<T>,
    gamma: Vec<T>,
    /// Per-edge inbox, aligned with `parent_list`.
    inbox: Vec<Message<T>>,
    /// What every node published at the current evaluation.
    outbox: Vec<Message<T>>,
    /// Recorded at the start of each step (and at construction), per follower `i − 1`.
    outputs: Vec<ControlOutput<T>>,
    virtual_leaders: Vec<VirtualLeader<T>>,
    leader_inputs: LeaderInputs<T>,
}

impl<T: RealField + Copy> Agents<T> {
    /// Algorithm 1 for all agents at time `t` with `states`; writes every vehicle's
    /// inputs into `inputs`. With `record`, keeps the outputs for the accessors.
    fn evaluate(
        &mut self,
        t: T,
        states: &[VehicleState<T>],
        inputs: &mut [Inputs<T>],
        record: bool,
    ) -> Result<(), FormationError> {
        let li = self.schedule.inputs(t);
        if !li.is_finite() {
            return Err(FormationError::LeaderInputs { t: to_f64(t) });
        }
        let zero = Vector3::zeros();
        if let (Some(s0), Some(m0), Some(u0)) =
            (states.first(), self.outbox.first_mut(), inputs.first_mut())
        {
            *m0 = Message {
                state: *s0,
                offset: zero,
                thrust: li.thrust,
                thrust_dot: li.thrust_dot,
                thrust_ddot: li.thrust_ddot,
                torque: li.torque,
            };
            *u0 = li.inputs();
        }
        if record {
            self.leader_inputs = li;
        }
        for &i in &self.order {
            let (a, b) = (self.parent_start[i], self.parent_start[i + 1]);
            for k in a..b {
                let j = self.parent_list[k];
                self.link
                    .transmit(t, i, j, &self.outbox[j], &mut self.inbox[k]);
            }
            let vl = virtual_leader(
                &self.params,
                &self.inbox[a..b],
                &self.lambda[a..b],
                &self.gamma[a..b],
                self.kinematics,
            )
            .map_err(|source| FormationError::VirtualLeader {
                follower: i,
                source,
            })?;
            let reference: TrackingReference<T> = vl.reference(&self.offsets[i]);
            let out = self
                .controller
                .evaluate(&states[i], &reference)
                .map_err(|e| FormationError::control(i, e))?;
            self.outbox[i] = Message {
                state: states[i],
                offset: self.offsets[i],
                thrust: out.inputs.thrust,
                thrust_dot: out.thrust_dot,
                thrust_ddot: out.thrust_ddot,
                torque: out.inputs.torque,
            };
            inputs[i] = out.inputs;
            if record {
                self.outputs[i - 1] = out;
                self.virtual_leaders[i - 1] = vl;
            }
        }
        Ok(())
    }
}

/// A leader and `n` followers running Algorithm 1 (Section IV).
pub struct Formation<T: RealField + Copy> {
    agents: Agents<T>,
    graph: Graph,
    params: Vec<VehicleParams<T>>,
    states: Vec<VehicleState<T>>,
    stepper: MultiStepper<T>,
    method: Method,
    control: ControlMode<T>,
    /// Inputs of all vehicles (held between samples in zero-order-hold mode).
    inputs: Vec<Inputs<T>>,
    t0: T,
    t: T,
    /// Index of the next control sample (zero-order hold).
    sample: u64,
}

impl<T: RealField + Copy> Formation<T> {
    /// Validates `config`, sizes every buffer and evaluates all agents once at `t0` (so
    /// an initial state outside `D`, a vanishing `F`, … are reported here).
    pub fn new(config: FormationConfig<T>) -> Result<Self, FormationError> {
        Self::with_link(config, Box::new(IdealLink))
    }

    /// As [`Formation::new`], with messages passed through `link` (fault injection).
    pub fn with_link(
        config: FormationConfig<T>,
        link: Box<dyn Link<T> + Send>,
    ) -> Result<Self, FormationError> {
        let FormationConfig {
            params,
            gains,
            f_min,
            leader,
            schedule,
            graph,
            lambda,
            followers,
            offsets,
            kinematics,
            method,
            control,
            t0,
        } = config;
        let n = graph.followers();
        let invalid = |field, reason, value: f64| FormationError::InvalidConfig {
            field,
            reason,
            value,
        };
        if followers.len() != n {
            return Err(invalid(
                "followers",
                "count must equal the graph's followers (value: the count given)",
                followers.len() as f64,
            ));
        }
        if offsets.len() != n {
            return Err(invalid(
                "offsets",
                "count must equal the graph's followers (value: the count given)",
                offsets.len() as f64,
            ));
        }
        if !leader.is_finite() {
            return Err(invalid("leader", "state must be finite", f64::NAN));
        }
        if let Some(k) = followers.iter().position(|s| !s.is_finite()) {
            return Err(invalid(
                "followers",
                "state must be finite (value: the follower)",
                (k + 1) as f64,
            ));
        }
        if let Some(k) = offsets.iter().position(|d| !all_finite(d)) {
            return Err(invalid(
                "offsets",
                "offset must be finite (value: the follower)",
                (k + 1) as f64,
            ));
        }
        if !t0.is_finite() {
            return Err(invalid("t0", "must be finite", to_f64(t0)));
        }
        if let ControlMode::ZeroOrderHold { period } = control
            && !(period.is_finite() && period > T::zero())
        {
            return Err(invalid(
                "control.period",
                "must be finite and > 0",
                to_f64(period),
            ));
        }
        let controller =
            Controller::new(params, gains, f_min).map_err(FormationError::Controller)?;
        let lambda_w = lambda_weights(&graph, &lambda)?;
        let gamma_w = gamma_weights(&lambda_w);

        let nodes = n + 1;
        let mut parent_start = Vec::with_capacity(nodes + 1);
        let mut parent_list = Vec::with_capacity(graph.edge_count());
        let mut lambda_t = Vec::with_capacity(graph.edge_count());
        let mut gamma_t = Vec::with_capacity(graph.edge_count());
        parent_start.push(0);
        for i in 0..nodes {
            parent_list.extend_from_slice(graph.parents(i));
            lambda_t.extend(
                lambda_w
                    .row(i)
                    .iter()
                    .map(|&x| nalgebra::convert::<f64, T>(x)),
            );
            gamma_t.extend(
                gamma_w
                    .row(i)
                    .iter()
                    .map(|&x| nalgebra::convert::<f64, T>(x)),
            );
            parent_start.push(parent_list.len());
        }
        let mut states = Vec::with_capacity(nodes);
        states.push(leader);
        states.extend_from_slice(&followers);
        let mut all_offsets = Vec::with_capacity(nodes);
        all_offsets.push(Vector3::zeros());
        all_offsets.extend_from_slice(&offsets);

        let blank = Message {
            state: leader,
            offset: Vector3::zeros(),
            thrust: T::zero(),
            thrust_dot: T::zero(),
            thrust_ddot: T::zero(),
            torque: Vector3::zeros(),
        };
        let blank_vl = VirtualLeader {
            attitude: leader.attitude,
            angular_velocity: Vector3::zeros(),
            angular_acceleration: Vector3::zeros(),
            torque: Vector3::zeros(),
            position: leader.position,
            velocity: leader.velocity,
            feedforward: Vector3::zeros(),
            feedforward_dot: Vector3::zeros(),
            feedforward_ddot: Vector3::zeros(),
        };
        let zero_inputs = Inputs {
            thrust: T::zero(),
            torque: Vector3::zeros(),
        };
        let mut agents = Agents {
            params,
            controller,
            schedule,
            link,
            kinematics,
            order: graph
                .topological_order()
                .iter()
                .copied()
                .filter(|&i| i != 0)
                .collect(),
            offsets: all_offsets,
            parent_start,
            parent_list,
            lambda: lambda_t,
            gamma: gamma_t,
            inbox: vec![blank; graph.edge_count()],
            outbox: vec![blank; nodes],
            // Placeholders, all overwritten by the initial evaluation below.
            outputs: vec![blank_output(); n],
            virtual_leaders: vec![blank_vl; n],
            leader_inputs: LeaderInputs {
                thrust: T::zero(),
                thrust_dot: T::zero(),
                thrust_ddot: T::zero(),
                torque: Vector3::zeros(),
            },
        };
        let mut inputs = vec![zero_inputs; nodes];
        agents.evaluate(t0, &states, &mut inputs, true)?;
        Ok(Self {
            agents,
            params: vec![params; nodes],
            stepper: MultiStepper::new(nodes),
            graph,
            states,
            method,
            control,
            inputs,
            t0,
            t: t0,
            sample: 1,
        })
    }

    /// Advances the leader and all followers from `t` to `t + dt` (Algorithm 1 at every
    /// stage in continuous mode; at the sample instants in zero-order-hold mode).
    /// Allocation-free. On error in continuous mode the states are unchanged; in
    /// zero-order-hold mode the sub-steps before the failing one are kept.
    pub fn step(&mut self, dt: T) -> Result<(), FormationError> {
        if !(dt.is_finite() && dt > T::zero()) {
            return Err(FormationError::InvalidTimeStep { dt: to_f64(dt) });
        }
        match self.control {
            ControlMode::Continuous => {
                let agents = &mut self.agents;
                let mut first = true;
                self.stepper
                    .step(
                        self.method,
                        &self.params,
                        &mut self.states,
                        self.t,
                        dt,
                        |ts, st: &[VehicleState<T>], out: &mut [Inputs<T>]| {
                            let record = first;
                            first = false;
                            agents.evaluate(ts, st, out, record)
                        },
                    )
                    .map_err(unwrap_step)?;
                self.t += dt;
            }
            ControlMode::ZeroOrderHold { period } => {
                let t_end = self.t + dt;
                let eps = period * nalgebra::convert::<f64, T>(1e-9);
                let mut sample_time = self.sample_time(period);
                while self.t < t_end - eps {
                    if self.t >= sample_time - eps {
                        // The sample due now (the initial one was taken in `new`).
                        self.agents
                            .evaluate(self.t, &self.states, &mut self.inputs, true)?;
                        self.sample += 1;
                        sample_time = self.sample_time(period);
                    }
                    let stop = if sample_time < t_end - eps {
                        sample_time
                    } else {
                        t_end
                    };
                    let held = &self.inputs;
                    let schedule = &self.agents.schedule;
                    self.stepper
                        .step(
                            self.method,
                            &self.params,
                            &mut self.states,
                            self.t,
                            stop - self.t,
                            |ts, _: &[VehicleState<T>], out: &mut [Inputs<T>]| {
                                out.copy_from_slice(held);
                                let li = schedule.inputs(ts);
                                if !li.is_finite() {
                                    return Err(FormationError::LeaderInputs { t: to_f64(ts) });
                                }
                                if let Some(u0) = out.first_mut() {
                                    *u0 = li.inputs();
                                }
                                Ok(())
                            },
                        )
                        .map_err(unwrap_step)?;
                    self.t = stop;
                }
            }
        }
        Ok(())
    }

    fn sample_time(&self, period: T) -> T {
        self.t0 + period * nalgebra::convert::<f64, T>(self.sample as f64)
    }

    /// The current time `t`, s.
    pub fn time(&self) -> T {
        self.t
    }

    /// All states: the leader at index 0, follower `i` at index `i`.
    pub fn states(&self) -> &[VehicleState<T>] {
        &self.states
    }

    /// The leader's state.
    pub fn leader(&self) -> &VehicleState<T> {
        &self.states[0]
    }

    /// The number of followers `n`.
    pub fn followers(&self) -> usize {
        self.graph.followers()
    }

    /// The graph.
    pub fn graph(&self) -> &Graph {
        &self.graph
    }

    /// The offsets `d_i0`: index 0 (the leader) is zero, follower `i` at index `i`.
    pub fn offsets(&self) -> &[Vector3<T>] {
        &self.agents.offsets
    }

    /// The last control output per follower (follower `i` at index `i − 1`): the
    /// evaluation at the start of the last step (at the last sample in zero-order-hold
    /// mode; at `t0` before any step).
    pub fn outputs(&self) -> &[ControlOutput<T>] {
        &self.agents.outputs
    }

    /// Follower `i`'s last control output (`i` in `1..=n`).
    pub fn output(&self, follower: usize) -> Option<&ControlOutput<T>> {
        follower
            .checked_sub(1)
            .and_then(|k| self.agents.outputs.get(k))
    }

    /// The virtual leaders recorded with [`Formation::outputs`] (follower `i` at `i − 1`).
    pub fn virtual_leaders(&self) -> &[VirtualLeader<T>] {
        &self.agents.virtual_leaders
    }

    /// Follower `i`'s last virtual leader (`i` in `1..=n`).
    pub fn virtual_leader(&self, follower: usize) -> Option<&VirtualLeader<T>> {
        follower
            .checked_sub(1)
            .and_then(|k| self.agents.virtual_leaders.get(k))
    }

    /// The leader's inputs recorded with [`Formation::outputs`].
    pub fn leader_inputs(&self) -> &LeaderInputs<T> {
        &self.agents.leader_inputs
    }

    /// The `γ_ij` of follower `i` (eq. (30)), aligned with `graph().parents(i)`.
    pub fn gamma(&self, follower: usize) -> &[T] {
        self.edge_row(&self.agents.gamma, follower)
    }

    /// The `λ_ij` of follower `i` (eq. (28)), aligned with `graph().parents(i)`.
    pub fn lambda(&self, follower: usize) -> &[T] {
        self.edge_row(&self.agents.lambda, follower)
    }

    fn edge_row<'a>(&self, values: &'a [T], i: usize) -> &'a [T] {
        match (
            self.agents.parent_start.get(i),
            self.agents.parent_start.get(i + 1),
        ) {
            (Some(&a), Some(&b)) => values.get(a..b).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// The kinematics mode.
    pub fn kinematics(&self) -> KinematicsMode {
        self.agents.kinematics
    }

    /// The integrator.
    pub fn method(&self) -> Method {
        self.method
    }

    /// The control mode.
    pub fn control_mode(&self) -> ControlMode<T> {
        self.control
    }

    /// The shared vehicle parameters.
    pub fn params(&self) -> &VehicleParams<T> {
        &self.agents.params
    }
}

/// An all-zero control output (identity rotations), a placeholder for the buffers.
fn blank_output<T: RealField + Copy>() -> ControlOutput<T> {
    let z = Vector3::zeros();
    ControlOutput {
        inputs: Inputs {
            thrust: T::zero(),
            torque: z,
        },
        thrust_dot: T::zero(),
        thrust_ddot: T::zero(),
        diagnostics: Diagnostics {
            position_error: z,
            velocity_error: z,
            virtual_control: z,
            intermediate_attitude: Rotation3::identity(),
            omega_c: z,
            omega_c_dot: z,
            attitude_error: Rotation3::identity(),
            e_e: z,
            e_omega: z,
            v_p: T::zero(),
            v_r: T::zero(),
            psi: T::zero(),
            heading_fallback: false,
        },
    }
}

fn unwrap_step(e: StepError<FormationError>) -> FormationError {
    match e {
        StepError::Control(e) => e,
        StepError::Dynamics(e) => FormationError::dynamics(e),
    }
}
