//! Shared test fixtures: the paper's vehicle, gains and leaders, random states, and
//! closed-loop simulations integrated with `vtol_dynamics` (RKMK4, control evaluated at every
//! stage, the reference from the leader's stage state).
#![allow(dead_code)]

use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use vtol_control::{ControlError, ControlOutput, Controller, Gains, TrackingReference};
use vtol_dynamics::{
    InputSchedule, Inputs, LeaderInputs, Method, MultiStepper, SinusoidalTorque, StepError,
    VehicleParams, VehicleState,
};

pub fn params() -> VehicleParams<f64> {
    VehicleParams::paper()
}

/// The paper's Section V controller for the V-B leader (`f_min = 43.3 N` is the leader's
/// constant thrust; Theorem 1 only needs `f_min − m(k1+k2) > 0`, and (21) holds with f_d).
pub fn controller() -> Controller<f64> {
    Controller::new(params(), Gains::paper(), 43.3).unwrap()
}

/// Section V-B's leader at t = 0: v0 = [0.45, 0.55, 0.5], Θ0 = [0, 0, π/3], at rest in
/// rotation, at the origin.
pub fn leader_vb() -> VehicleState<f64> {
    VehicleState {
        position: Vector3::zeros(),
        velocity: Vector3::new(0.45, 0.55, 0.5),
        attitude: vtol_so3::from_euler(0.0, 0.0, core::f64::consts::FRAC_PI_3),
        angular_velocity: Vector3::zeros(),
    }
}

pub fn vec3(range: f64) -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-range..range).prop_map(Vector3::from)
}

pub fn rotation() -> impl Strategy<Value = Rotation3<f64>> {
    // exp of a vector of norm < π covers SO(3).
    vec3(1.8).prop_map(|u| vtol_so3::exp(&u))
}

pub fn state(pos: f64, vel: f64, rate: f64) -> impl Strategy<Value = VehicleState<f64>> {
    (vec3(pos), vec3(vel), rotation(), vec3(rate)).prop_map(|(p, v, r, w)| VehicleState {
        position: p,
        velocity: v,
        attitude: r,
        angular_velocity: w,
    })
}

/// What one sample of a closed-loop run shows.
pub struct Sample {
    pub t: f64,
    pub leader: VehicleState<f64>,
    pub follower: VehicleState<f64>,
    pub leader_inputs: LeaderInputs<f64>,
    pub out: ControlOutput<f64>,
}

/// A leader whose inputs are given by a schedule.
pub trait Leader {
    fn at(&self, t: f64) -> LeaderInputs<f64>;
}
impl<S: InputSchedule<f64>> Leader for S {
    fn at(&self, t: f64) -> LeaderInputs<f64> {
        self.inputs(t)
    }
}

pub fn paper_leader() -> SinusoidalTorque<f64> {
    SinusoidalTorque::paper()
}

/// Runs leader and follower together for `steps` steps of `dt`; calls `sample` before
/// every step and once at the end. Stops with the first error.
pub fn run<L: Leader>(
    controller: &Controller<f64>,
    leader_schedule: &L,
    leader: VehicleState<f64>,
    follower: VehicleState<f64>,
    dt: f64,
    steps: usize,
    mut sample: impl FnMut(&Sample),
) -> Result<(), StepError<ControlError>> {
    let p = params();
    let ps = [p, p];
    let mut states = [leader, follower];
    let mut stepper = MultiStepper::new(2);
    let evaluate = |t: f64, s: &[VehicleState<f64>]| {
        let li = leader_schedule.at(t);
        let reference = TrackingReference::from_leader(&p, &s[0], &li);
        controller.evaluate(&s[1], &reference).map(|out| (li, out))
    };
    for k in 0..=steps {
        let t = k as f64 * dt;
        let (li, out) = evaluate(t, &states).map_err(StepError::Control)?;
        sample(&Sample {
            t,
            leader: states[0],
            follower: states[1],
            leader_inputs: li,
            out,
        });
        if k == steps {
            break;
        }
        stepper.step(
            Method::Rk4,
            &ps,
            &mut states,
            t,
            dt,
            |t, s, u: &mut [Inputs<f64>]| {
                let (li, out) = evaluate(t, s)?;
                u[0] = li.inputs();
                u[1] = out.inputs;
                Ok(())
            },
        )?;
    }
    Ok(())
}

/// An analytic reference consistent with (2a) (`v̇_r = g e3 − a_ff`): the position sways
/// along x, `p_r = [A sin t, 0, 0]`, `a_ff = [A sin t, 0, g]`, and the heading precesses
/// about e3 at 1 rad/s at the angle `beta` from e3: `b1d = R_z(t) [sin β, 0, cos β]`.
/// A small `beta` puts `b1d` nearly parallel to `b3c ≈ e3`: the Remark 4 blending zone.
pub fn sway(amplitude: f64, beta: f64, g: f64, t: f64) -> TrackingReference<f64> {
    let (s, c) = t.sin_cos();
    let a = amplitude;
    let e3 = Vector3::z();
    let h = Vector3::new(beta.sin() * c, beta.sin() * s, beta.cos());
    let h_dot = e3.cross(&h);
    TrackingReference {
        position: Vector3::new(a * s, 0.0, 0.0),
        velocity: Vector3::new(a * c, 0.0, 0.0),
        feedforward: Vector3::new(a * s, 0.0, g),
        feedforward_dot: Vector3::new(a * c, 0.0, 0.0),
        feedforward_ddot: Vector3::new(-a * s, 0.0, 0.0),
        heading: h,
        heading_dot: h_dot,
        heading_ddot: e3.cross(&h_dot),
    }
}

/// Runs one vehicle against an analytic reference `reference(t)`, sampling before every
/// step and at the end.
pub fn run_analytic(
    controller: &Controller<f64>,
    reference: impl Fn(f64) -> TrackingReference<f64>,
    follower: VehicleState<f64>,
    dt: f64,
    steps: usize,
    mut sample: impl FnMut(f64, &VehicleState<f64>, &ControlOutput<f64>),
) -> Result<(), StepError<ControlError>> {
    let p = params();
    let mut s = follower;
    for k in 0..=steps {
        let t = k as f64 * dt;
        let out = controller
            .evaluate(&s, &reference(t))
            .map_err(StepError::Control)?;
        sample(t, &s, &out);
        if k == steps {
            break;
        }
        s = vtol_dynamics::step(Method::Rk4, &p, &s, t, dt, |t, s| {
            controller.evaluate(s, &reference(t)).map(|o| o.inputs)
        })?;
    }
    Ok(())
}
