//! Algorithm 1 for one follower of the formation, steps 1–7, and what it publishes: the
//! scheduler ([`crate::schedule`], [`crate::depth_first`]) calls [`Agent::evaluate`] for
//! every follower once its parents are done.

use nalgebra::RealField;
use vtol_control::{
    ControlOutput, Controller, HeadingState, LawOutput, TrackingLaw, TrackingReference,
};
use vtol_dynamics::{Inputs, VehicleState};

use crate::agent::{Agent, Edges, Shared};
use crate::error::FormationError;
use crate::faults::NoiseSample;
use crate::parents::{LiveEdges, Parents, read_virtual_leader};
use crate::records::{Record, Records, current};
use crate::virtual_leader::ParentTerms;

/// What all followers of one evaluation share: the fleet's settings and law, and the
/// edge table.
pub(crate) struct Fleet<'a, T: RealField + Copy, L> {
    pub(crate) shared: &'a Shared<T, L>,
    pub(crate) edges: &'a Edges<T>,
}

impl<T: RealField + Copy, L> Clone for Fleet<'_, T, L> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T: RealField + Copy, L> Copy for Fleet<'_, T, L> {}

/// Which evaluation this is: `record` marks the first of control period `epoch` (noise
/// is drawn, messages enter the delay line, the law's outputs are kept in `rec[w]`).
#[derive(Clone, Copy)]
pub(crate) struct Eval {
    pub(crate) record: bool,
    pub(crate) epoch: u64,
    pub(crate) w: usize,
}

impl<T: RealField + Copy> Agent<T> {
    /// Algorithm 1 for this follower (all parents already evaluated), from its true state
    /// `truth`; returns what the plant gets.
    ///
    /// - Steps 1–2: its parents' messages on its live edges (where `parents` says, or its
    ///   inbox when a link stands in front), the virtual leader (26)–(32) and its
    ///   tracking reference with the offset `d_i0` ([`Agent::reference`]; an orphan
    ///   flies its hold instead).
    /// - Steps 3–7: the single-vehicle law on the measured state: `F_i` (33), `f_i`
    ///   (34), `R_c^i` (35), `ω_c^i`, `ω̇_c^i`, `τ_i` (36).
    ///
    /// Then the follower publishes its message for its children ([`Agent::publish`]),
    /// its inputs go through the rotor limits, if any ([`Agent::actuate`]), and a
    /// recording evaluation keeps what the accessors show ([`Agent::record`]).
    #[inline(always)]
    pub(crate) fn evaluate<L: TrackingLaw<T>>(
        &mut self,
        rec: &mut Records<T>,
        fleet: Fleet<'_, T, L>,
        parents: Parents<'_, T>,
        truth: &VehicleState<T>,
        ev: Eval,
    ) -> Result<Inputs<T>, FormationError> {
        let sh = fleet.shared;
        let noisy;
        let measured = match self.measure(sh, truth, ev) {
            Some(m) => {
                noisy = m;
                &noisy
            }
            None => truth,
        };
        let reference = self.reference(rec, fleet, parents, ev)?;
        let reference =
            self.compensate(&sh.compensation, &sh.params, measured, reference, ev.record);
        if ev.record {
            self.heading = self.select_heading(rec, sh, measured, &reference, ev)?;
        }
        let law = sh
            .law_of(self.node)
            .evaluate_law_with(measured, &reference, self.heading)
            .map_err(|e| FormationError::control(self.node, e))?;
        self.publish(sh, measured, &law);
        let inputs = self.actuate(sh, &law, ev)?;
        if ev.record {
            self.record(rec, measured, &law, ev, sh.delay);
        }
        Ok(inputs)
    }

    /// The heading logic state for this control period: the law's selection
    /// ([`TrackingLaw::select_heading`]) from the last good recorded one (a failed
    /// evaluation is not remembered), on the measured state and this period's reference.
    #[inline(always)]
    fn select_heading<L: TrackingLaw<T>>(
        &self,
        rec: &Records<T>,
        sh: &Shared<T, L>,
        measured: &VehicleState<T>,
        reference: &TrackingReference<T>,
        ev: Eval,
    ) -> Result<HeadingState, FormationError> {
        let prev = rec.get(ev.w ^ 1).map_or(self.heading, |r| r.heading);
        sh.law_of(self.node)
            .select_heading(measured, reference, prev)
            .map_err(|e| FormationError::control(self.node, e))
    }

    /// The state the law sees: `truth` with this period's sensor noise, if any (`None`:
    /// `truth` itself). A recording evaluation draws the noise.
    #[inline(always)]
    fn measure<L>(
        &mut self,
        sh: &Shared<T, L>,
        truth: &VehicleState<T>,
        ev: Eval,
    ) -> Option<VehicleState<T>> {
        let noise = sh.noise.as_ref()?;
        if ev.record {
            self.cold.noise = NoiseSample::draw(noise, sh.seed, self.node, ev.epoch);
        }
        Some(self.cold.noise.measure(truth))
    }

