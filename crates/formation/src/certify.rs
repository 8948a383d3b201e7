//! Certifying Assumption 1 at every depth of a formation: each follower's guaranteed
//! reference-thrust range, propagated down the graph, and per-level gains that keep it
//! above Theorem 1's bound (erratum 9, docs/errata.md).
//!
//! # The inequality
//! Follower `i`'s reference thrust is `f_d^i = m‖a_ff^i‖`, `a_ff^i = Σ_j γ_ij (f_j/m) R_j e3`
//! (32)–(33), and Theorem 1 needs `f_d^i ≥ f_min^i > m(k1 + k2)` (Assumption 1, bound (21)).
//! A parent's commanded thrust is `f_j = m‖F_j‖` with `F_j = a_ff^j + k1 σ(e_p) + k2 σ(e_v)`
//! (11), `‖σ‖ < 1`, so
//! `f_j ∈ [f_d^j − m s_j, f_d^j + m s_j]`, `s_j = k1 + k2` of `j` (the leader publishes its
//! own thrust, `f_0 ∈ [f_min, f_max]`), and its thrust axis `R_j e3` is within
//! `φ_j ≤ ψ_j + asin(m s_j / f_d^j) + θ_E` of the leader's `ū = R_0 e3`, where `ψ_j` bounds
//! the angle of `a_ff^j` from `ū`, `asin(m s_j / f_d^j)` the angle of `F_j` from `a_ff^j`
//! and `θ_E` the attitude error `∠(R_j e3, b3c_j)` (at most the rotation angle of `E_j`;
//! with exact kinematics Lemma 4 bounds it by `cos θ_E ≥ 2 e^{−2 V_R(0)/α1} − 1`, see
//! [`attitude_bound_from_lyapunov`]). With `Σ_j γ_ij = 1` (30), projecting on `ū`:
//!
//! `f_d^i ≥ ūᵀ m a_ff^i ≥ Σ_j γ_ij f_j^lo cos φ_j =: f_lo^i` (for `φ_j ≤ 90°`; for
//! `φ_j > 90°` the term is `f_j^hi cos φ_j < 0`), `f_d^i ≤ Σ_j γ_ij f_j^hi =: f_hi^i`,
//! `‖m a_ff^i − ū ūᵀ m a_ff^i‖ ≤ Σ_j γ_ij f_j^hi sin φ_j =: b^i`, so
//! `ψ_i ≤ atan(b^i / f_lo^i)`.
//!
//! The certified margin of follower `i` is `f_lo^i − m s_i`: positive means Assumption 1
//! holds for `i` with `f_min^i = f_lo^i` whatever the transients (within `θ_E`). Every level
//! loses `m s` of thrust and a factor `cos φ`: with the paper's gains (`m s = 34.72 N`,
//! `f_0 = 43.3 N`) only level 1 is certified. [`design_level_gains`] scales `k1, k2` per
//! level so that each level keeps a fraction `κ` of its guaranteed thrust.

use vtol_control::Gains;

use crate::graph::Graph;
use crate::weights::EdgeWeights;

/// What the certification assumes besides the graph and the weights.
#[derive(Debug, Clone, PartialEq)]
pub struct CertifyConfig {
    /// The vehicles' mass `m`, kg.
    pub mass: f64,
    /// The leader's thrust range `[f_min, f_max]`, N.
    pub leader_thrust: (f64, f64),
    /// `θ_E`: bound on every follower's attitude error angle, rad (`< π`).
    pub attitude_error: f64,
    /// `k1 + k2` by hierarchy level (index 0 unused: the leader); the last entry applies to
    /// deeper levels.
    pub gain_sum: Vec<f64>,
}

/// One follower's certificate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowerCertificate {
    /// The graph node.
    pub node: usize,
    /// Its hierarchy level.
    pub level: usize,
    /// `f_lo`: guaranteed lower bound of the reference thrust `m‖a_ff‖`, N.
    pub thrust_lower: f64,
    /// `f_hi`: upper bound of the reference thrust, N.
    pub thrust_upper: f64,
    /// `ψ`: bound on the angle of `a_ff` from the leader's thrust axis, rad.
    pub feedforward_tilt: f64,
    /// `φ`: bound on the angle of the follower's own thrust axis from the leader's, rad.
    pub axis_tilt: f64,
    /// `m (k1 + k2)` of this follower, N.
    pub bound: f64,
    /// `f_lo − m(k1 + k2)`, N: Assumption 1 / Theorem 1 certified when `> 0`.
    pub margin: f64,
}

