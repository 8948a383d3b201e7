//! Trajectory leaders, rotor drag and compensation through the scenario path
//! (`[leader] trajectory`, `[vehicle] drag_n_s_m`, `[compensation]` → runner →
//! `summary.json`'s error metrics), on the shipped scenarios, and the refusals of the
//! new keys (each naming its field).

use vtol_sim::{FollowerSummary, Scenario, ScenarioError};

const CIRCLE: &str = include_str!("../../../scenarios/trajectory_circle.toml");
const CIRCLE_DRAG: &str = include_str!("../../../scenarios/trajectory_circle_drag_wind.toml");
const WAYPOINTS: &str = include_str!("../../../scenarios/formation_waypoints.toml");

fn parse(text: &str) -> Scenario {
    Scenario::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"))
}

fn follower(s: &Scenario) -> FollowerSummary {
    let run = vtol_sim::run(s).unwrap_or_else(|e| panic!("{e}"));
    run.summary.followers[0].clone()
}

#[test]
fn circle_drag_free_converges_below_a_millimetre() {
    let f = follower(&parse(CIRCLE));
    eprintln!(
        "drag-free: second-half RMS {:.3e} m, max {:.3e} m",
        f.rms_position_error_second_half_m, f.max_position_error_second_half_m
    );
    // The follower starts 0.5 m off the circle and converges at 2 rad/s: after 20 s the
    // error is e^{-40}-small; the measured value is ~2e-12 m (the leader is exact, RK4 at
    // 2 ms integrates the follower). 1 mm is the Done-when bound.
    assert!(f.rms_position_error_second_half_m < 1e-3);
    assert!(f.max_position_error_second_half_m < 1e-3);
    // The whole run includes the 0.5 m start: its RMS and max are much larger.
    assert!(f.max_position_error_m >= 0.5 && f.rms_position_error_m > 0.05);
    assert!(f.rms_attitude_error_second_half_deg < 1e-3);
    assert!(f.convergence_time_s.is_some());
}

/// The drag + wind circle with the `[compensation]` table replaced by `comp` (TOML, may
/// be empty): the second-half RMS and max position error.
fn drag_wind(comp: &str) -> (f64, f64) {
    let start = CIRCLE_DRAG.find("\n[compensation]").expect("the table") + 1;
    let end = CIRCLE_DRAG.find("\n[simulation]").expect("the table") + 1;
    let text = format!("{}{comp}\n{}", &CIRCLE_DRAG[..start], &CIRCLE_DRAG[end..]);
    let f = follower(&parse(&text));
    (
        f.rms_position_error_second_half_m,
        f.max_position_error_second_half_m,
    )
}

#[test]
fn circle_with_drag_and_wind_needs_the_compensation() {
    let shipped = follower(&parse(CIRCLE_DRAG));
    let none = drag_wind("");
    let integral = drag_wind("[compensation]\nintegral = { gain = 4.0, bound_m_s2 = 1.5 }\n");
    let feedforward = drag_wind("[compensation]\ndrag_feedforward_n_s_m = [0.15, 0.15, 0.05]\n");
    eprintln!(
        "| none | {:.3e} | {:.3e} |\n| integral | {:.3e} | {:.3e} |\n| drag feed-forward | {:.3e} | {:.3e} |\n| both | {:.3e} | {:.3e} |",
        none.0,
        none.1,
        integral.0,
        integral.1,
        feedforward.0,
        feedforward.1,
        shipped.rms_position_error_second_half_m,
        shipped.max_position_error_second_half_m
    );
    // Done-when: < 2 cm with drag, wind and the compensation (measured 7.4 mm).
    assert!(shipped.rms_position_error_second_half_m < 0.02);
    // Without it the drag (0.3 N at 2 m/s) is fought by the saturated feedback alone:
    // measured 0.31 m; the integral alone cannot follow the drag turning with the
    // velocity, the feed-forward alone leaves the wind.
    assert!(none.0 > 0.1, "{none:?}");
    assert!(
        integral.0 > shipped.rms_position_error_second_half_m * 2.0,
        "{integral:?}"
    );
    assert!(
        feedforward.0 > shipped.rms_position_error_second_half_m * 2.0,
        "{feedforward:?}"
    );
}

#[test]
fn formation_waypoints_has_six_waypoints_and_converges() {
    let s = parse(WAYPOINTS);
    let Some(vtol_sim::scenario::trajectory::TrajectorySpec::Waypoints(w)) = &s.leader.trajectory
    else {
        panic!("a waypoints trajectory");
    };
    assert!(w.positions_m.len() >= 5);
    assert_eq!(s.followers.len(), 3);
    // A 10 ms step keeps the test short (the shipped file uses 1 ms).
    let s = parse(&WAYPOINTS.replacen("step_s = 0.001", "step_s = 0.01", 1));
    let run = vtol_sim::run(&s).unwrap_or_else(|e| panic!("{e}"));
    for f in &run.summary.followers {
        // Measured at 1 ms: converged by 36 s, final errors below 1e-6 m.
        assert!(f.convergence_time_s.is_some_and(|t| t < 45.0), "{f:?}");
        assert!(f.final_position_error_m < 1e-3, "{f:?}");
        assert!(f.rms_position_error_m > f.rms_position_error_second_half_m);
    }
}

