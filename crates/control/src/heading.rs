//! The heading of (6) near the Remark 4 singularity `b1d ∥ b3c`: today's continuous blend
//! ([`HeadingMode::Blend`], see [`crate::intermediate`]) or a hybrid selection among six
//! heading references with hysteresis and a synergistic jump near `∂D`
//! ([`HeadingMode::Hybrid`]).
//!
//! # Why hybrid
//! A continuous unit field orthogonal to `b3c` on the whole sphere does not exist
//! (hairy-ball theorem), so every continuous fallback has a point where `‖b3c × h‖ = 0`
//! and `ω_c`, `ω̇_c` blow up near it (the 79 kN·m spike of sample 53 of the V-B sweep).
//! A logic variable removes the obstruction, as in the synergistic hybrid feedback of
//! Mayhew & Teel (2011, "Synergistic potential functions for hybrid control of rigid-body
//! attitude") and Casau et al. (2019/2023, "Robust synergistic hybrid feedback").
//!
//! # Candidates
//! From the reference's heading `b1d` and feed-forward `a_ff` ((6), (11)):
//! `n = (a_ff × b1d)/‖a_ff × b1d‖`, `m = b1d × n`, so that `[b1d, n, m]` is orthonormal
//! (for a leader (2), `n = R_d e2` and `m = R_d e3`: the frame is `R_d`). The six
//! candidates are `h ∈ {±b1d, ±n, ±m}` ([`HeadingReference`]); `+b1d` is the primary (the
//! paper's (6)). Each is a smooth function of the reference data, with closed-form jets
//! (from [`Jet3`]), so while a candidate is held `R_c(h)` is smooth and `ω_c`, `ω̇_c` of
//! [`crate::intermediate`] are its exact rates.
//!
//! Margins `μ_h = ‖b3c × h‖`. As `Σ_k (b3cᵀ c_k)² = 1` over the three columns, at most one
//! column has `|b3cᵀ c_k| > 1/√2`: at least four candidates (two ± pairs) always have
//! `μ ≥ 1/√2`.
//!
//! # Switching rule (evaluated by the caller at sample instants, [`HybridHeading::select`])
//! Let `a` be the active candidate, `R_c^h` the attitude (7) built with `h`, `b1c^h` its
//! first column and, with the vehicle's attitude `R`,
//! `d_h = (3 − tr(R_c^hᵀ R))/4 ∈ [0, 1]` (the attitude error a jump to `h` would leave:
//! `sin²(θ/2)` of its angle), `p_h = (1 − b1c^hᵀ b1c^{b1d})/2` (the rotation about `b3c`
//! separating `h` from the primary; `p_{b1d} = 0`), the cost `c_h = d_h + w p_h` and the
//! jump size `j_h = (1 − b1c^hᵀ b1c^a)/2` (all candidates share `b3c`, so `R_c^h` and
//! `R_c^a` differ by a rotation about `b3c` of angle `acos(1 − 2 j_h)`).
//! - Primary active and `μ_{b1d} ≥ s_lo` ([`HybridHeading::switch_below`]): keep it (the
//!   law is then (6) as printed, bit for bit the blend's output whenever the blend is not
//!   blending, since `s_lo > s0`).
//! - `μ_a < s_lo` (forced jump): jump to the cheapest candidate with `μ_h ≥ s_hi`
//!   ([`HybridHeading::admit_above`]) and `j_h ≤ 3/4`. One exists when `s_hi ≤ 1/√2`: of
//!   the two ± pairs with `μ ≥ 1/√2`, one member's `b1c` is within 90° of `b1c^a`.
//! - Otherwise (a secondary active, `μ_a ≥ s_lo`; voluntary jump): among the candidates
//!   with `μ_h ≥ s_hi`, `j_h ≤ 3/4` and `d_h ≤ 3/4` (the vehicle is within 120° of the
//!   new `R_c`), return to the primary if it is one; else jump to the cheapest if
//!   `c_a − c_h > δ` ([`HybridHeading::hysteresis`]). The weight `w > 1 + 2δ`
//!   ([`HybridHeading::return_weight`]) makes a secondary 90° closer to the primary
//!   cheaper once the vehicle tracks the active one (at 180°: `c_a = w`, at 90°:
//!   `c_h = 1/2 + w/2`), so the reference walks back to `b1d` in steps of at most 120°,
//!   each after the attitude loop has caught up (`d_h ≤ 3/4` forbids a second jump
//!   before it has).
//!
//! Hysteresis: the primary is left only by a forced jump (`μ_{b1d} < s_lo`) and re-entered
//! only with `μ_{b1d} ≥ s_hi`; after any forced jump the active margin is `≥ s_hi` and the
//! next forced jump needs it below `s_lo`: a second switch on margins needs a margin to
//! change by the width `s_hi − s_lo`. A jump between secondaries that is not forced lowers
//! the cost by more than `δ`, and costs are continuous along flows (`R`, `b3c` and the
//! reference are), so jumps back and forth need the costs to move by `2δ`: no chattering,
//! no Zeno behaviour.
//!
//! # Synergy (the attitude error near `∂D`)
//! The margin rules above never look at the attitude error, and Lemma 4 alone does not
//! keep it away from `∂D = {tr E = −1}`: `V_R = α1 Ψ + ½ e_ωᵀJ e_ω` (19) is non-increasing,
//! but with `Ψ = −ln cos(θ/2)` it allows `cos(θ/2) ≥ exp(−V_R(0)/α1)`, and a large initial
//! `e_ω(0) = ω(0) − Eᵀω_c(0)` (a commanded attitude that already turns fast at `t = 0`)
//! lets `θ` come within micro-radians of 180°, where `‖e_E‖ = ½ tan(θ/2)` (17) and with it
//! `τ` (16) spike. All candidates share `b3c`; they differ by a rotation about it, which is
//! the yaw part of the error (the tilt `∠(R e3, b3c)` is common to all). Following the
//! synergistic potentials of Mayhew & Teel, [`HybridHeading::synergy`] adds one jump rule,
//! evaluated after the margin rules at each sample:
//! - while the active candidate's error `θ_a > θ_s` ([`HybridHeading::synergy_above`],
//!   `d_a > sin²(θ_s/2)`), compare `W_h = V_R,h/ᾱ1` (19) of the law with each candidate
//!   `h` held (the caller supplies it: the law evaluated once per candidate, only then)
//!   over the admissible candidates (`μ_h ≥ s_hi`), and jump to the smallest if
//!   `W_a − W_h > κ` ([`HybridHeading::synergy_gap`]).
//!
//! Flows: with `h` held and the exact rates of `R_c(h)`, `V̇_R = −α2‖e_ω‖²` (20).
//! Synergistic jumps: `V_R⁺ < V_R − κ ᾱ1`, a strict decrease, so along flows and these
//! jumps `V_R(t) ≤ V_R(0)` still holds and at most `V_R/(κ ᾱ1)` of them follow each other
//! without another kind of jump between; one back needs `W_a − W_h` to move by `2κ`
//! along a flow (no Zeno behaviour). Invariant after every selection: either
//! `θ_a ≤ θ_s`, or `W_a ≤ W_h + κ` for every admissible `h`. Since `α1 Ψ_a ≤ V_R,a`,
//! `‖e_E‖ ≤ ½ exp(Ψ_a) ≤ ½ exp(κ + min_h W_h)` (or `½ tan(θ_s/2)` below `θ_s`): the law
//! comes no closer to `∂D` than the best reference would, and when the yaw part of the
//! error is what drives `θ` to 180° (the tilt staying away from it), a jump removes it.
//! `θ_s > 120°` keeps the rule apart from the return to `b1d` (which needs `d ≤ 3/4`,
//! `θ ≤ 120°`): a jump away from the primary and the return need `θ_{b1d}` to cross the
//! band between. Below `θ_s` nothing is evaluated and the law is the one above, bit for
//! bit (Sections V-A and V-B stay below 90°).
//!
//! # Bounds
//! While `h` is held, `μ_h ≥ s_lo` (up to the drift within one sample), so with
//! `x = F` (11), `r = ‖F‖`, the formulas of [`crate::intermediate`] give
//! `|ω_x|, |ω_y| ≤ ‖Ḟ‖/r`, `|ω_z| ≤ (‖ḣ‖ + ‖Ḟ‖/r)/s_lo` and `ω̇_c` bounded by the same
//! data with `‖F̈‖`, `‖ḧ‖` over `r` and `s_lo` (no `1/μ` can grow beyond `1/s_lo`), where
//! `‖ḣ‖ ≤ ‖ḃ1d‖ + 2‖(a_ff × b1d)˙‖/‖a_ff × b1d‖` for the secondaries.
//!
//! A jump leaves `p, v, R, ω`, `F` and `b3c` unchanged and rotates `R_c` about `b3c` by at
//! most 120°. After a voluntary jump `tr E ≥ 0`, so `‖e_E‖ = ½ tan(θ/2) ≤ √3/2` (17); after
//! a forced jump `1 + tr E` is whatever the cheapest admissible candidate leaves (the law
//! refuses `E ∉ D` as before). With `‖e_ω‖ ≤ ‖ω‖ + ‖ω_c‖`, (16) gives, after any jump,
//! `‖τ‖ ≤ α1 ‖e_E‖ + α2 (‖ω‖ + ‖ω_c‖) + ‖J‖ ‖ω‖² + ‖J‖ (‖ω̇_c‖ + ‖ω‖ ‖ω_c‖)`, bounded
//! by the gains times bounded errors plus the feed-forward terms, with no `1/μ → ∞`.

