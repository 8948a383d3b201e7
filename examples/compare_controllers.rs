//! The paper's law (Peng, Guo & Geng 2018) beside the Lee, Leok & McClamroch (2010)
//! geometric SE(3) controller on the paper's Section V scenarios, same vehicle, same
//! integrator (`vtol_dynamics::step`, RKMK4, dt = 10 ms, law evaluated at every stage):
//!
//! - V-A: set-point stabilisation of each of the three followers to `p0 + d_i0`
//!   (`p0 = 0`, `Θ0 = [0, 0, π/4]`), from the paper's initial states;
//! - V-B: each follower tracking the flying leader (`f0 = 43.3 N`, sinusoidal torque) at
//!   its offset `d_i0` (a direct child of the leader: reference = leader + `d_i0`).
//!
//! ```text
//! cargo run --release --example compare_controllers
//! ```
//!
//! # Equal small-signal bandwidth
//! Linearised about hover with a perfectly tracked attitude, the paper's translational loop
//! is `ë = −k1 e − k2 ė` (`σ(x) ≈ x`) and Lee's `m ë = −kx e − kv ė`: equal for
//! `kx = m k1`, `kv = m k2`. About `E = I`, `E ≈ I + θ̂`: the paper's `e_E` (17) is
//! `(E − Eᵀ)^∨/(2(1 + tr E)) ≈ θ/4` and Lee's `e_R = ½(E − Eᵀ)^∨ ≈ θ`, so
//! `J θ̈ = −(α1/4) θ − α2 θ̇` against `J θ̈ = −kR θ − kΩ θ̇`: equal for `kR = α1/4`,
//! `kΩ = α2` (per axis). With the paper's `k1 = 5, k2 = 3, α1 = α2 = 0.5`: `kx = 21.7 N/m`,
//! `kv = 13.02 N·s/m`, `kR = 0.125 N·m`, `kΩ = 0.5 N·m·s`. Both laws then have the same
//! linearisation; the rows show what their nonlinear parts do with large errors.
//!
//! # Metrics
//! Position error `‖p − p_ref‖`; attitude error the angle of `R_refᵀ R` with `R_ref` the
//! set-point attitude (V-A) or the leader's attitude (V-B): full-state tracking, the same
//! target for both laws. Convergence time: from then on `‖e_p‖ < 0.1 m` and the angle
//! `< 0.01 rad`. RMS over the whole run. The thrust range is `[0, f_max]`,
//! `f_max = 2 m g = 86.8 N` (thrust-to-weight 2, an assumption: the paper gives no rotor
//! limits); the laws are flown unsaturated and the column says whether they stayed inside.

use std::convert::Infallible;

use nalgebra::{Rotation3, Vector3};
use vtol_control::{
    Controller, Gains, LeeController, LeeFeedback, LeeGains, TrackingLaw, TrackingReference,
};
use vtol_dynamics::{
    InputSchedule, LeaderInputs, Method, SinusoidalTorque, VehicleParams, VehicleState, step,
};

const DT: f64 = 0.01;

/// A reference as a function of time, with the attitude the vehicle should end in.
trait Scenario {
    fn reference(&self, t: f64) -> TrackingReference<f64>;
    fn attitude(&self, t: f64) -> Rotation3<f64>;
}

struct SetPoint {
    reference: TrackingReference<f64>,
    attitude: Rotation3<f64>,
}

impl Scenario for SetPoint {
    fn reference(&self, _t: f64) -> TrackingReference<f64> {
        self.reference
    }
    fn attitude(&self, _t: f64) -> Rotation3<f64> {
        self.attitude
    }
}

/// The V-B leader flown once at dt/2 (RK4's stage times are `t`, `t + dt/2`, `t + dt`),
/// then looked up; the follower's reference is the leader's shifted by `offset`.
struct FlyingLeader {
    params: VehicleParams<f64>,
    states: Vec<VehicleState<f64>>,
    inputs: Vec<LeaderInputs<f64>>,
    offset: Vector3<f64>,
}