/// Why a certification could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CertifyError {
    /// A parameter is out of range; `field` names it.
    #[error("certification parameter `{field}` = {value}: {reason}")]
    InvalidParameter {
        /// The parameter.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// The range it must lie in.
        reason: &'static str,
    },
    /// The weights do not cover the graph.
    #[error("weights cover {weights} nodes, the graph has {graph}")]
    WeightMismatch {
        /// Nodes in the weights.
        weights: usize,
        /// Nodes in the graph.
        graph: usize,
    },
}

fn bad(field: &'static str, value: f64, reason: &'static str) -> CertifyError {
    CertifyError::InvalidParameter {
        field,
        value,
        reason,
    }
}

impl CertifyConfig {
    fn validate(&self) -> Result<(), CertifyError> {
        if !(self.mass.is_finite() && self.mass > 0.0) {
            return Err(bad("mass", self.mass, "must be finite and > 0"));
        }
        let (lo, hi) = self.leader_thrust;
        if !(lo.is_finite() && lo > 0.0) {
            return Err(bad("leader_thrust.min", lo, "must be finite and > 0"));
        }
        if !(hi.is_finite() && hi >= lo) {
            return Err(bad("leader_thrust.max", hi, "must be finite and >= min"));
        }
        let t = self.attitude_error;
        if !(t.is_finite() && (0.0..core::f64::consts::PI).contains(&t)) {
            return Err(bad("attitude_error", t, "must be in [0, pi)"));
        }
        if self.gain_sum.len() < 2 {
            return Err(bad(
                "gain_sum",
                self.gain_sum.len() as f64,
                "needs an entry for level 1 (index 0 is the leader's)",
            ));
        }
        for &s in &self.gain_sum[1..] {
            if !(s.is_finite() && s > 0.0) {
                return Err(bad("gain_sum", s, "every k1 + k2 must be finite and > 0"));
            }
        }
        Ok(())
    }

    fn gain_sum_at(&self, level: usize) -> f64 {
        let last = self.gain_sum.len() - 1;
        self.gain_sum[level.clamp(1, last)]
    }
}

/// The certificates of all followers (index `i − 1` for follower `i`).
#[derive(Debug, Clone, PartialEq)]
pub struct Certificate {
    /// By follower.
    pub followers: Vec<FollowerCertificate>,
}

impl Certificate {
    /// The smallest certified margin, N (`+∞` without followers).
    pub fn min_margin(&self) -> f64 {
        self.followers
            .iter()
            .map(|c| c.margin)
            .fold(f64::INFINITY, f64::min)
    }

    /// True when every follower's margin is positive.
    #[must_use]
    pub fn certified(&self) -> bool {
        self.min_margin() > 0.0
    }

    /// The certificate of the same formation flying the inherited-thrust floor
    /// (`vtol_follower::thrust_floor`) with lower bound `lower`, N: the floored
    /// reference satisfies `a'_ffᵀ R_vt e₃ ≥ lower/m`, hence `m‖a'_ff‖ ≥ lower` whatever
    /// the parents do, so every follower's guaranteed thrust is at least `lower` (and its
    /// margin at least `lower − m(k1 + k2)`) at every depth.
    pub fn with_thrust_floor(&self, lower: f64) -> Self {
        let followers = self
            .followers
            .iter()
            .map(|c| {
                let thrust_lower = c.thrust_lower.max(lower);
                FollowerCertificate {
                    thrust_lower,
                    margin: thrust_lower - c.bound,
                    ..*c
                }
            })
            .collect();
        Self { followers }
    }