use nalgebra::{Matrix3, RealField, Vector3};
use vtol_so3::to_f64;

use crate::error::ControlError;
use crate::intermediate::{HEADING_FALLBACK_THRESHOLD, min_norm};
use crate::jet::Jet3;

/// Default `s_lo`: a held candidate is left when its margin `‖b3c × h‖` drops below it.
pub const DEFAULT_SWITCH_BELOW: f64 = 0.3;
/// Default `s_hi`: a candidate is admitted as a jump target only with margin at least this.
pub const DEFAULT_ADMIT_ABOVE: f64 = 0.5;
/// Default `δ`: a voluntary jump must lower the cost by more than this.
pub const DEFAULT_HYSTERESIS: f64 = 0.1;
/// Default `w`: the weight of the rotation separating a candidate from the primary.
pub const DEFAULT_RETURN_WEIGHT: f64 = 2.0;
/// Default `θ_s`, rad: above this attitude error of the active reference the synergistic
/// jump is considered (150°, the V-B sweep's largest initial error).
pub const DEFAULT_SYNERGY_ABOVE: f64 = 150.0 * core::f64::consts::PI / 180.0;
/// Default `κ`: a synergistic jump must lower `V_R/ᾱ1` (19) by more than this.
pub const DEFAULT_SYNERGY_GAP: f64 = 0.25;
/// Largest jump size `j = (1 − cos φ)/2` (and post-jump `d`): `φ ≤ 120°`.
const MAX_JUMP: f64 = 0.75;

