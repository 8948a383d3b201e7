//! Lie-group integrators for eq. (1) on SO(3) × ℝ⁹.
//!
//! Runge–Kutta–Munthe-Kaas (RKMK): each step works in exponential coordinates centred at
//! the start attitude, `R = R₀ exp(Θ)`, where the attitude equation `Ṙ = R ω̂` becomes
//! `Θ̇ = J_r⁻¹(Θ) ω` (`vtol_so3::right_jacobian_inv`), an ODE on ℝ³. Together with
//! `(p, v, ω)` this is an ODE on ℝ¹² that any explicit Runge–Kutta tableau integrates with
//! its classical order; the attitude is recovered as `R₀ exp(Θ)`, so `R` is a rotation to
//! machine precision at every stage without re-projection.
//!
//! Steps must keep `‖dt ω‖` well below π (the coordinates are singular at 2π); a step
//! whose result is not finite is reported as an error.

mod adaptive;
#[cfg(feature = "alloc")]
mod multi;
mod tableau;

use core::convert::Infallible;

use nalgebra::{RealField, SVector, Vector3};
use vtol_so3::{all_finite, exp, right_jacobian_inv, to_f64};

use crate::error::{DynamicsError, StepError};
use crate::model::{Inputs, VehicleParams, VehicleState, rhs, rhs_with_force};

pub use adaptive::{AdaptiveSolution, AdaptiveStep, AdaptiveStepper};
#[cfg(feature = "alloc")]
pub use multi::MultiStepper;
use tableau::Tableau;

/// What a non-finite result state is reported as.
pub(crate) const STATE_AFTER_STEP: &str = "state after the step (step too large?)";

/// Local coordinates / their rates on SO(3) × ℝ⁹: `[Θ, p, v, ω]`.
type Tangent<T> = SVector<T, 12>;

/// A fixed-step integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum Method {
    /// Lie–Euler, `R⁺ = R exp(dt ω)` and explicit Euler on `(p, v, ω)`: order 1, one
    /// evaluation per step. The simple baseline.
    LieEuler,
    /// RKMK4: the classical Runge–Kutta tableau in exponential coordinates (see the module
    /// docs): order 4, four evaluations per step.
    #[default]
    Rk4,
}

impl Method {
    /// Order of convergence (global error `O(dt^order)`).
    pub fn order(self) -> u32 {
        match self {
            Method::LieEuler => 1,
            Method::Rk4 => 4,
        }
    }

    /// Right-hand-side (and control) evaluations per step.
    pub fn stages(self) -> usize {
        self.tableau().stages
    }

    fn tableau(self) -> &'static Tableau<4> {
        match self {
            Method::LieEuler => &tableau::EULER,
            Method::Rk4 => &tableau::RK4,
        }
    }
}

#[inline]
fn k<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

/// `Err` with the first non-finite field of `state`.
pub(crate) fn check_state<T: RealField + Copy>(
    state: &VehicleState<T>,
) -> Result<(), &'static str> {
    if !all_finite(&state.position) {
        Err("state.position")
    } else if !all_finite(&state.velocity) {
        Err("state.velocity")
    } else if !all_finite(state.attitude.matrix()) {
        Err("state.attitude")
    } else if !all_finite(&state.angular_velocity) {
        Err("state.angular_velocity")
    } else {
        Ok(())
    }
}

/// `Err` with the first non-finite field of `inputs`.
pub(crate) fn check_inputs<T: RealField + Copy>(inputs: &Inputs<T>) -> Result<(), &'static str> {
    if !inputs.thrust.is_finite() {
        Err("inputs.thrust")
    } else if !all_finite(&inputs.torque) {
        Err("inputs.torque")
    } else {
        Ok(())
    }
}

/// `dt` finite and > 0.
pub(crate) fn check_dt<T: RealField + Copy>(dt: T) -> Result<(), DynamicsError> {
    if dt.is_finite() && dt > T::zero() {
        Ok(())
    } else {
        Err(DynamicsError::InvalidTimeStep { dt: to_f64(dt) })
    }
}

/// `t` finite.
pub(crate) fn check_t<T: RealField + Copy>(t: T) -> Result<(), DynamicsError> {
    if t.is_finite() {
        Ok(())
    } else {
        Err(DynamicsError::InvalidTime { t: to_f64(t) })
    }
}

/// The state at local coordinates `z` (an increment `[Θ, Δp, Δv, Δω]`) around `start`.
#[inline]
fn apply<T: RealField + Copy>(start: &VehicleState<T>, z: &Tangent<T>) -> VehicleState<T> {
    let theta: Vector3<T> = z.fixed_rows::<3>(0).into_owned();
    let attitude = if theta.iter().all(|x| x.is_zero()) {
        start.attitude
    } else {
        start.attitude * exp(&theta)
    };
    VehicleState {
        attitude,
        position: start.position + z.fixed_rows::<3>(3),
        velocity: start.velocity + z.fixed_rows::<3>(6),
        angular_velocity: start.angular_velocity + z.fixed_rows::<3>(9),
    }
}

