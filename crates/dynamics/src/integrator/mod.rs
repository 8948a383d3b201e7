//! Lie-group integrators for eq. (1) on SO(3) × ℝ⁹.
//!
//! Runge–Kutta–Munthe-Kaas (RKMK; Munthe-Kaas, BIT 38 (1998); Hairer, Lubich & Wanner,
//! *Geometric Numerical Integration*, IV.8): each step works in exponential coordinates
//! centred at the start attitude, body-frame convention `R = R₀ exp(Θ)`, where the attitude
//! equation `Ṙ = R ω̂` becomes `Θ̇ = J_r⁻¹(Θ) ω` (`dexp⁻¹` in this convention,
//! [`vtol_so3::right_jacobian_inv_mul`]: exact, not the truncated Bernoulli series, and
//! trig-free for the small `Θ` of a step). Together with `(p, v, ω)` this is an ODE on ℝ¹²
//! that any explicit Runge–Kutta tableau integrates with its classical order; the attitude
//! is recovered as `R₀ exp(Θ)` ([`vtol_so3::exp`], whose series branch covers
//! `‖Θ‖ < 0.12`), so `R` is a rotation to machine precision at every stage without
//! re-projection.
//!
//! Cost per vehicle and stage: one combination of the previous rates (only the tableau's
//! nonzero weights), one `exp` and one 3×3 product for the stage state, one evaluation of
//! eq. (1) and `J_r⁻¹(Θ) ω` by two cross products. Stage 0 of an explicit method is the
//! start state itself and is not copied.
//!
//! Every stage increment must satisfy `‖Θ‖ < π` (see [`theta_fits`] for why π): a stage
//! that asks for more is refused with [`DynamicsError::StepTooLarge`] naming the vehicle
//! and `‖Θ‖`, before its rates or the control law are evaluated, and the states are left
//! unchanged. Since `Θ ≈ (c dt) ω`, this means `‖ω‖ dt ≲ π`; it catches a diverging run
//! whose numbers are still finite. A step whose result is not finite is an error too.

mod adaptive;
mod checks;
#[cfg(feature = "alloc")]
mod multi;
mod tableau;

use core::convert::Infallible;

use nalgebra::{RealField, Rotation3, SVector, Vector3};
use vtol_so3::{all_finite, exp_small, right_jacobian_inv_mul_small};

use crate::error::{DynamicsError, StepError};
use crate::model::{Inputs, VehicleParams, VehicleState, rhs, rhs_with_force};

pub use adaptive::{AdaptiveSolution, AdaptiveStep, AdaptiveStepper};
#[cfg(feature = "alloc")]
use checks::first_bad_end;
pub(crate) use checks::{check_attitude, check_dt, check_inputs, check_state, check_t};
use checks::{stage_too_large, step_too_large};
#[cfg(feature = "alloc")]
pub use multi::{MultiStepper, WithForce};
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
    ///
    /// ```
    /// use vtol_dynamics::Method;
    ///
    /// assert_eq!((Method::LieEuler.order(), Method::Rk4.order()), (1, 4));
    /// ```
    #[must_use]
    pub fn order(self) -> u32 {
        match self {
            Method::LieEuler => 1,
            Method::Rk4 => 4,
        }
    }

    /// Right-hand-side (and control) evaluations per step.
    ///
    /// ```
    /// use vtol_dynamics::Method;
    ///
    /// assert_eq!((Method::LieEuler.stages(), Method::Rk4.stages()), (1, 4));
    /// ```
    #[must_use]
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

/// `‖Θ‖² < π²`: the stage increment `Θ` (squared norm `theta_sq`) lies in the ball where
/// the RKMK coordinates mean something.
///
/// Why π: `exp` maps the open ball `‖Θ‖ < π` diffeomorphically onto SO(3) minus the
/// half-turns, and no larger ball — at `‖Θ‖ = π`, `exp(Θ) = exp(−Θ)`, and beyond it an
/// increment is a longer vector than the principal logarithm of the same rotation, so the
/// local ODE `Θ̇ = J_r⁻¹(Θ) ω` (and the Runge–Kutta error expansion in it) no longer
/// describes the rotation uniquely; `J_r⁻¹(Θ)` itself has a pole at `‖Θ‖ = 2π` (its
/// `cot(‖Θ‖/2)` coefficient). Physically, `‖ω‖ dt ≥ π` is a rotation above the step's
/// Nyquist rate: the sampled attitudes cannot tell it from a slower turn the other way.
/// Accuracy wants far smaller increments (the error of RK4 scales as `(‖ω‖ dt)⁵`), so the
/// bound refuses only steps that are meaningless anyway. A NaN passes (it is reported by
/// the finiteness checks); `+∞` does not.
#[inline(always)]
#[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must pass: one comparison, no `is_nan`
fn theta_fits<T: RealField + Copy>(theta_sq: T) -> bool {
    !(theta_sq >= T::pi() * T::pi())
}

