//! Stepping many coupled vehicles at once (a formation): at every stage, the inputs of all
//! vehicles are computed from all stage states, so followers see their parents' stage
//! states exactly as a single big ODE would.

use alloc::vec;
use alloc::vec::Vec;
use core::convert::Infallible;

use nalgebra::{RealField, Rotation3, Vector3};

use super::{
    Laws, Method, Scratch, StageJob, Tangent, Weights, check_dt, check_inputs, check_state,
    check_t, finish, first_bad_end, no_force, run_stages,
};
use crate::error::{DynamicsError, StepError};
use crate::model::{Inputs, VehicleParams, VehicleState};

/// A fixed-step integrator for `n` coupled vehicles whose buffers are allocated once, in
/// [`MultiStepper::new`]; stepping does not allocate.
#[derive(Debug, Clone)]
pub struct MultiStepper<T: RealField + Copy> {
    ks: Vec<[Tangent<T>; 4]>,
    stage: Vec<VehicleState<T>>,
    inputs: Vec<Inputs<T>>,
    /// Run the per-vehicle stage arithmetic on rayon's pool (feature `parallel`).
    parallel: bool,
}

impl<T: RealField + Copy> MultiStepper<T> {
    /// A stepper for `n` vehicles.
    ///
    /// ```
    /// use vtol_dynamics::MultiStepper;
    ///
    /// let stepper = MultiStepper::<f64>::new(3);
    /// assert_eq!(stepper.len(), 3);
    /// ```
    #[must_use]
    pub fn new(n: usize) -> Self {
        let rest = VehicleState::at_rest(Vector3::zeros(), Rotation3::identity());
        let zero = Inputs {
            thrust: T::zero(),
            torque: Vector3::zeros(),
        };
        Self {
            ks: vec![[Tangent::zeros(); 4]; n],
            stage: vec![rest; n],
            inputs: vec![zero; n],
            parallel: false,
        }
    }

    /// With `on`, [`MultiStepper::step`] computes the vehicles' stage states and rates in
    /// parallel (rayon's global pool). Each vehicle's arithmetic is unchanged, so results
    /// are bit-identical to the sequential path. [`MultiStepper::with_force`] stays
    /// sequential (its force closure is `FnMut`).
    #[cfg(feature = "parallel")]
    pub fn set_parallel(&mut self, on: bool) {
        self.parallel = on;
    }

    /// Whether the stage arithmetic runs in parallel.
    #[must_use]
    pub fn parallel(&self) -> bool {
        self.parallel
    }

    /// The number of vehicles `n`.
    #[must_use]
    pub fn len(&self) -> usize {
        self.stage.len()
    }