/// The rate of the local coordinates at `state = start · exp(Θ)`: `[J_r⁻¹(Θ) ω, ṗ, v̇, ω̇]`.
#[inline]
fn tangent<T: RealField + Copy>(
    params: &VehicleParams<T>,
    state: &VehicleState<T>,
    theta: &Vector3<T>,
    inputs: &Inputs<T>,
    force: Option<&Vector3<T>>,
) -> Tangent<T> {
    let d = match force {
        Some(f) => rhs_with_force(params, state, inputs, f),
        None => rhs(params, state, inputs),
    };
    let theta_dot = if theta.iter().all(|x| x.is_zero()) {
        d.body_rate
    } else {
        right_jacobian_inv(theta) * d.body_rate
    };
    let mut out = Tangent::zeros();
    out.fixed_rows_mut::<3>(0).copy_from(&theta_dot);
    out.fixed_rows_mut::<3>(3).copy_from(&d.position_dot);
    out.fixed_rows_mut::<3>(6).copy_from(&d.velocity_dot);
    out.fixed_rows_mut::<3>(9)
        .copy_from(&d.angular_acceleration);
    out
}

/// `dt Σⱼ wⱼ Kⱼ` over the first `stages` entries.
#[inline]
fn combine<T: RealField + Copy, const W: usize>(
    weights: &[f64; W],
    ks: &[Tangent<T>; W],
    stages: usize,
    dt: T,
) -> Tangent<T> {
    let mut z = Tangent::zeros();
    for (w, kj) in weights.iter().zip(ks.iter()).take(stages) {
        if *w != 0.0 {
            z.axpy(dt * k::<T>(*w), kj, T::one());
        }
    }
    z
}

/// No external force: [`run_stages`] then uses the plain [`rhs`].
pub(crate) fn no_force<T: RealField + Copy>(
    _: T,
    _: usize,
    _: &VehicleState<T>,
) -> Option<Vector3<T>> {
    None
}

/// The fewest vehicles for which the parallel stage arithmetic is used (below, a rayon
/// split costs more than the ~0.1–0.2 µs of arithmetic per vehicle it spreads).
#[cfg(feature = "parallel")]
pub(crate) const PARALLEL_MIN_VEHICLES: usize = 128;

/// Runs the stages of `tab` for `n` coupled vehicles. `ks[i]` receives vehicle `i`'s
/// stage rates; `stage` and `inputs` are scratch of length `n`. `force(t, i, state)` is
/// an optional external force on vehicle `i` (`None`: the plain [`rhs`]). The caller has
/// checked `dt`, `t`, the start states and all slice lengths.
#[allow(clippy::too_many_arguments)]
fn run_stages<T, E, C, F, const W: usize>(
    tab: &Tableau<W>,
    params: &[VehicleParams<T>],
    start: &[VehicleState<T>],
    t: T,
    dt: T,
    ks: &mut [[Tangent<T>; W]],
    stage: &mut [VehicleState<T>],
    inputs: &mut [Inputs<T>],
    control: &mut C,
    force: &mut F,
    parallel: bool,
) -> Result<(), StepError<E>>
where
    T: RealField + Copy,
    C: FnMut(T, &[VehicleState<T>], &mut [Inputs<T>]) -> Result<(), E>,
    F: FnMut(T, usize, &VehicleState<T>) -> Option<Vector3<T>>,
{
    #[cfg(feature = "parallel")]
    let parallel = parallel && stage.len() >= PARALLEL_MIN_VEHICLES;
    #[cfg(not(feature = "parallel"))]
    let _ = parallel;
    for s in 0..tab.stages {
        let (row, cs) = (&tab.a[s], tab.c[s]);
        #[cfg(feature = "parallel")]
        if parallel {
            use rayon::prelude::*;
            stage
                .par_iter_mut()
                .zip(start.par_iter())
                .zip(ks.par_iter())
                .with_min_len(PARALLEL_MIN_VEHICLES / 2)
                .for_each(|((st, x0), ki)| *st = apply(x0, &combine(row, ki, s, dt)));
        }
        if !parallel {
            for ((st, x0), ki) in stage.iter_mut().zip(start).zip(ks.iter()) {
                *st = apply(x0, &combine(row, ki, s, dt));
            }
        }
        let ts = t + dt * k::<T>(cs);
        control(ts, stage, inputs).map_err(StepError::Control)?;
        for (i, u) in inputs.iter().enumerate() {
            check_inputs(u).map_err(|what| DynamicsError::VehicleNonFinite { vehicle: i, what })?;
        }
        // The rates; only the plain `step` (no force closure) asks for `parallel`.
        #[cfg(feature = "parallel")]
        if parallel {
            use rayon::prelude::*;
            ks.par_iter_mut()
                .zip(params.par_iter())
                .zip(stage.par_iter())
                .zip(inputs.par_iter())
                .with_min_len(PARALLEL_MIN_VEHICLES / 2)
                .for_each(|(((ki, p), st), u)| {
                    let theta: Vector3<T> = combine(row, ki, s, dt).fixed_rows::<3>(0).into_owned();
                    ki[s] = tangent(p, st, &theta, u, None);
                });
            continue;
        }
        for (i, (((ki, p), st), u)) in ks
            .iter_mut()
            .zip(params)
            .zip(stage.iter())
            .zip(inputs.iter())
            .enumerate()
        {
            // Θ of this stage again (cheaper than a scratch buffer per vehicle).
            let theta: Vector3<T> = combine(row, ki, s, dt).fixed_rows::<3>(0).into_owned();
            let f = force(ts, i, st);
            if let Some(f) = &f
                && !all_finite(f)
            {
                return Err(StepError::Dynamics(DynamicsError::VehicleNonFinite {
                    vehicle: i,
                    what: "external force",
                }));
            }
            ki[s] = tangent(p, st, &theta, u, f.as_ref());
        }
    }
    Ok(())
}

