//! One source for the paper's Section V settings: `scenarios/paper_set_point.toml` (V-A)
//! and `scenarios/paper_formation.toml` (V-B) must restate exactly the values of
//! `vtol_formation::paper`, which `flying_leader`, the examples, tests and benches use.
//! Exact comparisons: both sides are decimal literals of the same values.

use vtol::formation::paper::{self, FollowerSetting};
use vtol::sim::Scenario;
use vtol::sim::scenario::{Follower, Inertia, LeaderInputsSpec};

fn parse(text: &str) -> Scenario {
    Scenario::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"))
}

/// The settings shared by both simulations: vehicle, gains, `f_min`, graph, horizon, step.
fn check_common(s: &Scenario) {
    let tag = &s.name;
    assert_eq!(s.vehicle.mass_kg, paper::MASS_KG, "{tag}: vehicle.mass_kg");
    assert_eq!(
        s.vehicle.inertia_kg_m2,
        Inertia::Diagonal(paper::INERTIA_DIAG_KG_M2),
        "{tag}: vehicle.inertia_kg_m2"
    );
    assert_eq!(
        s.vehicle.gravity_m_s2,
        paper::GRAVITY_M_S2,
        "{tag}: gravity"
    );
    let g = &s.gains;
    assert_eq!(
        [g.k1, g.k2, g.alpha1, g.alpha2, g.f_min_n],
        [
            paper::K1,
            paper::K2,
            paper::ALPHA1,
            paper::ALPHA2,
            paper::F_MIN_N
        ],
        "{tag}: [gains]"
    );
    let edges: Vec<(usize, usize)> = s.graph.edges.iter().map(|e| (e.child, e.parent)).collect();
    assert_eq!(edges, paper::FIG4_EDGES, "{tag}: graph.edges (Fig. 4)");
    let lambda_32 = s
        .graph
        .edges
        .iter()
        .find(|e| (e.child, e.parent) == (3, 2))
        .and_then(|e| e.lambda)
        .unwrap_or(s.graph.default_lambda);
    assert_eq!(lambda_32, paper::FIG4_LAMBDA_32, "{tag}: λ_32");
    assert_eq!(
        s.simulation.duration_s,
        paper::DURATION_S,
        "{tag}: duration"
    );
    assert_eq!(s.simulation.integrator.step_s, paper::STEP_S, "{tag}: step");
}

fn check_followers(s: &Scenario, expected: &[FollowerSetting]) {
    assert_eq!(s.followers.len(), expected.len(), "{}: followers", s.name);
    for (k, (f, e)) in s.followers.iter().zip(expected).enumerate() {
        let at = format!("{}: followers[{k}]", s.name);
        let Follower {
            position_m,
            velocity_m_s,
            euler_rad,
            euler_deg,
            angular_velocity_rad_s,
            offset_m,
            ..
        } = f;
        assert_eq!(*position_m, e.position_m, "{at}.position_m");
        assert_eq!(*euler_deg, Some(e.euler_deg), "{at}.euler_deg");
        assert_eq!(*euler_rad, None, "{at}: give the angles in degrees");
        assert_eq!(*offset_m, e.offset_m, "{at}.offset_m");
        assert_eq!(*velocity_m_s, [0.0; 3], "{at}: v_i(0) = 0");
        assert_eq!(*angular_velocity_rad_s, [0.0; 3], "{at}: ω_i(0) = 0");
        // The same initial state either way (same conversion, bit for bit).
        assert_eq!(
            f.initial_state(k).unwrap_or_else(|e| panic!("{e}")),
            e.initial_state(),
            "{at}"
        );
    }
}

