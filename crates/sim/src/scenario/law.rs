//! The tracking law of each follower: the scenario key `controller = "peng2018"` (the
//! default, the paper's law) or `"lee2010"` (the Lee, Leok & McClamroch 2010 baseline), a
//! per-follower override `followers[i].controller`, and the Lee law's own `[lee_gains]`
//! table.
//!
//! ```toml
//! controller = "lee2010"        # every follower, unless overridden
//!
//! [lee_gains]                   # all keys optional
//! kx_n_m = 21.7                 # default m k1
//! kv_n_s_m = 13.02              # default m k2
//! k_r_n_m = [0.125, 0.125, 0.125]       # default α1/4 per axis
//! k_omega_n_m_s = [0.5, 0.5, 0.5]       # default α2 per axis
//! feedback = "saturated"        # or "linear" (the default: Lee as printed)
//!
//! [[followers]]
//! id = 1
//! controller = "peng2018"       # this follower flies the paper's law
//! ```
//!
//! The default Lee gains are the paper's `[gains]` matched by linearisation (same
//! closed-loop poles about hover: translation `s² + k2 s + k1`, attitude
//! `J_i s² + α2 s + α1/4`; the paper's `e_E` (17) is `θ/4` where Lee's `e_R` is `θ`), as
//! in the `compare_controllers` example. `feedback = "saturated"` puts the paper's `σ` of
//! (11) on `e_x`, `e_v` (`vtol_control::LeeFeedback::Saturated`): same linearisation, a
//! thrust vector bounded by `kx + kv + m‖a_ff‖`.
//!
//! What a Lee follower's log and summary hold: the log's columns are the flown state, the
//! inputs `(f, τ)`, the errors against the leader and `heading_fallback`, all defined for
//! either law (`heading_fallback` is `false` for Lee, which has no fallback heading: a
//! fact, not a placeholder). The summary's thrust margins are against the paper's band
//! `f_d ± m(k1 + k2)` of (21) for every follower: for a Lee follower with the default
//! gains and saturated feedback this is also its own bound (`kx + kv = m(k1 + k2)`), for
//! other gains it is a measurement, not a guarantee. Lemma 4's domain check of the initial
//! `E(0)` applies to the paper's followers only (Lee's law has no `D`: its domain is
//! `X ≠ 0`, `b1d ∦ b3d`, checked by the first evaluation). Nothing is ever written as NaN.

use serde::{Deserialize, Serialize};
use vtol_control::{LeeFeedback, LeeGains};
use vtol_dynamics::VehicleParams;

use super::{GainsSpec, Scenario};
use crate::error::ScenarioError;

/// The tracking law a follower flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum LawName {
    /// The paper's law (11)–(17).
    #[default]
    #[serde(rename = "peng2018")]
    Peng2018,
    /// Lee, Leok & McClamroch (2010), with the `[lee_gains]` table.
    #[serde(rename = "lee2010")]
    Lee2010,
}

impl LawName {
    /// True for the default (`peng2018`), which is not written back.
    pub fn is_default(&self) -> bool {
        *self == Self::Peng2018
    }
}

/// `feedback` of `[lee_gains]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FeedbackSpec {
    /// Lee's eq. (15) as printed.
    #[default]
    Linear,
    /// The paper's `σ` on `e_x`, `e_v`.
    Saturated,
}

/// The `[lee_gains]` table; an absent key takes the paper-matched default.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LeeGainsSpec {
    /// `kx > 0`, N/m (default `m k1`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kx_n_m: Option<f64>,
    /// `kv > 0`, N·s/m (default `m k2`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kv_n_s_m: Option<f64>,
    /// Diagonal of `K_R`, N·m (default `α1/4` per axis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_r_n_m: Option<[f64; 3]>,
    /// Diagonal of `K_Ω`, N·m·s (default `α2` per axis).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_omega_n_m_s: Option<[f64; 3]>,
    /// `"linear"` (default) or `"saturated"`.
    #[serde(default)]
    pub feedback: FeedbackSpec,
}

impl LeeGainsSpec {
    /// The gains and feedback, defaults from the paper's gains matched by linearisation.
    /// Errors name the field (`lee_gains.kx_n_m`, `lee_gains.k_r_n_m[1]`, …) of a
    /// non-finite or non-positive gain.
    pub fn gains(
        &self,
        params: &VehicleParams<f64>,
        paper: &GainsSpec,
    ) -> Result<(LeeGains<f64>, LeeFeedback), ScenarioError> {
        let m = params.mass();
        let g = LeeGains {
            kx: self.kx_n_m.unwrap_or(m * paper.k1),
            kv: self.kv_n_s_m.unwrap_or(m * paper.k2),
            k_r: self.k_r_n_m.unwrap_or([paper.alpha1 / 4.0; 3]).into(),
            k_omega: self.k_omega_n_m_s.unwrap_or([paper.alpha2; 3]).into(),
        };
        g.validate().map_err(|e| {
            let field = match e {
                vtol_control::ControlError::LeeInvalidGain { name, .. } => match name {
                    "kx" => "kx_n_m".to_string(),
                    "kv" => "kv_n_s_m".to_string(),
                    other => other
                        .replace("k_r", "k_r_n_m")
                        .replace("k_omega", "k_omega_n_m_s"),
                },
                _ => String::new(),
            };
            ScenarioError::invalid(&format!("lee_gains.{field}"), &e.to_string())
        })?;
        let feedback = match self.feedback {
            FeedbackSpec::Linear => LeeFeedback::Linear,
            FeedbackSpec::Saturated => LeeFeedback::Saturated,
        };
        Ok((g, feedback))
    }
}

impl Scenario {
    /// The law of each follower, in order: `followers[i].controller`, else `controller`.
    pub fn follower_laws(&self) -> Vec<LawName> {
        self.followers
            .iter()
            .map(|f| f.controller.unwrap_or(self.controller))
            .collect()
    }

    /// True when some follower flies the Lee 2010 law.
    pub fn uses_lee(&self) -> bool {
        self.follower_laws().contains(&LawName::Lee2010)
    }

    /// The Lee gains of the scenario (`[lee_gains]`, or all defaults).
    pub fn lee_gains(&self) -> Result<(LeeGains<f64>, LeeFeedback), ScenarioError> {
        let params = self.vehicle.params()?;
        self.lee_gains_table
            .clone()
            .unwrap_or_default()
            .gains(&params, &self.gains)
    }
}
