//! The formation: a leader and `n` followers running Algorithm 1 over a DAG, and its
//! accessors.
//!
//! A [`Formation`] is built once from a [`FormationConfig`] (`crate::build`); every
//! buffer (states, messages, inboxes, weights, integrator stages) is sized then, so
//! [`Formation::step`] does not allocate. One evaluation visits the nodes in topological
//! order (`crate::schedule`, or `crate::depth_first`): the leader publishes its state and
//! scheduled inputs; each follower reads its parents' messages (`crate::parents`; through
//! a [`Link`] when one stands in front), builds its virtual leader (26)–(32), and runs the
//! single-vehicle law on it (steps 3–7: `F_i` (33), `f_i` (34), `R_c^i` (35), `ω_c^i`,
//! `ω̇_c^i`, `τ_i` (36) with errata 2, 5 and 7; `crate::follower_step`), then publishes its
//! own message. All vehicles are advanced together by `vtol_dynamics::MultiStepper`.
//!
//! The law is any [`TrackingLaw`]: the paper's [`Controller`] by default
//! ([`Formation::new`]), another one with [`Formation::with_law`].
//!
//! A set-point formation (Remark 5) is the same machinery with a hovering leader, see
//! [`hover_leader`].

use nalgebra::{RealField, Vector3};
use vtol_control::{ControlOutput, Controller, Gains, HeadingState, LawOutput, TrackingLaw};
use vtol_dynamics::{
    Inputs, LeaderInputs, LinearDrag, Method, MultiStepper, VehicleParams, VehicleState,
};
use vtol_so3::to_f64;

use crate::agent::Agent;
use crate::agents::Agents;
use crate::compensation::plant_force;
pub use crate::config::{ControlMode, FormationConfig, hover_leader};
pub use crate::error::FormationError;
use crate::error::unwrap_step;
use crate::faults::{FaultConfig, FaultEvent, FollowerStatus, WindField};
use crate::graph::Graph;
pub use crate::link::{IdealLink, Link};
use crate::records::{Records, current};
use crate::virtual_leader::{KinematicsMode, VirtualLeader};

/// A leader and `n` followers running Algorithm 1 (Section IV).
///
/// # Example
/// The accessors after one step of the Section V-B formation (Fig. 4 graph):
/// ```
/// use vtol_formation::{Formation, flying_leader, paper};
///
/// let followers = paper::FORMATION_FOLLOWERS.iter().map(|f| f.initial_state()).collect();
/// let offsets = paper::FORMATION_FOLLOWERS.iter().map(|f| f.offset()).collect();
/// let mut formation = Formation::new(flying_leader(paper::fig4_graph()?, followers, offsets))?;
/// formation.step(0.001)?;
/// assert_eq!(formation.leader().position, formation.states()[0].position);
/// assert_eq!(formation.leader_inputs().thrust, paper::FORMATION_LEADER_THRUST_N);
/// assert_eq!(formation.graph().parents(3), &[1, 2]);
/// assert_eq!(formation.offsets()[1], paper::FORMATION_FOLLOWERS[0].offset());
/// // λ (28): 1 for the first parent, 0.5 for the other; γ (30): γ_k = λ_k Π_{m>k} (1 − λ_m).
/// assert_eq!(formation.lambda(3), &[1.0, 0.5]);
/// assert_eq!(formation.gamma(3), &[0.5, 0.5]);
/// assert_eq!((formation.law_outputs().len(), formation.virtual_leaders().len()), (3, 3));
/// // Follower 1's only parent is the leader: its virtual leader, recorded at the start
/// // of the step (t = 0), is the leader there (26).
/// let vl = formation.virtual_leader(1).unwrap();
/// assert_eq!(vl.position, paper::formation_leader_state().position);
/// assert_eq!(formation.law_output(1).map(|o| o.inputs.thrust > 0.0), Some(true));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct Formation<T: RealField + Copy, L = Controller<T>> {
    pub(crate) agents: Agents<T, L>,
    pub(crate) graph: Graph,
    pub(crate) params: Vec<VehicleParams<T>>,
    pub(crate) states: Vec<VehicleState<T>>,
    pub(crate) stepper: MultiStepper<T>,
    pub(crate) method: Method,
    pub(crate) control: ControlMode<T>,
    /// Inputs of all vehicles (held between samples in zero-order-hold mode).
    pub(crate) inputs: Vec<Inputs<T>>,
    pub(crate) t0: T,
    pub(crate) t: T,
    /// Index of the next control sample (zero-order hold).
    pub(crate) sample: u64,
    /// Steps taken (continuous mode: the control period index).
    pub(crate) steps: u64,
    pub(crate) faults: FaultConfig,
    pub(crate) wind: Option<WindField<T>>,
    /// Step continuous mode depth-first where it applies ([`Formation::set_depth_first`]);
    /// `None`: automatically, when the levels are evaluated in parallel.
    pub(crate) depth_first: Option<bool>,
    /// Linear rotor drag on the followers' plants (`crate::compensation`).
    pub(crate) drag: Option<LinearDrag<T>>,
}