#[test]
fn section_v_a_scenario_matches_the_paper_module() {
    let s = parse(include_str!("../scenarios/paper_set_point.toml"));
    check_common(&s);
    let l = &s.leader;
    assert_eq!(l.position_m, paper::SET_POINT_LEADER_POSITION_M);
    assert_eq!(l.velocity_m_s, [0.0; 3]);
    assert_eq!(l.euler_deg, Some(paper::SET_POINT_LEADER_EULER_DEG));
    assert_eq!(l.angular_velocity_rad_s, [0.0; 3]);
    // A fixed leader: f0 = m g, τ0 = 0.
    assert_eq!(l.inputs, LeaderInputsSpec::Hover);
    check_followers(&s, &paper::SET_POINT_FOLLOWERS);
}

#[test]
fn section_v_b_scenario_matches_the_paper_module() {
    let s = parse(include_str!("../scenarios/paper_formation.toml"));
    check_common(&s);
    let l = &s.leader;
    assert_eq!(l.position_m, paper::FORMATION_LEADER_POSITION_M);
    assert_eq!(l.velocity_m_s, paper::FORMATION_LEADER_VELOCITY_M_S);
    assert_eq!(l.euler_deg, Some(paper::FORMATION_LEADER_EULER_DEG));
    assert_eq!(l.angular_velocity_rad_s, [0.0; 3]);
    assert_eq!(
        l.inputs,
        LeaderInputsSpec::SinusoidalTorque {
            thrust_n: paper::FORMATION_LEADER_THRUST_N,
            amplitude_n_m: paper::FORMATION_LEADER_TORQUE_AMPLITUDE_N_M,
            angular_frequency_rad_s: paper::FORMATION_LEADER_TORQUE_FREQUENCY_RAD_S,
        }
    );
    assert_eq!(
        l.initial_state().unwrap_or_else(|e| panic!("{e}")),
        paper::formation_leader_state()
    );
    check_followers(&s, &paper::FORMATION_FOLLOWERS);
}

/// `flying_leader` (benches, swarm studies, formation tests) is the V-B configuration of
/// the scenario file, not a near copy.
#[test]
fn flying_leader_is_the_section_v_b_configuration() {
    let s = parse(include_str!("../scenarios/paper_formation.toml"));
    let graph = paper::fig4_graph().unwrap_or_else(|e| panic!("{e}"));
    let followers = paper::FORMATION_FOLLOWERS
        .iter()
        .map(FollowerSetting::initial_state)
        .collect();
    let offsets = paper::FORMATION_FOLLOWERS
        .iter()
        .map(FollowerSetting::offset)
        .collect();
    let cfg = vtol::formation::flying_leader(graph, followers, offsets);
    let mut ours = vtol::formation::Formation::new(cfg).unwrap_or_else(|e| panic!("{e}"));
    // The simulator's own formation of the file (the real API, as `vtol-sim run` builds it).
    let mut from_file = vtol::sim::setup::build(&s).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(ours.params(), from_file.params());
    assert_eq!(ours.law().gains(), from_file.law().gains());
    assert_eq!(ours.law().f_min(), from_file.law().f_min());
    assert_eq!(ours.states(), from_file.states());
    assert_eq!(ours.offsets(), from_file.offsets());
    assert_eq!(ours.graph().edges(), from_file.graph().edges());
    assert_eq!(
        (ours.kinematics(), ours.method(), ours.control_mode()),
        (
            from_file.kinematics(),
            from_file.method(),
            from_file.control_mode()
        )
    );
    for i in 1..=ours.followers() {
        assert_eq!(ours.lambda(i), from_file.lambda(i), "follower {i}");
    }
    // The leader schedules and everything else agree: the same states, bit for bit, after
    // 2 s at the file's step (the leader's torque schedule is sampled at every stage).
    let dt = s.simulation.integrator.step_s;
    for _ in 0..2000 {
        ours.step(dt).unwrap_or_else(|e| panic!("{e}"));
        from_file.step(dt).unwrap_or_else(|e| panic!("{e}"));
    }
    assert_eq!(ours.leader_inputs(), from_file.leader_inputs());
    assert_eq!(ours.states(), from_file.states());
}
