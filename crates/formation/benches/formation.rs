//! One formation step (RK4, continuous control, Paper kinematics) on a layered DAG of
//! width 10 with up to 3 parents, for n = 3, 100, 1000 and 10 000 followers. The
//! throughput is reported per follower, which must stay flat (linear scaling).

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Vector3;
use vtol_control::Gains;
use vtol_dynamics::{SinusoidalTorque, VehicleParams, VehicleState};
use vtol_formation::{Formation, FormationConfig, layered};
use vtol_so3::exp;

fn formation(n: usize) -> Formation<f64> {
    let params = VehicleParams::paper();
    let graph = layered(n, 10, 3, 7).expect("valid layout");
    let offsets: Vec<_> = (0..n)
        .map(|k| Vector3::new((k % 10) as f64 * 5.0, (k / 10) as f64 * 5.0, -10.0))
        .collect();
    let followers: Vec<_> = offsets
        .iter()
        .map(|d| {
            VehicleState::at_rest(
                d + Vector3::new(1.0, -1.0, 2.0),
                exp(&Vector3::new(0.1, 0.1, 0.2)),
            )
        })
        .collect();
    let mut leader = VehicleState::at_rest(Vector3::zeros(), exp(&Vector3::new(0.0, 0.0, 1.0)));
    leader.velocity = Vector3::new(0.45, 0.55, 0.5);
    let cfg = FormationConfig::new(
        params,
        Gains::paper(),
        43.3,
        leader,
        Box::new(SinusoidalTorque::paper()),
        graph,
        followers,
        offsets,
    );
    Formation::new(cfg).expect("valid formation")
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
    let graph = layered(n, n.div_ceil(5), 3, 7).expect("valid layout");
    let offsets: Vec<_> = (0..n)
        .map(|k| Vector3::new((k % 100) as f64 * 5.0, (k / 100) as f64 * 5.0, -10.0))
        .collect();
    let followers: Vec<_> = offsets
        .iter()
        .map(|d| {
            VehicleState::at_rest(
                d + Vector3::new(1.0, -1.0, 2.0),
                exp(&Vector3::new(0.1, 0.1, 0.2)),
            )
        })
        .collect();
    let mut leader = VehicleState::at_rest(Vector3::zeros(), exp(&Vector3::new(0.0, 0.0, 1.0)));
    leader.velocity = Vector3::new(0.45, 0.55, 0.5);
    let cfg = FormationConfig::new(
        VehicleParams::paper(),
        Gains::paper(),
        43.3,
        leader,
        Box::new(SinusoidalTorque::paper()),
        graph,
        followers,
        offsets,
    );
    Formation::new(cfg).expect("valid formation")
}

criterion_group!(benches, bench, bench_parallel);
criterion_main!(benches);
