//! A fixed amount of work for instruction-count and cache profiles (the criterion bench's
//! swarm: `layered_swarm(n, 10, 10, 7)`, RK4 at 1 ms): `n` followers, `steps` steps.
//!
//! Run: `valgrind --tool=callgrind target/release/examples/step_profile 10000 4` and
//! subtract a `… 10000 0` run (construction and the initial evaluation).

use vtol_formation::{Formation, layered_swarm};

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let n = args.first().copied().unwrap_or(100);
    let steps = args.get(1).copied().unwrap_or(100);
    let cfg = layered_swarm(n, 10, 10, 7).expect("valid layout");
    let mut f = Formation::new(cfg).expect("valid formation");
    for _ in 0..steps {
        f.step(1e-3).expect("step");
    }
    println!("{n} followers, {steps} steps, t = {}", f.time());
}