/// The `Θ` block of local coordinates `z`.
#[inline(always)]
fn theta_of<T: RealField + Copy>(z: &Tangent<T>) -> Vector3<T> {
    Vector3::new(z[0], z[1], z[2])
}

/// The state at local coordinates `z` (an increment `[Θ, Δp, Δv, Δω]`) around `start`:
/// `(R₀ exp(Θ), p₀ + Δp, v₀ + Δv, ω₀ + Δω)`. Stage increments are small (`‖Θ‖ ~ h‖ω‖`),
/// where `exp` takes its trig-free series branch; `exp(0) = I` exactly, so a zero `Θ`
/// returns `R₀` bit for bit. [`exp_small`]: a state whose `Θ` does not
/// [fit](theta_fits) (`‖Θ‖ ≥ π`) is never used (the stage or step is refused), and below
/// `π` it is [`vtol_so3::exp`] bit for bit without the large-angle test.
#[inline(always)]
fn apply<T: RealField + Copy>(start: &VehicleState<T>, z: &Tangent<T>) -> VehicleState<T> {
    let theta = theta_of(z);
    VehicleState {
        attitude: compose(&start.attitude, &exp_small(&theta)),
        position: start.position + Vector3::new(z[3], z[4], z[5]),
        velocity: start.velocity + Vector3::new(z[6], z[7], z[8]),
        angular_velocity: start.angular_velocity + Vector3::new(z[9], z[10], z[11]),
    }
}

/// `a b` as three matrix–vector products `a (b eⱼ)`, column by column (what the generic
/// product computes, in the shape the compiler vectorises best for 3×3).
#[inline(always)]
fn compose<T: RealField + Copy>(a: &Rotation3<T>, b: &Rotation3<T>) -> Rotation3<T> {
    let (a, b) = (a.matrix(), b.matrix());
    let (a0, a1, a2) = (a.column(0), a.column(1), a.column(2));
    let col = |j: usize| a0 * b[(0, j)] + a1 * b[(1, j)] + a2 * b[(2, j)];
    Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[col(0), col(1), col(2)]))
}

/// The rate of the local coordinates at `state = start · exp(Θ)`:
/// `[J_r⁻¹(Θ) ω, ṗ, v̇, ω̇]`, with `J_r⁻¹(Θ) ω` applied as a vector
/// ([`right_jacobian_inv_mul_small`]: exact, and bit for bit
/// [`vtol_so3::right_jacobian_inv_mul`] for the stage's `Θ`, which [fits](theta_fits)
/// when the rates are asked for). `theta = None` means `Θ = 0` (the first stage of an
/// explicit method), where `J_r⁻¹ = I`.
#[inline(always)]
fn tangent<T: RealField + Copy>(
    params: &VehicleParams<T>,
    state: &VehicleState<T>,
    theta: Option<&Vector3<T>>,
    inputs: &Inputs<T>,
    force: Option<&Vector3<T>>,
) -> Tangent<T> {
    let d = match force {
        Some(f) => rhs_with_force(params, state, inputs, f),
        None => rhs(params, state, inputs),
    };
    let w = match theta {
        Some(theta) => right_jacobian_inv_mul_small(theta, &d.body_rate),
        None => d.body_rate,
    };
    let (p, v, a) = (d.position_dot, d.velocity_dot, d.angular_acceleration);
    Tangent::from([w.x, w.y, w.z, p.x, p.y, p.z, v.x, v.y, v.z, a.x, a.y, a.z])
}

/// The nonzero weights of one tableau row (or of `b`) scaled by the step, `(j, dt wⱼ)`:
/// built once per stage, not per vehicle, so that [`combine`] touches only the rates that
/// contribute (one per stage for classical RK4).
#[derive(Debug, Clone, Copy)]
struct Weights<T, const W: usize> {
    len: usize,
    index: [usize; W],
    h: [T; W],
}

