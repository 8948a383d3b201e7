//! Fixtures shared by the formation's integration tests.
#![allow(dead_code)] // each test binary uses a subset

use nalgebra::Vector3;
use vtol_control::Gains;
use vtol_dynamics::{SinusoidalTorque, VehicleParams, VehicleState};
use vtol_formation::{Edge, Formation, FormationConfig, Graph};
use vtol_so3::exp;

/// A Section V-B style formation on `graph`: the paper's vehicle and gains, `f_min` =
/// 43.3 N, and a leader starting at the origin with yaw 1 rad and velocity
/// (0.45, 0.55, 0.5) m/s under the paper's sinusoidal torque schedule.
pub fn flying_leader(
    graph: Graph,
    followers: Vec<VehicleState<f64>>,
    offsets: Vec<Vector3<f64>>,
) -> FormationConfig<f64> {
    let mut leader = VehicleState::at_rest(Vector3::zeros(), exp(&Vector3::new(0.0, 0.0, 1.0)));
    leader.velocity = Vector3::new(0.45, 0.55, 0.5);
    FormationConfig::new(
        VehicleParams::paper(),
        Gains::paper(),
        43.3,
        leader,
        Box::new(SinusoidalTorque::paper()),
        graph,
        followers,
        offsets,
    )
}

/// Every state entry of every vehicle as bits, for bit-for-bit comparisons.
pub fn bits(f: &Formation<f64>) -> Vec<u64> {
    f.states()
        .iter()
        .flat_map(|s| {
            s.position
                .iter()
                .chain(s.velocity.iter())
                .chain(s.attitude.matrix().iter())
                .chain(s.angular_velocity.iter())
                .map(|x| x.to_bits())
                .collect::<Vec<_>>()
        })
        .collect()
}

/// `g` with the followers numbered backwards (`i ↦ n + 1 − i`): every parent then has a
/// larger index than its children, so the level order of the agents is not the node order.
pub fn reversed(g: &Graph) -> Graph {
    let n = g.followers();
    let flip = |i: usize| if i == 0 { 0 } else { n + 1 - i };
    let edges: Vec<Edge> = g
        .edges()
        .iter()
        .map(|e| Edge {
            child: flip(e.child),
            parent: flip(e.parent),
            weight: e.weight,
        })
        .collect();
    Graph::new(n, &edges).unwrap_or_else(|e| panic!("a flipped DAG is a DAG: {e}"))
}
