//! The communication graph `G = {V, E, A}` of Section IV: a directed acyclic graph
//! (Assumption 2) over the nodes `0..=n`, node 0 the leader.
//!
//! An [`Edge`] `{ child: i, parent: j, weight: a_ij }` means "follower `i` receives from
//! `j`" (`a_ij > 0`). [`Graph::new`] validates the edge list once; afterwards the parent
//! sets `N_i` (Algorithm 1, step 1), a topological order and the hierarchy levels of
//! Fig. 3 are read from flat arrays.

use serde::{Deserialize, Serialize};

use crate::rng::SplitMix64;

/// One edge of the graph: `child` receives from `parent`, with `a_{child,parent} = weight > 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Edge {
    /// The receiving node `i` (a follower, `1..=n`).
    pub child: usize,
    /// The sending node `j` (`0..=n`, node 0 the leader).
    pub parent: usize,
    /// The adjacency weight `a_ij` (finite, `> 0`). The control law only uses `a_ij > 0`;
    /// the value is kept for logging and for other consensus weightings.
    pub weight: f64,
}

impl Edge {
    /// `child` receives from `parent` with weight 1.
    #[must_use]
    pub fn new(child: usize, parent: usize) -> Self {
        Self {
            child,
            parent,
            weight: 1.0,
        }
    }
}

/// Why an edge list is not a valid formation graph (Assumption 2).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GraphError {
    /// An edge names a node outside `0..=followers`.
    #[error("edge {child} ← {parent}: node {node} is out of range 0..={max}")]
    NodeOutOfRange {
        /// The edge's child.
        child: usize,
        /// The edge's parent.
        parent: usize,
        /// The offending node index.
        node: usize,
        /// The largest valid node index (`n`).
        max: usize,
    },
    /// An edge `i ← i` (the paper requires `a_ii = 0`).
    #[error("self-loop at node {node}")]
    SelfLoop {
        /// The node.
        node: usize,
    },
    /// The same `child ← parent` pair appears twice.
    #[error("duplicate edge {child} ← {parent}")]
    DuplicateEdge {
        /// The edge's child.
        child: usize,
        /// The edge's parent.
        parent: usize,
    },
    /// The leader (node 0) is given a parent: it must be driven by its own inputs only.
    #[error("the leader (node 0) cannot receive from node {parent}")]
    LeaderHasParent {
        /// The parent given to the leader.
        parent: usize,
    },
    /// A weight `a_ij` that is not finite and positive.
    #[error("edge {child} ← {parent}: weight a_ij = {weight} must be finite and > 0")]
    InvalidWeight {
        /// The edge's child.
        child: usize,
        /// The edge's parent.
        parent: usize,
        /// The offending weight.
        weight: f64,
    },
    /// A follower without any parent (`N_i = ∅`): it has nothing to track.
    #[error("follower {follower} has no parent")]
    NoParent {
        /// The follower.
        follower: usize,
    },
    /// A directed cycle. Together with [`GraphError::NoParent`] this is exactly the case of
    /// a follower without a path from the leader: in an acyclic graph where every follower
    /// has a parent, walking up the parents always ends at the leader.
    #[error("directed cycle {cycle:?} (each node sends to the next, the last to the first)")]
    Cycle {
        /// The nodes of the cycle in the direction information flows.
        cycle: Vec<usize>,
    },
    /// A parameter of the [`layered`] generator is out of range.
    #[error("layered graph: `{field}` = {value} is invalid ({reason})")]
    InvalidLayout {
        /// The parameter's name.
        field: &'static str,
        /// Its value.
        value: usize,
        /// Why it was refused.
        reason: &'static str,
    },
}

/// A validated directed acyclic formation graph over the nodes `0..=n`.
///
/// Storage is flat (compressed rows): `parents(i)` and `children(j)` are slices.
#[derive(Debug, Clone, PartialEq)]
pub struct Graph {
    followers: usize,
    /// `N_i` for every node, concatenated, each sorted ascending.
    parent_list: Vec<usize>,
    /// `a_ij` aligned with `parent_list`.
    parent_weights: Vec<f64>,
    /// `parent_list[parent_start[i]..parent_start[i + 1]]` is `N_i`.
    parent_start: Vec<usize>,
    child_list: Vec<usize>,
    child_start: Vec<usize>,
    order: Vec<usize>,
    levels: Vec<usize>,
    level_count: usize,
}