/// One of the six heading references `±b1d, ±n, ±m` (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum HeadingReference {
    /// `+b1d`, the primary: (6) as printed.
    #[default]
    B1d,
    /// `−b1d`.
    MinusB1d,
    /// `n = (a_ff × b1d)/‖a_ff × b1d‖` (`R_d e2` for a leader).
    N,
    /// `−n`.
    MinusN,
    /// `m = b1d × n` (`R_d e3` for a leader).
    M,
    /// `−m`.
    MinusM,
}

impl HeadingReference {
    /// All six, the primary first.
    pub const ALL: [Self; 6] = [
        Self::B1d,
        Self::MinusB1d,
        Self::N,
        Self::MinusN,
        Self::M,
        Self::MinusM,
    ];

    /// True for `+b1d`.
    #[must_use]
    pub fn is_primary(self) -> bool {
        self == Self::B1d
    }
}

/// The hybrid heading's logic state: which reference is active, and how many jumps so far.
/// Owned by the caller (one per vehicle), `Copy`, allocation-free.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HeadingState {
    /// The active reference.
    pub active: HeadingReference,
    /// Jumps since the start (saturating).
    pub switches: u32,
}

impl HeadingState {
    /// The initial state: the primary `b1d`, no jumps.
    pub const PRIMARY: Self = Self {
        active: HeadingReference::B1d,
        switches: 0,
    };
}