    /// True when built for zero vehicles.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.stage.is_empty()
    }

    fn check_len(&self, what: &'static str, found: usize) -> Result<(), DynamicsError> {
        if found == self.len() {
            Ok(())
        } else {
            Err(DynamicsError::LengthMismatch {
                what,
                expected: self.len(),
                found,
            })
        }
    }

    /// Advances all `states` from `t` to `t + dt` with `method`. At every stage,
    /// `inputs(t_stage, stage_states, out)` must write every vehicle's inputs into `out`
    /// (which holds the previous stage's values). On error `states` is left unchanged.
    ///
    /// # Errors
    /// Slice lengths ≠ `n`, `dt ≤ 0` or non-finite, non-finite `t`, states or
    /// inputs (naming the vehicle), a stage attitude increment `‖Θ‖ ≥ π`
    /// ([`DynamicsError::StepTooLarge`] naming the lowest such vehicle, the same with
    /// and without `parallel`: reduce `dt`), and the input function's own errors.
    ///
    /// ```
    /// use vtol_dynamics::{Inputs, Method, MultiStepper, VehicleParams, VehicleState};
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = [VehicleParams::<f64>::paper(); 2];
    /// let mut states = [
    ///     VehicleState::at_rest(Vector3::zeros(), Rotation3::identity()),
    ///     VehicleState::at_rest(Vector3::new(5.0, 0.0, 0.0), Rotation3::identity()),
    /// ];
    /// let mut stepper = MultiStepper::new(2);
    /// // Vehicle 0 hovers, vehicle 1 falls freely (no allocation per step).
    /// stepper
    ///     .step(Method::Rk4, &params, &mut states, 0.0, 0.1, |_t, _stage, out| {
    ///         out[0] = Inputs { thrust: 43.4, torque: Vector3::zeros() };
    ///         out[1] = Inputs { thrust: 0.0, torque: Vector3::zeros() };
    ///         Ok::<_, core::convert::Infallible>(())
    ///     })
    ///     .unwrap();
    /// assert!(states[0].position.norm() < 1e-14);
    /// assert!((states[1].position.z - 0.05).abs() < 1e-14);
    /// ```
    pub fn step<E, C>(
        &mut self,
        method: Method,
        params: &[VehicleParams<T>],
        states: &mut [VehicleState<T>],
        t: T,
        dt: T,
        mut inputs: C,
    ) -> Result<(), StepError<E>>
    where
        C: FnMut(T, &[VehicleState<T>], &mut [Inputs<T>]) -> Result<(), E>,
    {
        let laws = Laws {
            control: &mut inputs,
            force: &mut no_force,
            parallel: self.parallel,
        };
        self.advance(method, params, states, (t, dt), laws)
    }

    /// This stepper with an external inertial force on every vehicle's centre of mass
    /// (wind, a tether, …): [`WithForce::step`] is [`MultiStepper::step`] where, at every
    /// stage, vehicle `i`'s translational dynamics use `vtol_dynamics::rhs_with_force` with
    /// `force(t_stage, i, stage_state)` (N). The force must be a smooth function of time
    /// and state for the method's order to hold.
    ///
    /// ```
    /// use vtol_dynamics::{Inputs, Method, MultiStepper, VehicleParams, VehicleState};
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = [VehicleParams::<f64>::paper()];
    /// let mut states = [VehicleState::at_rest(Vector3::zeros(), Rotation3::identity())];
    /// let mut stepper = MultiStepper::new(1);
    /// // No thrust, and a force m g upwards (z down): the vehicle stays where it is.
    /// let up = Vector3::new(0.0, 0.0, -params[0].mass() * params[0].gravity());
    /// stepper
    ///     .with_force(|_t, _i, _x: &VehicleState<f64>| up)
    ///     .step(Method::Rk4, &params, &mut states, 0.0, 0.1, |_t, _stage, out| {
    ///         out[0] = Inputs { thrust: 0.0, torque: Vector3::zeros() };
    ///         Ok::<_, core::convert::Infallible>(())
    ///     })
    ///     .unwrap();
    /// assert!(states[0].position.norm() < 1e-15);
    /// ```
    pub fn with_force<F>(&mut self, force: F) -> WithForce<'_, T, F>
    where
        F: FnMut(T, usize, &VehicleState<T>) -> Vector3<T>,
    {
        WithForce {
            stepper: self,
            force,
        }
    }

    /// The common step: lengths and start checked, the stages run, the end states
    /// committed only if all are acceptable; from `t` to `t + dt`.
    fn advance<E, C, F>(
        &mut self,
        method: Method,
        params: &[VehicleParams<T>],
        states: &mut [VehicleState<T>],
        (t, dt): (T, T),
        laws: Laws<'_, C, F>,
    ) -> Result<(), StepError<E>>
    where
        C: FnMut(T, &[VehicleState<T>], &mut [Inputs<T>]) -> Result<(), E>,
        F: FnMut(T, usize, &VehicleState<T>) -> Option<Vector3<T>>,
    {
        self.check_len("params", params.len())?;
        self.check_len("states", states.len())?;
        check_dt(dt)?;
        check_t(t)?;
        for (vehicle, s) in states.iter().enumerate() {
            check_state(s).map_err(|what| DynamicsError::VehicleNonFinite { vehicle, what })?;
        }
        let tab = method.tableau();
        #[cfg(feature = "parallel")]
        let parallel = laws.parallel;
        let job = StageJob {
            tab,
            params,
            start: states,
            t,
            dt,
        };
        let scratch = Scratch {
            ks: &mut self.ks,
            stage: &mut self.stage,
            inputs: &mut self.inputs,
        };
        run_stages(&job, scratch, laws)?;
        // Final combination into the stage buffer; commit only if every vehicle's `Θ` fits
        // and its end state is finite (the first offender is searched for on failure).
        let hb = Weights::new(&tab.b, tab.stages, dt);
        #[cfg(feature = "parallel")]
        let ok = if parallel && self.stage.len() >= super::PARALLEL_MIN_VEHICLES {
            use rayon::prelude::*;
            self.stage
                .par_iter_mut()
                .zip(states.par_iter())
                .zip(self.ks.par_iter())
                .with_min_len(super::PARALLEL_MIN_VEHICLES / 2)
                .map(|((st, x0), ki)| finish(&hb, x0, ki, st))
                .reduce(|| true, |a, b| a & b)
        } else {
            self.finish_sequential(&hb, states)
        };
        #[cfg(not(feature = "parallel"))]
        let ok = self.finish_sequential(&hb, states);
        if !ok {
            first_bad_end(&hb, &self.stage, &self.ks, dt)?;
        }
        states.copy_from_slice(&self.stage);
        Ok(())
    }

    /// The end states into the stage buffer, sequentially; whether all are acceptable.
    #[inline(always)]
    fn finish_sequential(&mut self, hb: &Weights<T, 4>, states: &[VehicleState<T>]) -> bool {
        let mut ok = true;
        for ((st, x0), ki) in self.stage.iter_mut().zip(states).zip(&self.ks) {
            ok &= finish(hb, x0, ki, st);
        }
        ok
    }

    /// Advances all `states` by `dt` with `inputs[i]` held constant for vehicle `i`
    /// (zero-order hold).
    ///
    /// # Errors
    /// As [`MultiStepper::step`]: slice lengths ≠ `n`, an invalid `dt`, non-finite states
    /// or inputs, a stage increment `‖Θ‖ ≥ π`.
    ///
    /// ```
    /// use vtol_dynamics::{Inputs, Method, MultiStepper, VehicleParams, VehicleState};
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let params = [VehicleParams::<f64>::paper()];
    /// let mut states = [VehicleState::at_rest(Vector3::zeros(), Rotation3::identity())];
    /// let hover = [Inputs { thrust: 43.4, torque: Vector3::zeros() }];
    /// let mut stepper = MultiStepper::new(1);
    /// stepper.step_zoh(Method::Rk4, &params, &mut states, 0.01, &hover).unwrap();
    /// assert!(states[0].position.norm() < 1e-15);
    /// // Two inputs for a stepper built for one vehicle: a length mismatch.
    /// assert!(stepper.step_zoh(Method::Rk4, &params, &mut states, 0.01, &[hover[0]; 2]).is_err());
    /// ```
    pub fn step_zoh(
        &mut self,
        method: Method,
        params: &[VehicleParams<T>],
        states: &mut [VehicleState<T>],
        dt: T,
        inputs: &[Inputs<T>],
    ) -> Result<(), DynamicsError> {
        self.check_len("inputs", inputs.len())?;
        for (vehicle, u) in inputs.iter().enumerate() {
            check_inputs(u).map_err(|what| DynamicsError::VehicleNonFinite { vehicle, what })?;
        }
        self.step(
            method,
            params,
            states,
            T::zero(),
            dt,
            |_, _, out: &mut [Inputs<T>]| {
                out.copy_from_slice(inputs);
                Ok::<_, Infallible>(())
            },
        )
        .map_err(DynamicsError::from)
    }
}

