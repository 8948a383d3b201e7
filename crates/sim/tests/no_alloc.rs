//! The runner's stepping loop does not allocate: between the first progress report (after
//! step 0) and the last one, a counting global allocator sees no allocation, although
//! the loop steps the formation, updates the per-step extremes and writes log rows.
//! One test function only, so that no parallel test disturbs the count.

#[global_allocator]
static GLOBAL: vtol_testkit::CountingAllocator = vtol_testkit::CountingAllocator;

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
    let (run, _) = vtol_testkit::allocations_during(|| {
        vtol_sim::run_with_progress(&scenario, &mut |_| {
            let now = vtol_testkit::allocations();
            first.get_or_insert(now);
            last = now;
            reports += 1;
            true
        })
    });
    let run = run.unwrap_or_else(|e| panic!("{e}"));
    assert!(reports >= 100, "only {reports} reports");
    assert_eq!(run.log.instants(), 101);
    assert_eq!(
        last - first.unwrap_or(last),
        0,
        "allocations in the stepping loop"
    );
}
