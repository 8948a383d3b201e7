//! The geodesic step sizes `λ_ij` of eq. (28) and the convex weights `γ_ij` of eq. (30).
//!
//! Follower `i` builds its virtual leader by walking its parents `N_i` in ascending index
//! order, moving the fraction `λ_ij` of the way from the running combination toward
//! parent `j` (eq. (27)). The smallest-index parent gets `λ = 1` (the walk jumps to it);
//! every other parent a value in `(0, 1)`. Unrolling the walk on a vector space gives
//! `γ_ij = λ_ij Π_{k ∈ N_i, k > j} (1 − λ_ik)` (eq. (30); errata 1 and 10 of the reading
//! notes: the printed (29) swaps `λ` and `1 − λ`, and `i` ranges over the followers).
//!
//! One follower's part: the check of a `λ` and its row of `γ`. The graph-wide tables are
//! `vtol_formation::weights`.

use nalgebra::RealField;

/// The default `λ_ij` for a non-first parent (the paper gives no value: docs/errata.md, "λ defaults, horizon and step").
pub const DEFAULT_LAMBDA: f64 = 0.5;

/// "for edge c ← p", or "for the non-first parents" for the default (tied to no edge).
struct Edge<'a>(&'a &'static str, &'a usize, &'a usize);

impl core::fmt::Display for Edge<'_> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if *self.0 == "default_lambda" {
            f.write_str("for the non-first parents")
        } else {
            write!(f, "for edge {} ← {}", self.1, self.2)
        }
    }
}

/// Why a `λ` configuration was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WeightError {
    /// A `λ` outside the open interval `(0, 1)` required by eq. (28) for non-first parents.
    #[error(
        "`{field}` λ = {value} {} must lie in (0, 1) (eq. (28))",
        Edge(.field, .child, .parent)
    )]
    LambdaOutOfRange {
        /// `default_lambda` or `overrides`.
        field: &'static str,
        /// The edge's child (0 for the default, which is not tied to an edge).
        child: usize,
        /// The edge's parent (0 for the default).
        parent: usize,
        /// The offending value.
        value: f64,
    },
    /// An override for a pair that is not an edge of the graph.
    #[error("λ override for {child} ← {parent}: not an edge of the graph")]
    NotAnEdge {
        /// The override's child.
        child: usize,
        /// The override's parent.
        parent: usize,
    },
    /// An override for the smallest-index parent, whose `λ` eq. (28) fixes to 1.
    #[error(
        "λ override for {child} ← {parent}: {parent} is the first parent of {child}, \
         whose λ is fixed to 1 by eq. (28) (got {value})"
    )]
    FirstParent {
        /// The override's child.
        child: usize,
        /// The override's parent.
        parent: usize,
        /// The value that was given.
        value: f64,
    },
}

/// Checks that a non-first parent's `λ` lies in the open interval `(0, 1)` of eq. (28);
/// `field`, `child` and `parent` name it in the error.
///
/// # Errors
/// [`WeightError::LambdaOutOfRange`] otherwise (NaN included).
///
/// # Example
/// ```
/// assert!(vtol_follower::check_lambda("lambda", 3, 2, 0.5).is_ok());
/// let e = vtol_follower::check_lambda("lambda", 3, 2, 1.0).unwrap_err();
/// assert!(e.to_string().contains("lambda"));
/// ```
pub fn check_lambda(
    field: &'static str,
    child: usize,
    parent: usize,
    value: f64,
) -> Result<(), WeightError> {
    if value.is_finite() && value > 0.0 && value < 1.0 {
        Ok(())
    } else {
        Err(WeightError::LambdaOutOfRange {
            field,
            child,
            parent,
            value,
        })
    }
}

/// One follower's `γ` from its `λ` (both in ascending parent order), eq. (30):
/// `γ_k = λ_k Π_{m > k} (1 − λ_m)`. With `λ_0 = 1` the weights are non-negative and sum
/// to 1 (the product telescopes). Writes `min(lambda.len(), gamma.len())` entries.
///
/// # Example
/// ```
/// let mut gamma = [0.0; 3];
/// vtol_follower::gamma_row(&[1.0, 0.5, 0.5], &mut gamma);
/// // γ_k = λ_k Π_{m>k} (1 − λ_m): (0.25, 0.25, 0.5), summing to 1.
/// assert_eq!(gamma, [0.25, 0.25, 0.5]);
/// ```
pub fn gamma_row<T: RealField + Copy>(lambda: &[T], gamma: &mut [T]) {
    let mut tail = T::one();
    for (l, g) in lambda.iter().zip(gamma.iter_mut()).rev() {
        *g = *l * tail;
        tail *= T::one() - *l;
    }
}