/// A [`MultiStepper`] with an external force on every vehicle, from
/// [`MultiStepper::with_force`].
#[derive(Debug)]
pub struct WithForce<'s, T: RealField + Copy, F> {
    stepper: &'s mut MultiStepper<T>,
    force: F,
}

impl<T: RealField + Copy, F> WithForce<'_, T, F>
where
    F: FnMut(T, usize, &VehicleState<T>) -> Vector3<T>,
{
    /// [`MultiStepper::step`] under the force (see [`MultiStepper::with_force`]); always
    /// sequential (the force closure is `FnMut`).
    ///
    /// # Errors
    /// As [`MultiStepper::step`], plus a non-finite force (naming the vehicle).
    pub fn step<E, C>(
        &mut self,
        method: Method,
        params: &[VehicleParams<T>],
        states: &mut [VehicleState<T>],
        t: T,
        dt: T,
        mut inputs: C,
    ) -> Result<(), StepError<E>>
    where
        C: FnMut(T, &[VehicleState<T>], &mut [Inputs<T>]) -> Result<(), E>,
    {
        let force = &mut self.force;
        let mut some = |t: T, i: usize, s: &VehicleState<T>| Some(force(t, i, s));
        let laws = Laws {
            control: &mut inputs,
            force: &mut some,
            parallel: false,
        };
        self.stepper.advance(method, params, states, (t, dt), laws)
    }
}