impl<T: RealField + Copy, const W: usize> Weights<T, W> {
    /// The nonzero entries of `weights[..stages]`, times `dt`.
    #[inline]
    fn new(weights: &[f64; W], stages: usize, dt: T) -> Self {
        let mut out = Self {
            len: 0,
            index: [0; W],
            h: [T::zero(); W],
        };
        for (j, &w) in weights.iter().enumerate().take(stages) {
            if w != 0.0 {
                out.index[out.len] = j;
                out.h[out.len] = dt * k::<T>(w);
                out.len += 1;
            }
        }
        out
    }
}

/// `Σⱼ dt wⱼ Kⱼ` over the nonzero weights `w`.
#[inline(always)]
fn combine<T: RealField + Copy, const W: usize>(
    w: &Weights<T, W>,
    ks: &[Tangent<T>; W],
) -> Tangent<T> {
    let mut terms = w.index.iter().zip(w.h.iter()).take(w.len);
    let Some((&j, &h)) = terms.next() else {
        return Tangent::zeros();
    };
    let mut z = ks[j] * h;
    for (&j, &h) in terms {
        z += ks[j] * h;
    }
    z
}

/// Stage `s ≥ 1` of one vehicle: its stage state from the previous rates, keeping the
/// stage's `Θ` in the not yet filled slot `ki[s]` (stage `s` reads only slots `< s`, and
/// the slot is overwritten by the stage's rates), so that the rates need not combine
/// again; and whether `Θ` [fits](theta_fits) (`‖Θ‖²` is the one `exp` computes too).
#[inline(always)]
fn stage_state<T: RealField + Copy, const W: usize>(
    w: &Weights<T, W>,
    s: usize,
    x0: &VehicleState<T>,
    ki: &mut [Tangent<T>; W],
) -> (VehicleState<T>, bool) {
    let z = combine(w, ki);
    ki[s][0] = z[0];
    ki[s][1] = z[1];
    ki[s][2] = z[2];
    (apply(x0, &z), theta_fits(theta_of(&z).norm_squared()))
}

#[cfg(feature = "alloc")]
/// Writes the end state of one vehicle, `start · exp(Θ)` with the `b`-weighted increment,
/// into `out`; returns whether it is acceptable: its `Θ` [fits](theta_fits) and it is
/// finite.
#[inline(always)]
fn finish<T: RealField + Copy, const W: usize>(
    hb: &Weights<T, W>,
    x0: &VehicleState<T>,
    ki: &[Tangent<T>; W],
    out: &mut VehicleState<T>,
) -> bool {
    let z = combine(hb, ki);
    *out = apply(x0, &z);
    theta_fits(theta_of(&z).norm_squared()) & out.is_finite()
}

/// `Θ` of stage `s` as kept by [`stage_state`]; `None` at stage 0 (`Θ = 0`).
#[inline(always)]
fn stage_theta<T: RealField + Copy, const W: usize>(
    s: usize,
    ki: &[Tangent<T>; W],
) -> Option<Vector3<T>> {
    (s > 0).then(|| Vector3::new(ki[s][0], ki[s][1], ki[s][2]))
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

/// One step's job for [`run_stages`]: the method's tableau, the vehicles' parameters and
/// start states, the start time and the step. The caller has checked `dt`, `t`, the start
/// states and all slice lengths.
pub(crate) struct StageJob<'a, T: RealField + Copy, const W: usize> {
    pub(crate) tab: &'a Tableau<W>,
    pub(crate) params: &'a [VehicleParams<T>],
    pub(crate) start: &'a [VehicleState<T>],
    pub(crate) t: T,
    pub(crate) dt: T,
}

/// The per-vehicle scratch of [`run_stages`], each of length `n`: `ks[i]` receives vehicle
/// `i`'s stage rates (slot `s` briefly holds stage `s`'s `Θ`, see [`stage_state`]),
/// `stage` the stage states (stage 0 uses the start directly), `inputs` the inputs.
pub(crate) struct Scratch<'a, T: RealField + Copy, const W: usize> {
    pub(crate) ks: &'a mut [[Tangent<T>; W]],
    pub(crate) stage: &'a mut [VehicleState<T>],
    pub(crate) inputs: &'a mut [Inputs<T>],
}

