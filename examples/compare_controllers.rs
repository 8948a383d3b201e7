//! The paper's law (Peng, Guo & Geng 2018) beside the Lee, Leok & McClamroch (2010)
//! geometric SE(3) controller on the paper's Section V scenarios, same vehicle, same
//! integrator (`vtol_dynamics::step`, RKMK4, dt = 10 ms, law evaluated at every stage):
//!
//! - V-A: set-point stabilisation of each of the three followers to `p0 + d_i0`
//!   (`p0 = 0`, `Θ0 = [0, 0, π/4]`), from the paper's initial states;
//! - V-B: each follower tracking the flying leader (`f0 = 43.3 N`, sinusoidal torque) at
//!   its offset `d_i0` (a direct child of the leader: reference = leader + `d_i0`);
//! - circle: radius 5 m at 10 m altitude, 0.5 rad/s (2.5 m/s), nose along the velocity,
//!   from rest 3.7 m off the start point, tilted;
//! - minimum snap: `vtol_control::trajectory::MinimumSnap` through five waypoints of a
//!   10 m square at 5 s intervals (rest to rest, then hover), from rest 4.1 m off, tilted.
//!
//! Three laws per row: `peng2018` (the paper), `lee2010` (Lee as printed, linear `X`) and
//! `lee2010-sat` (`LeeFeedback::Saturated`: `X = kx σ(e_x) + kv σ(e_v) + m a_ff` with the
//! paper's `σ`, same linearisation).
//!
//! ```text
//! cargo run --release --example compare_controllers
//! ```
//!
//! prints the table and writes the error curves to `out/compare_controllers/errors.svg`
//! and `errors.png`.
//!
//! # Equal small-signal bandwidth
//! Linearised about hover with a perfectly tracked attitude, the paper's translational loop
//! is `ë = −k1 e − k2 ė` (`σ(x) ≈ x`) and Lee's `m ë = −kx e − kv ė`: equal for
//! `kx = m k1`, `kv = m k2`. About `E = I`, `E ≈ I + θ̂`: the paper's `e_E` (17) is
//! `(E − Eᵀ)^∨/(2(1 + tr E)) ≈ θ/4` and Lee's `e_R = ½(E − Eᵀ)^∨ ≈ θ`, so
//! `J θ̈ = −(α1/4) θ − α2 θ̇` against `J θ̈ = −kR θ − kΩ θ̇`: equal for `kR = α1/4`,
//! `kΩ = α2` (per axis). With the paper's `k1 = 5, k2 = 3, α1 = α2 = 0.5`: `kx = 21.7 N/m`,
//! `kv = 13.02 N·s/m`, `kR = 0.125 N·m`, `kΩ = 0.5 N·m·s`. Both laws then have the same
//! linearisation, so the same closed-loop poles: translation `s² + k2 s + k1`
//! (ω_n = √5 = 2.24 rad/s, ζ = 0.67), attitude per axis `J_i s² + α2 s + α1/4`
//! (ω_n = √(0.125/J_i), e.g. 1.24 rad/s about x). `σ(x) = x + O(‖x‖³)`, so the saturated
//! variant has the same linearisation too. The rows show what the nonlinear parts do with
//! large errors.
//!
//! # Metrics
//! Position error `‖p − p_ref‖`; attitude error the angle of `R_refᵀ R` with `R_ref` the
//! set-point attitude (V-A) or the leader's attitude (V-B): full-state tracking, the same
//! target for both laws. Convergence time: from then on `‖e_p‖ < 0.1 m` and the angle
//! `< 0.01 rad`. RMS over the whole run. The thrust range is `[f_min, f_max] = [0, 2 m g]`
//! (`f_max = 86.8 N`, thrust-to-weight 2, an assumption: the paper gives no rotor limits;
//! `f_min = 0`, rotors only push); the laws are flown unsaturated and the column says
//! whether they stayed inside. Attitude reference on the trajectories: the flat attitude
//! `R_d` (`b3d = a_ff/‖a_ff‖`, heading `b1d` projected), what exact tracking flies.

use std::convert::Infallible;
use std::path::Path;

use nalgebra::{Matrix3, Rotation3, Vector3};
use vtol_control::trajectory::{Circle, MinimumSnap, YawMode};
use vtol_control::{
    Controller, Gains, LeeController, LeeFeedback, LeeGains, TrackingLaw, TrackingReference,
    Trajectory,
};
use vtol_dynamics::{
    InputSchedule, LeaderInputs, Method, SinusoidalTorque, VehicleParams, VehicleState, step,
};
use vtol_sim::curves::{Curve, Panel, draw_panels};

const DT: f64 = 0.01;
const T_END: f64 = 60.0;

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

/// A trajectory through `TrackingReference::from_flat`; the attitude target is the flat
/// attitude `R_d = [b2d × b3d, b2d, b3d]`, `b3d = a_ff/‖a_ff‖`, `b2d ∝ b3d × b1d`.
struct Flat<Tr> {
    params: VehicleParams<f64>,
    trajectory: Tr,
}

impl<Tr: Trajectory<f64>> Scenario for Flat<Tr> {
    fn reference(&self, t: f64) -> TrackingReference<f64> {
        TrackingReference::from_flat(&self.params, &self.trajectory.sample(t))
            .expect("the trajectories here never free-fall")
    }
    fn attitude(&self, t: f64) -> Rotation3<f64> {
        let r = self.reference(t);
        let b3 = r.feedforward.normalize();
        let b2 = b3.cross(&r.heading).normalize();
        Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[b2.cross(&b3), b2, b3]))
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

