//! The followers' laws in a sweep: every sample is drawn as the paper's sweep of the same
//! scenario draws it, then flown by the laws the scenario names (`controller`,
//! `followers[i].controller`: the paper's, Lee 2010's, or a mix).
//!
//! So that a comparison of laws is paired sample by sample, a sweep's draws never depend
//! on the laws: sample `i` of seed `S` starts from the same states, gain factors, graph,
//! `λ` and fault seed under `controller = "lee2010"` as under `"peng2018"`. The attitude
//! draws are accepted or redrawn against Lemma 4's domain with the paper's commanded
//! attitude `R_c(0)` (5)–(7) of the sampled states (see [`super::sample::draw`]), whatever
//! law then flies them: the sample set is one measure, not a law's own. A scenario with a
//! Lee follower must therefore also be runnable under the paper's law (Theorem 1's gains,
//! Lemma 4's `D` at the nominal attitudes), which [`super::SweepPlan::new`] checks with
//! [`paper_twin`].
//!
//! The sample's figures ([`super::SampleOutcome`]) keep their meaning for every law:
//! `initial_*` describe the drawn states (the paper's `E(0)` for the attitude, the same
//! number under every law, which is what pairs the samples); the peak and final errors,
//! the convergence time and the peak torque are measured on the run; the thrust margin is
//! against the paper's band `f_d − m(k1 + k2)` of (21) for every follower, a measurement
//! for a Lee follower, not a guarantee (see [`crate::scenario::law`]); `heading_fallback`
//! is `false` for a Lee follower, which has no fallback. The gain factors of
//! `sweep.gain_scale_range` scale the paper's `[gains]`; Lee gains follow them where they
//! default to the paper-matched values (an absent `[lee_gains]` key) and stay fixed where
//! the scenario sets them. A sample whose run fails under some law (Lee's as published,
//! `feedback = "linear"`, can diverge from large initial errors) is recorded with its
//! error and counted as not converged, as under any law.

use vtol_formation::Formation;

use crate::error::ScenarioError;
use crate::runner::{self, Run};
use crate::scenario::Scenario;
use crate::scenario::law::LawName;

/// `s` with every follower on the paper's law: the scenario whose sweep draws the samples
/// of `s`'s sweep.
pub fn paper_twin(s: &Scenario) -> Scenario {
    let mut twin = s.clone();
    twin.controller = LawName::Peng2018;
    for f in &mut twin.followers {
        f.controller = None;
    }
    twin
}

/// Refuses, as bad input, a scenario whose samples cannot be drawn or flown: under the
/// paper's law ([`paper_twin`], which draws them) and under its own laws.
pub fn check_runnable(s: &Scenario) -> Result<(), ScenarioError> {
    if s.uses_lee() {
        crate::setup::check_runnable(&paper_twin(s)).map_err(|e| match e {
            ScenarioError::Invalid { path, reason } => ScenarioError::Invalid {
                path,
                reason: format!(
                    "{reason} (a sweep draws every sample under the paper's law, the same \
                     samples for every controller, so the scenario must also run with \
                     controller = \"peng2018\")"
                ),
            },
            other => other,
        })?;
    }
    crate::law_setup::check_runnable(s)
}

/// Flies a drawn sample (its scenario `s` and its drawn formation, every follower on the
/// paper's law) under the scenario's laws: the drawn formation itself when every follower
/// flies the paper's law, else a formation with one law per follower built from the same
/// drawn states ([`crate::law_setup::build_with`]: the paper's followers checked against
/// Lemma 4's `D` as the drawn formation was; nothing else differs from the paper's sweep).
pub fn fly(s: &Scenario, drawn: Formation<f64>) -> Result<Run, String> {
    if !s.uses_lee() {
        return runner::simulate(s, drawn, &mut |_| true).map_err(|e| e.to_string());
    }
    let states = drawn.states().iter().skip(1).copied().collect();
    let formation = crate::law_setup::build_with(s, states).map_err(|e| e.to_string())?;
    runner::simulate(s, formation, &mut |_| true).map_err(|e| e.to_string())
}