    /// One line per follower whose margin is not positive, with the numbers (for a
    /// scenario's validation warnings).
    #[must_use]
    pub fn warnings(&self) -> Vec<String> {
        self.followers
            .iter()
            .filter(|c| c.margin <= 0.0)
            .map(|c| {
                format!(
                    "follower {} (level {}): guaranteed reference thrust {:.3} N <= m(k1+k2) = {:.3} N (margin {:.3} N): Assumption 1 not certified",
                    c.node, c.level, c.thrust_lower, c.bound, c.margin
                )
            })
            .collect()
    }
}

/// What follower `c` publishes to its children: the commanded thrust range
/// `[f_lo − m s, f_hi + m s]` (bound (21)) and its thrust-axis tilt `φ`.
fn published(c: &FollowerCertificate) -> (f64, f64, f64) {
    (
        (c.thrust_lower - c.bound).max(0.0),
        c.thrust_upper + c.bound,
        c.axis_tilt,
    )
}

/// One follower's `(f_lo, f_hi, ψ, φ)` from its parents' published `(f^lo, f^hi, φ)` and
/// `γ`, with its own `m(k1 + k2) = bound` and attitude-error bound `θ_E`: the inequality
/// of the [module docs](self).
#[must_use]
pub fn propagate(
    parents: &[(f64, f64, f64)],
    gamma: &[f64],
    bound: f64,
    theta_e: f64,
) -> (f64, f64, f64, f64) {
    let half_pi = core::f64::consts::FRAC_PI_2;
    let (mut along, mut upper, mut across) = (0.0, 0.0, 0.0);
    for (&(lo, hi, phi), &g) in parents.iter().zip(gamma) {
        let c = phi.cos();
        along += g * if c >= 0.0 { lo * c } else { hi * c };
        upper += g * hi;
        across += g * hi * phi.min(half_pi).sin();
    }
    let lower = along.max(0.0);
    let (psi, phi) = if lower > 0.0 {
        let psi = across.atan2(lower);
        let command = (bound / lower).min(1.0).asin();
        (psi, (psi + command + theta_e).min(core::f64::consts::PI))
    } else {
        (core::f64::consts::PI, core::f64::consts::PI)
    };
    (lower, upper, psi, phi)
}

/// Certifies every follower of `graph` with the weights `gamma` (30) under `config`, in
/// topological order (each parent before its children). Allocates the result.
///
/// # Errors
/// [`CertifyError`] for a configuration out of range or weights that do not match the
/// graph.
///
/// # Example
/// With the paper's gains only level 1 of Fig. 4 is certified (see the module docs);
/// [`design_level_gains`] finds per-level gains that certify every follower.
/// ```
/// use vtol_formation::{LambdaConfig, gamma_weights, lambda_weights, paper};
/// use vtol_formation::certify::{CertifyConfig, certify, design_level_gains};
///
/// let graph = paper::fig4_graph()?;
/// let gamma = gamma_weights(&lambda_weights(&graph, &LambdaConfig::default())?);
/// let config = CertifyConfig {
///     mass: paper::MASS_KG,
///     leader_thrust: (43.3, 43.3),
///     attitude_error: 0.1,
///     gain_sum: vec![8.0, 8.0],
/// };
/// let c = certify(&graph, &gamma, &config)?;
/// assert!(c.followers[0].margin > 0.0 && c.followers[2].margin < 0.0 && !c.certified());
/// assert_eq!(c.warnings().len(), 1);
/// let gains = design_level_gains(&graph, &gamma, &config, &paper::gains(), 0.2)?;
/// let gain_sum = gains.iter().map(|g| g.k1 + g.k2).collect();
/// let c = certify(&graph, &gamma, &CertifyConfig { gain_sum, ..config })?;
/// assert!(c.certified() && c.min_margin() > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn certify(
    graph: &Graph,
    gamma: &EdgeWeights,
    config: &CertifyConfig,
) -> Result<Certificate, CertifyError> {
    config.validate()?;
    if gamma.nodes() != graph.nodes() {
        return Err(CertifyError::WeightMismatch {
            weights: gamma.nodes(),
            graph: graph.nodes(),
        });
    }
    let (f_min, f_max) = config.leader_thrust;
    let mut pubs = vec![(f_min, f_max, 0.0); graph.nodes()];
    let mut out = vec![None; graph.followers()];
    let mut inbox = Vec::new();
    for &i in graph.topological_order() {
        if i == 0 {
            continue;
        }
        let level = graph.level(i).unwrap_or(1);
        let bound = config.mass * config.gain_sum_at(level);
        inbox.clear();
        inbox.extend(graph.parents(i).iter().map(|&j| pubs[j]));
        let (lower, upper, psi, phi) =
            propagate(&inbox, gamma.row(i), bound, config.attitude_error);
        let cert = FollowerCertificate {
            node: i,
            level,
            thrust_lower: lower,
            thrust_upper: upper,
            feedforward_tilt: psi,
            axis_tilt: phi,
            bound,
            margin: lower - bound,
        };
        pubs[i] = published(&cert);
        out[i - 1] = Some(cert);
    }
    Ok(Certificate {
        followers: out.into_iter().flatten().collect(),
    })
}

