//! The thrust bound at depth: layered DAGs of depth 2…10 (width 2 and 3, random λ,
//! initial errors up to 40 m and 90°, RK4 at 1 ms, 180 s), each flown without and with the
//! inherited-thrust floor (`vtol_follower::thrust_floor`, the scenario default `auto`:
//! lower = m(k1 + k2) + (f_min − m(k1 + k2))/4, upper = f_min), both with the hybrid heading.
//!
//! Per run: the certified thrust margin (`vtol_formation::certify` with θ_E = 90°, then
//! `Certificate::with_thrust_floor` for the floored run), the observed one
//! (`min_{i,t} m‖a_ff‖ − m(k1 + k2)`, from the recorded virtual leaders at every step) and
//! the convergence time (every follower within 0.1 m of its reference from then on).
//! Prints a Markdown table and writes `docs/figures/depth_study.{png,svg}` (or the folder
//! given).
//!
//! `cargo run --release -p vtol-sim --example depth_study -- [out_dir] [seconds] [seed] [depths] [widths]`
//! (`depths`, `widths`: comma-separated lists, default `2,3,…,10` and `2,3`)

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use plotters::prelude::*;
use rayon::prelude::*;
use vtol_control::{Controller, HeadingMode, HybridHeading};
use vtol_dynamics::VehicleState;
use vtol_formation::certify::CertifyConfig;
use vtol_formation::weights::LambdaOverride;
use vtol_formation::{
    Formation, LambdaConfig, ThrustFloor, certify, flying_leader, gamma_weights, lambda_weights,
    layered,
};
use vtol_sim::sweep::sample::SampleRng;

/// One run's numbers.
#[derive(Debug, Clone)]
struct Row {
    depth: usize,
    width: usize,
    floor: bool,
    certified: f64,
    observed: f64,
    converged_s: Option<f64>,
    error: Option<String>,
}

