//! One formation step (RK4, continuous control, Paper kinematics) on a layered DAG of
//! width 10 with up to 3 parents, for n = 3, 100, 1000 and 10 000 followers. The
//! throughput is reported per follower, which must stay flat (linear scaling).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use vtol_formation::{Formation, layered_swarm};

fn formation(n: usize) -> Formation<f64> {
    Formation::new(layered_swarm(n, 10, 10, 7).expect("valid layout")).expect("valid formation")
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("formation_step_rk4");
    for n in [3usize, 100, 1000, 10_000] {
        let mut f = formation(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| {
                f.step(black_box(1e-3)).expect("step");
            })
        });
    }
    group.finish();
}

/// The per-level parallel step (rayon) on wide layered DAGs (5 levels), against the
/// sequential step on the same graph: the `parallel` / `sequential` ratio is the speedup.
fn bench_parallel(c: &mut Criterion) {
    let mut group = c.benchmark_group("formation_step_rk4_levels");
    for n in [1000usize, 10_000] {
        for parallel in [false, true] {
            let mut f = wide(n);
            f.set_parallel(parallel);
            group.throughput(Throughput::Elements(n as u64));
            let name = if parallel { "parallel" } else { "sequential" };
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| f.step(black_box(1e-2)).expect("step"))
            });
        }
    }
    group.finish();
}

fn wide(n: usize) -> Formation<f64> {
    let cfg = layered_swarm(n, n.div_ceil(5), 100, 7).expect("valid layout");
    Formation::new(cfg).expect("valid formation")
}

criterion_group!(benches, bench, bench_parallel);
criterion_main!(benches);