/// The parameters of the hybrid heading (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct HybridHeading<T: RealField + Copy> {
    /// `s_lo`: the active candidate is left when its margin drops below it.
    pub switch_below: T,
    /// `s_hi`: jump targets need a margin of at least this; `s_hi − s_lo` is the margin
    /// hysteresis width.
    pub admit_above: T,
    /// `δ`: a voluntary jump must lower the cost by more than this.
    pub hysteresis: T,
    /// `w`: weight of the rotation separating a candidate from the primary in the cost.
    pub return_weight: T,
    /// `θ_s`, rad, in `(2π/3, π]`: the synergistic jump ([`HybridHeading::synergy`]) is
    /// considered only while the active reference's attitude error exceeds it (`π`: never).
    pub synergy_above: T,
    /// `κ > 0`: a synergistic jump must lower `V_R/ᾱ1` (19) by more than this.
    pub synergy_gap: T,
}

impl<T: RealField + Copy> Default for HybridHeading<T> {
    fn default() -> Self {
        let c = nalgebra::convert::<f64, T>;
        Self {
            switch_below: c(DEFAULT_SWITCH_BELOW),
            admit_above: c(DEFAULT_ADMIT_ABOVE),
            hysteresis: c(DEFAULT_HYSTERESIS),
            return_weight: c(DEFAULT_RETURN_WEIGHT),
            synergy_above: c(DEFAULT_SYNERGY_ABOVE),
            synergy_gap: c(DEFAULT_SYNERGY_GAP),
        }
    }
}

/// How the heading of (6) is chosen near the Remark 4 singularity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum HeadingMode<T: RealField + Copy> {
    /// The continuous blend of [`crate::intermediate`] (stateless; unbounded `ω_c` near
    /// one point of the blending zone). The default: it needs no caller state, so every
    /// [`crate::TrackingLaw`] user gets it, and it reproduces the paper's runs.
    #[default]
    Blend,
    /// The hybrid selection of this module: the caller keeps a [`HeadingState`] and calls
    /// [`crate::Controller::select_heading`] once per sample.
    Hybrid(HybridHeading<T>),
}

impl<T: RealField + Copy> HybridHeading<T> {
    /// Checks `s0 < s_lo < s_hi ≤ 1/√2`, `δ > 0`, `w > 1 + 2δ`, `2π/3 < θ_s ≤ π` and
    /// `κ > 0` (all finite);
    /// [`ControlError::InvalidHeadingMode`] names the field otherwise.
    ///
    /// # Errors
    /// [`ControlError::InvalidHeadingMode`] naming the first field out of range.
    ///
    /// # Example
    /// ```
    /// use vtol_control::HybridHeading;
    ///
    /// assert!(HybridHeading::<f64>::default().validate().is_ok());
    /// let bad = HybridHeading { switch_below: 0.6, ..HybridHeading::<f64>::default() }; // s_lo > s_hi
    /// assert!(bad.validate().is_err());
    /// ```
    pub fn validate(&self) -> Result<(), ControlError> {
        let (lo, hi) = (to_f64(self.switch_below), to_f64(self.admit_above));
        let (delta, w) = (to_f64(self.hysteresis), to_f64(self.return_weight));
        let bad = |field: &'static str, value: f64, reason: &'static str| {
            Err(ControlError::InvalidHeadingMode {
                field,
                value,
                reason,
            })
        };
        if !(lo.is_finite() && lo > HEADING_FALLBACK_THRESHOLD) {
            return bad(
                "switch_below",
                lo,
                "must be finite and > 0.1 (the blend's s0)",
            );
        }
        if !(hi.is_finite() && hi > lo && hi <= core::f64::consts::FRAC_1_SQRT_2) {
            return bad("admit_above", hi, "must be > switch_below and <= 1/sqrt(2)");
        }
        if !(delta.is_finite() && delta > 0.0) {
            return bad("hysteresis", delta, "must be finite and > 0");
        }
        if !(w.is_finite() && w > 1.0 + 2.0 * delta) {
            return bad("return_weight", w, "must be finite and > 1 + 2 hysteresis");
        }
        let (above, gap) = (to_f64(self.synergy_above), to_f64(self.synergy_gap));
        let pi = core::f64::consts::PI;
        if !(above > 2.0 * pi / 3.0 && above <= pi) {
            return bad(
                "synergy_above",
                above,
                "must be > 2 pi/3 (120 deg, the return to b1d) and <= pi",
            );
        }
        if !(gap.is_finite() && gap > 0.0) {
            return bad("synergy_gap", gap, "must be finite and > 0");
        }
        Ok(())
    }