/// Per-level gains that certify every follower: level by level, `k1 + k2` is the smaller
/// of the base gains' and `(1 − κ) f_lo/m` over the level's followers (with the gains of
/// the levels above already chosen), so each keeps at least `κ f_lo` of margin; `k1 : k2`
/// and `α1, α2` as in `base`. Index `ℓ` of the result is level `ℓ` (index 0 = `base`, the
/// leader's entry, unused). `config.gain_sum` is ignored.
///
/// # Errors
/// As [`certify`], and [`CertifyError::InvalidParameter`] for `keep` outside `(0, 1)`.
pub fn design_level_gains(
    graph: &Graph,
    gamma: &EdgeWeights,
    config: &CertifyConfig,
    base: &Gains<f64>,
    keep: f64,
) -> Result<Vec<Gains<f64>>, CertifyError> {
    if !(keep.is_finite() && keep > 0.0 && keep < 1.0) {
        return Err(bad("keep", keep, "must be in (0, 1)"));
    }
    let s_base = base.k1 + base.k2;
    let levels = graph.level_count().max(2);
    let mut cfg = config.clone();
    cfg.gain_sum = vec![s_base; levels];
    let mut gains = vec![*base; levels];
    for (level, level_gains) in gains.iter_mut().enumerate().skip(1) {
        let cert = certify(graph, gamma, &cfg)?;
        let lo = cert
            .followers
            .iter()
            .filter(|c| c.level == level)
            .map(|c| c.thrust_lower)
            .fold(f64::INFINITY, f64::min);
        let s = if lo.is_finite() {
            s_base.min((1.0 - keep) * lo / config.mass)
        } else {
            s_base
        };
        if s.is_nan() || s <= 0.0 {
            return Err(bad(
                "keep",
                keep,
                "a level's guaranteed thrust vanished: no positive gains certify it",
            ));
        }
        cfg.gain_sum[level] = s;
        let scale = s / s_base;
        *level_gains = Gains {
            k1: base.k1 * scale,
            k2: base.k2 * scale,
            ..*base
        };
    }
    Ok(gains)
}

/// `θ_E` from Lemma 4: with `V_R` non-increasing (exact kinematics), `Ψ ≤ V_R(0)/α1`, i.e.
/// `1 + cos θ ≥ 2 e^{−2 V_R(0)/α1}` (19); `π` when that gives no bound.
///
/// # Example
/// ```
/// use vtol_formation::certify::attitude_bound_from_lyapunov;
///
/// assert_eq!(attitude_bound_from_lyapunov(0.0, 0.5), 0.0); // V_R(0) = 0: no error ever
/// let theta = attitude_bound_from_lyapunov(0.1, 0.5);
/// assert!(theta > 0.0 && theta < std::f64::consts::PI);
/// assert_eq!(attitude_bound_from_lyapunov(10.0, 0.5), std::f64::consts::PI); // no bound
/// ```
#[must_use]
pub fn attitude_bound_from_lyapunov(v_r0: f64, alpha1: f64) -> f64 {
    let c = 2.0 * (-2.0 * v_r0 / alpha1).exp() - 1.0;
    if c.is_finite() && c > -1.0 {
        c.min(1.0).acos()
    } else {
        core::f64::consts::PI
    }
}
