//! λ (28) and γ (30): range, normalisation, and agreement with a brute-force expansion of
//! the (erratum-1-corrected) iteration (29).

use proptest::prelude::*;
use vtol_formation::{
    Edge, Graph, LambdaConfig, WeightError, gamma_row, gamma_weights, lambda_weights, layered,
};

/// Runs the corrected iteration (29), `x ← (1 − λ_k) x + λ_k x_k`, on the basis vector
/// `x_k = e_k` of every parent: by linearity, entry `k` of the result is `γ_k`.
fn gamma_by_iteration(lambda: &[f64]) -> Vec<f64> {
    let n = lambda.len();
    let mut x = vec![0.0; n];
    for (k, &l) in lambda.iter().enumerate() {
        for v in x.iter_mut() {
            *v *= 1.0 - l;
        }
        x[k] += l;
    }
    x
}

/// The explicit product of (30): `γ_j = λ_j Π_{k > j} (1 − λ_k)`, as a double loop.
fn gamma_by_product(lambda: &[f64]) -> Vec<f64> {
    (0..lambda.len())
        .map(|j| {
            let mut g = lambda[j];
            for l in &lambda[j + 1..] {
                g *= 1.0 - l;
            }
            g
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn gamma_is_a_convex_combination(rest in prop::collection::vec(0.001f64..0.999, 0..8)) {
        let mut lambda = vec![1.0];
        lambda.extend(&rest);
        let mut gamma = vec![0.0; lambda.len()];
        gamma_row(&lambda, &mut gamma);
        let sum: f64 = gamma.iter().sum();
        // 8 products and a sum of 9 terms of order 1: a few ulps.
        prop_assert!((sum - 1.0).abs() < 1e-14, "Σγ = {sum}");
        prop_assert!(gamma.iter().all(|&g| g > 0.0), "γ > 0 on edges: {gamma:?}");
        for (a, b) in gamma.iter().zip(gamma_by_iteration(&lambda)) {
            prop_assert!((a - b).abs() < 1e-14, "{gamma:?}");
        }
        for (a, b) in gamma.iter().zip(gamma_by_product(&lambda)) {
            prop_assert!((a - b).abs() < 1e-14, "{gamma:?}");
        }
    }

    /// Graph-wide λ and γ: rows aligned with the parent sets, first parent λ = 1.
    #[test]
    fn graph_weights(seed in any::<u64>(), lam in 0.01f64..0.99) {
        let g = layered(30, 4, 3, seed).unwrap();
        let l = lambda_weights(&g, &LambdaConfig::new(lam).unwrap()).unwrap();
        let gm = gamma_weights(&l);
        for i in 1..=30 {
            let row = l.row(i);
            prop_assert_eq!(row.len(), g.parents(i).len());
            prop_assert_eq!(row[0], 1.0);
            prop_assert!(row[1..].iter().all(|&x| x == lam));
            let gr = gm.row(i);
            prop_assert!((gr.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            for (a, b) in gr.iter().zip(gamma_by_product(row)) {
                prop_assert!((a - b).abs() < 1e-15);
            }
        }
        prop_assert!(l.row(0).is_empty());
    }
}

#[test]
fn two_parents_default() {
    // Fig. 4 (assumed): 3 ← {1, 2}, λ_31 = 1, λ_32 = 0.5 ⇒ γ_31 = γ_32 = 0.5.
    let g = Graph::new(
        3,
        &[
            Edge::new(1, 0),
            Edge::new(2, 0),
            Edge::new(3, 1),
            Edge::new(3, 2),
        ],
    )
    .unwrap();
    let l = lambda_weights(&g, &LambdaConfig::default()).unwrap();
    assert_eq!(l.row(3), &[1.0, 0.5]);
    assert_eq!(gamma_weights(&l).row(3), &[0.5, 0.5]);
    // Three parents with λ = (1, 0.5, 0.25): γ = (0.375, 0.375, 0.25) by hand from (30).
    assert_eq!(
        gamma_by_product(&[1.0, 0.5, 0.25]),
        vec![0.375, 0.375, 0.25]
    );
}

#[test]
fn overrides_and_errors() {
    let g = Graph::new(
        3,
        &[
            Edge::new(1, 0),
            Edge::new(2, 0),
            Edge::new(3, 1),
            Edge::new(3, 2),
            Edge::new(3, 0),
        ],
    )
    .unwrap();
    let cfg = LambdaConfig::default().with_override(3, 2, 0.2).unwrap();
    let l = lambda_weights(&g, &cfg).unwrap();
    assert_eq!(l.row(3), &[1.0, 0.5, 0.2], "parents 0, 1, 2");

    for bad in [0.0, 1.0, -0.1, 1.5, f64::NAN] {
        assert!(matches!(
            LambdaConfig::new(bad),
            Err(WeightError::LambdaOutOfRange {
                field: "default_lambda",
                ..
            })
        ));
        assert!(matches!(
            LambdaConfig::default().with_override(3, 2, bad),
            Err(WeightError::LambdaOutOfRange {
                field: "overrides",
                child: 3,
                parent: 2,
                ..
            })
        ));
    }
    // A deserialised config bypasses `new`: lambda_weights validates again.
    let raw = LambdaConfig {
        default_lambda: 1.0,
        overrides: vec![],
    };
    assert!(matches!(
        lambda_weights(&g, &raw),
        Err(WeightError::LambdaOutOfRange { .. })
    ));

    let not_edge = LambdaConfig::default().with_override(2, 1, 0.3).unwrap();
    assert_eq!(
        lambda_weights(&g, &not_edge),
        Err(WeightError::NotAnEdge {
            child: 2,
            parent: 1
        })
    );
    let first = LambdaConfig::default().with_override(3, 0, 0.3).unwrap();
    assert_eq!(
        lambda_weights(&g, &first),
        Err(WeightError::FirstParent {
            child: 3,
            parent: 0,
            value: 0.3
        })
    );
}