fn run(depth: usize, width: usize, seed: u64, floor: bool, seconds: f64) -> Row {
    let n = depth * width;
    let mut row = Row {
        depth,
        width,
        floor,
        certified: f64::NAN,
        observed: f64::INFINITY,
        converged_s: None,
        error: None,
    };
    let mut rng = SampleRng::new(seed, (depth * 10 + width) as u64);
    let graph = match layered(n, width, 3, rng.next_u64()) {
        Ok(g) => g,
        Err(e) => {
            row.error = Some(e.to_string());
            return row;
        }
    };
    let mut overrides = Vec::new();
    for i in 1..=n {
        for &j in graph.parents(i).iter().skip(1) {
            overrides.push(LambdaOverride {
                child: i,
                parent: j,
                lambda: rng.between(0.2, 0.8),
            });
        }
    }
    let lambda = LambdaConfig {
        overrides,
        ..LambdaConfig::default()
    };
    let offsets: Vec<Vector3<f64>> = (0..n)
        .map(|k| Vector3::new((k % width) as f64 * 8.0, (k / width) as f64 * 8.0, -10.0))
        .collect();
    let box_half = 40.0 / 3f64.sqrt();
    let states = offsets
        .iter()
        .map(|d| {
            let dp = Vector3::from_fn(|_, _| rng.symmetric(box_half));
            let axis = Vector3::from_fn(|_, _| rng.symmetric(1.0));
            let angle = rng.uniform() * std::f64::consts::FRAC_PI_2;
            let rot = vtol_so3::exp(&(axis.normalize() * angle));
            VehicleState::at_rest(d + dp, rot)
        })
        .collect();
    let mut config = flying_leader(graph.clone(), states, offsets.clone());
    config.lambda = lambda.clone();
    let m = config.params.mass();
    let bound = m * (config.gains.k1 + config.gains.k2);
    let lower = bound + 0.25 * (config.f_min - bound);
    if floor {
        config.thrust_floor = Some(ThrustFloor {
            lower,
            upper: config.f_min,
        });
    }
    let cert = lambda_weights(&graph, &lambda)
        .map(|w| gamma_weights(&w))
        .map_err(|e| e.to_string())
        .and_then(|gamma| {
            let cfg = CertifyConfig {
                mass: m,
                leader_thrust: (43.3, 43.3),
                attitude_error: std::f64::consts::FRAC_PI_2,
                gain_sum: vec![config.gains.k1 + config.gains.k2; 2],
            };
            certify(&graph, &gamma, &cfg).map_err(|e| e.to_string())
        });
    match cert {
        Ok(c) => {
            let c = if floor { c.with_thrust_floor(lower) } else { c };
            row.certified = c.min_margin();
        }
        Err(e) => {
            row.error = Some(e);
            return row;
        }
    }
    let law = Controller::new(config.params, config.gains, config.f_min)
        .and_then(|c| c.with_heading(HeadingMode::Hybrid(HybridHeading::default())));
    let mut f = match law
        .map_err(|e| e.to_string())
        .and_then(|law| Formation::with_law(config, law, None).map_err(|e| e.to_string()))
    {
        Ok(f) => f,
        Err(e) => {
            row.error = Some(e);
            return row;
        }
    };
    let dt = 1e-3;
    let steps = (seconds / dt).round() as usize;
    let mut last_out = 0.0;
    for k in 0..=steps {
        for vl in f.virtual_leaders() {
            row.observed = row.observed.min(m * vl.feedforward.norm() - bound);
        }
        if k % 50 == 0 {
            let states = f.states();
            // The virtual leaders are recorded at the start of the last step (at t0 before
            // any): carry them to the states' time with their velocity (residual
            // ‖v̇‖dt²/2), else the lag ‖v_vt‖dt reads as a tracking error (it grew to
            // 0.96 m by 180 s on depth 2, width 2, every follower alike: the leader speeds
            // up over the horizon).
            let lag = if k == 0 { 0.0 } else { dt };
            let out = f.virtual_leaders().enumerate().any(|(i, vl)| {
                let target = vl.position + vl.velocity * lag + offsets[i];
                (states[i + 1].position - target).norm() >= 0.1
            });
            if out {
                last_out = f.time();
            }
        }
        if k < steps
            && let Err(e) = f.step(dt)
        {
            row.error = Some(format!("t = {:.3} s: {e}", f.time()));
            return row;
        }
    }
    if last_out < seconds - 1.0 {
        row.converged_s = Some(last_out);
    }
    row
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    rows: &[Row],
    seconds: f64,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 / 2);
    let series = |floor: bool, width: usize| -> Vec<&Row> {
        rows.iter()
            .filter(|r| r.floor == floor && r.width == width)
            .collect()
    };
    let style = |floor: bool, width: usize| {
        let c = if floor { BLUE } else { RED };
        if width == 2 {
            c.stroke_width(3)
        } else {
            c.mix(0.5).stroke_width(3)
        }
    };
    let label = |floor: bool, width: usize| {
        format!(
            "width {width}, {}",
            if floor {
                "thrust floor (auto)"
            } else {
                "paper (33), no floor"
            }
        )
    };
    {
        let mut chart = ChartBuilder::on(&top)
            .caption(
                "Convergence time against graph depth (180 s = not converged)",
                ("sans-serif", 30),
            )
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(1.5f64..10.5, 0.0..seconds * 1.05)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("depth (levels of followers)")
            .y_desc("convergence time / s")
            .label_style(("sans-serif", 20))
            .draw()
            .map_err(err)?;
        for floor in [false, true] {
            for width in [2, 3] {
                let pts: Vec<(f64, f64)> = series(floor, width)
                    .iter()
                    .map(|r| (r.depth as f64, r.converged_s.unwrap_or(seconds)))
                    .collect();
                let st = style(floor, width);
                chart
                    .draw_series(LineSeries::new(pts.clone(), st))
                    .map_err(err)?
                    .label(label(floor, width))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], st));
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 5, st.filled())))
                    .map_err(err)?;
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 20))
            .draw()
            .map_err(err)?;
    }
    let lo = rows
        .iter()
        .map(|r| r.observed.min(r.certified))
        .filter(|x| x.is_finite())
        .fold(0.0f64, f64::min);
    let hi = rows
        .iter()
        .map(|r| r.observed.max(r.certified))
        .filter(|x| x.is_finite())
        .fold(0.0f64, f64::max);
    let mut chart = ChartBuilder::on(&bottom)
        .caption(
            "Thrust margin min m‖a_ff‖ − m(k1 + k2): observed (solid) and certified (dashed)",
            ("sans-serif", 30),
        )
        .margin(20)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(1.5f64..10.5, (lo - 2.0)..(hi + 2.0))
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("depth (levels of followers)")
        .y_desc("margin / N")
        .label_style(("sans-serif", 20))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(
            vec![(1.5, 0.0), (10.5, 0.0)],
            BLACK.stroke_width(1),
        ))
        .map_err(err)?;
    for floor in [false, true] {
        for width in [2, 3] {
            let st = style(floor, width);
            let obs: Vec<(f64, f64)> = series(floor, width)
                .iter()
                .filter(|r| r.observed.is_finite())
                .map(|r| (r.depth as f64, r.observed))
                .collect();
            chart
                .draw_series(LineSeries::new(obs.clone(), st))
                .map_err(err)?;
            chart
                .draw_series(obs.iter().map(|&p| Circle::new(p, 5, st.filled())))
                .map_err(err)?;
            let cert: Vec<(f64, f64)> = series(floor, width)
                .iter()
                .filter(|r| r.certified.is_finite())
                .map(|r| (r.depth as f64, r.certified.max(lo - 2.0)))
                .collect();
            chart
                .draw_series(DashedLineSeries::new(cert, 8, 6, st))
                .map_err(err)?;
        }
    }
    Ok(())
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let out = PathBuf::from(args.get(1).map_or("docs/figures", String::as_str));
    let seconds: f64 = args.get(2).map_or(Ok(180.0), |s| s.parse()).map_err(err)?;
    let seed: u64 = args.get(3).map_or(Ok(1), |s| s.parse()).map_err(err)?;
    let depths: Vec<usize> = match args.get(4) {
        Some(list) => list
            .split(',')
            .map(|d| d.parse().map_err(err))
            .collect::<Result<_, _>>()?,
        None => (2..=10).collect(),
    };
    let widths: Vec<usize> = match args.get(5) {
        Some(list) => list
            .split(',')
            .map(|w| w.parse().map_err(err))
            .collect::<Result<_, _>>()?,
        None => vec![2, 3],
    };
    let jobs: Vec<(usize, usize, bool)> = depths
        .iter()
        .flat_map(|&d| {
            widths
                .iter()
                .flat_map(move |&w| [false, true].map(|fl| (d, w, fl)))
        })
        .collect();
    let rows: Vec<Row> = jobs
        .par_iter()
        .map(|&(d, w, fl)| {
            let r = run(d, w, seed, fl, seconds);
            // Each run as it finishes (stderr): a long study shows its progress.
            eprintln!("{r:?}");
            r
        })
        .collect();
    println!(
        "| depth | width | floor | certified margin (N) | observed margin (N) | converged at (s) |"
    );
    println!("|---|---|---|---|---|---|");
    for r in &rows {
        let conv = match (&r.error, r.converged_s) {
            (Some(e), _) => format!("failed: {e}"),
            (None, Some(t)) => format!("{t:.2}"),
            (None, None) => "not within the horizon".into(),
        };
        println!(
            "| {} | {} | {} | {:.2} | {:.2} | {conv} |",
            r.depth,
            r.width,
            if r.floor { "auto" } else { "off" },
            r.certified,
            r.observed
        );
    }
    std::fs::create_dir_all(&out).map_err(err)?;
    vtol_sim::plot::register_font()?;
    let png: &Path = &out.join("depth_study.png");
    let root = BitMapBackend::new(png, (1600, 1400)).into_drawing_area();
    draw(&root, &rows, seconds)?;
    root.present().map_err(err)?;
    let svg = out.join("depth_study.svg");
    let root = SVGBackend::new(&svg, (1600, 1400)).into_drawing_area();
    draw(&root, &rows, seconds)?;
    root.present().map_err(err)?;
    println!("wrote {} and {}", png.display(), svg.display());
    Ok(())
}
