//! exp, log (generic and near-π) and geodesic, each beside nalgebra's equivalent.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Rotation3, Vector3};
use vtol_so3::{exp, geodesic, log};

fn inputs() -> (Vector3<f64>, Vector3<f64>, Rotation3<f64>, Rotation3<f64>) {
    let generic = Vector3::new(0.4, -1.1, 0.7);
    let near_pi = Vector3::new(0.48, -0.6, 0.64) * (std::f64::consts::PI - 1e-6);
    (
        generic,
        near_pi,
        Rotation3::from_scaled_axis(generic),
        Rotation3::from_scaled_axis(near_pi),
    )
}

fn bench(c: &mut Criterion) {
    let (w, w_pi, r, r_pi) = inputs();
    let _ = w_pi; // exp near π costs the same as generic exp (no branch)
    let a = Rotation3::from_scaled_axis(Vector3::new(-0.2, 0.5, 1.3));

    let mut g = c.benchmark_group("exp");
    g.bench_function("vtol_so3::exp", |b| b.iter(|| exp(black_box(&w))));
    g.bench_function("nalgebra::from_scaled_axis", |b| {
        b.iter(|| Rotation3::from_scaled_axis(*black_box(&w)))
    });
    g.finish();

    let mut g = c.benchmark_group("log_generic");
    g.bench_function("vtol_so3::log", |b| b.iter(|| log(black_box(&r))));
    g.bench_function("nalgebra::scaled_axis", |b| {
        b.iter(|| black_box(&r).scaled_axis())
    });
    g.finish();

    let mut g = c.benchmark_group("log_near_pi");
    g.bench_function("vtol_so3::log", |b| b.iter(|| log(black_box(&r_pi))));
    g.bench_function("nalgebra::scaled_axis", |b| {
        b.iter(|| black_box(&r_pi).scaled_axis())
    });
    g.finish();

    let mut g = c.benchmark_group("geodesic");
    g.bench_function("vtol_so3::geodesic", |b| {
        b.iter(|| geodesic(black_box(&a), black_box(&r), black_box(0.3)))
    });
    g.bench_function("nalgebra::powf", |b| {
        b.iter(|| {
            let (a, r) = (black_box(&a), black_box(&r));
            a * (a.transpose() * r).powf(black_box(0.3))
        })
    });
    g.bench_function("nalgebra::UnitQuaternion::slerp", |b| {
        let (qa, qr) = (
            nalgebra::UnitQuaternion::from_rotation_matrix(&a),
            nalgebra::UnitQuaternion::from_rotation_matrix(&r),
        );
        b.iter(|| black_box(&qa).slerp(black_box(&qr), black_box(0.3)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
