//! The geodesic step sizes `λ_ij` of eq. (28) and the convex weights `γ_ij` of eq. (30).
//!
//! Follower `i` builds its virtual leader by walking its parents `N_i` in ascending index
//! order, moving the fraction `λ_ij` of the way from the running combination toward
//! parent `j` (eq. (27)). The smallest-index parent gets `λ = 1` (the walk jumps to it);
//! every other parent a value in `(0, 1)`. Unrolling the walk on a vector space gives
//! `γ_ij = λ_ij Π_{k ∈ N_i, k > j} (1 − λ_ik)` (eq. (30); errata 1 and 10 of the reading
//! notes: the printed (29) swaps `λ` and `1 − λ`, and `i` ranges over the followers).

use serde::{Deserialize, Serialize};

use vtol_follower::weights::check_lambda as check_open_unit;
pub use vtol_follower::weights::{DEFAULT_LAMBDA, WeightError, gamma_row};

use crate::graph::Graph;

/// One per-edge `λ_ij` override.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LambdaOverride {
    /// Follower `i`.
    pub child: usize,
    /// Parent `j ∈ N_i` (not the smallest-index one).
    pub parent: usize,
    /// `λ_ij ∈ (0, 1)`.
    pub lambda: f64,
}

/// The `λ` of every non-first parent: a default plus per-edge overrides (eq. (28)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LambdaConfig {
    /// `λ_ij` for every non-first parent without an override, in `(0, 1)`.
    pub default_lambda: f64,
    /// Per-edge values; a later entry for the same edge wins.
    #[serde(default)]
    pub overrides: Vec<LambdaOverride>,
}

impl Default for LambdaConfig {
    fn default() -> Self {
        Self {
            default_lambda: DEFAULT_LAMBDA,
            overrides: Vec::new(),
        }
    }
}

impl LambdaConfig {
    /// All non-first parents get `default_lambda ∈ (0, 1)`.
    ///
    /// # Errors
    /// [`WeightError`] when `default_lambda` is not in `(0, 1)`.
    ///
    /// # Example
    /// ```
    /// use vtol_formation::LambdaConfig;
    ///
    /// assert!(LambdaConfig::new(0.3).is_ok());
    /// assert!(LambdaConfig::new(1.0).is_err());
    /// ```
    pub fn new(default_lambda: f64) -> Result<Self, WeightError> {
        check_open_unit("default_lambda", 0, 0, default_lambda)?;
        Ok(Self {
            default_lambda,
            overrides: Vec::new(),
        })
    }

    /// Adds the override `λ_{child,parent} = lambda ∈ (0, 1)`.
    ///
    /// # Errors
    /// [`WeightError`] when `lambda` is not in `(0, 1)`.
    ///
    /// # Example
    /// ```
    /// use vtol_formation::{LambdaConfig, lambda_weights, paper};
    ///
    /// let config = LambdaConfig::new(0.5)?.with_override(3, 2, 0.25)?;
    /// let lambda = lambda_weights(&paper::fig4_graph()?, &config)?;
    /// assert_eq!(lambda.row(3), &[1.0, 0.25]); // parent 1 first (λ = 1), then parent 2
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn with_override(
        mut self,
        child: usize,
        parent: usize,
        lambda: f64,
    ) -> Result<Self, WeightError> {
        check_open_unit("overrides", child, parent, lambda)?;
        self.overrides.push(LambdaOverride {
            child,
            parent,
            lambda,
        });
        Ok(self)
    }
}

/// Per-edge values aligned with the graph's parent rows: `row(i)[k]` belongs to the edge
/// `i ← graph.parents(i)[k]`.
#[derive(Debug, Clone, PartialEq)]
pub struct EdgeWeights {
    values: Vec<f64>,
    start: Vec<usize>,
}

impl EdgeWeights {
    /// The values of follower `i`'s edges, in ascending parent order; empty for the leader
    /// and for an index out of range.
    #[must_use]
    pub fn row(&self, i: usize) -> &[f64] {
        match (self.start.get(i), self.start.get(i + 1)) {
            (Some(&a), Some(&b)) => self.values.get(a..b).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// The number of nodes covered (leader included).
    #[must_use]
    pub fn nodes(&self) -> usize {
        self.start.len().saturating_sub(1)
    }
}

/// `λ_ij` of eq. (28) for every edge of `graph`: 1 for the smallest-index parent of each
/// follower, the configured value in `(0, 1)` for the others.
///
/// # Errors
/// [`WeightError`] for an override on an edge the graph does not have.
///
/// # Example
/// ```
/// use vtol_formation::{LambdaConfig, gamma_weights, lambda_weights, paper};
///
/// let lambda = lambda_weights(&paper::fig4_graph()?, &LambdaConfig::default())?;
/// assert_eq!((lambda.nodes(), lambda.row(1), lambda.row(3)), (4, &[1.0][..], &[1.0, 0.5][..]));
/// assert!(lambda.row(0).is_empty()); // the leader has no parents
/// // γ (30) is a convex combination per follower.
/// let gamma = gamma_weights(&lambda);
/// assert_eq!(gamma.row(3), &[0.5, 0.5]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn lambda_weights(graph: &Graph, config: &LambdaConfig) -> Result<EdgeWeights, WeightError> {
    check_open_unit("default_lambda", 0, 0, config.default_lambda)?;
    let nodes = graph.nodes();
    let mut start = Vec::with_capacity(nodes + 1);
    let mut values = Vec::with_capacity(graph.edge_count());
    start.push(0);
    for i in 0..nodes {
        for k in 0..graph.parents(i).len() {
            values.push(if k == 0 { 1.0 } else { config.default_lambda });
        }
        start.push(values.len());
    }
    let mut out = EdgeWeights { values, start };
    for o in &config.overrides {
        check_open_unit("overrides", o.child, o.parent, o.lambda)?;
        let Ok(k) = graph.parents(o.child).binary_search(&o.parent) else {
            return Err(WeightError::NotAnEdge {
                child: o.child,
                parent: o.parent,
            });
        };
        if k == 0 {
            return Err(WeightError::FirstParent {
                child: o.child,
                parent: o.parent,
                value: o.lambda,
            });
        }
        if let (Some(&a), Some(_)) = (out.start.get(o.child), out.start.get(o.child + 1))
            && let Some(v) = out.values.get_mut(a + k)
        {
            *v = o.lambda;
        }
    }
    Ok(out)
}

/// `γ_ij` of eq. (30) for every edge, from the `λ_ij` of [`lambda_weights`].
#[must_use]
pub fn gamma_weights(lambda: &EdgeWeights) -> EdgeWeights {
    let mut values = lambda.values.clone();
    for i in 0..lambda.nodes() {
        if let (Some(&a), Some(&b)) = (lambda.start.get(i), lambda.start.get(i + 1))
            && let (Some(l), Some(g)) = (lambda.values.get(a..b), values.get_mut(a..b))
        {
            gamma_row(l, g);
        }
    }
    EdgeWeights {
        values,
        start: lambda.start.clone(),
    }
}
