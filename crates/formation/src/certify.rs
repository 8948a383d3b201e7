//! Certifying Assumption 1 at every depth of a formation: a bound on how far each
//! follower's reference thrust vector can stray from the leader's, propagated down the
//! graph, and per-level gains that keep every follower's reference thrust above Theorem 1's
//! bound (erratum 9, docs/errata.md "The thrust bound at depth").
//!
//! # The inequality
//! Follower `i`'s reference thrust vector is `m a_ff^i = Σ_j γ_ij T_j` (32)–(33), with
//! `T_j = f_j R_j e3` what parent `j` applies and publishes (`T_0 = f_0 R_0 e3` for the
//! leader, `f_0 ∈ [f_min, f_max]`), and Theorem 1 needs `m‖a_ff^i‖ ≥ f_min^i > m(k1 + k2)`
//! (Assumption 1, bound (21)). A follower commands `F_j = a_ff^j + k1 σ(e_p) + k2 σ(e_v)`
//! (11) with `‖σ‖ < 1`, thrust `f_j = m‖F_j‖` and `b3c_j = F_j/‖F_j‖` (5); its thrust axis
//! `R_j e3` is within the attitude error `θ_j = ∠(R_j e3, b3c_j) ≤ θ_E` of `b3c_j`, so
//!
//! `‖T_j − m a_ff^j‖ ≤ ‖m F_j − m a_ff^j‖ + f_j ‖R_j e3 − b3c_j‖ ≤ m s_j + c_E (m‖a_ff^j‖ + m s_j)`,
//!
//! `s_j = k1 + k2` of `j`, `c_E = 2 sin(θ_E/2)` (the chord of `θ_E`). With `Σ_j γ_ij = 1`
//! (30) every path from the leader carries the same `T_0`, so `m a_ff^i = T_0 + D_i` with
//!
//! `‖D_i‖ ≤ Δ_i := Σ_{j ≥ 1} γ_ij (Δ_j + m s_j + c_E (f_max + Δ_j + m s_j))` (`Δ` of the
//! leader's term 0),
//!
//! hence `f_lo^i := f_min − Δ_i ≤ m‖a_ff^i‖ ≤ f_max + Δ_i =: f_hi^i`, and the angle of
//! `a_ff^i` from the leader's axis is at most `ψ_i = asin(Δ_i / f_min)`. The losses add up
//! along the graph instead of compounding through angles: a level costs its parents'
//! `m s (1 + c_E)` plus `c_E` of their thrust, no more.
//!
//! The certified margin of follower `i` is `f_lo^i − m s_i`: positive means Assumption 1
//! holds for `i` with `f_min^i = f_lo^i` whenever every follower's attitude error stays
//! within `θ_E` (with exact kinematics Lemma 4 bounds it from `V_R(0)`, see
//! [`attitude_bound_from_lyapunov`]). With the paper's gains (`m s = 34.72 N`,
//! `f_0 = 43.3 N`) only level 1 is certified: level 2 is left `43.3 − 34.72 = 8.58 N`.
//! [`design_level_gains`] scales `k1, k2` per level so that every follower keeps a
//! fraction `κ` of its guaranteed thrust. The bound assumes the messages of one instant
//! (no delay, no zero-order hold) and no compensation term in (11).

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
    /// `Δ`: bound on `‖m a_ff − T_0‖`, the reference thrust vector's distance from the
    /// leader's, N.
    pub deviation: f64,
    /// `f_lo = f_min − Δ` (at least 0): guaranteed lower bound of the reference thrust
    /// `m‖a_ff‖`, N.
    pub thrust_lower: f64,
    /// `f_hi = f_max + Δ`: upper bound of the reference thrust, N.
    pub thrust_upper: f64,
    /// `ψ = asin(Δ/f_min)`: bound on the angle of `a_ff` from the leader's thrust axis,
    /// rad (`π` when `Δ ≥ f_min`).
    pub feedforward_tilt: f64,
    /// `φ = ψ + asin(m(k1 + k2)/f_lo) + θ_E`: bound on the angle of the follower's own
    /// thrust axis from the leader's, rad (at most `π`).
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
    /// margin at least `lower − m(k1 + k2)`) at every depth. Level 1 (the leader's
    /// children, whose only parent is the leader) keeps its own bound when larger: there
    /// `a_ff = (f_0/m) R_0 e3` and raising its component along `R_0 e3` only lengthens it.
    /// Deeper, the floor changes the parents' transients and with them the deviation
    /// bound, so only `lower` is claimed.
    pub fn with_thrust_floor(&self, lower: f64) -> Self {
        let followers = self
            .followers
            .iter()
            .map(|c| {
                let thrust_lower = if c.level == 1 {
                    c.thrust_lower.max(lower)
                } else {
                    lower
                };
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

/// `c_E = 2 sin(θ_E/2)`: `‖u − b‖` for unit vectors `u`, `b` at most `θ_E` apart.
#[must_use]
pub fn chord(theta_e: f64) -> f64 {
    2.0 * (0.5 * theta_e).sin()
}

/// How far the thrust vector `T_j = f_j R_j e3` that follower `j` publishes can be from
/// the leader's `T_0`: `Δ_j + m s_j + c_E (f_max + Δ_j + m s_j)`, from its own deviation
/// bound `Δ_j`, `m(k1 + k2) = bound`, the leader's largest thrust `f_max` and `θ_E` (the
/// inequality of the [module docs](self)).
#[must_use]
pub fn published_deviation(deviation: f64, bound: f64, f_max: f64, theta_e: f64) -> f64 {
    deviation + bound + chord(theta_e) * (f_max + deviation + bound)
}

/// `Δ_i = Σ_j γ_ij d_j`: the deviation bound of a follower whose parents publish thrust
/// vectors within `d_j` of the leader's (`d = 0` for the leader itself), with weights
/// `gamma` (30).
#[must_use]
pub fn propagate(parents: &[f64], gamma: &[f64]) -> f64 {
    parents.iter().zip(gamma).map(|(d, g)| g * d).sum()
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
///     attitude_error: 1f64.to_radians(),
///     gain_sum: vec![8.0, 8.0],
/// };
/// let c = certify(&graph, &gamma, &config)?;
/// assert!(c.followers[0].margin > 0.0 && c.followers[2].margin < 0.0 && !c.certified());
/// assert_eq!(c.warnings().len(), 1);
/// let gains = design_level_gains(&graph, &gamma, &config, &paper::gains(), 0.5)?;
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
    let theta_e = config.attitude_error;
    let pi = core::f64::consts::PI;
    // What each node publishes: its thrust vector's distance bound from the leader's.
    let mut pubs = vec![0.0; graph.nodes()];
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
        let deviation = propagate(&inbox, gamma.row(i));
        let lower = (f_min - deviation).max(0.0);
        let psi = if deviation < f_min {
            (deviation / f_min).asin()
        } else {
            pi
        };
        let phi = if lower > 0.0 {
            (psi + (bound / lower).min(1.0).asin() + theta_e).min(pi)
        } else {
            pi
        };
        let cert = FollowerCertificate {
            node: i,
            level,
            deviation,
            thrust_lower: lower,
            thrust_upper: f_max + deviation,
            feedforward_tilt: psi,
            axis_tilt: phi,
            bound,
            margin: lower - bound,
        };
        pubs[i] = published_deviation(deviation, bound, f_max, theta_e);
        out[i - 1] = Some(cert);
    }
    Ok(Certificate {
        followers: out.into_iter().flatten().collect(),
    })
}

/// Bisection steps of [`design_level_gains`]: the scale is found to `2⁻⁴⁸` of the base.
const BISECTION_STEPS: usize = 48;

/// The largest `t` in `[lo, hi]` with `feasible(t)`, to [`BISECTION_STEPS`] halvings, for
/// `feasible` true at `lo` and monotone (true below some threshold, false above); `lo`
/// itself when no tried point is feasible.
fn largest_feasible<E>(
    mut lo: f64,
    mut hi: f64,
    mut feasible: impl FnMut(f64) -> Result<bool, E>,
) -> Result<f64, E> {
    for _ in 0..BISECTION_STEPS {
        let t = 0.5 * (lo + hi);
        if feasible(t)? {
            lo = t;
        } else {
            hi = t;
        }
    }
    Ok(lo)
}

/// True when every follower of `cert` keeps at least `keep` of a positive guaranteed
/// thrust.
fn keeps(cert: &Certificate, keep: f64) -> bool {
    cert.followers
        .iter()
        .all(|c| c.thrust_lower > 0.0 && c.margin >= keep * c.thrust_lower)
}

/// Per-level gains that certify every follower with margin `f_lo − m(k1 + k2) ≥ κ f_lo`
/// (`κ = keep`): first the largest common scale `t ≤ 1` of the base gains' `k1, k2` that
/// does (bisection: every margin decreases with `t`), then, from the deepest level up, each
/// level's own scale raised in `[t, 1]` as far as every follower still keeps `κ`. The
/// first stage maximises the smallest gain (the deepest level is the binding one in a
/// layered graph); the second gives a level whatever slack its descendants leave.
/// `k1 : k2` and `α1, α2` are as in `base`. Index `ℓ` of the result is level `ℓ` (index
/// 0 = `base`, the leader's entry, unused). `config.gain_sum` is ignored.
///
/// # Errors
/// As [`certify`]; [`CertifyError::InvalidParameter`] for `keep` outside `(0, 1)` or base
/// gains `k1 + k2` not finite and positive, and for `attitude_error` when the attitude
/// losses alone (`c_E` of every level's thrust) leave some follower no guaranteed thrust
/// at vanishing gains: then no positive gains certify it.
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
    if !(s_base.is_finite() && s_base > 0.0) {
        return Err(bad(
            "gain_sum",
            s_base,
            "the base k1 + k2 must be finite and > 0",
        ));
    }
    let levels = graph.level_count().max(2);
    let mut cfg = config.clone();
    let mut scales = vec![1.0; levels];
    let feasible = |scales: &[f64], cfg: &mut CertifyConfig| {
        cfg.gain_sum = scales.iter().map(|t| t * s_base).collect();
        certify(graph, gamma, cfg).map(|c| keeps(&c, keep))
    };
    if !feasible(&scales, &mut cfg)? {
        // The limit t → 0: only the attitude losses remain.
        scales.fill(1e-12);
        if !feasible(&scales, &mut cfg)? {
            return Err(bad(
                "attitude_error",
                config.attitude_error,
                "the attitude-error losses alone exhaust the leader's thrust: no positive gains certify every follower",
            ));
        }
        let common = largest_feasible(0.0, 1.0, |t| {
            scales.fill(t);
            feasible(&scales, &mut cfg)
        })?;
        scales.fill(common);
        for level in (1..levels).rev() {
            scales[level] = largest_feasible(common, 1.0, |t| {
                scales[level] = t;
                feasible(&scales, &mut cfg)
            })?;
        }
        if common <= 0.0 || !feasible(&scales, &mut cfg)? {
            return Err(bad(
                "keep",
                keep,
                "no positive per-level gains keep this fraction of every follower's guaranteed thrust",
            ));
        }
    }
    Ok(scales
        .iter()
        .enumerate()
        .map(|(level, &t)| {
            if level == 0 {
                *base
            } else {
                Gains {
                    k1: base.k1 * t,
                    k2: base.k2 * t,
                    ..*base
                }
            }
        })
        .collect())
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

/// Follower `i`'s gains (index `i − 1`) from per-level gains `level_gains` (index `ℓ` =
/// level `ℓ`, as [`design_level_gains`] returns them; the last entry applies to deeper
/// levels). Allocates the result.
///
/// # Example
/// ```
/// use vtol_control::Gains;
/// use vtol_formation::{Edge, Graph};
/// use vtol_formation::certify::follower_gains;
///
/// let graph = Graph::new(2, &[Edge::new(1, 0), Edge::new(2, 1)])?;
/// let slow = Gains { k1: 1.0, k2: 0.6, ..Gains::paper() };
/// let g = follower_gains(&graph, &[Gains::paper(), Gains::paper(), slow]);
/// assert_eq!(g, vec![Gains::paper(), slow]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[must_use]
pub fn follower_gains(graph: &Graph, level_gains: &[Gains<f64>]) -> Vec<Gains<f64>> {
    let last = level_gains.len().saturating_sub(1);
    (1..=graph.followers())
        .filter_map(|i| {
            let level = graph.level(i).unwrap_or(1);
            level_gains.get(level.min(last)).copied()
        })
        .collect()
}

/// The attitude error the certificate bounds by `θ_E`: `∠(R e3, b3c)`, the angle between
/// the thrust axis and its command, from the attitude error `E = R_cᵀR` (17) (with
/// `b3c = R_c e3`, it is the angle of `E e3` from `e3`; at most the rotation angle of
/// `E`, blind to the heading). `atan2` form: exact near 0.
///
/// # Example
/// ```
/// use vtol_formation::certify::thrust_axis_error;
/// use vtol_so3::{Rotation3, Vector3};
///
/// // A pure heading error leaves the thrust axis on its command.
/// let yaw = Rotation3::from_axis_angle(&Vector3::z_axis(), 1.0);
/// assert!(thrust_axis_error(&yaw) < 1e-15);
/// let tilt = Rotation3::from_axis_angle(&Vector3::x_axis(), 0.25);
/// assert!((thrust_axis_error(&(yaw * tilt)) - 0.25).abs() < 1e-15);
/// ```
#[must_use]
pub fn thrust_axis_error(e: &nalgebra::Rotation3<f64>) -> f64 {
    let axis = e.matrix().column(2).into_owned();
    let e3 = nalgebra::Vector3::z();
    e3.cross(&axis).norm().atan2(e3.dot(&axis))
}