/// The paper's law (11)–(17) from the configuration's gains, checked against Theorem 1
/// with `f_min` by `Controller::new`.
fn paper_law<T: RealField + Copy>(
    params: VehicleParams<T>,
    gains: Gains<T>,
    f_min: T,
) -> Result<Controller<T>, FormationError> {
    Controller::new(params, gains, f_min).map_err(FormationError::Controller)
}

impl<T: RealField + Copy> Formation<T> {
    /// Validates `config`, sizes every buffer and evaluates all agents once at `t0` (so
    /// an initial state outside `D`, a vanishing `F`, … are reported here).
    ///
    /// # Errors
    /// [`FormationError`] naming what is wrong: sizes that do not match the graph, a bad
    /// weight or parameter, gains violating Theorem 1 ([`FormationError::Controller`]), or an
    /// initial evaluation the law refuses.
    ///
    /// # Example
    /// ```
    /// use vtol_formation::{Formation, flying_leader, paper};
    ///
    /// let followers = paper::FORMATION_FOLLOWERS.iter().map(|f| f.initial_state()).collect();
    /// let offsets = paper::FORMATION_FOLLOWERS.iter().map(|f| f.offset()).collect();
    /// let formation = Formation::new(flying_leader(paper::fig4_graph()?, followers, offsets))?;
    /// assert_eq!((formation.followers(), formation.states().len()), (3, 4));
    /// // Fewer offsets than followers is refused.
    /// let followers = paper::FORMATION_FOLLOWERS.iter().map(|f| f.initial_state()).collect();
    /// assert!(Formation::new(flying_leader(paper::fig4_graph()?, followers, vec![])).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(config: FormationConfig<T>) -> Result<Self, FormationError> {
        Self::build(config, paper_law, None)
    }

    /// As [`Formation::new`], with messages passed through `link` (fault injection).
    /// The link is called sequentially for every live edge, level by level.
    ///
    /// # Errors
    /// As [`Formation::new`].
    pub fn with_link(
        config: FormationConfig<T>,
        link: Box<dyn Link<T> + Send>,
    ) -> Result<Self, FormationError> {
        Self::build(config, paper_law, Some(link))
    }

    /// The full control output, with the diagnostics (errors, `R_c`, `E`, `Ψ`, `V_p`,
    /// `V_R`), of the last recorded evaluation (see [`Formation::law_outputs`]),
    /// followers `1..=n` in order.
    ///
    /// Computed on demand from the recorded measured state and tracking reference: the
    /// same numbers, bit for bit, as the evaluation that ran (which computes only the
    /// law). Fails only where [`Controller::evaluate`] refuses what the law accepted: a
    /// Lyapunov value `V_p` (14) or `V_R` (19) overflows. Allocates the returned vector.
    ///
    /// # Errors
    /// [`FormationError::Controller`] when `V_p` or `V_R` overflow (see above).
    ///
    /// # Example
    /// ```
    /// use vtol_formation::{Formation, layered_swarm};
    ///
    /// let mut formation = Formation::new(layered_swarm(3, 3, 2, 1)?)?;
    /// formation.step(0.01)?;
    /// let outs = formation.outputs()?;
    /// assert_eq!(outs.len(), 3);
    /// // The diagnostics belong to the law that ran: the same inputs, bit for bit.
    /// for (full, law) in outs.iter().zip(formation.law_outputs()) {
    ///     assert_eq!(full.inputs, law.inputs);
    ///     assert!(full.diagnostics.v_p >= 0.0 && full.diagnostics.v_r >= 0.0);
    /// }
    /// assert_eq!(formation.output(2).transpose()?, Some(outs[1]));
    /// assert!(formation.output(0).is_none()); // the leader has no law
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn outputs(&self) -> Result<Vec<ControlOutput<T>>, FormationError> {
        let (sh, cur) = (&self.agents.shared, self.agents.cur);
        self.agents
            .followers()
            .map(|(a, r)| a.recorded_output(r, sh, cur))
            .collect()
    }

    /// Follower `i`'s [`Formation::outputs`] entry (`i` in `1..=n`; `None` otherwise).
    pub fn output(&self, follower: usize) -> Option<Result<ControlOutput<T>, FormationError>> {
        self.follower_agent(follower)
            .map(|(a, r)| a.recorded_output(r, &self.agents.shared, self.agents.cur))
    }
}

