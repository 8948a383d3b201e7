//! `[gains]`: the gains of the control law (11)–(16) and `f_min` of Assumption 1, shared
//! by every follower unless `simulation.level_gains` designs them per level
//! ([`super::level_gains`]).

use serde::{Deserialize, Serialize};

/// Gains of the control law (11)–(16) and `f_min` of Assumption 1.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GainsSpec {
    /// `k1 > 0`, position gain of (11), m/s² (the saturation `σ` is dimensionless).
    pub k1: f64,
    /// `k2 > 0`, velocity gain of (11), m/s².
    pub k2: f64,
    /// `α1 > 0`, attitude gain of (16), N·m.
    pub alpha1: f64,
    /// `α2 > 0`, angular-rate gain of (16), N·m·s.
    pub alpha2: f64,
    /// `f_min`, N: a known lower bound of the leader's thrust, `f_d > f_min` (Assumption 1);
    /// Theorem 1 needs `f_min − m(k1 + k2) > 0`.
    pub f_min_n: f64,
}

impl GainsSpec {
    /// The gains `k1, k2, α1, α2` as the control crate's `Gains`.
    pub fn gains(&self) -> vtol_control::Gains<f64> {
        vtol_control::Gains {
            k1: self.k1,
            k2: self.k2,
            alpha1: self.alpha1,
            alpha2: self.alpha2,
        }
    }
}