/// The closures of a step: `control(t, states, out)` writes every vehicle's inputs,
/// `force(t, i, state)` is an optional external force on vehicle `i` (`None`: the plain
/// [`rhs`]); `parallel` lets the per-vehicle arithmetic run on rayon (feature `parallel`;
/// only the plain `step` asks for it, a force closure is `FnMut`).
pub(crate) struct Laws<'a, C, F> {
    pub(crate) control: &'a mut C,
    pub(crate) force: &'a mut F,
    pub(crate) parallel: bool,
}

/// Runs the stages of `job.tab` for `n` coupled vehicles into `scratch` (see [`Scratch`]).
fn run_stages<T, E, C, F, const W: usize>(
    job: &StageJob<'_, T, W>,
    scratch: Scratch<'_, T, W>,
    laws: Laws<'_, C, F>,
) -> Result<(), StepError<E>>
where
    T: RealField + Copy,
    C: FnMut(T, &[VehicleState<T>], &mut [Inputs<T>]) -> Result<(), E>,
    F: FnMut(T, usize, &VehicleState<T>) -> Option<Vector3<T>>,
{
    let StageJob {
        tab,
        params,
        start,
        t,
        dt,
    } = *job;
    let Scratch { ks, stage, inputs } = scratch;
    let Laws {
        control,
        force,
        parallel,
    } = laws;
    #[cfg(feature = "parallel")]
    let parallel = parallel && stage.len() >= PARALLEL_MIN_VEHICLES;
    #[cfg(not(feature = "parallel"))]
    let _ = parallel;
    for s in 0..tab.stages {
        let h = Weights::new(&tab.a[s], s, dt);
        // Stage 0 of an explicit method is the start itself (row a₀ = 0): no stage states
        // to build, the control sees `start` directly.
        // Every vehicle's `Θ` is checked (`&`, no short cut: all slots `ks[i][s]` hold
        // this stage's `Θ`), then the first offender is searched for on the cold path.
        if s > 0 {
            let mut fits = true;
            #[cfg(feature = "parallel")]
            if parallel {
                use rayon::prelude::*;
                fits = stage
                    .par_iter_mut()
                    .zip(start.par_iter())
                    .zip(ks.par_iter_mut())
                    .with_min_len(PARALLEL_MIN_VEHICLES / 2)
                    .map(|((st, x0), ki)| {
                        let (x, fits) = stage_state(&h, s, x0, ki);
                        *st = x;
                        fits
                    })
                    .reduce(|| true, |a, b| a & b);
            }
            if !parallel {
                for ((st, x0), ki) in stage.iter_mut().zip(start).zip(ks.iter_mut()) {
                    let (x, ok) = stage_state(&h, s, x0, ki);
                    *st = x;
                    fits &= ok;
                }
            }
            if !fits {
                stage_too_large(ks, s, dt)?;
            }
        }
        let states: &[VehicleState<T>] = if s == 0 { start } else { stage };
        let ts = t + dt * k::<T>(tab.c[s]);
        control(ts, states, inputs).map_err(StepError::Control)?;
        if !inputs.iter().fold(true, |ok, u| ok & u.is_finite()) {
            for (i, u) in inputs.iter().enumerate() {
                check_inputs(u)
                    .map_err(|what| DynamicsError::VehicleNonFinite { vehicle: i, what })?;
            }
        }
        // The rates; only the plain `step` (no force closure) asks for `parallel`.
        #[cfg(feature = "parallel")]
        if parallel {
            use rayon::prelude::*;
            ks.par_iter_mut()
                .zip(params.par_iter())
                .zip(states.par_iter())
                .zip(inputs.par_iter())
                .with_min_len(PARALLEL_MIN_VEHICLES / 2)
                .for_each(|(((ki, p), st), u)| {
                    ki[s] = tangent(p, st, stage_theta(s, ki).as_ref(), u, None);
                });
            continue;
        }
        for (i, (((ki, p), st), u)) in ks
            .iter_mut()
            .zip(params)
            .zip(states)
            .zip(inputs.iter())
            .enumerate()
        {
            let f = force(ts, i, st);
            if let Some(f) = &f
                && !all_finite(f)
            {
                return Err(StepError::Dynamics(DynamicsError::VehicleNonFinite {
                    vehicle: i,
                    what: "external force",
                }));
            }
            ki[s] = tangent(p, st, stage_theta(s, ki).as_ref(), u, f.as_ref());
        }
    }
    Ok(())
}

/// A trial step: the new state and the stage rates.
type Trial<T, const W: usize> = (VehicleState<T>, [Tangent<T>; W]);

