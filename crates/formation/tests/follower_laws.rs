//! A law per follower (`Formation::with_follower_laws`, `AnyLaw`): all-Peng is bit for bit
//! `Formation::new`; in a mixed fleet each follower flies its own law (a follower whose
//! parent is the leader matches, bit for bit, the same follower of a fleet that flies its
//! law throughout); the recorded outputs are that law's; bad law lists are refused.

use nalgebra::Vector3;
use vtol_control::{AnyLaw, AnyOutput, Controller, Gains, LeeController, LeeFeedback, LeeGains};
use vtol_dynamics::{SinusoidalTorque, VehicleParams, VehicleState};
use vtol_formation::{Edge, Formation, FormationConfig, FormationError, Graph};
use vtol_so3::from_euler;

/// Section V-B: the flying leader, Fig. 4 (3 ← {1, 2}).
fn section_vb() -> FormationConfig<f64> {
    let graph = Graph::new(
        3,
        &[
            Edge::new(1, 0),
            Edge::new(2, 0),
            Edge::new(3, 1),
            Edge::new(3, 2),
        ],
    )
    .unwrap();
    let mut leader = VehicleState::at_rest(Vector3::zeros(), from_euler(0.0, 0.0, 1.0));
    leader.velocity = Vector3::new(0.45, 0.55, 0.5);
    let followers = vec![
        VehicleState::at_rest(Vector3::new(0.0, 30.0, -40.0), from_euler(0.6, 0.4, 0.8)),
        VehicleState::at_rest(Vector3::new(-50.0, 30.0, -20.0), from_euler(0.6, 0.0, 0.0)),
        VehicleState::at_rest(Vector3::new(-30.0, 0.0, -30.0), from_euler(1.0, 0.0, 0.0)),
    ];
    let offsets = vec![
        Vector3::new(-20.0, -20.0, -8.0),
        Vector3::new(-40.0, -30.0, -15.0),
        Vector3::new(25.0, -25.0, -15.0),
    ];
    FormationConfig::new(
        VehicleParams::paper(),
        Gains::paper(),
        43.0,
        (leader, Box::new(SinusoidalTorque::paper())),
        graph,
        followers,
        offsets,
    )
}

fn peng() -> AnyLaw<f64> {
    AnyLaw::Peng(Controller::new(VehicleParams::paper(), Gains::paper(), 43.0).unwrap())
}

fn lee() -> AnyLaw<f64> {
    let p = VehicleParams::paper();
    let g = Gains::paper();
    let gains = LeeGains::uniform(p.mass() * g.k1, p.mass() * g.k2, g.alpha1 / 4.0, g.alpha2);
    AnyLaw::Lee(
        LeeController::new(p, gains)
            .unwrap()
            .with_feedback(LeeFeedback::Saturated),
    )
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

const STEPS: usize = 400;

#[test]
fn all_peng_is_formation_new_bit_for_bit() {
    let mut a = Formation::new(section_vb()).unwrap();
    let mut b = Formation::with_follower_laws(section_vb(), vec![peng(); 3], None).unwrap();
    for _ in 0..STEPS {
        a.step(1e-3).unwrap();
        b.step(1e-3).unwrap();
    }
    for (x, y) in a.states().iter().zip(b.states()) {
        assert_eq!(bits(x), bits(y));
    }
    assert!(a.law_outputs().eq(b.law_outputs()));
}

#[test]
fn each_follower_flies_its_own_law() {
    let mut mixed =
        Formation::with_follower_laws(section_vb(), vec![peng(), lee(), peng()], None).unwrap();
    let mut all_peng = Formation::new(section_vb()).unwrap();
    let mut all_lee = Formation::with_law(section_vb(), lee(), None).unwrap();
    for _ in 0..STEPS {
        mixed.step(1e-3).unwrap();
        all_peng.step(1e-3).unwrap();
        all_lee.step(1e-3).unwrap();
    }
    // Followers 1 and 2 read only the leader: each matches the fleet of its own law.
    assert_eq!(bits(&mixed.states()[1]), bits(&all_peng.states()[1]));
    assert_eq!(bits(&mixed.states()[2]), bits(&all_lee.states()[2]));
    // ... and not the other law's (the laws really differ there).
    assert_ne!(bits(&mixed.states()[2]), bits(&all_peng.states()[2]));
    assert!(matches!(mixed.follower_law(1), Some(AnyLaw::Peng(_))));
    assert!(matches!(mixed.follower_law(2), Some(AnyLaw::Lee(_))));
    assert!(mixed.follower_law(0).is_none() && mixed.follower_law(4).is_none());
    for i in 1..=3 {
        let out = mixed.any_output(i).unwrap().unwrap();
        assert_eq!(&out.law(), mixed.law_output(i).unwrap(), "follower {i}");
        assert_eq!(matches!(out, AnyOutput::Lee(_)), i == 2);
    }
}

#[test]
fn refuses_bad_law_lists() {
    let field = |r: Result<Formation<f64, AnyLaw<f64>>, FormationError>| match r {
        Err(FormationError::InvalidConfig { field, value, .. }) => (field, value),
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("accepted"),
    };
    assert_eq!(
        field(Formation::with_follower_laws(section_vb(), vec![], None)),
        ("laws", 3.0)
    );
    assert_eq!(
        field(Formation::with_follower_laws(
            section_vb(),
            vec![peng(); 2],
            None
        )),
        ("laws", 2.0)
    );
    let mut other = VehicleParams::paper();
    other = VehicleParams::new(other.mass() * 2.0, *other.inertia(), other.gravity()).unwrap();
    let heavy = AnyLaw::Peng(Controller::new(other, Gains::paper(), 86.0).unwrap());
    assert_eq!(
        field(Formation::with_follower_laws(
            section_vb(),
            vec![peng(), peng(), heavy],
            None
        )),
        ("laws", 3.0)
    );
}