    /// The next logic state from `prev`, for a thrust axis `b3c` (unit, (5)), the
    /// vehicle's attitude `attitude` (`R`) and the reference's heading and feed-forward
    /// (values only). Pure: the same inputs give the same state. See the
    /// [module docs](self) for the rule.
    ///
    /// # Errors
    /// [`ControlError::HeadingSingular`] when the candidates are needed and
    /// `‖a_ff × b1d‖ ≤ √ε` (no secondary frame), or when no admissible candidate exists
    /// (only for a non-unit or non-finite `b3c`).
    ///
    /// # Example
    /// ```
    /// use vtol_control::{HeadingReference, HeadingState, HybridHeading};
    /// use vtol_so3::{Matrix3, Vector3};
    ///
    /// let h = HybridHeading::<f64>::default();
    /// let (b1d, a_ff, r) = (Vector3::x(), Vector3::new(0.0, 0.0, 10.0), Matrix3::identity());
    /// // Thrust axis straight down: b1d is far from it and stays.
    /// let s = h.select(HeadingState::PRIMARY, &Vector3::z(), &r, &b1d, &a_ff)?;
    /// assert_eq!(s, HeadingState::PRIMARY);
    /// // Thrust axis along b1d (margin 0 < s_lo): the state jumps to another reference.
    /// let s = h.select(HeadingState::PRIMARY, &Vector3::x(), &r, &b1d, &a_ff)?;
    /// assert_ne!(s.active, HeadingReference::B1d);
    /// assert_eq!(s.switches, 1);
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn select(
        &self,
        prev: HeadingState,
        b3c: &Vector3<T>,
        attitude: &Matrix3<T>,
        heading: &Vector3<T>,
        feedforward: &Vector3<T>,
    ) -> Result<HeadingState, ControlError> {
        let mu_primary = margin(b3c, heading);
        if prev.active.is_primary() && mu_primary >= self.switch_below {
            return Ok(prev);
        }
        let frame = HeadingFrame::values(heading, feedforward)?;
        let one = T::one();
        let half = nalgebra::convert::<f64, T>(0.5);
        let quarter = nalgebra::convert::<f64, T>(0.25);
        let max_jump = nalgebra::convert::<f64, T>(MAX_JUMP);
        let three = nalgebra::convert::<f64, T>(3.0);
        let b1c_of = |h: &Vector3<T>| first_column(b3c, h);
        let b1c_primary = b1c_of(heading);
        let h_active = frame.value(prev.active);
        let b1c_active = b1c_of(&h_active);
        let cost = |b1c: &Vector3<T>| -> (T, T) {
            let b2c = b3c.cross(b1c);
            let tr = b1c.dot(&attitude.column(0))
                + b2c.dot(&attitude.column(1))
                + b3c.dot(&attitude.column(2));
            let d = (three - tr) * quarter;
            let p = match &b1c_primary {
                Some(b0) => (one - b1c.dot(b0)) * half,
                None => half,
            };
            (d, d + self.return_weight * p)
        };
        let mu_active = margin(b3c, &h_active);
        let forced = mu_active < self.switch_below;
        let cost_active = b1c_active.map(|b| cost(&b).1);
        let mut best: Option<(HeadingReference, T)> = None;
        for k in HeadingReference::ALL {
            if k == prev.active {
                continue;
            }
            let h = frame.value(k);
            if margin(b3c, &h) < self.admit_above {
                continue;
            }
            let Some(b1c) = b1c_of(&h) else { continue };
            if let Some(ba) = &b1c_active
                && (one - b1c.dot(ba)) * half > max_jump
            {
                continue;
            }
            let (d, c) = cost(&b1c);
            if !forced && d > max_jump {
                continue;
            }
            if !forced && k.is_primary() {
                // The primary is re-entered whenever it is admissible.
                best = Some((k, c));
                break;
            }
            if best.is_none_or(|(_, cb)| c < cb) {
                best = Some((k, c));
            }
        }
        let jump = match (forced, best, cost_active) {
            (true, Some((k, _)), _) => Some(k),
            (false, Some((k, _)), _) if k.is_primary() => Some(k),
            (true, None, _) => {
                return Err(ControlError::HeadingSingular {
                    cross_norm: to_f64(mu_active),
                });
            }
            (false, Some((k, c)), Some(ca)) if ca - c > self.hysteresis => Some(k),
            _ => None,
        };
        Ok(match jump {
            Some(active) => HeadingState {
                active,
                switches: prev.switches.saturating_add(1),
            },
            None => prev,
        })
    }