    /// Steps 1–2: the tracking reference from the virtual leader of the parents'
    /// messages, or an orphan's hold. A recording evaluation keeps the virtual leader
    /// (an orphan its last one).
    #[inline(always)]
    fn reference<L>(
        &self,
        rec: &mut Records<T>,
        fleet: Fleet<'_, T, L>,
        parents: Parents<'_, T>,
        ev: Eval,
    ) -> Result<TrackingReference<T>, FormationError> {
        if self.orphan
            && let Some(held) = self.cold.held
        {
            if ev.record {
                let last = rec.get(ev.w ^ 1).map(|r| r.vl);
                if let (Some(r), Some(vl)) = (rec.get_mut(ev.w), last) {
                    r.vl = vl;
                }
            }
            return Ok(held);
        }
        let i = self.node;
        let Some((slots, lambda, gamma)) = self.row(fleet.edges) else {
            return Err(FormationError::InvalidConfig {
                field: "graph",
                reason: "edge table out of range (value: the follower)",
                value: i as f64,
            });
        };
        let cold = &*self.cold;
        let live = if self.degraded {
            LiveEdges {
                slots,
                live: Some(&cold.act_edge),
                lambda: &cold.act_lambda,
                gamma: &cold.act_gamma,
            }
        } else {
            LiveEdges {
                slots,
                live: None,
                lambda,
                gamma,
            }
        };
        let parents = if cold.inbox.is_empty() {
            parents
        } else {
            Parents::Inbox(&cold.inbox)
        };
        let sh = fleet.shared;
        // Read in place: the virtual leader is large, and moving it out of the `Result`
        // (`map_err`, `?`) copies it.
        let vl = read_virtual_leader(&sh.params, sh.kinematics, parents, live);
        let vl = match &vl {
            Ok(vl) => vl,
            Err(source) => {
                return Err(FormationError::VirtualLeader {
                    follower: i,
                    source: source.clone(),
                });
            }
        };
        let floored;
        let vl = match &sh.thrust_floor {
            Some(floor) => {
                floored = floor.apply(vl, sh.params.mass());
                &floored
            }
            None => vl,
        };
        if ev.record
            && let Some(r) = rec.get_mut(ev.w)
        {
            r.vl = *vl;
        }
        Ok(vl.reference(&self.sent.offset))
    }

    /// What the children read: the measured state (unless they read it in place), the
    /// law's `f`, `ḟ`, `f̈`, `τ` and their terms. Only children read it (a leaf's `sent`
    /// is never read).
    #[inline(always)]
    fn publish<L>(&mut self, sh: &Shared<T, L>, measured: &VehicleState<T>, law: &LawOutput<T>) {
        if !self.publishes {
            return;
        }
        if !sh.state_in_place {
            self.sent.state = *measured;
        }
        self.sent.set_law_output(law);
        // Finite: the law refuses a non-finite state and output, and the offset was
        // checked at construction.
        self.sent_finite = true;
        self.terms = ParentTerms::of(&sh.params, measured, &self.sent);
    }

    /// The plant's inputs: the law's, or what the rotor limits allow of them.
    #[inline(always)]
    fn actuate<L>(
        &mut self,
        sh: &Shared<T, L>,
        law: &LawOutput<T>,
        ev: Eval,
    ) -> Result<Inputs<T>, FormationError> {
        let Some(mixer) = &sh.mixer else {
            return Ok(law.inputs);
        };
        let (applied, saturated) =
            mixer
                .apply(&law.inputs)
                .map_err(|source| FormationError::Dynamics {
                    vehicle: Some(self.node),
                    source,
                })?;
        if ev.record {
            self.cold.status.saturated = saturated;
            self.cold.status.saturated_periods += u64::from(saturated);
        }
        Ok(applied)
    }

    /// Keeps the measured state and the law's output for the accessors, and the message
    /// in the delay line.
    #[inline(always)]
    fn record(
        &mut self,
        rec: &mut Records<T>,
        measured: &VehicleState<T>,
        law: &LawOutput<T>,
        ev: Eval,
        delay: usize,
    ) {
        if let Some(r) = rec.get_mut(ev.w) {
            r.measured = *measured;
            r.law = *law;
            r.held = self.orphan && self.cold.held.is_some();
            r.heading = self.heading;
        }
        self.cold.delay.push(&self.sent, ev.epoch, delay);
    }

    /// The full control output of the last recorded evaluation, with the diagnostics:
    /// the controller on the recorded measured state and reference (the hold of an
    /// orphan, else the recorded virtual leader's) with the recorded heading state, bit for
    /// bit the law that ran.
    pub(crate) fn recorded_output(
        &self,
        rec: &Records<T>,
        sh: &Shared<T, Controller<T>>,
        cur: usize,
    ) -> Result<ControlOutput<T>, FormationError> {
        let rec = current(rec, cur);
        let reference = self.recorded_reference(rec, sh);
        sh.law_of(self.node)
            .evaluate_with(&rec.measured, &reference, rec.heading)
            .map_err(|e| FormationError::control(self.node, e))
    }

    /// The reference of the recorded evaluation `rec`: the hold of an orphan, else the
    /// recorded virtual leader's (32), with the follower's compensation applied, as it ran.
    pub(crate) fn recorded_reference<L>(
        &self,
        rec: &Record<T>,
        sh: &Shared<T, L>,
    ) -> TrackingReference<T> {
        let reference = match (rec.held, self.cold.held) {
            (true, Some(held)) => held,
            _ => rec.vl.reference(&self.sent.offset),
        };
        crate::compensation::compensated(
            &sh.compensation,
            &sh.params,
            &self.cold.integral.z,
            &rec.measured,
            reference,
        )
    }
}
