//! Zero heap allocations in `Formation::step` after construction (both control modes,
//! both kinematics modes), measured with a counting global allocator. One test function
//! so that no parallel test disturbs the count.

use nalgebra::Vector3;
use vtol_control::{Controller, HeadingMode, HybridHeading};
use vtol_dynamics::VehicleState;
use vtol_formation::faults::{Airframe, RotorAllocation};
use vtol_formation::{
    ControlMode, FaultConfig, Formation, KinematicsMode, ParentLoss, RotorLimits, SensorNoise,
    Wind, flying_leader, layered,
};
use vtol_so3::exp;

#[global_allocator]
static GLOBAL: vtol_testkit::CountingAllocator = vtol_testkit::CountingAllocator;

fn formation(
    kinematics: KinematicsMode,
    control: ControlMode<f64>,
    faults: FaultConfig,
    hybrid: bool,
) -> Formation<f64> {
    let graph = layered(12, 3, 3, 42).unwrap();
    let offsets: Vec<_> = (0..12)
        .map(|k| Vector3::new(5.0 * k as f64, -3.0 * k as f64, -10.0))
        .collect();
    let followers: Vec<_> = offsets
        .iter()
        .enumerate()
        .map(|(k, d)| {
            VehicleState::at_rest(
                d + Vector3::new(2.0, -1.0, 3.0),
                exp(&Vector3::new(0.1 * k as f64 / 12.0, 0.2, 0.3)),
            )
        })
        .collect();
    let mut cfg = flying_leader(graph, followers, offsets);
    cfg.kinematics = kinematics;
    cfg.control = control;
    cfg.faults = faults;
    if hybrid {
        // One heading logic state per follower, selected at every recorded evaluation.
        let law = Controller::new(cfg.params, cfg.gains, cfg.f_min)
            .and_then(|c| c.with_heading(HeadingMode::Hybrid(HybridHeading::default())))
            .unwrap();
        Formation::with_law(cfg, law, None).unwrap()
    } else {
        Formation::new(cfg).unwrap()
    }
}

/// Every fault on, with parent losses (one leaving an orphan) inside the counted window.
fn all_faults() -> FaultConfig {
    FaultConfig {
        seed: 3,
        sensor_noise: Some(SensorNoise {
            position: 0.01,
            velocity: 0.01,
            attitude: 0.001,
            angular_velocity: 0.001,
        }),
        rotor_limits: Some(RotorLimits {
            arm_length: 0.25,
            torque_coefficient: 0.016,
            thrust_coefficient: 8.5e-6,
            min_thrust: 0.0,
            max_thrust: 30.0,
            layout: Airframe::X,
            allocation: RotorAllocation::Prioritized,
        }),
        wind: Some(Wind {
            constant: [0.3, 0.0, 0.0],
            gust_amplitude: 0.3,
            ..Wind::default()
        }),
        delay_periods: 3,
        parent_loss: vec![
            ParentLoss {
                parent: 0,
                time: 0.5,
                child: None,
            },
            ParentLoss {
                parent: 4,
                time: 1.0,
                child: None,
            },
        ],
    }
}

#[test]
fn formation_step_does_not_allocate() {
    // The counter sees this thread's allocations.
    let (probe, n) =
        vtol_testkit::allocations_during(|| std::hint::black_box(Vec::<u8>::with_capacity(8)));
    assert_eq!(n, 1);
    drop(probe);
    for kinematics in [KinematicsMode::Paper, KinematicsMode::Exact] {
        for control in [
            ControlMode::Continuous,
            ControlMode::ZeroOrderHold { period: 0.013 },
        ] {
            for (faults, parallel, hybrid) in [
                (FaultConfig::default(), false, false),
                (FaultConfig::default(), false, true),
                (all_faults(), false, false),
                (all_faults(), false, true),
                (all_faults(), true, false),
            ] {
                let mut f = formation(kinematics, control, faults.clone(), hybrid);
                #[cfg(feature = "parallel")]
                f.set_parallel(parallel);
                #[cfg(not(feature = "parallel"))]
                let _ = parallel;
                // Warm-up.
                for _ in 0..10 {
                    f.step(0.005).unwrap();
                }
                let mut ok = true;
                let ((), n) = vtol_testkit::allocations_during(|| {
                    for _ in 0..500 {
                        ok &= f.step(0.005).is_ok();
                    }
                });
                assert!(ok, "every step succeeded");
                assert_eq!(n, 0, "{kinematics:?} {control:?}");
                // The steps did something (guards against a vacuous loop).
                assert!((f.time() - 2.55).abs() < 1e-9);
                if !faults.is_off() {
                    assert!(f.orphaned(1), "the loss happened inside the window");
                }
            }
        }
    }
}