/// A trial step: the new state and the stage rates.
type Trial<T, const W: usize> = (VehicleState<T>, [Tangent<T>; W]);

/// One step of one vehicle, in local coordinates: returns the new state (not yet checked
/// for finiteness) and the stage rates (for error estimates).
fn single<T, E, C, const W: usize>(
    tab: &Tableau<W>,
    params: &VehicleParams<T>,
    state: &VehicleState<T>,
    t: T,
    dt: T,
    control: &mut C,
) -> Result<Trial<T, W>, StepError<E>>
where
    T: RealField + Copy,
    C: FnMut(T, &VehicleState<T>) -> Result<Inputs<T>, E>,
{
    check_dt(dt)?;
    check_t(t)?;
    check_state(state).map_err(|what| DynamicsError::NonFinite { what })?;
    let mut ks = [[Tangent::zeros(); W]];
    let mut stage = [*state];
    let mut inputs = [Inputs {
        thrust: T::zero(),
        torque: Vector3::zeros(),
    }];
    let mut multi = |t: T, s: &[VehicleState<T>], u: &mut [Inputs<T>]| {
        if let (Some(s), Some(u)) = (s.first(), u.first_mut()) {
            *u = control(t, s)?;
        }
        Ok(())
    };
    run_stages(
        tab,
        core::slice::from_ref(params),
        core::slice::from_ref(state),
        t,
        dt,
        &mut ks,
        &mut stage,
        &mut inputs,
        &mut multi,
        &mut no_force,
        false,
    )
    .map_err(|e| match e {
        StepError::Dynamics(DynamicsError::VehicleNonFinite { what, .. }) => {
            StepError::Dynamics(DynamicsError::NonFinite { what })
        }
        other => other,
    })?;
    let [ks] = ks;
    Ok((apply(state, &combine(&tab.b, &ks, tab.stages, dt)), ks))
}

/// One step of `method` from `(t, state)` to `t + dt`, with the inputs given by the
/// control law `control(t, state)` evaluated at every stage (continuous-time control, as
/// in the paper's analysis).
///
/// Errors: `dt ≤ 0` or non-finite, non-finite `t` or state, non-finite inputs returned
/// by `control` (all `StepError::Dynamics`), and `control`'s own errors
/// (`StepError::Control`).
pub fn step<T, E, C>(
    method: Method,
    params: &VehicleParams<T>,
    state: &VehicleState<T>,
    t: T,
    dt: T,
    mut control: C,
) -> Result<VehicleState<T>, StepError<E>>
where
    T: RealField + Copy,
    C: FnMut(T, &VehicleState<T>) -> Result<Inputs<T>, E>,
{
    let (next, _) = single(method.tableau(), params, state, t, dt, &mut control)?;
    check_state(&next).map_err(|_| DynamicsError::NonFinite {
        what: STATE_AFTER_STEP,
    })?;
    Ok(next)
}

/// One step of `method` with `inputs` held constant over the step (zero-order hold:
/// digital control at its own rate).
pub fn step_zoh<T: RealField + Copy>(
    method: Method,
    params: &VehicleParams<T>,
    state: &VehicleState<T>,
    dt: T,
    inputs: &Inputs<T>,
) -> Result<VehicleState<T>, DynamicsError> {
    check_inputs(inputs).map_err(|what| DynamicsError::NonFinite { what })?;
    let held = *inputs;
    step(method, params, state, T::zero(), dt, |_, _| {
        Ok::<_, Infallible>(held)
    })
    .map_err(DynamicsError::from)
}
