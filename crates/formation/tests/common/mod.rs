//! Fixtures shared by the formation's integration tests.
#![allow(dead_code)] // each test binary uses a subset

use vtol_formation::{Edge, Formation, Graph};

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