impl<T: RealField + Copy, L: TrackingLaw<T> + Sync> Formation<T, L> {
    /// As [`Formation::with_link`] (`link`: `None` for the ideal one), with every
    /// follower flying `law` (any [`TrackingLaw`]) instead of the paper's controller: the
    /// configuration's `gains` and `f_min` are then not used. `law.params()` must be the
    /// fleet's `config.params`.
    ///
    /// # Errors
    /// As [`Formation::new`], and [`FormationError::InvalidConfig`] (`law`) when
    /// `law.params()` is not `config.params`.
    pub fn with_law(
        config: FormationConfig<T>,
        law: L,
        link: Option<Box<dyn Link<T> + Send>>,
    ) -> Result<Self, FormationError> {
        let make = |params: VehicleParams<T>, _: Gains<T>, _: T| {
            if law.params() == &params {
                Ok(law)
            } else {
                Err(FormationError::InvalidConfig {
                    field: "law",
                    reason: "the law's vehicle parameters differ from the fleet's",
                    value: to_f64(law.params().mass()),
                })
            }
        };
        Self::build(config, make, link)
    }

    /// The followers' tracking law.
    pub fn law(&self) -> &L {
        &self.agents.shared.law
    }

    /// Advances the leader and all followers from `t` to `t + dt` (Algorithm 1 at every
    /// stage in continuous mode; at the sample instants in zero-order-hold mode).
    /// Allocation-free. On error in continuous mode the states are unchanged; in
    /// zero-order-hold mode the sub-steps before the failing one are kept.
    ///
    /// # Errors
    /// [`FormationError::InvalidTimeStep`] for a `dt` that is not finite and `> 0`; the law's
    /// or the integrator's refusal of a state reached on the way.
    ///
    /// # Example
    /// ```
    /// use vtol_formation::{Formation, layered_swarm};
    ///
    /// let mut formation = Formation::new(layered_swarm(4, 2, 2, 7)?)?;
    /// let start = formation.states()[1].position;
    /// for _ in 0..50 {
    ///     formation.step(0.01)?;
    /// }
    /// assert!((formation.time() - 0.5).abs() < 1e-12);
    /// assert_ne!(formation.states()[1].position, start);
    /// assert!(formation.step(-0.01).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn step(&mut self, dt: T) -> Result<(), FormationError> {
        if !(dt.is_finite() && dt > T::zero()) {
            return Err(FormationError::InvalidTimeStep { dt: to_f64(dt) });
        }
        match self.control {
            ControlMode::Continuous if self.steps_depth_first() => {
                self.agents.step_depth_first(
                    self.method,
                    &mut self.states,
                    (self.t, dt, self.steps),
                )?;
                self.t += dt;
                self.steps += 1;
            }
            ControlMode::Continuous => {
                let agents = &mut self.agents;
                let mut first = true;
                let epoch = self.steps;
                let law = |ts, st: &[VehicleState<T>], out: &mut [Inputs<T>]| {
                    let record = first;
                    first = false;
                    agents.evaluate(ts, st, out, (record, epoch))
                };
                let (method, params, states) = (self.method, &self.params, &mut self.states);
                match (&self.wind, &self.drag) {
                    (None, None) => self.stepper.step(method, params, states, self.t, dt, law),
                    (w, d) => self
                        .stepper
                        .with_force(|ts, i, x: &VehicleState<T>| {
                            plant_force(w.as_ref(), d.as_ref(), ts, i, x)
                        })
                        .step(method, params, states, self.t, dt, law),
                }
                .map_err(unwrap_step)?;
                self.t += dt;
                self.steps += 1;
            }
            ControlMode::ZeroOrderHold { period } => {
                let t_end = self.t + dt;
                let eps = period * nalgebra::convert::<f64, T>(1e-9);
                let mut sample_time = self.sample_time(period);
                while self.t < t_end - eps {
                    if self.t >= sample_time - eps {
                        // The sample due now (the initial one was taken in `new`).
                        self.agents.evaluate(
                            self.t,
                            &self.states,
                            &mut self.inputs,
                            (true, self.sample),
                        )?;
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
                    let law = |ts, _: &[VehicleState<T>], out: &mut [Inputs<T>]| {
                        out.copy_from_slice(held);
                        let li = schedule.inputs(ts);
                        if !li.is_finite() {
                            return Err(FormationError::LeaderInputs { t: to_f64(ts) });
                        }
                        if let Some(u0) = out.first_mut() {
                            *u0 = li.inputs();
                        }
                        Ok(())
                    };
                    let (method, params, states) = (self.method, &self.params, &mut self.states);
                    let h = stop - self.t;
                    match (&self.wind, &self.drag) {
                        (None, None) => self.stepper.step(method, params, states, self.t, h, law),
                        (w, d) => self
                            .stepper
                            .with_force(|ts, i, x: &VehicleState<T>| {
                                plant_force(w.as_ref(), d.as_ref(), ts, i, x)
                            })
                            .step(method, params, states, self.t, h, law),
                    }
                    .map_err(unwrap_step)?;
                    self.t = stop;
                }
            }
        }
        // A trajectory leader ends the step on its exact state (`crate::leader`).
        if let (Some(x), Some(s0)) = (self.agents.schedule.state(self.t)?, self.states.first_mut())
        {
            *s0 = x;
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

    /// The law's outputs of the last recorded evaluation, followers `1..=n` in order:
    /// `f`, `τ`, `ḟ`, `f̈` and the heading fallback, at the start of the last step (at the
    /// last sample in zero-order-hold mode; at `t0` before any step). Cheap: what a logger
    /// reads every step.
    pub fn law_outputs(&self) -> impl ExactSizeIterator<Item = &LawOutput<T>> + '_ {
        self.agents
            .followers()
            .map(|(_, r)| &current(r, self.agents.cur).law)
    }

    /// Follower `i`'s [`Formation::law_outputs`] entry (`i` in `1..=n`).
    pub fn law_output(&self, follower: usize) -> Option<&LawOutput<T>> {
        self.follower_agent(follower)
            .map(|(_, r)| &current(r, self.agents.cur).law)
    }

    /// Follower `i`'s hybrid heading logic state (`i` in `1..=n`): the heading reference
    /// the law ran with at the last recorded evaluation and the jumps so far (always the
    /// primary `b1d`, no jumps, for a law without a hybrid heading).
    pub fn heading(&self, follower: usize) -> Option<HeadingState> {
        self.follower_agent(follower)
            .map(|(_, r)| current(r, self.agents.cur).heading)
    }

    /// The virtual leaders recorded with [`Formation::law_outputs`], followers `1..=n` in
    /// order (an orphan keeps its last one).
    pub fn virtual_leaders(&self) -> impl ExactSizeIterator<Item = &VirtualLeader<T>> + '_ {
        self.agents
            .followers()
            .map(|(_, r)| &current(r, self.agents.cur).vl)
    }