impl Graph {
    /// Builds and validates the graph of `followers` followers (nodes `1..=followers`) plus
    /// the leader (node 0) from `edges`.
    ///
    /// Checks, in this order: node indices in range, no self-loops, finite positive
    /// weights, no duplicate edges, no parent for the leader, at least one parent for every
    /// follower, no directed cycle (Assumption 2). Together these guarantee a path from
    /// the leader to every follower.
    ///
    /// # Errors
    /// The first failed check, as a [`GraphError`] naming the edge or node.
    ///
    /// # Example
    /// The graph of Fig. 4: followers 1 and 2 receive from the leader, 3 from both.
    /// ```
    /// use vtol_formation::{Edge, Graph, GraphError};
    ///
    /// let edges = [Edge::new(1, 0), Edge::new(2, 0), Edge::new(3, 1), Edge::new(3, 2)];
    /// let g = Graph::new(3, &edges)?;
    /// assert_eq!((g.nodes(), g.edge_count()), (4, 4));
    /// assert_eq!((g.parents(3), g.children(0)), (&[1, 2][..], &[1, 2][..]));
    /// assert_eq!((g.level(3), g.level_count()), (Some(2), 3));
    /// assert_eq!(g.hierarchy(), vec![vec![0], vec![1, 2], vec![3]]);
    /// assert_eq!(g.topological_order()[0], 0);
    /// assert_eq!(g.weight(3, 1), Some(1.0));
    /// assert_eq!(g.edges(), edges.to_vec());
    /// // A cycle 1 → 2 → 1 breaks Assumption 2.
    /// let cycle = [Edge::new(1, 0), Edge::new(1, 2), Edge::new(2, 1)];
    /// assert!(Graph::new(2, &cycle).is_err());
    /// assert!(matches!(Graph::new(1, &[Edge::new(1, 1)]), Err(GraphError::SelfLoop { .. })));
    /// # Ok::<(), GraphError>(())
    /// ```
    pub fn new(followers: usize, edges: &[Edge]) -> Result<Self, GraphError> {
        let nodes = followers + 1;
        for e in edges {
            for node in [e.child, e.parent] {
                if node >= nodes {
                    return Err(GraphError::NodeOutOfRange {
                        child: e.child,
                        parent: e.parent,
                        node,
                        max: followers,
                    });
                }
            }
            if e.child == e.parent {
                return Err(GraphError::SelfLoop { node: e.child });
            }
            if !(e.weight.is_finite() && e.weight > 0.0) {
                return Err(GraphError::InvalidWeight {
                    child: e.child,
                    parent: e.parent,
                    weight: e.weight,
                });
            }
            if e.child == 0 {
                return Err(GraphError::LeaderHasParent { parent: e.parent });
            }
        }
        let mut sorted: Vec<Edge> = edges.to_vec();
        sorted.sort_by_key(|e| (e.child, e.parent));
        for pair in sorted.windows(2) {
            if let [a, b] = pair
                && a.child == b.child
                && a.parent == b.parent
            {
                return Err(GraphError::DuplicateEdge {
                    child: a.child,
                    parent: a.parent,
                });
            }
        }

        // Compressed parent rows (edges are sorted by child, then parent).
        let mut parent_start = vec![0usize; nodes + 1];
        for e in &sorted {
            parent_start[e.child + 1] += 1;
        }
        for i in 0..nodes {
            parent_start[i + 1] += parent_start[i];
        }
        let parent_list: Vec<usize> = sorted.iter().map(|e| e.parent).collect();
        let parent_weights: Vec<f64> = sorted.iter().map(|e| e.weight).collect();
        if let Some(follower) = (1..nodes).find(|&i| parent_start[i] == parent_start[i + 1]) {
            return Err(GraphError::NoParent { follower });
        }

        // Compressed child rows.
        let mut child_start = vec![0usize; nodes + 1];
        for e in &sorted {
            child_start[e.parent + 1] += 1;
        }
        for j in 0..nodes {
            child_start[j + 1] += child_start[j];
        }
        let mut child_list = vec![0usize; sorted.len()];
        let mut fill = child_start.clone();
        for e in &sorted {
            child_list[fill[e.parent]] = e.child;
            fill[e.parent] += 1;
        }

        // Kahn's algorithm; level = 1 + max level of the parents (longest path from 0).
        let mut remaining: Vec<usize> = (0..nodes)
            .map(|i| parent_start[i + 1] - parent_start[i])
            .collect();
        let mut levels = vec![0usize; nodes];
        let mut order = Vec::with_capacity(nodes);
        order.extend((0..nodes).filter(|&i| remaining[i] == 0));
        let mut head = 0;
        while let Some(&j) = order.get(head) {
            head += 1;
            for &i in &child_list[child_start[j]..child_start[j + 1]] {
                levels[i] = levels[i].max(levels[j] + 1);
                remaining[i] -= 1;
                if remaining[i] == 0 {
                    order.push(i);
                }
            }
        }
        if order.len() < nodes {
            return Err(GraphError::Cycle {
                cycle: find_cycle(&remaining, &parent_start, &parent_list),
            });
        }
        let level_count = levels.iter().copied().max().unwrap_or(0) + 1;
        Ok(Self {
            followers,
            parent_list,
            parent_weights,
            parent_start,
            child_list,
            child_start,
            order,
            levels,
            level_count,
        })
    }

