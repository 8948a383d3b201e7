//! The whole fleet as the scheduler stores it: the agents by hierarchy level, their edge
//! table, records and stage messages in dense per-slot arrays.

use nalgebra::{RealField, Vector3};
use vtol_dynamics::{LeaderInputs, VehicleState};

use crate::agent::{Agent, Edges, Shared, StageMessages};
use crate::faults::FaultEvent;
use crate::leader::LeaderSource;
use crate::link::Link;
use crate::parents::ExactLen;
use crate::records::Records;

/// Everything one evaluation of all agents reads and writes (kept apart from the states
/// and the stepper so the integrator can borrow them separately).
pub(crate) struct Agents<T: RealField + Copy, L> {
    pub(crate) shared: Shared<T, L>,
    /// The leader's inputs (and, for a trajectory, its state).
    pub(crate) schedule: LeaderSource<T>,
    /// A user link (`None`: the ideal link; with a delay it fills the inboxes).
    pub(crate) link: Option<Box<dyn Link<T> + Send>>,
    /// Level-ordered agents; `agents[0]` is the leader.
    pub(crate) agents: Vec<Agent<T>>,
    /// By slot (aligned with `agents`): each follower's recorded evaluations. Dense
    /// arrays apart from the agents, like the two below, so that what one step writes
    /// per vehicle lies in a few sequential streams.
    pub(crate) records: Vec<Records<T>>,
    /// By slot: depth-first stepping's stage messages (`Formation::set_depth_first`).
    pub(crate) staged: Vec<StageMessages<T>>,
    /// By slot: depth-first stepping's end-of-step states, committed once every vehicle
    /// has succeeded.
    pub(crate) next: Vec<VehicleState<T>>,
    /// The edges, by agent slot.
    pub(crate) edges: Edges<T>,
    /// `agents[level_start[ℓ]..level_start[ℓ + 1]]` is hierarchy level `ℓ`.
    pub(crate) level_start: Vec<usize>,
    /// The slot of every node.
    pub(crate) slot_of: Vec<usize>,
    /// True when slot `k` holds node `k` for every `k` (graphs numbered level by level,
    /// the usual case): the followers then write their inputs in place.
    pub(crate) node_order: bool,
    /// `offsets[i] = d_i0`, `offsets[0] = 0`.
    pub(crate) offsets: Vec<Vector3<T>>,
    pub(crate) leader_inputs: LeaderInputs<T>,
    /// The current half of every agent's double-buffered record (see `Records`).
    pub(crate) cur: usize,
    /// Whether the agents' recorded virtual leaders hold a real evaluation yet.
    pub(crate) recorded: bool,
    /// Scheduled edge losses `(time, slot, edge)`, sorted; `losses[next_loss..]` pending.
    pub(crate) losses: Vec<(T, usize, usize)>,
    pub(crate) next_loss: usize,
    /// Fault events in order (capacity reserved: pushing does not allocate).
    pub(crate) events: Vec<FaultEvent>,
    /// Evaluate the followers of one level in parallel (feature `parallel`).
    pub(crate) parallel: bool,
}

impl<T: RealField + Copy, L> Agents<T, L> {
    /// Node `node`'s agent and records.
    pub(crate) fn agent(&self, node: usize) -> Option<(&Agent<T>, &Records<T>)> {
        let s = *self.slot_of.get(node)?;
        Some((self.agents.get(s)?, self.records.get(s)?))
    }

    /// The agents and records of followers `1..=n`, in node order.
    pub(crate) fn followers(&self) -> impl ExactSizeIterator<Item = (&Agent<T>, &Records<T>)> + '_ {
        ExactLen(
            self.slot_of
                .iter()
                .skip(1)
                .filter_map(|&s| Some((self.agents.get(s)?, self.records.get(s)?))),
            self.slot_of.len().saturating_sub(1),
        )
    }
}
