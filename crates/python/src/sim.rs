//! The simulator of `vtol-sim` from Python: `run_scenario` (the run behind
//! `vtol-sim run`, log as columns, summary as JSON), `sweep` (one shard of a Monte Carlo
//! sweep, the run behind `vtol-sim sweep`) and `merge` (`vtol-sim merge`). Every call
//! releases the GIL while Rust works.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vtol_sim::sweep::{self, Shard, SweepError, SweepPlan};
use vtol_sim::{LogRow, Scenario, SimError};

use crate::convert::{os_error, runtime_error, value_error};

fn sim_error(e: SimError) -> PyErr {
    match e {
        SimError::Scenario(e) => value_error(e),
        SimError::Output(e) => os_error(e),
        e => runtime_error(e),
    }
}

fn sweep_error(e: SweepError) -> PyErr {
    match e {
        SweepError::Output(e) => os_error(e),
        e if e.is_bad_input() => value_error(e),
        e => runtime_error(e),
    }
}

/// Reads one 3-vector field of a log row.
type Axes = fn(&LogRow) -> [f64; 3];

/// The log as columns named as in `log.csv` (`vtol_sim::log::CSV_HEADER`).
fn columns<'py>(py: Python<'py>, rows: &[LogRow]) -> PyResult<Bound<'py, PyDict>> {
    let col = |f: &dyn Fn(&LogRow) -> f64| -> Vec<f64> { rows.iter().map(f).collect() };
    let d = PyDict::new(py);
    let put = |name: &str, v: Vec<f64>| d.set_item(name, PyArray1::from_vec(py, v));
    put("t_s", col(&|r| r.t))?;
    let v3: [(&str, Axes); 7] = [
        ("p_{}_m", |r| r.p),
        ("v_{}_m_s", |r| r.v),
        ("omega_{}_rad_s", |r| r.omega),
        ("tau_{}_n_m", |r| r.torque),
        ("e_p_{}_m", |r| r.position_error),
        ("e_v_{}_m_s", |r| r.velocity_error),
        ("e_omega_{}_rad_s", |r| r.rate_error),
    ];
    for (pattern, get) in v3 {
        for (k, axis) in ["x", "y", "z"].into_iter().enumerate() {
            put(&pattern.replace("{}", axis), col(&|r| get(r)[k]))?;
        }
    }
    for (k, name) in ["phi_rad", "theta_rad", "psi_rad"].into_iter().enumerate() {
        put(name, col(&|r| r.euler[k]))?;
    }
    put("f_n", col(&|r| r.thrust))?;
    put("e_p_norm_m", col(&LogRow::position_error_norm))?;
    put("e_att_deg", col(&|r| r.attitude_error_deg))?;
    put("e_omega_norm_rad_s", col(&LogRow::rate_error_norm))?;
    for (k, name) in ["q_w", "q_x", "q_y", "q_z"].into_iter().enumerate() {
        put(name, col(&|r| r.attitude_quaternion()[k]))?;
    }
    for (k, name) in ["rc_q_w", "rc_q_x", "rc_q_y", "rc_q_z"]
        .into_iter()
        .enumerate()
    {
        put(name, col(&|r| r.commanded_attitude[k]))?;
    }
    for (k, name) in ["e_e_x", "e_e_y", "e_e_z"].into_iter().enumerate() {
        put(name, col(&|r| r.e_e[k]))?;
    }
    put("lyap_v_p", col(&|r| r.v_p))?;
    put("lyap_v_r", col(&|r| r.v_r))?;
    put("f_margin_21_n", col(&|r| r.thrust_margin))?;
    d.set_item(
        "heading_ref",
        PyArray1::from_vec(
            py,
            rows.iter()
                .map(|r| u64::from(r.heading_reference))
                .collect(),
        ),
    )?;
    d.set_item(
        "heading_switches",
        PyArray1::from_vec(
            py,
            rows.iter().map(|r| u64::from(r.heading_switches)).collect(),
        ),
    )?;
    d.set_item(
        "agent",
        PyArray1::from_vec(py, rows.iter().map(|r| r.agent as u64).collect()),
    )?;
    d.set_item(
        "heading_fallback",
        PyArray1::from_vec(py, rows.iter().map(|r| r.heading_fallback).collect()),
    )?;
    Ok(d)
}