impl FlyingLeader {
    fn new(params: VehicleParams<f64>, t_end: f64, offset: Vector3<f64>) -> Self {
        let schedule = SinusoidalTorque::paper();
        let h = DT / 2.0;
        let n = (t_end / h).round() as usize + 2;
        let mut s = VehicleState {
            position: Vector3::zeros(),
            velocity: Vector3::new(0.45, 0.55, 0.5),
            attitude: vtol_so3::from_euler(0.0, 0.0, core::f64::consts::FRAC_PI_3),
            angular_velocity: Vector3::zeros(),
        };
        let (mut states, mut inputs) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for k in 0..n {
            let t = k as f64 * h;
            states.push(s);
            inputs.push(schedule.inputs(t));
            s = step(Method::Rk4, &params, &s, t, h, |t, _| {
                Ok::<_, Infallible>(schedule.inputs(t).inputs())
            })
            .expect("the leader's step is valid");
        }
        Self {
            params,
            states,
            inputs,
            offset,
        }
    }

    fn index(&self, t: f64) -> usize {
        ((t / (DT / 2.0)).round() as usize).min(self.states.len() - 1)
    }
}

impl Scenario for FlyingLeader {
    fn reference(&self, t: f64) -> TrackingReference<f64> {
        let k = self.index(t);
        let mut r = TrackingReference::from_leader(&self.params, &self.states[k], &self.inputs[k]);
        r.position += self.offset;
        r
    }
    fn attitude(&self, t: f64) -> Rotation3<f64> {
        self.states[self.index(t)].attitude
    }
}

struct Row {
    convergence: Option<f64>,
    rms_position: f64,
    rms_attitude: f64,
    peak_thrust: f64,
    peak_torque: f64,
    min_thrust: f64,
}

fn fly<L: TrackingLaw<f64>>(
    law: &L,
    sc: &dyn Scenario,
    s0: VehicleState<f64>,
    t_end: f64,
) -> Result<Row, String> {
    let p = *law.params();
    let steps = (t_end / DT).round() as usize;
    let mut s = s0;
    let (mut sq_p, mut sq_a, mut peak_f, mut peak_t, mut min_f) =
        (0.0, 0.0, 0.0f64, 0.0f64, f64::INFINITY);
    let mut last_bad = Some(0.0);
    for k in 0..=steps {
        let t = k as f64 * DT;
        let out = law
            .evaluate_law(&s, &sc.reference(t))
            .map_err(|e| format!("t = {t:.2}: {e}"))?;
        let ep = (s.position - sc.reference(t).position).norm();
        let ea = vtol_so3::distance(&sc.attitude(t), &s.attitude);
        sq_p += ep * ep;
        sq_a += ea * ea;
        peak_f = peak_f.max(out.inputs.thrust);
        min_f = min_f.min(out.inputs.thrust);
        peak_t = peak_t.max(out.inputs.torque.norm());
        if ep >= 0.1 || ea >= 0.01 {
            last_bad = Some(t + DT);
        }
        if k == steps {
            break;
        }
        s = step(Method::Rk4, &p, &s, t, DT, |t, s| {
            law.evaluate_law(s, &sc.reference(t)).map(|o| o.inputs)
        })
        .map_err(|e| format!("t = {t:.2}: {e}"))?;
    }
    let n = (steps + 1) as f64;
    Ok(Row {
        convergence: last_bad.filter(|&t| t <= t_end),
        rms_position: (sq_p / n).sqrt(),
        rms_attitude: (sq_a / n).sqrt(),
        peak_thrust: peak_f,
        peak_torque: peak_t,
        min_thrust: min_f,
    })
}

