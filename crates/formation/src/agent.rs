//! One node of the formation as the scheduler stores it: what every evaluation reads or
//! writes (its edges, its last message), and the rarely touched fault machinery.

use nalgebra::RealField;
use vtol_control::{HeadingState, TrackingReference};
use vtol_dynamics::{Inputs, VehicleParams, VehicleState};

use crate::actuation::Actuator;

use crate::compensation::{Compensation, IntegralState};
use crate::faults::{FollowerStatus, NoiseSample, SensorNoise};
use crate::link::{DelayLine, Posted};
use crate::message::Message;
use crate::virtual_leader::{KinematicsMode, ParentTerms, Published};
use vtol_follower::ThrustFloor;

/// The immutable part of an evaluation, shared by all followers (and threads).
pub(crate) struct Shared<T: RealField + Copy, L> {
    pub(crate) params: VehicleParams<T>,
    /// The single-vehicle law every follower flies (Algorithm 1, steps 3–7).
    pub(crate) law: L,
    pub(crate) kinematics: KinematicsMode,
    pub(crate) noise: Option<SensorNoise>,
    pub(crate) mixer: Option<Actuator<T>>,
    pub(crate) seed: u64,
    /// Message delay `k`, control periods.
    pub(crate) delay: usize,
    /// True without link, delay, sensor noise and parent losses: every message's state is
    /// then the sender's stage state, which children read in place from the integrator's
    /// states (`Message::state` is not written).
    pub(crate) state_in_place: bool,
    /// How every follower compensates external forces (`crate::compensation`).
    pub(crate) compensation: Compensation<T>,
    /// The lower bound on the inherited feed-forward, if any (`vtol_follower::thrust_floor`).
    pub(crate) thrust_floor: Option<ThrustFloor<T>>,
    /// Per-follower laws by node ([`crate::Formation::with_follower_laws`]); empty: every
    /// follower flies `law`.
    pub(crate) laws: Vec<L>,
}

impl<T: RealField + Copy, L> Shared<T, L> {
    /// The law node `node` flies.
    #[inline(always)]
    pub(crate) fn law_of(&self, node: usize) -> &L {
        self.laws.get(node).unwrap_or(&self.law)
    }
}

/// The graph's edges in compressed rows by agent slot: agent `a`'s edges are
/// `a.e0..a.e0 + a.np`, aligned with `graph.parents(a.node)`. One allocation per array for
/// the whole fleet, read-only during an evaluation (only a parent loss rewrites `λ`, `γ`).
pub(crate) struct Edges<T: RealField + Copy> {
    /// The parent's slot.
    pub(crate) parent: Vec<usize>,
    /// `λ_ij` (28) and `γ_ij` (30); 0 once dropped.
    pub(crate) lambda: Vec<T>,
    pub(crate) gamma: Vec<T>,
}

/// One node's evaluation state: what every evaluation reads or writes. Agents are stored
/// by hierarchy level (level 0 the leader, then level 1, …; ascending node index within a
/// level), so that one level is a contiguous slice whose parents all sit in the slice
/// before it.
#[derive(Clone)]
pub(crate) struct Agent<T: RealField + Copy> {
    /// The graph node.
    pub(crate) node: usize,
    /// The first of this agent's edges in [`Edges`], and their number.
    pub(crate) e0: usize,
    pub(crate) np: usize,
    /// True when the node has children.
    pub(crate) publishes: bool,
    /// True after a parent loss (the remaining edges are in `cold.act_*`).
    pub(crate) degraded: bool,
    /// True once the agent is an orphan (it then flies `cold.held`).
    pub(crate) orphan: bool,
    /// Whether `sent` is finite (kept up to date when `publishes`): checked once here
    /// instead of once per child.
    pub(crate) sent_finite: bool,
    /// What the node published at the current evaluation. `sent.offset` is the node's
    /// `d_i0` (zero for the leader), set once at construction.
    pub(crate) sent: Message<T>,
    /// `ParentTerms` of `sent`, for the children (kept up to date when `publishes`).
    pub(crate) terms: ParentTerms<T>,
    /// The fault machinery (and the plant inputs of a graph not numbered level by
    /// level), kept out of line so that a level of agents (what every evaluation walks)
    /// stays dense.
    pub(crate) cold: Box<Cold<T>>,
    /// The hybrid heading's logic state for this control period, chosen at the recording
    /// evaluation ([`vtol_control::TrackingLaw::select_heading`]) and held at every stage
    /// (the primary, unchanged, for a law without a hybrid heading).
    pub(crate) heading: HeadingState,
}

/// The rarely touched part of an [`Agent`].
#[derive(Clone)]
pub(crate) struct Cold<T: RealField + Copy> {
    /// The hover reference of an orphan.
    pub(crate) held: Option<TrackingReference<T>>,
    /// What the plant gets, when the slot order is not the node order (else it goes
    /// straight into the integrator's input slice).
    pub(crate) inputs: Inputs<T>,
    pub(crate) noise: NoiseSample<T>,
    pub(crate) status: FollowerStatus,
    /// Per-edge inbox, aligned with the agent's edges, filled by the link in front (a
    /// user link or a delay); empty when the parents are read in place.
    pub(crate) inbox: Vec<Posted<T>>,
    /// The configured `λ` (1 for the first parent), to re-apply (28) after a loss.
    pub(crate) lambda_cfg: Vec<T>,
    /// Dropped edges (parent loss); empty if the agent has no scheduled loss.
    pub(crate) dropped: Vec<bool>,
    /// After a loss: the remaining edges and their `λ`, `γ` (capacity reserved at
    /// construction so a loss does not allocate).
    pub(crate) act_edge: Vec<usize>,
    pub(crate) act_lambda: Vec<T>,
    pub(crate) act_gamma: Vec<T>,
    /// The messages children receive with a delay.
    pub(crate) delay: DelayLine<T>,
    /// The integral action's state (`crate::compensation`).
    pub(crate) integral: IntegralState<T>,
}

/// The most stages of an integration method (RK4's four).
pub(crate) const MAX_STAGES: usize = 4;

/// What a publisher sent at each integrator stage of the current step (depth-first
/// stepping; kept by slot in one dense array, `Agents::staged`; a leaf's is unused).
pub(crate) type StageMessages<T> = [Posted<T>; MAX_STAGES];

impl<T: RealField + Copy> Agent<T> {
    /// What children receive at control period `epoch` (through the delay line).
    #[inline]
    pub(crate) fn published(&self, epoch: u64, delay: usize) -> &Message<T> {
        self.cold.delay.delayed(&self.sent, epoch, delay)
    }

    /// What the children read in place: `sent` with its terms, and the stage state from
    /// `states` when `in_place`.
    #[inline]
    pub(crate) fn published_view<'a>(
        &'a self,
        states: &'a [VehicleState<T>],
        in_place: bool,
    ) -> Published<'a, T> {
        let state = if in_place {
            states.get(self.node).unwrap_or(&self.sent.state)
        } else {
            &self.sent.state
        };
        Published {
            message: &self.sent,
            state,
            terms: &self.terms,
            finite: self.sent_finite,
        }
    }

    /// The edge rows of this agent: parent slots, `λ`, `γ`.
    #[inline]
    pub(crate) fn row<'a>(&self, edges: &'a Edges<T>) -> Option<(&'a [usize], &'a [T], &'a [T])> {
        let range = self.e0..self.e0 + self.np;
        Some((
            edges.parent.get(range.clone())?,
            edges.lambda.get(range.clone())?,
            edges.gamma.get(range)?,
        ))
    }
}
