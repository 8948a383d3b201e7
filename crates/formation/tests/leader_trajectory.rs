//! A leader flying a trajectory exactly (`FormationConfig::leader_trajectory`): its state
//! and inputs are the closed-form flat leader at every step, and a follower with a zero
//! offset that starts on it tracks it to integration accuracy.

use nalgebra::{Rotation3, Vector3};
use vtol_control::trajectory::{Circle, MinimumSnap, YawMode};
use vtol_control::{Gains, Trajectory};
use vtol_dynamics::{ConstantSchedule, VehicleParams, VehicleState};
use vtol_formation::{ControlMode, Edge, Formation, FormationConfig, Graph};

fn circle() -> Circle<f64> {
    Circle::new(
        Vector3::new(0.0, 0.0, -5.0),
        2.0,
        0.5,
        0.0,
        YawMode::AlongVelocity,
    )
    .expect("valid circle")
}

/// The paper's vehicle and gains; follower 1 (offset 0) starts on the trajectory's flat
/// leader at t = 0, follower 2 (offset `[1, 0, 0]`, child of 1) at rest 2 m away.
fn config(traj: Box<dyn Trajectory<f64> + Send>, start: VehicleState<f64>) -> FormationConfig<f64> {
    let p = VehicleParams::paper();
    let graph = Graph::new(
        2,
        &[
            Edge {
                child: 1,
                parent: 0,
                weight: 1.0,
            },
            Edge {
                child: 2,
                parent: 1,
                weight: 1.0,
            },
        ],
    )
    .expect("valid graph");
    let far = VehicleState::at_rest(
        start.position + Vector3::new(2.0, 1.0, 0.0),
        Rotation3::identity(),
    );
    let mut c = FormationConfig::new(
        p,
        Gains::paper(),
        43.0,
        // Ignored: the trajectory replaces the open-loop leader.
        (
            VehicleState::at_rest(Vector3::zeros(), Rotation3::identity()),
            Box::new(ConstantSchedule::hover(&p)),
        ),
        graph,
        vec![start, far],
        vec![Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0)],
    );
    c.leader_trajectory = Some(traj);
    c
}

fn bits(s: &VehicleState<f64>) -> Vec<u64> {
    s.position
        .iter()
        .chain(s.velocity.iter())
        .chain(s.attitude.matrix().iter())
        .chain(s.angular_velocity.iter())
        .map(|x| x.to_bits())
        .collect()
}

#[test]
fn the_leader_flies_the_circle_exactly_and_a_follower_on_it_stays_on_it() {
    let p = VehicleParams::paper();
    let c = circle();
    let (x0, _) = c.sample(0.0).leader(&p).expect("flyable");
    let mut f = Formation::new(config(Box::new(c), x0)).expect("valid formation");
    assert_eq!(bits(f.leader()), bits(&x0));
    let dt = 0.01;
    let mut worst = 0.0_f64;
    for _ in 0..500 {
        let t = f.time();
        f.step(dt).expect("step");
        let (x, _) = c.sample(f.time()).leader(&p).expect("flyable");
        assert_eq!(
            bits(f.leader()),
            bits(&x),
            "leader state at t = {}",
            f.time()
        );
        // The inputs recorded at the period's first evaluation (t), in closed form.
        let (_, u) = c.sample(t).leader(&p).expect("flyable");
        assert_eq!(*f.leader_inputs(), u, "leader inputs at t = {t}");
        worst = worst.max((f.states()[1].position - x.position).norm());
    }
    // RK4 at 10 ms on a 12.6 s period: the follower's closed loop is integrated with a
    // local error ~1e-12 m per step; 1e-8 m over 500 steps is far below any tracking
    // error (an integrated leader would drift by its own RK4 error instead).
    assert!(worst < 1e-8, "follower 1 left the circle by {worst:e} m");
    // Follower 2 converges towards follower 1 + [1, 0, 0] (it started 2.2 m away).
    let e2 = (f.states()[2].position - f.states()[1].position - Vector3::new(1.0, 0.0, 0.0)).norm();
    assert!(e2 < 2.0, "follower 2: {e2} m");
}

#[test]
fn zero_order_hold_and_minimum_snap_keep_the_leader_exact() {
    let p = VehicleParams::paper();
    let ts = [0.0, 2.0, 4.0, 6.0, 8.0];
    let ps = [
        Vector3::new(0.0, 0.0, -5.0),
        Vector3::new(1.0, 0.5, -5.5),
        Vector3::new(2.0, -0.5, -6.0),
        Vector3::new(1.0, -1.0, -5.5),
        Vector3::new(0.0, 0.0, -5.0),
    ];
    let m = MinimumSnap::new(&ts, &ps, None).expect("valid waypoints");
    let (x0, _) = m.sample(0.0).leader(&p).expect("flyable");
    let mut c = config(Box::new(m.clone()), x0);
    c.control = ControlMode::ZeroOrderHold { period: 0.02 };
    let mut f = Formation::new(c).expect("valid formation");
    let mut worst = 0.0_f64;
    for _ in 0..400 {
        f.step(0.01).expect("step");
        let (x, _) = m.sample(f.time()).leader(&p).expect("flyable");
        assert_eq!(bits(f.leader()), bits(&x));
        worst = worst.max((f.states()[1].position - x.position).norm());
    }
    // Held for 20 ms, the law lags the reference by O(period): well below 1 cm on a path
    // with accelerations under 1 m/s².
    assert!(worst < 1e-2, "follower 1 under zero-order hold: {worst} m");
    assert!(worst > 0.0, "a held law cannot be exact");
}

#[test]
fn a_free_falling_trajectory_is_refused_with_its_time() {
    // A vertical drop at g needs no thrust: a free fall has no flat leader.
    struct Drop;
    impl Trajectory<f64> for Drop {
        fn sample(&self, t: f64) -> vtol_control::FlatOutputs<f64> {
            let mut f = vtol_control::FlatOutputs::hover(Vector3::new(0.0, 0.0, 5.0 * t * t), 0.0);
            f.velocity.z = 10.0 * t;
            f.acceleration.z = 10.0;
            f
        }
    }
    let x0 = VehicleState::at_rest(Vector3::zeros(), Rotation3::identity());
    let e = Formation::new(config(Box::new(Drop), x0))
        .err()
        .expect("refused");
    assert!(e.to_string().contains("leader trajectory at t = 0"), "{e}");
}