    /// The number of followers `n`.
    #[must_use]
    pub fn followers(&self) -> usize {
        self.followers
    }

    /// The number of nodes `n + 1` (leader included).
    #[must_use]
    pub fn nodes(&self) -> usize {
        self.followers + 1
    }

    /// The number of edges.
    #[must_use]
    pub fn edge_count(&self) -> usize {
        self.parent_list.len()
    }

    /// The parent set `N_i = { j | a_ij > 0 }` (Algorithm 1, step 1), sorted ascending.
    /// Empty for the leader and for an index out of range.
    #[must_use]
    pub fn parents(&self, i: usize) -> &[usize] {
        self.row(i)
            .and_then(|r| self.parent_list.get(r))
            .unwrap_or(&[])
    }

    /// The weights `a_ij` aligned with [`Graph::parents`]`(i)`.
    #[must_use]
    pub fn parent_weights(&self, i: usize) -> &[f64] {
        self.row(i)
            .and_then(|r| self.parent_weights.get(r))
            .unwrap_or(&[])
    }

    /// The nodes that receive from `j`, sorted ascending. Empty for an index out of range.
    #[must_use]
    pub fn children(&self, j: usize) -> &[usize] {
        match (self.child_start.get(j), self.child_start.get(j + 1)) {
            (Some(&a), Some(&b)) => self.child_list.get(a..b).unwrap_or(&[]),
            _ => &[],
        }
    }

    /// `a_ij`, or `None` if `i` does not receive from `j`.
    #[must_use]
    pub fn weight(&self, i: usize, j: usize) -> Option<f64> {
        let k = self.parents(i).binary_search(&j).ok()?;
        self.parent_weights(i).get(k).copied()
    }

    /// The edges, sorted by child then parent.
    #[must_use]
    pub fn edges(&self) -> Vec<Edge> {
        (0..self.nodes())
            .flat_map(|i| {
                self.parents(i)
                    .iter()
                    .zip(self.parent_weights(i))
                    .map(move |(&parent, &weight)| Edge {
                        child: i,
                        parent,
                        weight,
                    })
            })
            .collect()
    }

    /// A topological order: every node comes after all its parents; starts with the leader.
    #[must_use]
    pub fn topological_order(&self) -> &[usize] {
        &self.order
    }

    /// The hierarchy level of every node (Assumption 2, Fig. 3): 0 for the leader,
    /// `1 + max` over the parents' levels otherwise (the longest path from the leader),
    /// so every parent sits in a strictly lower level.
    #[must_use]
    pub fn levels(&self) -> &[usize] {
        &self.levels
    }

    /// The hierarchy level of node `i` (`None` out of range).
    #[must_use]
    pub fn level(&self, i: usize) -> Option<usize> {
        self.levels.get(i).copied()
    }

    /// The number of levels, leader's included.
    #[must_use]
    pub fn level_count(&self) -> usize {
        self.level_count
    }

