//! Zero heap allocations per step: a counting global allocator around `System`.
//! One test function only, so that no parallel test disturbs the count.

mod common;

use common::{asymmetric, paper, thrusting_law, tumbling};
use vtol_dynamics::{AdaptiveStepper, Inputs, Method, MultiStepper, step, step_zoh};

#[global_allocator]
static GLOBAL: vtol_testkit::CountingAllocator = vtol_testkit::CountingAllocator;

fn allocations_during(f: impl FnOnce()) -> usize {
    vtol_testkit::allocations_during(f).1
}

#[test]
fn steps_do_not_allocate() {
    let params = asymmetric();
    let x0 = tumbling();
    let held = thrusting_law(0.0, &x0).unwrap();

    // Construction (allocates) happens before counting.
    let n = 8;
    let multi_params = vec![paper(); n];
    let mut multi_states = vec![x0; n];
    let multi_inputs = vec![held; n];
    let mut stepper = MultiStepper::new(n);
    let adaptive = AdaptiveStepper::new(1e-8, 1e-8, 1e-9, 0.1).unwrap();

    let count = allocations_during(|| {
        let mut x = x0;
        for method in [Method::Rk4, Method::LieEuler] {
            for i in 0..1000 {
                let t = i as f64 * 1e-3;
                x = step(method, &params, &x, t, 1e-3, thrusting_law).unwrap();
                x = step_zoh(method, &params, &x, 1e-3, &held).unwrap();
                stepper
                    .step(
                        method,
                        &multi_params,
                        &mut multi_states,
                        t,
                        1e-3,
                        |t, xs, us: &mut [Inputs<f64>]| {
                            for (x, u) in xs.iter().zip(us.iter_mut()) {
                                *u = thrusting_law(t, x)?;
                            }
                            Ok::<_, core::convert::Infallible>(())
                        },
                    )
                    .unwrap();
                stepper
                    .step_zoh(
                        method,
                        &multi_params,
                        &mut multi_states,
                        1e-3,
                        &multi_inputs,
                    )
                    .unwrap();
            }
        }
        let (mut t, mut dt) = (0.0, 0.01);
        for _ in 0..200 {
            let s = adaptive.step(&params, &x, t, dt, thrusting_law).unwrap();
            t += s.dt;
            dt = s.next_dt;
            x = s.state;
        }
        let _ = adaptive.step_zoh(&params, &x, dt, &held).unwrap();
        let _ = adaptive
            .integrate(&params, &x, t, t + 1.0, dt, thrusting_law)
            .unwrap();
        std::hint::black_box(x);
    });
    assert_eq!(count, 0, "{count} heap allocations during stepping");
    // The counter itself works (guards against a vacuous pass).
    let v = allocations_during(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert!(v >= 1);
}
