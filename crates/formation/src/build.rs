//! Building a formation: the configuration's checks, the level order of the agents, the
//! edge table with `λ` (28) and `γ` (30), and every buffer sized once.

use nalgebra::{RealField, Vector3};
use vtol_control::{Gains, HeadingState, LawOutput, TrackingLaw};
use vtol_dynamics::{Inputs, LeaderInputs, MultiStepper, VehicleParams};
use vtol_so3::{all_finite, to_f64};

use crate::agent::{Agent, Cold, Edges, MAX_STAGES, Shared};
use crate::agents::Agents;
use crate::compensation::IntegralState;
use crate::config::{ControlMode, FormationConfig};
use crate::error::FormationError;
use crate::faults::{FollowerStatus, NoiseSample, WindField};
use crate::formation::Formation;
use crate::leader::LeaderSource;
use crate::link::{DelayLine, Link, Posted};
use crate::message::Message;
use crate::records::Record;
use crate::virtual_leader::{ParentTerms, VirtualLeader};
use crate::weights::{gamma_weights, lambda_weights};

impl<T: RealField + Copy, L: TrackingLaw<T> + Sync> Formation<T, L> {
    /// Validates `config`, sizes every buffer and evaluates all agents once at `t0`. The
    /// law comes from `make_law` (given the fleet's parameters, the gains and `f_min`),
    /// called after the configuration's own checks.
    pub(crate) fn build(
        config: FormationConfig<T>,
        make_law: impl FnOnce(VehicleParams<T>, Gains<T>, T) -> Result<L, FormationError>,
        link: Option<Box<dyn Link<T> + Send>>,
    ) -> Result<Self, FormationError> {
        Self::build_with_laws(config, make_law, Vec::new(), link)
    }

