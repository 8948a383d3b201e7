//! Monte Carlo sweeps through the library: determinism across thread counts, shard +
//! merge equal to the unsharded sweep (byte for byte, figures included), and the
//! fault-free paper scenario converging in every sample.
//!
//! The runs use the shipped V-B scenario with a 5 ms RK4 step (instead of 1 ms) to keep
//! each sample to a fraction of a second in the test profile.

use std::path::{Path, PathBuf};

use vtol_sim::sweep::{self, Shard, SweepPlan, SweepSpec};

mod common;

use common::paper;

fn tmp(tag: &str) -> PathBuf {
    common::fresh_dir("sweep", tag)
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(Result::ok)
        .map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            (name, std::fs::read(e.path()).unwrap_or_default())
        })
        .collect();
    out.sort();
    out
}

#[test]
fn results_do_not_depend_on_threads_or_shards() {
    // 20 s is enough for determinism (convergence is not the point here); 7 samples split
    // 3 ways gives shards of 2, 2 and 3 samples.
    let s = paper(20.0, "[\"png\", \"svg\"]");
    let samples = 7;
    let plan = SweepPlan::new(s, 42, samples, Shard::WHOLE).unwrap_or_else(|e| panic!("{e}"));
    let one = sweep::run_sweep(&plan, Some(1), &|_| {}).unwrap_or_else(|e| panic!("{e}"));
    let two = sweep::run_sweep(&plan, Some(2), &|_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(one.len(), samples);
    let csv1 = sweep::table::to_csv(&one);
    assert_eq!(csv1, sweep::table::to_csv(&two), "1 vs 2 threads");
    // The samples really differ from one another (the draws are not all the same).
    assert!(
        one.windows(2)
            .all(|w| w[0].initial_position_error_m != w[1].initial_position_error_m)
    );
    assert!(one.iter().all(|o| o.error.is_none()), "{one:?}");
    // Replaying one sample alone (`vtol-sim sample`) gives the same figures.
    let (sample_scenario, peak) = common::replay(&plan, 2);
    assert_eq!(Some(peak), one[2].peak_torque_n_m);
    // Its stand-alone scenario starts from the drawn states (not the nominal ones).
    assert!(sample_scenario.followers[0].position_m != plan.scenario.followers[0].position_m);
    assert!(sample_scenario.validate().is_ok());

    let root = tmp("shards");
    let whole = root.join("whole");
    let summary = sweep::summarise(&plan, &one);
    sweep::write(&whole, &plan, &one, &summary).unwrap_or_else(|e| panic!("{e}"));
    let mut shard_dirs = Vec::new();
    // Given out of order on purpose: the merge sorts shards by index.
    for index in [3, 1, 2] {
        let shard = Shard { index, count: 3 };
        let p = SweepPlan::new(plan.scenario.clone(), 42, samples, shard)
            .unwrap_or_else(|e| panic!("{e}"));
        let out = sweep::run_sweep(&p, None, &|_| {}).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(out.len(), shard.range(samples).len());
        let dir = root.join(format!("shard{index}"));
        sweep::write(&dir, &p, &out, &sweep::summarise(&p, &out)).unwrap_or_else(|e| panic!("{e}"));
        // A shard folder has no figures (only a complete sweep does).
        assert_eq!(files(&dir).len(), 3, "{}", dir.display());
        shard_dirs.push(dir);
    }
    let merged = root.join("merged");
    let (m, written) = sweep::merge_dirs(&shard_dirs, &merged).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m, summary);
    // scenario.toml, samples.csv, sweep.json and 2 figures × 2 formats.
    assert_eq!(written.len(), 7);
    let (a, b) = (files(&whole), files(&merged));
    assert_eq!(a.len(), 7);
    for ((na, da), (nb, db)) in a.iter().zip(&b) {
        assert_eq!(na, nb);
        assert!(
            da == db,
            "{na} differs between the unsharded and the merged sweep"
        );
    }
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn fault_free_paper_sweep_converges_in_every_sample() {
    // Default ranges (5 m box, ±1 m/s, ±0.5 rad/s, attitudes uniform with ∠E(0) ≤ 150°).
    // With such attitudes the slowest of 32 samples (seed 3) converged at 71 s (release
    // build, `vtol-sim sweep`), later than the paper's 60 s horizon, so the horizon is
    // 120 s here.
    let s = paper(120.0, "[]");
    let plan = SweepPlan::new(s, 1, 8, Shard::WHOLE).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(plan.spec(), SweepSpec::default());
    let out = sweep::run_sweep(&plan, None, &|_| {}).unwrap_or_else(|e| panic!("{e}"));
    let summary = sweep::summarise(&plan, &out);
    assert_eq!(summary.converged, 8, "{}", summary.text());
    assert_eq!(summary.failed, 0);
    // Wilson 95 % for 8/8 is [n/(n + z²), 1] = [0.6756, 1].
    let [lo, hi] = summary.convergence_rate_ci95.unwrap_or([0.0; 2]);
    assert!((lo - 8.0 / (8.0 + 1.959_964_f64.powi(2))).abs() < 1e-4 && hi == 1.0);
    for o in &out {
        let e0 = o.initial_attitude_error_deg.unwrap_or(f64::NAN);
        // Drawn inside D with the default 30° margin (to rounding of the angle).
        assert!(e0 <= 150.0 + 1e-9, "sample {}: ∠E(0) = {e0}", o.sample);
        // Three followers, at least one draw each.
        assert!(o.attitude_draws >= 3);
        // Every sample ends far inside the criterion (0.1 m, 1°).
        assert!(o.final_position_error_m.unwrap_or(f64::INFINITY) < 0.1);
        // The hybrid heading (the default) may leave b1d where ‖b3c × b1d‖ < 0.3; the
        // torque stays below the 500 N·m target either way.
        assert!(o.orphaned.is_empty());
        assert!(o.peak_torque_n_m.unwrap_or(f64::INFINITY) <= 500.0);
    }
    let q = summary
        .convergence_time_s
        .unwrap_or_else(|| panic!("no quantiles"));
    assert!(q.p5 <= q.p50 && q.p50 <= q.p95 && q.p95 <= q.max && q.max < 120.0);
}

#[test]
fn sampling_options_gains_lambda_and_random_graphs() {
    // Gains ±10 %, λ in [0.3, 0.7] and a random layered graph (width 2, ≤ 2 parents) per
    // sample; 10 s are enough to check that the draws land in the scenario each sample runs.
    let mut s = paper(10.0, "[]");
    s.sweep = Some(SweepSpec {
        gain_scale_range: 0.1,
        lambda_range: Some([0.3, 0.7]),
        layered_graph: Some(sweep::LayeredGraphSpec {
            width: 2,
            max_parents: 2,
        }),
        ..SweepSpec::default()
    });
    let plan = SweepPlan::new(s, 5, 6, Shard::WHOLE).unwrap_or_else(|e| panic!("{e}"));
    let spec = plan.spec();
    let mut graphs = std::collections::BTreeSet::new();
    for i in 0..6 {
        let d =
            sweep::sample::draw(&plan.scenario, &spec, 5, i).unwrap_or_else(|e| panic!("{e:?}"));
        let g = &d.scenario.gains;
        for (k, k0) in [(g.k1, 5.0), (g.k2, 3.0), (g.alpha1, 0.5), (g.alpha2, 0.5)] {
            assert!((k / k0 - 1.0).abs() <= 0.1, "gain {k} vs {k0}");
        }
        for e in &d.scenario.graph.edges {
            if let Some(l) = e.lambda {
                assert!((0.3..0.7).contains(&l), "λ = {l}");
            }
        }
        // Level 1 (followers 1, 2) listen to the leader only (the generator's layout).
        assert!(
            d.scenario
                .graph
                .edges
                .iter()
                .any(|e| e.child == 1 && e.parent == 0)
        );
        let edges: Vec<(usize, usize)> = d
            .scenario
            .graph
            .edges
            .iter()
            .map(|e| (e.child, e.parent))
            .collect();
        graphs.insert(edges);
        assert!(d.initial_attitude_error <= (150.0f64).to_radians() + 1e-12);
    }
    // Follower 3 has 1 or 2 parents among {0, 1, 2}: six samples draw more than one graph.
    assert!(graphs.len() > 1, "{graphs:?}");
    let out = sweep::run_sweep(&plan, Some(2), &|_| {}).unwrap_or_else(|e| panic!("{e}"));
    assert!(out.iter().all(|o| o.error.is_none()), "{out:?}");
}