    /// The synergistic jump (see the [module docs](self), "Synergy"): from `current`
    /// (after [`HybridHeading::select`]), when the active reference's attitude error
    /// exceeds [`HybridHeading::synergy_above`], jump to the admissible reference
    /// (`‖b3c × h‖ ≥ s_hi`) with the smallest `lyapunov(h)` if that lowers it by more than
    /// [`HybridHeading::synergy_gap`]. `lyapunov(h)` is `V_R/ᾱ1` (19) of the law with
    /// reference `h` held (`None`: not evaluable, never a target; for the active one: no
    /// jump). Below the threshold `lyapunov` is not called and `current` is returned
    /// unchanged. Pure, like `select`.
    ///
    /// # Errors
    /// [`ControlError::HeadingSingular`] when a secondary is active (or needed) and
    /// `‖a_ff × b1d‖ ≤ √ε`.
    ///
    /// # Example
    /// ```
    /// use vtol_control::{HeadingReference, HeadingState, HybridHeading};
    /// use vtol_so3::{Matrix3, Rotation3, Vector3};
    ///
    /// let h = HybridHeading::<f64>::default();
    /// let (b1d, a_ff) = (Vector3::x(), Vector3::new(0.0, 0.0, 10.0));
    /// // The vehicle yawed by 170° from R_c(b1d) = I: −b1d leaves only 10°.
    /// let r = *Rotation3::from_axis_angle(&Vector3::z_axis(), 170f64.to_radians()).matrix();
    /// let psi = |k: HeadingReference| {
    ///     let angle: f64 = match k {
    ///         HeadingReference::B1d => 170.0,
    ///         HeadingReference::MinusB1d => 10.0,
    ///         _ => 80.0,
    ///     };
    ///     // Ψ = −ln cos(θ/2) (19), no kinetic term.
    ///     Some(-(angle.to_radians() / 2.0).cos().ln())
    /// };
    /// let s = h.synergy(HeadingState::PRIMARY, &Vector3::z(), &r, &b1d, &a_ff, psi)?;
    /// assert_eq!(s.active, HeadingReference::MinusB1d);
    /// // At 100° (below θ_s = 150°) nothing changes, and Ψ is not evaluated.
    /// let r = *Rotation3::from_axis_angle(&Vector3::z_axis(), 100f64.to_radians()).matrix();
    /// let s = h.synergy(HeadingState::PRIMARY, &Vector3::z(), &r, &b1d, &a_ff, |_| unreachable!())?;
    /// assert_eq!(s, HeadingState::PRIMARY);
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn synergy<F>(
        &self,
        current: HeadingState,
        b3c: &Vector3<T>,
        attitude: &Matrix3<T>,
        heading: &Vector3<T>,
        feedforward: &Vector3<T>,
        mut lyapunov: F,
    ) -> Result<HeadingState, ControlError>
    where
        F: FnMut(HeadingReference) -> Option<T>,
    {
        let frame = if current.active.is_primary() {
            None
        } else {
            Some(HeadingFrame::values(heading, feedforward)?)
        };
        let h_active = frame.as_ref().map_or(*heading, |f| f.value(current.active));
        let Some(b1c) = first_column(b3c, &h_active) else {
            return Ok(current);
        };
        // d = (3 − tr E)/4 = sin²(θ/2) ≥ sin²(θ_s/2) = (1 − cos θ_s)/2.
        let quarter = nalgebra::convert::<f64, T>(0.25);
        let three = nalgebra::convert::<f64, T>(3.0);
        let b2c = b3c.cross(&b1c);
        let tr = b1c.dot(&attitude.column(0))
            + b2c.dot(&attitude.column(1))
            + b3c.dot(&attitude.column(2));
        let d = (three - tr) * quarter;
        let d_above = (T::one() - self.synergy_above.cos()) * nalgebra::convert::<f64, T>(0.5);
        if d.partial_cmp(&d_above) != Some(core::cmp::Ordering::Greater) {
            return Ok(current);
        }
        let frame = match frame {
            Some(f) => f,
            None => HeadingFrame::values(heading, feedforward)?,
        };
        let Some(v_active) = lyapunov(current.active) else {
            return Ok(current);
        };
        let mut best: Option<(HeadingReference, T)> = None;
        for k in HeadingReference::ALL {
            if k == current.active || margin(b3c, &frame.value(k)) < self.admit_above {
                continue;
            }
            if let Some(v) = lyapunov(k).filter(|v| v.is_finite())
                && best.is_none_or(|(_, vb)| v < vb)
            {
                best = Some((k, v));
            }
        }
        Ok(match best {
            Some((active, v)) if v_active - v > self.synergy_gap => HeadingState {
                active,
                switches: current.switches.saturating_add(1),
            },
            _ => current,
        })
    }
}

