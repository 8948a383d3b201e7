//! Followers compensating external forces (`FormationConfig::compensation`): a constant
//! wind leaves no steady error with the integral action (and one without it), rotor drag
//! on a circle is mostly removed by the drag feed-forward; without compensation the
//! formation is unchanged bit for bit.

use nalgebra::{Rotation3, Vector3};
use vtol_control::Trajectory;
use vtol_control::disturbance::IntegralAction;
use vtol_control::presets::Preset;
use vtol_control::trajectory::{Circle, Hover, YawMode};
use vtol_dynamics::{ConstantSchedule, LinearDrag, VehicleState};
use vtol_formation::{Compensation, Edge, FaultConfig, Formation, FormationConfig, Graph, Wind};

fn config(traj: Box<dyn Trajectory<f64> + Send>, start: VehicleState<f64>) -> FormationConfig<f64> {
    let p = Preset::<f64>::small_quadrotor();
    let graph = Graph::new(
        1,
        &[Edge {
            child: 1,
            parent: 0,
            weight: 1.0,
        }],
    )
    .expect("graph");
    let mut c = FormationConfig::new(
        p.params,
        p.gains,
        4.6,
        (start, Box::new(ConstantSchedule::hover(&p.params))),
        graph,
        vec![start],
        vec![Vector3::zeros()],
    );
    c.leader_trajectory = Some(traj);
    c
}

/// Second-half RMS and final position error of follower 1 over `steps` of `dt`.
fn fly(c: FormationConfig<f64>, steps: usize, dt: f64) -> (f64, f64) {
    let p = Preset::<f64>::small_quadrotor();
    let law = p.controller(4.6).expect("preset");
    let mut f = Formation::with_law(c, law, None).expect("formation");
    let (mut sum, mut n, mut last) = (0.0, 0, 0.0);
    for k in 0..steps {
        f.step(dt).expect("step");
        last = (f.states()[1].position - f.states()[0].position).norm();
        if k >= steps / 2 {
            sum += last * last;
            n += 1;
        }
    }
    ((sum / n as f64).sqrt(), last)
}

fn integral() -> IntegralAction<f64> {
    let p = Preset::<f64>::small_quadrotor();
    IntegralAction::new(&p.controller(4.6).expect("preset"), 4.0, 1.5).expect("valid")
}

#[test]
fn a_constant_wind_leaves_no_steady_error_with_the_integral_action() {
    let x0 = VehicleState::at_rest(Vector3::new(0.0, 0.0, -2.0), Rotation3::identity());
    let hover = Hover {
        position: x0.position,
        yaw: 0.0,
    };
    let wind = |c: &mut FormationConfig<f64>| {
        c.faults = FaultConfig {
            wind: Some(Wind {
                constant: [0.4, -0.2, 0.0],
                ..Wind::default()
            }),
            ..FaultConfig::default()
        };
    };
    let mut plain = config(Box::new(hover), x0);
    wind(&mut plain);
    let (_, e_plain) = fly(plain, 3000, 0.01);
    let mut comp = config(Box::new(hover), x0);
    wind(&mut comp);
    comp.compensation = Compensation {
        drag: None,
        integral: Some(integral()),
    };
    let (_, e_comp) = fly(comp, 3000, 0.01);
    // Without it the wind's 0.9 m/s² is balanced by the saturated feedback: an error of
    // the order of a metre; with it the error decays like exp(-t) (slowest pole ~1/s for
    // γ = 4 < k1 k2 = 14.4), 30 s give far below a millimetre.
    eprintln!("constant wind: {e_plain} m without, {e_comp} m with the integral");
    assert!(e_plain > 0.05, "no integral: {e_plain}");
    assert!(e_comp < 1e-3, "integral: {e_comp}");
}

#[test]
fn drag_feedforward_and_integral_track_a_circle_in_drag_and_wind() {
    let circle = Circle::new(
        Vector3::new(0.0, 0.0, -2.0),
        2.0,
        1.0,
        0.0,
        YawMode::AlongVelocity,
    )
    .expect("circle");
    let p = Preset::<f64>::small_quadrotor();
    let (x0, _) = circle.sample(0.0).leader(&p.params).expect("flyable");
    let drag = Vector3::new(0.15, 0.15, 0.05);
    let disturbed = |comp: Compensation<f64>| {
        let mut c = config(Box::new(circle), x0);
        c.drag = Some(LinearDrag::new(drag).expect("drag"));
        c.faults = FaultConfig {
            wind: Some(Wind {
                constant: [0.375, 0.0, 0.0],
                ..Wind::default()
            }),
            ..FaultConfig::default()
        };
        c.compensation = comp;
        fly(c, 2000, 0.01).0
    };
    let none = disturbed(Compensation::default());
    let both = disturbed(Compensation {
        drag: Some(drag),
        integral: Some(integral()),
    });
    // Measured 0.3 m without compensation (the library example); the feed-forward of
    // the model's own drag and the integral for the wind leave about 1 cm.
    eprintln!("circle in drag and wind: {none} m uncompensated, {both} m compensated");
    assert!(none > 0.1, "uncompensated: {none}");
    assert!(both < 0.02, "compensated: {both}");
}

#[test]
fn no_compensation_is_bit_identical_to_the_default() {
    let circle = Circle::new(
        Vector3::new(0.0, 0.0, -2.0),
        2.0,
        1.0,
        0.0,
        YawMode::AlongVelocity,
    )
    .expect("circle");
    let p = Preset::<f64>::small_quadrotor();
    let (x0, _) = circle.sample(0.0).leader(&p.params).expect("flyable");
    let start = VehicleState::at_rest(
        x0.position + Vector3::new(0.5, 0.0, 0.0),
        Rotation3::identity(),
    );
    let run = |explicit: bool| {
        let mut c = config(Box::new(circle), x0);
        c.followers = vec![start];
        if explicit {
            c.compensation = Compensation {
                drag: None,
                integral: None,
            };
            c.drag = None;
        }
        let mut f = Formation::with_law(c, p.controller(4.6).expect("preset"), None).expect("f");
        for _ in 0..200 {
            f.step(0.01).expect("step");
        }
        let s = f.states()[1];
        s.position
            .iter()
            .chain(s.velocity.iter())
            .map(|x| x.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(run(false), run(true));
}
