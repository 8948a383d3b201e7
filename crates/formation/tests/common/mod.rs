//! Fixtures shared by the formation's integration tests.
#![allow(dead_code)] // each test binary uses a subset

use nalgebra::Vector3;
use vtol_formation::weights::LambdaOverride;
use vtol_formation::{Edge, Formation, Graph, LambdaConfig};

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

/// λ of every non-first edge of `graph`, cycling through `lambdas` (random layered DAGs).
pub fn random_lambda(graph: &Graph, lambdas: &[f64]) -> LambdaConfig {
    let mut overrides = Vec::new();
    let mut k = 0;
    for i in 1..=graph.followers() {
        for &j in graph.parents(i).iter().skip(1) {
            overrides.push(LambdaOverride {
                child: i,
                parent: j,
                lambda: lambdas[k % lambdas.len()],
            });
            k += 1;
        }
    }
    LambdaConfig {
        overrides,
        ..LambdaConfig::default()
    }
}

/// Offsets `d_i0` of `n` followers on a grid of `width` columns, 8 m apart, 10 m above
/// the leader (z down).
pub fn grid_offsets(n: usize, width: usize) -> Vec<Vector3<f64>> {
    (0..n)
        .map(|k| Vector3::new((k % width) as f64 * 8.0, (k / width) as f64 * 8.0, -10.0))
        .collect()
}