    /// As [`Formation::build`], with follower `i` flying `laws[i]` (by node; empty: every
    /// follower flies the law of `make_law`).
    pub(crate) fn build_with_laws(
        config: FormationConfig<T>,
        make_law: impl FnOnce(VehicleParams<T>, Gains<T>, T) -> Result<L, FormationError>,
        laws: Vec<L>,
        link: Option<Box<dyn Link<T> + Send>>,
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
            faults,
            leader_trajectory,
            drag,
            compensation,
            thrust_floor,
        } = config;
        let schedule = LeaderSource::new(schedule, leader_trajectory, params);
        let leader = schedule.state(t0)?.unwrap_or(leader);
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
        if let Some(fl) = &thrust_floor
            && !fl.is_valid()
        {
            return Err(invalid(
                "thrust_floor",
                "needs finite 0 <= lower < upper (value: lower)",
                to_f64(fl.lower),
            ));
        }
        if let Some(k) = followers.iter().position(|s| !s.is_finite()) {
            return Err(invalid(
                "followers",
                "state must be finite (value: the follower)",
                (k + 1) as f64,
            ));
        }
        // Attitudes must be rotations (a `Rotation3` can be built unchecked from any
        // matrix): max |RᵀR − I| within `rotation_tolerance`, det R > 0.
        let not_rotation = |s: &vtol_dynamics::VehicleState<T>| {
            vtol_so3::check_rotation(s.attitude.matrix(), vtol_so3::rotation_tolerance()).is_err()
        };
        if not_rotation(&leader) {
            return Err(invalid(
                "leader",
                "attitude is not a rotation (RᵀR ≠ I or det R < 0)",
                f64::NAN,
            ));
        }
        if let Some(k) = followers.iter().position(not_rotation) {
            return Err(invalid(
                "followers",
                "attitude is not a rotation (RᵀR ≠ I or det R < 0; value: the follower)",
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
        faults.validate(&graph)?;
        // Depth-first stepping keeps `MAX_STAGES` stage messages per publisher.
        if method.stages() > MAX_STAGES {
            return Err(invalid(
                "method",
                "more stages than depth-first stepping keeps (value: the stages)",
                method.stages() as f64,
            ));
        }
        let law = make_law(params, gains, f_min)?;
        let lambda_w = lambda_weights(&graph, &lambda)?;
        let gamma_w = gamma_weights(&lambda_w);
        let mixer = match &faults.rotor_limits {
            Some(r) => Some(r.actuator::<T>()?),
            None => None,
        };
        let delay = faults.delay_periods;

        let nodes = n + 1;
        let mut states = Vec::with_capacity(nodes);
        states.push(leader);
        states.extend_from_slice(&followers);
        let mut all_offsets = Vec::with_capacity(nodes);
        all_offsets.push(Vector3::zeros());
        all_offsets.extend_from_slice(&offsets);

        // Level order: by hierarchy level, then node index (the leader alone in level 0).
        let mut slot_node: Vec<usize> = (0..nodes).collect();
        slot_node.sort_by_key(|&i| (graph.level(i).unwrap_or(0), i));
        let mut slot_of = vec![0usize; nodes];
        for (slot, &i) in slot_node.iter().enumerate() {
            slot_of[i] = slot;
        }
        let mut level_start = vec![0usize; graph.level_count() + 1];
        for &i in &slot_node {
            let l = graph.level(i).unwrap_or(0);
            level_start[l + 1] += 1;
        }
        for l in 0..graph.level_count() {
            level_start[l + 1] += level_start[l];
        }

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

        // Scheduled losses per edge `(time, slot, edge)`.
        let mut losses = Vec::new();
        for l in &faults.parent_loss {
            let time = nalgebra::convert::<f64, T>(l.time);
            for &child in graph.children(l.parent) {
                if l.child.is_some_and(|c| c != child) {
                    continue;
                }
                if let Ok(e) = graph.parents(child).binary_search(&l.parent) {
                    losses.push((time, slot_of[child], e));
                }
            }
        }
        losses.sort_by(|a, b| {
            a.0.partial_cmp(&b.0)
                .unwrap_or(core::cmp::Ordering::Equal)
                .then((a.1, a.2).cmp(&(b.1, b.2)))
        });

        // The edges in compressed rows, in slot order (a level's edges are contiguous).
        let to_t = |x: &f64| nalgebra::convert::<f64, T>(*x);
        let edge_count: usize = slot_node.iter().map(|&i| graph.parents(i).len()).sum();
        let mut edges = Edges {
            parent: Vec::with_capacity(edge_count),
            lambda: Vec::with_capacity(edge_count),
            gamma: Vec::with_capacity(edge_count),
        };
        let mut agents: Vec<Agent<T>> = Vec::with_capacity(nodes);
        for &i in &slot_node {
            let parents = graph.parents(i);
            let p = parents.len();
            let e0 = edges.parent.len();
            edges.parent.extend(parents.iter().map(|&j| slot_of[j]));
            let lambda_row: Vec<T> = lambda_w.row(i).iter().map(to_t).collect();
            edges.lambda.extend_from_slice(&lambda_row);
            edges.gamma.extend(gamma_w.row(i).iter().map(to_t));
            let has_loss = losses.iter().any(|&(_, s, _)| s == slot_of[i]);
            let reserve = if has_loss { p } else { 0 };
            // Without a link in front (a user link or a delay) the parents are read in
            // place: an inbox only where it is used.
            let inbox = if link.is_some() || delay > 0 { p } else { 0 };
            let publishes = !graph.children(i).is_empty();
            agents.push(Agent {
                node: i,
                e0,
                np: p,
                publishes,
                degraded: false,
                orphan: false,
                sent_finite: publishes && blank.is_finite(),
                sent: Message {
                    offset: all_offsets[i],
                    ..blank
                },
                terms: ParentTerms::new(&params, &blank),
                cold: Box::new(Cold {
                    held: None,
                    inputs: zero_inputs,
                    noise: NoiseSample::zero(),
                    status: FollowerStatus {
                        active_parents: p,
                        ..FollowerStatus::default()
                    },
                    inbox: vec![Posted::new(&params, blank); inbox],
                    lambda_cfg: if has_loss { lambda_row } else { Vec::new() },
                    dropped: vec![false; reserve],
                    act_edge: Vec::with_capacity(reserve),
                    act_lambda: Vec::with_capacity(reserve),
                    act_gamma: Vec::with_capacity(reserve),
                    delay: DelayLine::new(delay, blank),
                    integral: IntegralState::default(),
                }),
                heading: HeadingState::PRIMARY,
            });
        }
        let blank_record = Record {
            measured: blank.state,
            law: LawOutput {
                inputs: zero_inputs,
                thrust_dot: T::zero(),
                thrust_ddot: T::zero(),
                heading_fallback: false,
            },
            vl: blank_vl,
            held: false,
            heading: HeadingState::PRIMARY,
        };
        // A publisher's offset goes with its stage messages (its children read it there).
        let staged = slot_node
            .iter()
            .map(|&i| {
                let sent = Message {
                    offset: all_offsets[i],
                    ..blank
                };
                [Posted::new(&params, sent); MAX_STAGES]
            })
            .collect();
        let events = Vec::with_capacity(losses.len() * 2);
        let wind = faults
            .wind
            .as_ref()
            .map(|w| WindField::new(w, faults.seed, nodes));
        let mut agents = Agents {
            shared: Shared {
                params,
                law,
                kinematics,
                noise: faults.sensor_noise,
                mixer,
                seed: faults.seed,
                delay,
                state_in_place: link.is_none()
                    && delay == 0
                    && faults.sensor_noise.is_none()
                    && losses.is_empty()
                    && !schedule.is_flat(),
                compensation,
                thrust_floor,
                laws,
            },
            schedule,
            link,
            agents,
            records: vec![[blank_record; 2]; nodes],
            staged,
            next: vec![blank.state; nodes],
            edges,
            level_start,
            node_order: slot_node.iter().enumerate().all(|(k, &i)| k == i),
            slot_of,
            offsets: all_offsets,
            cur: 0,
            leader_inputs: LeaderInputs {
                thrust: T::zero(),
                thrust_dot: T::zero(),
                thrust_ddot: T::zero(),
                torque: Vector3::zeros(),
            },
            recorded: false,
            losses,
            next_loss: 0,
            events,
            parallel: false,
        };
        let mut inputs = vec![zero_inputs; nodes];
        agents.evaluate(t0, &states, &mut inputs, (true, 0))?;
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
            steps: 0,
            faults,
            wind,
            depth_first: None,
            drag,
        })
    }
}