fn main() {
    let params = VehicleParams::<f64>::paper();
    let m = params.mass();
    let g = Gains::paper();
    let peng = Controller::new(params, g, 43.3).expect("the paper's gains satisfy Theorem 1");
    let peng_set = Controller::set_point(params, g).expect("valid");
    // Equal small-signal bandwidth (see the module docs).
    let lee_gains = LeeGains::uniform(m * g.k1, m * g.k2, g.alpha1 / 4.0, g.alpha2);
    let lee = LeeController::new(params, lee_gains).expect("positive gains");
    let lee_sat = lee.with_feedback(LeeFeedback::Saturated);
    let f_max = 2.0 * m * params.gravity();
    let pi = core::f64::consts::PI;
    let e = |a: f64, b: f64, c: f64| vtol_so3::from_euler(a, b, c);
    let at = |p: [f64; 3], r: Rotation3<f64>| VehicleState::at_rest(Vector3::from(p), r);

    let att0 = e(0.0, 0.0, pi / 4.0);
    let va = [
        (
            [20.0, -20.0, -15.0],
            at([60.0, -85.0, 60.0], e(pi / 5.0, 0.0, 0.0)),
        ),
        (
            [-20.0, -20.0, -15.0],
            at([-70.0, -65.0, -50.0], e(pi / 5.0, pi / 8.0, pi / 4.0)),
        ),
        (
            [-20.0, 20.0, -15.0],
            at([-80.0, 80.0, 0.0], e(pi / 3.0, 0.0, pi / 6.0)),
        ),
    ];
    let vb = [
        (
            [-20.0, -20.0, -8.0],
            at([0.0, 30.0, -40.0], e(pi / 5.0, pi / 8.0, pi / 4.0)),
        ),
        (
            [-40.0, -30.0, -15.0],
            at([-50.0, 30.0, -20.0], e(pi / 5.0, 0.0, 0.0)),
        ),
        (
            [25.0, -25.0, -15.0],
            at([-30.0, 0.0, -30.0], e(pi / 3.0, 0.0, 0.0)),
        ),
    ];
    let t_end = 60.0;
    println!(
        "Lee gains for equal small-signal bandwidth: kx = {:.3} N/m, kv = {:.3} N s/m, kR = {:.4} N m, kOmega = {:.3} N m s; f_max = {f_max:.1} N; {t_end} s, dt = {DT} s",
        lee_gains.kx, lee_gains.kv, lee_gains.k_r.x, lee_gains.k_omega.x
    );
    println!();
    println!(
        "| scenario | law | convergence (s) | RMS ‖e_p‖ (m) | RMS attitude (rad) | peak f (N) | peak ‖τ‖ (N·m) | f in [0, f_max] |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let print = |name: &str, law: &str, r: Result<Row, String>| match r {
        Ok(r) => println!(
            "| {name} | {law} | {} | {:.3} | {:.4} | {:.1} | {:.2} | {} (min {:.1}) |",
            r.convergence
                .map_or("not within run".into(), |t| format!("{t:.2}")),
            r.rms_position,
            r.rms_attitude,
            r.peak_thrust,
            r.peak_torque,
            if r.min_thrust >= 0.0 && r.peak_thrust <= f_max {
                "yes"
            } else {
                "no"
            },
            r.min_thrust,
        ),
        Err(e) => println!("| {name} | {law} | failed: {e} | | | | | |"),
    };
    for (i, (d, s0)) in va.iter().enumerate() {
        let reference =
            TrackingReference::set_point(&params, Vector3::from(*d), att0).expect("level");
        let sc = SetPoint {
            reference,
            attitude: att0,
        };
        let name = format!("V-A follower {}", i + 1);
        print(&name, "peng2018", fly(&peng_set, &sc, *s0, t_end));
        print(&name, "lee2010", fly(&lee, &sc, *s0, t_end));
        print(&name, "lee2010-sat", fly(&lee_sat, &sc, *s0, t_end));
    }
    for (i, (d, s0)) in vb.iter().enumerate() {
        let sc = FlyingLeader::new(params, t_end, Vector3::from(*d));
        let name = format!("V-B follower {}", i + 1);
        print(&name, "peng2018", fly(&peng, &sc, *s0, t_end));
        print(&name, "lee2010", fly(&lee, &sc, *s0, t_end));
        print(&name, "lee2010-sat", fly(&lee_sat, &sc, *s0, t_end));
    }
}
