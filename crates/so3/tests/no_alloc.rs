//! The per-step operations of `vtol-so3` never allocate: counted with a wrapping global
//! allocator. One test function only, so that no parallel test disturbs the count.

use nalgebra::{Matrix3, Vector3};
use vtol_so3::*;

#[global_allocator]
static GLOBAL: vtol_testkit::CountingAllocator = vtol_testkit::CountingAllocator;

fn step(k: usize) -> f64 {
    let t = k as f64 * 1e-3;
    let w = Vector3::new(0.3 + t, -1.2, 2.9 - t);
    let r = exp(&w);
    let l = log(&r);
    let g = geodesic(&r, &exp(&(w * -0.5)), 0.3);
    let jr =
        right_jacobian(&l) * right_jacobian_inv(&l) + left_jacobian(&l) * left_jacobian_inv(&l);
    let jd = right_jacobian_derivative(&l, &w);
    let e = to_euler(&g);
    let f = from_euler(e.x, e.y, e.z);
    let p = nearest_rotation(&(f.matrix() + Matrix3::identity() * 1e-6)).map_or(0.0, |p| p[(0, 0)]);
    let c = rotation_from_matrix(r.matrix(), 1e-12).map_or(0.0, |c| c[(1, 1)]);
    let a = attitude_error(&(r.transpose() * g)).map_or(0.0, |a| a.psi);
    angle(&g) + distance(&r, &g) + jr.trace() + jd.trace() + p + c + a + vee(&hat(&w)).x
}

#[test]
fn per_step_operations_do_not_allocate() {
    let mut acc = 0.0;
    for k in 0..10 {
        acc += step(k); // warm-up
    }
    let ((), n) = vtol_testkit::allocations_during(|| {
        for k in 0..1000 {
            acc += step(k);
        }
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "allocations during 1000 steps");
}
