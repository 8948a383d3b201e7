//! Stage-by-stage scheduling: Algorithm 1 for all vehicles at one integrator stage (or
//! control sample), level by level in topological order — the leader publishes, then
//! each level's followers, in parallel within a level (feature `parallel`).

use nalgebra::RealField;
use vtol_control::TrackingLaw;
use vtol_dynamics::{Inputs, VehicleState};

use crate::agent::{Agent, Edges};
use crate::agents::Agents;
use crate::error::FormationError;
use crate::follower_step::{Eval, Fleet};
use crate::link::{IdealLink, Link};
use crate::parents::Parents;
use crate::records::Records;
use crate::virtual_leader::ParentTerms;

/// The fewest followers one parallel task evaluates (a level shorter than twice this
/// runs sequentially: below that, scheduling costs more than it saves).
#[cfg(feature = "parallel")]
pub(crate) const PARALLEL_MIN_CHUNK: usize = 32;

impl<T: RealField + Copy, L: TrackingLaw<T> + Sync> Agents<T, L> {
    /// Algorithm 1 for all agents at time `t` with `states` (node order); writes every
    /// vehicle's inputs into `inputs`. `record` marks the first evaluation of control
    /// period `epoch`: losses are applied, noise is drawn, messages enter the delay
    /// buffers and the law's outputs are kept for the accessors.
    pub(crate) fn evaluate(
        &mut self,
        t: T,
        states: &[VehicleState<T>],
        inputs: &mut [Inputs<T>],
        (record, epoch): (bool, u64),
    ) -> Result<(), FormationError> {
        // A trajectory leader's state is its flat state at `t` (`crate::leader`).
        let (li, flown) = self.schedule.at(t)?;
        let delay = self.shared.delay;
        if let (Some(s0), Some(a0), Some(u0)) =
            (states.first(), self.agents.first_mut(), inputs.first_mut())
        {
            let in_place = self.shared.state_in_place;
            let sent = &mut a0.sent;
            if !in_place {
                sent.state = flown.unwrap_or(*s0);
            }
            sent.set_leader_inputs(&li);
            if a0.publishes {
                // The leader's state is the integrator's: checked here, once per stage
                // (its inputs were checked above, its offset is zero).
                a0.sent_finite = if in_place {
                    s0.is_finite()
                } else {
                    a0.sent.is_finite()
                };
                let x0 = if in_place { s0 } else { &a0.sent.state };
                a0.terms = ParentTerms::of(&self.shared.params, x0, &a0.sent);
            }
            *u0 = li.inputs();
            if record {
                a0.cold.delay.push(&a0.sent, epoch, delay);
            }
        }
        if record {
            self.leader_inputs = li;
            self.apply_losses(t, states)?;
            self.advance_integrals(t);
        }
        let ev = Eval {
            record,
            epoch,
            w: self.cur ^ 1,
        };
        for w in self.level_start.windows(2).skip(1) {
            let (a, b) = match *w {
                [a, b] => (a, b),
                _ => continue,
            };
            let (lower, rest) = self.agents.split_at_mut(a);
            let level = rest.get_mut(..b - a).unwrap_or(&mut []);
            let records = self.records.get_mut(a..b).unwrap_or(&mut []);
            if self.link.is_some() || delay > 0 {
                let link: &mut dyn Link<T> = match &mut self.link {
                    Some(link) => &mut **link,
                    None => &mut IdealLink,
                };
                deliver(
                    link,
                    &self.shared.params,
                    (lower, &mut *level),
                    &self.edges,
                    (t, epoch, delay),
                );
            }
            // In node order, the level's inputs are one slice: written in place.
            let slots = inputs.len();
            let out = if self.node_order {
                Some(inputs.get_mut(a..b).ok_or(FormationError::InvalidConfig {
                    field: "inputs",
                    reason: "fewer input slots than vehicles (value: the count)",
                    value: slots as f64,
                })?)
            } else {
                None
            };
            let parents = Parents::Current {
                lower,
                states,
                in_place: self.shared.state_in_place,
            };
            let fleet = Fleet {
                shared: &self.shared,
                edges: &self.edges,
            };
            run_level(
                fleet,
                (level, records),
                parents,
                states,
                ev,
                out,
                self.parallel,
            )?;
        }
        if !self.node_order {
            for ag in self.agents.iter().skip(1) {
                if let Some(u) = inputs.get_mut(ag.node) {
                    *u = ag.cold.inputs;
                }
            }
        }
        if record {
            // Every follower succeeded: the records just written become current.
            self.cur ^= 1;
            self.recorded = true;
        }
        Ok(())
    }
}