    /// Follower `i`'s last virtual leader (`i` in `1..=n`).
    pub fn virtual_leader(&self, follower: usize) -> Option<&VirtualLeader<T>> {
        self.follower_agent(follower)
            .map(|(_, r)| &current(r, self.agents.cur).vl)
    }

    pub(crate) fn follower_agent(&self, follower: usize) -> Option<(&Agent<T>, &Records<T>)> {
        if follower == 0 {
            return None;
        }
        self.agents.agent(follower)
    }

    /// The leader's inputs recorded with [`Formation::outputs`].
    pub fn leader_inputs(&self) -> &LeaderInputs<T> {
        &self.agents.leader_inputs
    }

    /// The `γ_ij` of follower `i` (eq. (30)), aligned with `graph().parents(i)`.
    ///
    /// After a parent loss the dropped edges read 0 and the others the re-applied (30).
    pub fn gamma(&self, follower: usize) -> &[T] {
        self.follower_agent(follower)
            .and_then(|(a, _)| self.agents.edges.gamma.get(a.e0..a.e0 + a.np))
            .unwrap_or(&[])
    }

    /// The `λ_ij` of follower `i` (eq. (28)), aligned with `graph().parents(i)`.
    ///
    /// After a parent loss the dropped edges read 0 and the others the re-applied (28).
    pub fn lambda(&self, follower: usize) -> &[T] {
        self.follower_agent(follower)
            .and_then(|(a, _)| self.agents.edges.lambda.get(a.e0..a.e0 + a.np))
            .unwrap_or(&[])
    }