/// One step of one vehicle, in local coordinates: returns the new state (not yet checked
/// for finiteness) and the stage rates (for error estimates). Every stage's `Θ`, and the
/// step's, must fit ([`theta_fits`]; [`DynamicsError::StepTooLarge`] with vehicle 0).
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
    let job = StageJob {
        tab,
        params: core::slice::from_ref(params),
        start: core::slice::from_ref(state),
        t,
        dt,
    };
    let scratch = Scratch {
        ks: &mut ks,
        stage: &mut stage,
        inputs: &mut inputs,
    };
    let laws = Laws {
        control: &mut multi,
        force: &mut no_force,
        parallel: false,
    };
    run_stages(&job, scratch, laws).map_err(|e| match e {
        StepError::Dynamics(DynamicsError::VehicleNonFinite { what, .. }) => {
            StepError::Dynamics(DynamicsError::NonFinite { what })
        }
        other => other,
    })?;
    let [ks] = ks;
    let z = combine(&Weights::new(&tab.b, tab.stages, dt), &ks);
    let theta_sq = theta_of(&z).norm_squared();
    if !theta_fits(theta_sq) {
        return Err(step_too_large(0, theta_sq, dt).into());
    }
    Ok((apply(state, &z), ks))
}

/// One step of `method` from `(t, state)` to `t + dt`, with the inputs given by the
/// control law `control(t, state)` evaluated at every stage (continuous-time control, as
/// in the paper's analysis).
///
/// # Errors
/// `dt ≤ 0` or non-finite, non-finite `t` or state, non-finite inputs returned
/// by `control`, a stage attitude increment `‖Θ‖ ≥ π`
/// ([`DynamicsError::StepTooLarge`], vehicle 0: reduce `dt`) (all `StepError::Dynamics`),
/// and `control`'s own errors (`StepError::Control`).
///
/// ```
/// use vtol_dynamics::{Inputs, Method, VehicleParams, VehicleState, step};
/// use vtol_so3::{Rotation3, Vector3};
///
/// let params = VehicleParams::<f64>::paper();
/// let state = VehicleState::at_rest(Vector3::zeros(), Rotation3::identity());
/// // No thrust: one 0.1 s step of free fall, z down (RK4 is exact for this quadratic).
/// let next = step(Method::Rk4, &params, &state, 0.0, 0.1, |_t, _s| {
///     Ok::<_, core::convert::Infallible>(Inputs { thrust: 0.0, torque: Vector3::zeros() })
/// })
/// .unwrap();
/// assert!((next.position.z - 0.5 * 10.0 * 0.01).abs() < 1e-14);
/// assert!((next.velocity.z - 1.0).abs() < 1e-14);
/// ```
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
///
/// # Errors
/// As [`step`], with non-finite `inputs` refused up front, plus
/// [`DynamicsError::NotRotation`] for an attitude that is not a rotation
/// (`vtol_so3::check_rotation`). [`step`] itself, the per-step path of a formation whose
/// states come from its own integration, takes the attitude as given.
///
/// ```
/// use vtol_dynamics::{DynamicsError, Inputs, Method, VehicleParams, VehicleState, step_zoh};
/// use vtol_so3::{Rotation3, Vector3};
///
/// let params = VehicleParams::<f64>::paper();
/// let state = VehicleState::at_rest(Vector3::zeros(), Rotation3::identity());
/// let hover = Inputs { thrust: 43.4, torque: Vector3::zeros() };
/// let next = step_zoh(Method::Rk4, &params, &state, 0.01, &hover).unwrap();
/// assert!(next.position.norm() < 1e-15);
/// let bad = step_zoh(Method::Rk4, &params, &state, -0.01, &hover);
/// assert!(matches!(bad, Err(DynamicsError::InvalidTimeStep { .. })));
/// ```
pub fn step_zoh<T: RealField + Copy>(
    method: Method,
    params: &VehicleParams<T>,
    state: &VehicleState<T>,
    dt: T,
    inputs: &Inputs<T>,
) -> Result<VehicleState<T>, DynamicsError> {
    check_inputs(inputs).map_err(|what| DynamicsError::NonFinite { what })?;
    check_attitude(state, "state.attitude")?;
    let held = *inputs;
    step(method, params, state, T::zero(), dt, |_, _| {
        Ok::<_, Infallible>(held)
    })
    .map_err(DynamicsError::from)
}