/// The link in front of a level's followers: every live edge's message, as the parent
/// publishes it `k` periods late, goes through `link` into the child's inbox (called
/// sequentially, in level order).
fn deliver<T: RealField + Copy>(
    link: &mut dyn Link<T>,
    params: &vtol_dynamics::VehicleParams<T>,
    (lower, level): (&[Agent<T>], &mut [Agent<T>]),
    edges: &Edges<T>,
    (t, epoch, delay): (T, u64, usize),
) {
    for ag in level.iter_mut() {
        let slots = edges.parent.get(ag.e0..ag.e0 + ag.np).unwrap_or(&[]);
        let cold = &mut *ag.cold;
        for (k, (&ps, dst)) in slots.iter().zip(cold.inbox.iter_mut()).enumerate() {
            if cold.dropped.get(k) == Some(&true) {
                continue;
            }
            if let Some(src) = lower.get(ps) {
                link.transmit(
                    t,
                    ag.node,
                    src.node,
                    src.published(epoch, delay),
                    &mut dst.sent,
                );
                dst.refresh(params);
            }
        }
    }
}

/// Evaluates the followers of one hierarchy level; their parents (in `parents`) are
/// done. Each follower's inputs go to `out` (aligned with `level`) if given, else to
/// `Cold::inputs`. In parallel mode the level is split into disjoint chunks; on error
/// the level is re-run sequentially so the error reported is the first in level order,
/// as without `parallel`.
fn run_level<T: RealField + Copy, L: TrackingLaw<T> + Sync>(
    fleet: Fleet<'_, T, L>,
    (level, records): (&mut [Agent<T>], &mut [Records<T>]),
    parents: Parents<'_, T>,
    states: &[VehicleState<T>],
    ev: Eval,
    mut out: Option<&mut [Inputs<T>]>,
    parallel: bool,
) -> Result<(), FormationError> {
    let eval = |ag: &mut Agent<T>, rec: &mut Records<T>| {
        let Some(truth) = states.get(ag.node) else {
            return Err(FormationError::InvalidConfig {
                field: "states",
                reason: "too few states for the graph (value: the follower)",
                value: ag.node as f64,
            });
        };
        ag.evaluate(rec, fleet, parents, truth, ev)
    };
    #[cfg(feature = "parallel")]
    if parallel && level.len() >= 2 * PARALLEL_MIN_CHUNK {
        use rayon::prelude::*;
        let ok = match out.as_deref_mut() {
            Some(out) => level
                .par_iter_mut()
                .zip(records.par_iter_mut())
                .zip(out.par_iter_mut())
                .with_min_len(PARALLEL_MIN_CHUNK)
                .try_for_each(|((ag, rec), u)| eval(ag, rec).map(|x| *u = x))
                .is_ok(),
            None => level
                .par_iter_mut()
                .zip(records.par_iter_mut())
                .with_min_len(PARALLEL_MIN_CHUNK)
                .try_for_each(|(ag, rec)| eval(ag, rec).map(|x| ag.cold.inputs = x))
                .is_ok(),
        };
        if ok {
            return Ok(());
        }
    }
    #[cfg(not(feature = "parallel"))]
    let _ = parallel;
    // Through a reborrow, so that `out` is used mutably with and without `parallel`.
    match &mut out {
        Some(out) => {
            for ((ag, rec), u) in level.iter_mut().zip(records.iter_mut()).zip(out.iter_mut()) {
                *u = eval(ag, rec)?;
            }
        }
        None => {
            for (ag, rec) in level.iter_mut().zip(records.iter_mut()) {
                ag.cold.inputs = eval(ag, rec)?;
            }
        }
    }
    Ok(())
}