    /// The injected faults.
    pub fn faults(&self) -> &FaultConfig {
        &self.faults
    }

    /// Follower `i`'s fault state (`i` in `1..=n`): parents left, orphaned, saturation.
    pub fn status(&self, follower: usize) -> Option<&FollowerStatus> {
        self.follower_agent(follower).map(|(a, _)| &a.cold.status)
    }

    /// True when follower `i` has lost all its parents (it then hovers at its last
    /// reference, see [`crate::faults`]).
    pub fn orphaned(&self, follower: usize) -> bool {
        self.status(follower)
            .is_some_and(|s| s.orphaned_at.is_some())
    }

    /// Every fault event so far (parents dropped, followers orphaned), in order.
    pub fn events(&self) -> &[FaultEvent] {
        &self.agents.events
    }

    /// The wind force on `vehicle` (0 the leader) at time `t`, N (zero without wind).
    pub fn wind_force(&self, t: T, vehicle: usize) -> Vector3<T> {
        self.wind
            .as_ref()
            .map_or_else(Vector3::zeros, |w| w.force(t, vehicle))
    }

    /// Steps continuous mode depth-first when `on`: each vehicle's whole RK4 step at once,
    /// level by level, from its parents' messages of every stage — instead of all
    /// vehicles stage by stage. The same arithmetic in the same order, so the same states
    /// bit for bit (tested); one parallel fork-join per level and step instead of one per
    /// level and stage plus the integrator's pass. By default it is on exactly when the
    /// levels run in parallel ([`Formation::set_parallel`]): measured on the 2-core dev
    /// machine it is faster there (1 000 followers: 1.08 vs 1.66 ms per step; 10 000:
    /// 10.4 vs 12.7 ms) and slower sequentially (10 000: 20.7 vs 17.4 ms; the stage-wise
    /// pass streams through memory, the depth-first one reads each parent's four stage
    /// messages). It applies only with the ideal link and no delay, sensor noise, parent
    /// loss or wind ([`Formation::steps_depth_first`]); otherwise the formation steps
    /// stage by stage. Where two followers fail in one step the error may name another
    /// one than stage by stage (the first in level order either way).
    pub fn set_depth_first(&mut self, on: bool) {
        self.depth_first = Some(on);
    }

    /// Whether [`Formation::step`] steps depth-first (see [`Formation::set_depth_first`]).
    pub fn steps_depth_first(&self) -> bool {
        self.depth_first.unwrap_or(self.agents.parallel)
            && matches!(self.control, ControlMode::Continuous)
            && self.agents.shared.state_in_place
            && self.wind.is_none()
            && self.drag.is_none()
            && self.agents.shared.compensation.integral.is_none()
    }

    /// Evaluates the followers of each hierarchy level in parallel (rayon's global
    /// pool) when `on`. Results are bit-identical to the sequential evaluation: the
    /// followers of a level only read their parents' messages, and every fault draw is
    /// keyed by vehicle and period.
    #[cfg(feature = "parallel")]
    pub fn set_parallel(&mut self, on: bool) {
        self.agents.parallel = on;
        // The integrator's per-vehicle stage arithmetic too (plain steps; with wind the
        // force closure keeps it sequential).
        self.stepper.set_parallel(on);
    }

    /// Whether levels are evaluated in parallel.
    pub fn parallel(&self) -> bool {
        self.agents.parallel
    }

    /// The kinematics mode.
    pub fn kinematics(&self) -> KinematicsMode {
        self.agents.shared.kinematics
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
        &self.agents.shared.params
    }
}