/// Runs a scenario given as TOML text (the run of `vtol-sim run`); with `out_dir`, also
/// writes its outputs there (scenario.toml, log.csv, summary.json, figures) as the CLI
/// does. Returns `(columns, summary_json)`: the log as a dict of arrays named as the
/// columns of log.csv, one row per agent per log instant (time-major), and the summary
/// as JSON text. ValueError for a refused scenario, RuntimeError for a failed run,
/// OSError for a failed write.
#[pyfunction]
#[pyo3(signature = (text, out_dir=None))]
pub fn run_scenario_text<'py>(
    py: Python<'py>,
    text: &str,
    out_dir: Option<PathBuf>,
) -> PyResult<(Bound<'py, PyDict>, String)> {
    let text = text.to_owned();
    let run = py
        .detach(move || match out_dir {
            Some(dir) => {
                vtol_sim::run_scenario_text(&text, Some(&dir), &mut |_| true).map(|j| j.run)
            }
            None => {
                let s = Scenario::from_toml_str(&text)?;
                vtol_sim::run(&s).map_err(SimError::from)
            }
        })
        .map_err(sim_error)?;
    let summary = serde_json::to_string_pretty(&run.summary).map_err(runtime_error)?;
    Ok((columns(py, run.log.rows())?, summary))
}

/// Runs shard `(k, n)` (1-based; default the whole sweep) of a Monte Carlo sweep of
/// `samples` samples with `seed` around the scenario given as TOML text (ranges from its
/// `[sweep]` table), on `threads` threads (default one per core), and writes
/// samples.csv, sweep.json and scenario.toml (and, for a whole sweep, the figures) into
/// `out_dir`, exactly as `vtol-sim sweep --shard k/n --out out_dir`. Returns sweep.json's
/// summary as JSON text.
#[pyfunction]
#[pyo3(signature = (text, samples, seed, out_dir, shard=None, threads=None))]
pub fn sweep_shard(
    py: Python<'_>,
    text: &str,
    samples: usize,
    seed: u64,
    out_dir: PathBuf,
    shard: Option<(usize, usize)>,
    threads: Option<usize>,
) -> PyResult<String> {
    let shard = match shard {
        None => Shard::WHOLE,
        Some((index, count)) => Shard::parse(&format!("{index}/{count}")).map_err(value_error)?,
    };
    let text = text.to_owned();
    py.detach(move || {
        let s = Scenario::from_toml_str(&text)?;
        let plan = SweepPlan::new(s, seed, samples, shard)?;
        let outcomes = sweep::run_sweep(&plan, threads, &|_| {})?;
        let summary = sweep::summarise(&plan, &outcomes);
        sweep::write(&out_dir, &plan, &outcomes, &summary)?;
        serde_json::to_string_pretty(&summary)
            .map_err(|e| SweepError::Argument(format!("summary: {e}")))
    })
    .map_err(sweep_error)
}

/// Merges shard folders into `out_dir` (`vtol-sim merge`): refuses an incomplete or
/// inconsistent set, naming the missing shards. Returns the merged summary as JSON text.
#[pyfunction]
pub fn merge(py: Python<'_>, dirs: Vec<PathBuf>, out_dir: PathBuf) -> PyResult<String> {
    py.detach(move || {
        let (summary, _) = sweep::merge_dirs(&dirs, &out_dir)?;
        serde_json::to_string_pretty(&summary)
            .map_err(|e| SweepError::Argument(format!("summary: {e}")))
    })
    .map_err(sweep_error)
}
