//! A ready-made swarm on a random layered DAG (Fig. 3), for benchmarks, scaling studies
//! and examples: one set-up instead of a copy in each of them.

use nalgebra::Vector3;
use vtol_dynamics::VehicleState;
use vtol_so3::exp;

use crate::formation::FormationConfig;
use crate::graph::{Graph, GraphError, layered};
use crate::paper;

/// `followers` paper vehicles (Section V) over `layered(followers, width, 3, seed)`, tracking
/// the Section V-B leader of [`flying_leader`] (`f0 = 43.3 N`, sinusoidal torque,
/// `v0 = [0.45, 0.55, 0.5]` m/s, yaw `π/3`).
/// Offsets form a grid of `columns` followers per row, 5 m apart and 10 m above the
/// leader; each follower starts at rest, 2.4 m and 0.24 rad from its slot.
///
/// # Errors
/// As [`crate::graph::layered`].
///
/// # Example
/// ```
/// let config = vtol_formation::layered_swarm(12, 4, 4, 3)?;
/// assert_eq!((config.followers.len(), config.offsets.len(), config.graph.level_count()), (12, 12, 4));
/// # Ok::<(), vtol_formation::GraphError>(())
/// ```
pub fn layered_swarm(
    followers: usize,
    width: usize,
    columns: usize,
    seed: u64,
) -> Result<FormationConfig<f64>, GraphError> {
    let graph = layered(followers, width, 3, seed)?;
    let columns = columns.max(1);
    let offsets: Vec<_> = (0..followers)
        .map(|k| {
            Vector3::new(
                (k % columns) as f64 * 5.0,
                (k / columns) as f64 * 5.0,
                -10.0,
            )
        })
        .collect();
    let start = exp(&Vector3::new(0.1, 0.1, 0.2));
    let states = offsets
        .iter()
        .map(|d| VehicleState::at_rest(d + Vector3::new(1.0, -1.0, 2.0), start))
        .collect();
    Ok(flying_leader(graph, states, offsets))
}

/// A Section V-B formation on any `graph`: the paper's vehicle and gains, `f_min`, the
/// leader's initial state and its sinusoidal torque schedule, all from [`crate::paper`];
/// `followers` and `offsets` (`d_i0`, m) are by follower, as in [`FormationConfig::new`].
///
/// # Example
/// ```
/// use vtol_formation::{flying_leader, paper};
///
/// let followers = paper::FORMATION_FOLLOWERS.iter().map(|f| f.initial_state()).collect();
/// let offsets = paper::FORMATION_FOLLOWERS.iter().map(|f| f.offset()).collect();
/// let config = flying_leader(paper::fig4_graph()?, followers, offsets);
/// assert_eq!((config.f_min, config.leader), (paper::F_MIN_N, paper::formation_leader_state()));
/// # Ok::<(), vtol_formation::GraphError>(())
/// ```
#[must_use]
pub fn flying_leader(
    graph: Graph,
    followers: Vec<VehicleState<f64>>,
    offsets: Vec<Vector3<f64>>,
) -> FormationConfig<f64> {
    FormationConfig::new(
        paper::vehicle(),
        paper::gains(),
        paper::F_MIN_N,
        (
            paper::formation_leader_state(),
            Box::new(paper::formation_leader_schedule()),
        ),
        graph,
        followers,
        offsets,
    )
}