fn refused(text: &str) -> (String, String) {
    let s = Scenario::from_toml_str(text);
    let e = match s {
        Err(e) => e,
        Ok(s) => vtol_sim::setup::build(&s).err().expect("refused"),
    };
    assert!(
        matches!(e, ScenarioError::Invalid { .. }),
        "not an Invalid error: {e:?}"
    );
    match e {
        ScenarioError::Invalid { path, reason } => (path, reason),
        other => (String::new(), other.to_string()),
    }
}

#[test]
fn the_new_keys_are_refused_with_their_field() {
    let circle_key = "radius_m = 2.0";
    let cases: Vec<(String, &str)> = vec![
        (
            CIRCLE.replacen(circle_key, "radius_m = -2.0", 1),
            "leader.trajectory.circle.radius_m",
        ),
        (
            CIRCLE.replacen("[leader]\n", "[leader]\nposition_m = [1.0, 0.0, 0.0]\n", 1),
            "leader.trajectory",
        ),
        // Assumption 1 along the circle: f_d ≈ 5.12 N is not above 5.2 N.
        (
            CIRCLE.replacen("f_min_n = 4.6", "f_min_n = 5.2", 1),
            "leader.trajectory",
        ),
        (
            WAYPOINTS.replacen("times_s = [0.0, 8.0,", "times_s = [0.0, 0.0,", 1),
            "leader.trajectory.waypoints.times_s",
        ),
        (
            WAYPOINTS.replacen("yaws_rad = [1.047, 1.2,", "yaws_rad = [1.2,", 1),
            "leader.trajectory.waypoints.yaws_rad",
        ),
        (
            CIRCLE_DRAG.replacen("drag_n_s_m = [0.15", "drag_n_s_m = [-0.15", 1),
            "vehicle.drag_n_s_m",
        ),
        // Theorem 1 with the bound: 4.6 − 0.5(7.6 + 2) < 0.
        (
            CIRCLE_DRAG.replacen("bound_m_s2 = 1.5", "bound_m_s2 = 2.0", 1),
            "compensation.integral.bound_m_s2",
        ),
        (
            CIRCLE_DRAG.replacen("gain = 4.0", "gain = 20.0", 1),
            "compensation.integral.gain",
        ),
    ];
    for (text, field) in &cases {
        let (path, reason) = refused(text);
        assert_eq!(&path, field, "{reason}");
    }
}

/// The circle scenario with the leader from the CSV `csv` (written next to it in a
/// fresh folder), read back through `Scenario::from_file`.
fn with_csv(name: &str, csv: &str) -> Result<Scenario, ScenarioError> {
    let dir = std::env::temp_dir().join(format!("vtol_trajsim_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    std::fs::write(dir.join("path.csv"), csv).expect("write csv");
    let start = CIRCLE.find("trajectory = {").expect("key");
    let end = start + CIRCLE[start..].find('\n').expect("line");
    let text = format!(
        "{}trajectory = {{ csv = \"path.csv\" }}{}",
        &CIRCLE[..start],
        &CIRCLE[end..]
    )
    .replacen("duration_s = 40.0", "duration_s = 10.0", 1);
    std::fs::write(dir.join("s.toml"), text).expect("write toml");
    let s = Scenario::from_file(&dir.join("s.toml"))?;
    vtol_sim::setup::build(&s).map(|_| s)
}

#[test]
fn a_csv_trajectory_is_flown_and_bad_files_are_refused() {
    // 0.1 s samples of the 2 m circle at 0.2 rad/s (a slow one: the natural spline's
    // free ends add no large snap), yaw fixed.
    let mut good = String::from("t_s,x_m,y_m,z_m,yaw_rad\n");
    for k in 0..=120 {
        let t = 0.1 * k as f64;
        good += &format!(
            "{t},{},{},-2.0,0.0\n",
            2.0 * (0.2 * t).cos(),
            2.0 * (0.2 * t).sin()
        );
    }
    let s = with_csv("good", &good).unwrap_or_else(|e| panic!("{e}"));
    let run = vtol_sim::run(&s).unwrap_or_else(|e| panic!("{e}"));
    let f = &run.summary.followers[0];
    // The follower starts 0.5 m out and converges within the 10 s.
    assert!(f.final_position_error_m < 1e-2, "{f:?}");
    let bad = [
        ("header", "t,x,y,z\n0,0,0,-2\n1,0,0,-2\n", "header"),
        (
            "number",
            "t_s,x_m,y_m,z_m\n0,0,0,-2\n1,zero,0,-2\n",
            "column x_m",
        ),
        (
            "nan",
            "t_s,x_m,y_m,z_m\n0,0,0,-2\n1,NaN,0,-2\n",
            "non-finite",
        ),
        ("order", "t_s,x_m,y_m,z_m\n0,0,0,-2\n0,1,0,-2\n", "increase"),
        ("short", "t_s,x_m,y_m,z_m\n0,0,0,-2\n", "at least 2"),
    ];
    for (name, text, needle) in bad {
        let e = with_csv(name, text).expect_err("refused");
        let message = e.to_string();
        assert!(
            message.contains("leader.trajectory.csv"),
            "{name}: {message}"
        );
        assert!(message.contains(needle), "{name}: {message}");
    }
}

#[test]
fn the_trajectory_scenarios_round_trip() {
    for text in [CIRCLE, CIRCLE_DRAG, WAYPOINTS] {
        let s = parse(text);
        let back = parse(&s.to_toml_string().unwrap_or_else(|e| panic!("{e}")));
        assert_eq!(back, s);
    }
}
