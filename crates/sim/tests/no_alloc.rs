//! The runner's stepping loop does not allocate: between the first progress report (after
//! step 0) and the last one, a counting global allocator sees no allocation, although
//! the loop steps the formation, updates the per-step extremes and writes log rows.
//! One test function only, so that no parallel test disturbs the count.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn stepping_loop_does_not_allocate() {
    // 5 s of the V-B scenario: 5 000 steps, 101 log instants, 100 progress reports.
    let text = include_str!("../../../scenarios/paper_formation.toml").replacen(
        "duration_s = 60.0",
        "duration_s = 5.0",
        1,
    );
    let scenario = vtol_sim::Scenario::from_toml_str(&text).unwrap_or_else(|e| panic!("{e}"));
    let mut first: Option<usize> = None;
    let mut last = 0usize;
    let mut reports = 0usize;
    let run = vtol_sim::run_with_progress(&scenario, &mut |_| {
        let now = ALLOCATIONS.load(Ordering::Relaxed);
        first.get_or_insert(now);
        last = now;
        reports += 1;
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(reports >= 100, "only {reports} reports");
    assert_eq!(run.log.instants(), 101);
    assert_eq!(
        last - first.unwrap_or(last),
        0,
        "allocations in the stepping loop"
    );
}
