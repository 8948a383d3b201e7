//! A formation whose followers fly different laws ([`Formation::with_follower_laws`]),
//! e.g. [`AnyLaw`]: the paper's law on some followers, the Lee 2010 baseline on others.
//! The virtual leader (26)–(32) and every message are unchanged: a follower's children
//! read its `f`, `ḟ`, `f̈`, `τ` whatever law produced them.

use nalgebra::RealField;
use vtol_control::{AnyLaw, AnyOutput, Gains, TrackingLaw};
use vtol_dynamics::VehicleParams;

use crate::config::FormationConfig;
use crate::error::FormationError;
use crate::formation::Formation;
use crate::link::Link;
use crate::records::current;

impl<T: RealField + Copy, L: TrackingLaw<T> + Sync + Clone> Formation<T, L> {
    /// As [`Formation::with_law`], with follower `i` (in `1..=n`) flying `laws[i − 1]`.
    /// Every law's `params()` must be the fleet's `config.params`; the configuration's
    /// `gains` and `f_min` are not used. [`Formation::law`] is then follower 1's.
    ///
    /// # Errors
    /// [`FormationError::InvalidConfig`] (`laws`) when `laws.len()` is not the number of
    /// followers or a law's vehicle differs from the fleet's; otherwise as
    /// [`Formation::new`].
    pub fn with_follower_laws(
        config: FormationConfig<T>,
        laws: Vec<L>,
        link: Option<Box<dyn Link<T> + Send>>,
    ) -> Result<Self, FormationError> {
        let n = config.followers.len();
        let invalid = |reason, value| FormationError::InvalidConfig {
            field: "laws",
            reason,
            value,
        };
        let Some(first) = laws.first().cloned() else {
            return Err(invalid(
                "one law per follower is needed (value: the followers)",
                n as f64,
            ));
        };
        if laws.len() != n {
            return Err(invalid(
                "one law per follower is needed (value: the laws given)",
                laws.len() as f64,
            ));
        }
        if let Some((k, _)) = laws
            .iter()
            .enumerate()
            .find(|(_, l)| l.params() != &config.params)
        {
            return Err(invalid(
                "a law's vehicle parameters differ from the fleet's (value: the follower)",
                (k + 1) as f64,
            ));
        }
        // By node: the leader's slot (never evaluated by a law) repeats follower 1's.
        let mut by_node = Vec::with_capacity(n + 1);
        by_node.push(first.clone());
        by_node.extend(laws);
        let make = move |_: VehicleParams<T>, _: Gains<T>, _: T| Ok(first);
        Self::build_with_laws(config, make, by_node, link)
    }

    /// The law follower `i` flies (`i` in `1..=n`; `None` otherwise).
    pub fn follower_law(&self, follower: usize) -> Option<&L> {
        if follower == 0 || follower > self.agents.offsets.len().saturating_sub(1) {
            return None;
        }
        Some(self.agents.shared.law_of(follower))
    }
}

impl<T: RealField + Copy> Formation<T, AnyLaw<T>> {
    /// Follower `i`'s full output with its own law's diagnostics, of the last recorded
    /// evaluation (as [`Formation::output`] for the paper's law: recomputed from the
    /// recorded measured state and reference, bit for bit the law that ran).
    pub fn any_output(&self, follower: usize) -> Option<Result<AnyOutput<T>, FormationError>> {
        let law = self.follower_law(follower)?;
        let (agent, rec) = self.follower_agent(follower)?;
        let rec = current(rec, self.agents.cur);
        let reference = agent.recorded_reference(rec, &self.agents.shared);
        Some(
            law.evaluate_with(&rec.measured, &reference, rec.heading)
                .map_err(|e| FormationError::control(follower, e)),
        )
    }
}
