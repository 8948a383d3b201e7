//! One type for either tracking law, so that a formation can fly a different law per
//! follower: [`AnyLaw`] forwards every [`TrackingLaw`] method to the law it holds.

use nalgebra::RealField;
use vtol_dynamics::{VehicleParams, VehicleState};

use crate::controller::{ControlOutput, Controller, LawOutput};
use crate::error::ControlError;
use crate::heading::HeadingState;
use crate::law::TrackingLaw;
use crate::lee::{LeeController, LeeOutput};
use crate::reference::TrackingReference;

/// The paper's law or the Lee 2010 baseline (either feedback of [`crate::LeeFeedback`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyLaw<T: RealField + Copy> {
    /// Peng, Guo & Geng (2018), eqs. (11)–(17).
    Peng(Controller<T>),
    /// Lee, Leok & McClamroch (2010).
    Lee(LeeController<T>),
}

/// The full output of an [`AnyLaw`] evaluation, with the law's own diagnostics (the two
/// laws' diagnostics differ: `R_c`, `e_E`, `V_p`, `V_R` are the paper's; `R_d`, `e_R`,
/// `e_Ω`, `Ψ` Lee's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyOutput<T: RealField + Copy> {
    /// [`Controller::evaluate`]'s output.
    Peng(ControlOutput<T>),
    /// [`LeeController::evaluate`]'s output.
    Lee(LeeOutput<T>),
}

impl<T: RealField + Copy> AnyOutput<T> {
    /// What the vehicle flies: `(f, τ)`, `ḟ`, `f̈` and the heading-fallback flag (always
    /// `false` for Lee, which has no fallback heading).
    pub fn law(&self) -> LawOutput<T> {
        match self {
            Self::Peng(o) => LawOutput {
                inputs: o.inputs,
                thrust_dot: o.thrust_dot,
                thrust_ddot: o.thrust_ddot,
                heading_fallback: o.diagnostics.heading_fallback,
            },
            Self::Lee(o) => o.law(),
        }
    }
}

impl<T: RealField + Copy> AnyLaw<T> {
    /// The full output with diagnostics ([`Controller::evaluate`] or
    /// [`LeeController::evaluate`]).
    ///
    /// # Errors
    /// The held law's.
    pub fn evaluate(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Result<AnyOutput<T>, ControlError> {
        match self {
            Self::Peng(c) => c.evaluate(state, reference).map(AnyOutput::Peng),
            Self::Lee(c) => c.evaluate(state, reference).map(AnyOutput::Lee),
        }
    }

    /// [`AnyLaw::evaluate`] with the hybrid heading's state held by the caller (ignored by
    /// Lee).
    ///
    /// # Errors
    /// The held law's.
    pub fn evaluate_with(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
    ) -> Result<AnyOutput<T>, ControlError> {
        match self {
            Self::Peng(c) => c
                .evaluate_with(state, reference, heading)
                .map(AnyOutput::Peng),
            Self::Lee(c) => c.evaluate(state, reference).map(AnyOutput::Lee),
        }
    }

    /// The scenario name of the law: `"peng2018"` or `"lee2010"`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Peng(_) => "peng2018",
            Self::Lee(_) => "lee2010",
        }
    }
}

impl<T: RealField + Copy> From<Controller<T>> for AnyLaw<T> {
    fn from(c: Controller<T>) -> Self {
        Self::Peng(c)
    }
}

impl<T: RealField + Copy> From<LeeController<T>> for AnyLaw<T> {
    fn from(c: LeeController<T>) -> Self {
        Self::Lee(c)
    }
}

impl<T: RealField + Copy> TrackingLaw<T> for AnyLaw<T> {
    #[inline]
    fn params(&self) -> &VehicleParams<T> {
        match self {
            Self::Peng(c) => TrackingLaw::params(c),
            Self::Lee(c) => TrackingLaw::params(c),
        }
    }

    #[inline]
    fn evaluate_law(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Result<LawOutput<T>, ControlError> {
        match self {
            Self::Peng(c) => TrackingLaw::evaluate_law(c, state, reference),
            Self::Lee(c) => TrackingLaw::evaluate_law(c, state, reference),
        }
    }

    #[inline]
    fn select_heading(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        prev: HeadingState,
    ) -> Result<HeadingState, ControlError> {
        match self {
            Self::Peng(c) => TrackingLaw::select_heading(c, state, reference, prev),
            Self::Lee(c) => TrackingLaw::select_heading(c, state, reference, prev),
        }
    }

    #[inline]
    fn evaluate_law_with(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
    ) -> Result<LawOutput<T>, ControlError> {
        match self {
            Self::Peng(c) => TrackingLaw::evaluate_law_with(c, state, reference, heading),
            Self::Lee(c) => TrackingLaw::evaluate_law_with(c, state, reference, heading),
        }
    }
}