    /// The nodes of each level, level 0 (the leader) first, each sorted ascending.
    #[must_use]
    pub fn hierarchy(&self) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::new(); self.level_count];
        for (i, &l) in self.levels.iter().enumerate() {
            if let Some(row) = out.get_mut(l) {
                row.push(i);
            }
        }
        out
    }

    /// Offsets of node `i`'s parent row in the flat arrays.
    pub(crate) fn row(&self, i: usize) -> Option<core::ops::Range<usize>> {
        match (self.parent_start.get(i), self.parent_start.get(i + 1)) {
            (Some(&a), Some(&b)) => Some(a..b),
            _ => None,
        }
    }
}

/// Finds a cycle among the nodes Kahn's algorithm could not order (`remaining > 0`):
/// each such node has a parent that is also unordered, so walking up parents repeats.
fn find_cycle(remaining: &[usize], parent_start: &[usize], parent_list: &[usize]) -> Vec<usize> {
    let stuck = |i: usize| remaining.get(i).is_some_and(|&r| r > 0);
    let Some(start) = (0..remaining.len()).find(|&i| stuck(i)) else {
        return Vec::new();
    };
    let mut seen = vec![usize::MAX; remaining.len()];
    let mut walk = Vec::new();
    let mut node = start;
    while seen.get(node) == Some(&usize::MAX) {
        seen[node] = walk.len();
        walk.push(node);
        let row = parent_start[node]..parent_start[node + 1];
        match parent_list[row].iter().copied().find(|&j| stuck(j)) {
            Some(j) => node = j,
            None => return walk,
        }
    }
    // walk[seen[node]..] is the cycle in "child → parent" order; reverse it so that each
    // node sends to the next.
    let mut cycle = walk.split_off(seen.get(node).copied().unwrap_or(0));
    cycle.reverse();
    cycle
}

/// A seeded random layered DAG (Fig. 3) for tests, sweeps and benchmarks.
///
/// The `followers` followers fill levels of `width` nodes in index order (the last level may
/// be shorter). A follower of level 1 receives from the leader only; a follower of level
/// `ℓ ≥ 2` receives from one random node of level `ℓ − 1` (which fixes its level) and from
/// up to `max_parents − 1` further distinct random nodes of any lower level, the leader
/// included. The same seed always gives the same graph.
///
/// # Errors
/// [`GraphError::InvalidLayout`] for a zero `width` or `max_parents`.
///
/// # Example
/// ```
/// let g = vtol_formation::layered(10, 3, 2, 42)?;
/// assert_eq!((g.followers(), g.level_count()), (10, 5)); // ⌈10/3⌉ levels + the leader's
/// assert!((1..=10).all(|i| !g.parents(i).is_empty() && g.parents(i).len() <= 2));
/// assert_eq!(g, vtol_formation::layered(10, 3, 2, 42)?); // the seed fixes the graph
/// # Ok::<(), vtol_formation::GraphError>(())
/// ```
pub fn layered(
    followers: usize,
    width: usize,
    max_parents: usize,
    seed: u64,
) -> Result<Graph, GraphError> {
    if width == 0 {
        return Err(GraphError::InvalidLayout {
            field: "width",
            value: width,
            reason: "must be at least 1",
        });
    }
    if max_parents == 0 {
        return Err(GraphError::InvalidLayout {
            field: "max_parents",
            value: max_parents,
            reason: "must be at least 1",
        });
    }
    let mut rng = SplitMix64(seed);
    let mut edges = Vec::new();
    let mut chosen = Vec::with_capacity(max_parents);
    for i in 1..=followers {
        let level = (i - 1) / width + 1;
        if level == 1 {
            edges.push(Edge::new(i, 0));
            continue;
        }
        // Level ℓ holds nodes (ℓ−1)·width+1 ..= ℓ·width; below it: 0 ..= (ℓ−1)·width.
        let prev_first = (level - 2) * width + 1;
        let below = (level - 1) * width + 1;
        chosen.clear();
        chosen.push(prev_first + rng.below(width));
        let extra = rng.below(max_parents);
        for _ in 0..extra {
            let j = rng.below(below);
            if !chosen.contains(&j) {
                chosen.push(j);
            }
        }
        edges.extend(chosen.iter().map(|&j| Edge::new(i, j)));
    }
    Graph::new(followers, &edges)
}
