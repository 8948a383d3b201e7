//! `[graph]`: the communication DAG (Assumption 2) and its weights λ (eq. (28)).

use serde::{Deserialize, Serialize};

/// The DAG (Assumption 2): edges `child ← parent` with weights λ (eq. (28)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraphSpec {
    /// λ for every edge to a non-first parent without its own `lambda`; `0 < λ < 1`.
    #[serde(default = "default_lambda")]
    pub default_lambda: f64,
    /// `child ← parent` edges; node 0 is the leader.
    pub edges: Vec<Edge>,
}

fn default_lambda() -> f64 {
    0.5
}

/// One edge `child ← parent` (the child receives the parent's [`Message`]s).
///
/// [`Message`]: vtol_formation::Message
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Edge {
    /// The follower that listens, `1…n`.
    pub child: usize,
    /// The agent it listens to, `0…n` (0 is the leader).
    pub parent: usize,
    /// λ of this edge, overriding the default. By eq. (28) the edge to the child's
    /// smallest-index parent has λ = 1; the others `0 < λ < 1`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lambda: Option<f64>,
}
