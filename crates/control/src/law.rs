//! The single-vehicle tracking law as a trait: what a follower (Algorithm 1, step 7), a
//! simulator or a flight loop calls, whatever law sits behind it.

use nalgebra::RealField;
use vtol_dynamics::{VehicleParams, VehicleState};

use crate::controller::{Controller, LawOutput};
use crate::error::ControlError;
use crate::heading::HeadingState;
use crate::reference::TrackingReference;

/// A tracking law for one under-actuated VTOL vehicle: from the measured state and a
/// [`TrackingReference`] to the inputs `(f, τ)` the vehicle flies and the commanded
/// thrust's rates `ḟ`, `f̈` its children need (a parent publishes them, Section IV).
///
/// Implemented by the paper's law ([`Controller`], eqs. (11)–(17)); other laws (baselines)
/// implement it too, so that a formation or a comparison can swap them without changing
/// anything else.
///
/// ```
/// use nalgebra::{Rotation3, Vector3};
/// use vtol_control::{Controller, Gains, TrackingLaw, TrackingReference};
/// use vtol_dynamics::{VehicleParams, VehicleState};
///
/// fn hover_thrust<L: TrackingLaw<f64>>(law: &L) -> f64 {
///     let params = *law.params();
///     let reference =
///         TrackingReference::set_point(&params, Vector3::zeros(), Rotation3::identity()).unwrap();
///     let state = VehicleState::at_rest(Vector3::zeros(), Rotation3::identity());
///     law.evaluate_law(&state, &reference).unwrap().inputs.thrust
/// }
///
/// let params = VehicleParams::paper();
/// let law = Controller::set_point(params, Gains::paper()).unwrap();
/// // At the set point the law hovers: f = m g (12).
/// assert!((hover_thrust(&law) - params.mass() * params.gravity()).abs() < 1e-12);
/// ```
pub trait TrackingLaw<T: RealField + Copy> {
    /// The vehicle the law is built for.
    fn params(&self) -> &VehicleParams<T>;

    /// One evaluation: `(f, τ)` with `ḟ`, `f̈` for `state` tracking `reference`.
    ///
    /// # Errors
    /// A [`ControlError`] when an input is not finite or the law is not defined there
    /// (each law documents its own domain).
    fn evaluate_law(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Result<LawOutput<T>, ControlError>;

    /// The heading reference to fly next, from the one flown last (`prev`): the hybrid
    /// selection of [`crate::heading`] for a law that has one; a law without a hybrid
    /// heading keeps `prev` (the default).
    ///
    /// # Errors
    /// As [`TrackingLaw::evaluate_law`].
    #[inline]
    fn select_heading(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        prev: HeadingState,
    ) -> Result<HeadingState, ControlError> {
        let _ = (state, reference);
        Ok(prev)
    }

    /// [`TrackingLaw::evaluate_law`] with the heading reference `heading` held by the
    /// caller (one [`HeadingState`] per vehicle). The default ignores it.
    ///
    /// # Errors
    /// As [`TrackingLaw::evaluate_law`].
    #[inline]
    fn evaluate_law_with(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
    ) -> Result<LawOutput<T>, ControlError> {
        let _ = heading;
        self.evaluate_law(state, reference)
    }
}

impl<T: RealField + Copy> TrackingLaw<T> for Controller<T> {
    #[inline]
    fn params(&self) -> &VehicleParams<T> {
        Controller::params(self)
    }

    #[inline]
    fn evaluate_law(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
    ) -> Result<LawOutput<T>, ControlError> {
        Controller::evaluate_law(self, state, reference)
    }

    #[inline]
    fn select_heading(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        prev: HeadingState,
    ) -> Result<HeadingState, ControlError> {
        Controller::select_heading(self, state, reference, prev)
    }

    #[inline]
    fn evaluate_law_with(
        &self,
        state: &VehicleState<T>,
        reference: &TrackingReference<T>,
        heading: HeadingState,
    ) -> Result<LawOutput<T>, ControlError> {
        Controller::evaluate_law_with(self, state, reference, heading)
    }
}