/// `‖b3c × h‖`, the separation of a heading from the thrust axis.
///
/// # Example
/// ```
/// use vtol_so3::Vector3;
///
/// assert_eq!(vtol_control::heading::margin(&Vector3::<f64>::z(), &Vector3::x()), 1.0);
/// assert_eq!(vtol_control::heading::margin(&Vector3::<f64>::x(), &Vector3::x()), 0.0);
/// ```
pub fn margin<T: RealField + Copy>(b3c: &Vector3<T>, h: &Vector3<T>) -> T {
    b3c.cross(h).norm()
}

/// `b1c = b2c × b3c` with `b2c = (b3c × h)/‖b3c × h‖` (6)–(7); `None` when `‖b3c × h‖ ≤ √ε`.
fn first_column<T: RealField + Copy>(b3c: &Vector3<T>, h: &Vector3<T>) -> Option<Vector3<T>> {
    let y = b3c.cross(h);
    let r = y.norm();
    (r.is_finite() && r > min_norm::<T>()).then(|| (y / r).cross(b3c))
}

/// The orthonormal frame `[b1d, n, m]` of the candidates, as jets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingFrame<T: RealField + Copy> {
    /// `b1d`.
    pub b1d: Jet3<T>,
    /// `n = (a_ff × b1d)/‖a_ff × b1d‖`.
    pub n: Jet3<T>,
    /// `m = b1d × n`.
    pub m: Jet3<T>,
}

/// The frame's values only (for the selection).
struct FrameValues<T: RealField + Copy> {
    b1d: Vector3<T>,
    n: Vector3<T>,
    m: Vector3<T>,
}

impl<T: RealField + Copy> FrameValues<T> {
    fn value(&self, k: HeadingReference) -> Vector3<T> {
        match k {
            HeadingReference::B1d => self.b1d,
            HeadingReference::MinusB1d => -self.b1d,
            HeadingReference::N => self.n,
            HeadingReference::MinusN => -self.n,
            HeadingReference::M => self.m,
            HeadingReference::MinusM => -self.m,
        }
    }
}

impl<T: RealField + Copy> HeadingFrame<T> {
    fn values(
        heading: &Vector3<T>,
        feedforward: &Vector3<T>,
    ) -> Result<FrameValues<T>, ControlError> {
        let y = feedforward.cross(heading);
        let r = y.norm();
        if !(r.is_finite() && r > min_norm::<T>()) {
            return Err(ControlError::HeadingSingular {
                cross_norm: to_f64(r),
            });
        }
        let n = y / r;
        Ok(FrameValues {
            b1d: *heading,
            n,
            m: heading.cross(&n),
        })
    }

    /// The frame from the heading `b1d` and the feed-forward `a_ff` jets;
    /// [`ControlError::HeadingSingular`] when `‖a_ff × b1d‖ ≤ √ε`.
    ///
    /// # Errors
    /// [`ControlError::HeadingSingular`] when `‖a_ff × b1d‖ ≤ √ε`.
    pub fn new(heading: &Jet3<T>, feedforward: &Jet3<T>) -> Result<Self, ControlError> {
        let n = feedforward
            .cross(heading)
            .normalize(min_norm::<T>())
            .ok_or(ControlError::HeadingSingular {
                cross_norm: to_f64(feedforward.value.cross(&heading.value).norm()),
            })?
            .unit;
        Ok(Self {
            b1d: *heading,
            n,
            m: heading.cross(&n),
        })
    }

    /// The jet of candidate `k`.
    pub fn candidate(&self, k: HeadingReference) -> Jet3<T> {
        match k {
            HeadingReference::B1d => self.b1d,
            HeadingReference::MinusB1d => -self.b1d,
            HeadingReference::N => self.n,
            HeadingReference::MinusN => -self.n,
            HeadingReference::M => self.m,
            HeadingReference::MinusM => -self.m,
        }
    }
}