/// The error curves of one flight: `(t, ‖e_p‖)` and `(t, attitude angle)`.
#[derive(Default)]
struct Curves {
    position: Vec<(f64, f64)>,
    attitude: Vec<(f64, f64)>,
}

fn fly<L: TrackingLaw<f64>>(
    law: &L,
    sc: &dyn Scenario,
    s0: VehicleState<f64>,
    curves: &mut Curves,
) -> Result<Row, String> {
    let p = *law.params();
    let steps = (T_END / DT).round() as usize;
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
        curves.position.push((t, ep));
        curves.attitude.push((t, ea));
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
        convergence: last_bad.filter(|&t| t <= T_END),
        rms_position: (sq_p / n).sqrt(),
        rms_attitude: (sq_a / n).sqrt(),
        peak_thrust: peak_f,
        peak_torque: peak_t,
        min_thrust: min_f,
    })
}

/// The laws of every row, by name.
struct Laws {
    peng: Controller<f64>,
    lee: LeeController<f64>,
    lee_sat: LeeController<f64>,
}

const LAW_NAMES: [&str; 3] = ["peng2018", "lee2010", "lee2010-sat"];

impl Laws {
    fn fly(
        &self,
        i: usize,
        sc: &dyn Scenario,
        s0: VehicleState<f64>,
        c: &mut Curves,
    ) -> Result<Row, String> {
        match i {
            0 => fly(&self.peng, sc, s0, c),
            1 => fly(&self.lee, sc, s0, c),
            _ => fly(&self.lee_sat, sc, s0, c),
        }
    }
}

fn print_row(name: &str, law: &str, f_max: f64, r: &Result<Row, String>) {
    match r {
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
    }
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
    let mut rows: Vec<(String, Box<dyn Scenario>, VehicleState<f64>)> = Vec::new();
    for (i, (d, s0)) in va.iter().enumerate() {
        let reference =
            TrackingReference::set_point(&params, Vector3::from(*d), att0).expect("level");
        let sc = SetPoint {
            reference,
            attitude: att0,
        };
        rows.push((format!("V-A follower {}", i + 1), Box::new(sc), *s0));
    }
    for (i, (d, s0)) in vb.iter().enumerate() {
        let sc = FlyingLeader::new(params, T_END, Vector3::from(*d));
        rows.push((format!("V-B follower {}", i + 1), Box::new(sc), *s0));
    }
    let circle = Circle::new(
        Vector3::new(0.0, 0.0, -10.0),
        5.0,
        0.5,
        0.0,
        YawMode::AlongVelocity,
    )
    .expect("valid circle");
    rows.push((
        "circle".into(),
        Box::new(Flat {
            params,
            trajectory: circle,
        }),
        at([8.0, -2.0, -9.0], e(0.3, -0.2, 0.5)),
    ));
    let corners = [
        [0.0, 0.0, -5.0],
        [10.0, 0.0, -8.0],
        [10.0, 10.0, -10.0],
        [0.0, 10.0, -8.0],
        [0.0, 0.0, -5.0],
    ]
    .map(Vector3::from);
    let snap =
        MinimumSnap::new(&[0.0, 5.0, 10.0, 15.0, 20.0], &corners, None).expect("valid waypoints");
    rows.push((
        "minimum snap".into(),
        Box::new(Flat {
            params,
            trajectory: snap,
        }),
        at([-3.0, 2.0, -2.0], e(-0.3, 0.25, 0.4)),
    ));

    println!(
        "Lee gains for equal small-signal bandwidth: kx = {:.3} N/m, kv = {:.3} N s/m, kR = {:.4} N m, kOmega = {:.3} N m s; [f_min, f_max] = [0, {f_max:.1}] N; {T_END} s, dt = {DT} s",
        lee_gains.kx, lee_gains.kv, lee_gains.k_r.x, lee_gains.k_omega.x
    );
    println!();
    println!(
        "| scenario | law | convergence (s) | RMS ‖e_p‖ (m) | RMS attitude (rad) | peak f (N) | peak ‖τ‖ (N·m) | f in [f_min, f_max] |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let mut curves: Vec<[Curves; 3]> = Vec::new();
    for (name, sc, s0) in &rows {
        let set_point = name.starts_with("V-A");
        let laws = Laws {
            peng: if set_point { peng_set } else { peng },
            lee,
            lee_sat,
        };
        let mut c: [Curves; 3] = Default::default();
        for (i, law) in LAW_NAMES.iter().enumerate() {
            let r = laws.fly(i, sc.as_ref(), *s0, &mut c[i]);
            print_row(name, law, f_max, &r);
        }
        curves.push(c);
    }

    let dir = Path::new("out/compare_controllers");
    std::fs::create_dir_all(dir).expect("the output folder can be created");
    let mut panels = Vec::new();
    for ((name, _, _), c) in rows.iter().zip(&curves) {
        for (what, unit, floor) in [
            ("position error", "‖e_p‖ (m)", 1e-6),
            ("attitude error", "angle (rad)", 1e-6),
        ] {
            let pick = |k: usize| {
                if what.starts_with("position") {
                    &c[k].position
                } else {
                    &c[k].attitude
                }
            };
            panels.push(Panel {
                title: format!("{name}: {what}"),
                y_label: unit,
                y_floor: floor,
                curves: (0..3)
                    .map(|k| Curve {
                        label: LAW_NAMES[k],
                        points: pick(k),
                    })
                    .collect(),
            });
        }
    }
    for file in ["errors.svg", "errors.png"] {
        let path = dir.join(file);
        draw_panels(&path, 2, (800, 360), &panels).expect("the figure can be drawn");
        println!();
        println!("wrote {}", path.display());
    }
}
