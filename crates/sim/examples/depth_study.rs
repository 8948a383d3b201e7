//! The thrust bound at depth: layered DAGs of depth 2…10 (width 2 and 3, random λ,
//! initial errors up to 40 m and 90°, RK4 at 1 ms, 180 s, the hybrid heading), each
//! flown in four arms:
//!
//! - `paper`: the paper's gains at every level, (33) as printed (no floor);
//! - `floor`: the paper's gains with the inherited-thrust floor (`vtol_follower::thrust_floor`,
//!   the scenario default `auto`: lower = m(k1 + k2) + (f_min − m(k1 + k2))/4, upper = f_min);
//! - `certified`: per-level gains from `vtol_formation::certify::design_level_gains`
//!   (κ = 0.5, θ_E = 1°, the scenario defaults of `simulation.level_gains = "certified"`)
//!   with the floor `auto` (its band from the largest level gains), as the scenario key
//!   flies them;
//! - `certified_no_floor`: the same gains, (33) as printed: the certificate alone.
//!
//! Per run: the certified thrust margin (`min_i f_lo^i − m(k1 + k2)_i`; θ_E = 1° for the
//! certified arms, 90° for the paper's gains, then `Certificate::with_thrust_floor` with a
//! floor), the observed one (`min_{i,t} m‖a_ff^i‖ − m(k1 + k2)_i`, from the recorded virtual
//! leaders at every step, each follower against its own gains), for the certified arms the
//! attitude-error hypothesis (the last time some follower's thrust-axis error
//! `∠(R_i e3, b3c_i)` exceeded θ_E, and the observed margin from then on, which the certificate bounds), and the
//! convergence time (every follower within 0.1 m of its reference from then on).
//! Prints a Markdown table and writes `docs/figures/depth_study.{png,svg}` (or the folder
//! given).
//!
//! `cargo run --release -p vtol-sim --example depth_study -- [out_dir] [seconds] [seed] [depths] [widths] [arms]`
//! (`depths`, `widths`, `arms`: comma-separated lists, default `2,3,…,10`, `2,3` and all
//! four arms)

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use plotters::prelude::*;
use rayon::prelude::*;
use vtol_control::{Controller, Gains, HeadingMode, HybridHeading};
use vtol_dynamics::VehicleState;
use vtol_formation::certify::{
    CertifyConfig, design_level_gains, follower_gains, thrust_axis_error,
};
use vtol_formation::weights::LambdaOverride;
use vtol_formation::{
    Formation, LambdaConfig, ThrustFloor, certify, flying_leader, gamma_weights, lambda_weights,
    layered,
};
use vtol_sim::scenario::level_gains::{DEFAULT_ATTITUDE_ERROR_DEG, DEFAULT_KEEP};
use vtol_sim::sweep::sample::SampleRng;

/// How a run's followers fly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Arm {
    Paper,
    Floor,
    Certified,
    CertifiedNoFloor,
}

impl Arm {
    const ALL: [Arm; 4] = [
        Arm::Paper,
        Arm::Floor,
        Arm::Certified,
        Arm::CertifiedNoFloor,
    ];

    fn name(self) -> &'static str {
        match self {
            Arm::Paper => "paper",
            Arm::Floor => "floor",
            Arm::Certified => "certified",
            Arm::CertifiedNoFloor => "certified_no_floor",
        }
    }

    fn label(self) -> &'static str {
        match self {
            Arm::Paper => "paper gains, (33), no floor",
            Arm::Floor => "paper gains + floor (auto)",
            Arm::Certified => "certified gains + floor (auto)",
            Arm::CertifiedNoFloor => "certified gains, no floor",
        }
    }

    fn certified(self) -> bool {
        matches!(self, Arm::Certified | Arm::CertifiedNoFloor)
    }

    fn floor(self) -> bool {
        matches!(self, Arm::Floor | Arm::Certified)
    }

    fn color(self) -> RGBColor {
        match self {
            Arm::Paper => RED,
            Arm::Floor => BLUE,
            Arm::Certified => RGBColor(0, 150, 0),
            Arm::CertifiedNoFloor => RGBColor(200, 120, 0),
        }
    }
}

/// One run's numbers.
#[derive(Debug, Clone)]
struct Row {
    depth: usize,
    width: usize,
    arm: Arm,
    /// `k1 + k2` of the deepest level.
    deepest_gain_sum: f64,
    certified: f64,
    observed: f64,
    /// Last time some follower's thrust-axis error exceeded θ_E (certified arms), s.
    last_outside_theta_s: Option<f64>,
    /// The observed margin from then on (the certificate's claim), N.
    observed_within: f64,
    max_attitude_error_deg: f64,
    /// Largest position error of any follower at the end, m.
    final_error_m: f64,
    converged_s: Option<f64>,
    error: Option<String>,
}

fn run(depth: usize, width: usize, seed: u64, arm: Arm, seconds: f64) -> Row {
    let n = depth * width;
    let mut row = Row {
        depth,
        width,
        arm,
        deepest_gain_sum: f64::NAN,
        certified: f64::NAN,
        observed: f64::INFINITY,
        last_outside_theta_s: None,
        observed_within: f64::INFINITY,
        max_attitude_error_deg: 0.0,
        final_error_m: f64::NAN,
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
    let gamma = match lambda_weights(&graph, &lambda) {
        Ok(w) => gamma_weights(&w),
        Err(e) => {
            row.error = Some(e.to_string());
            return row;
        }
    };
    let theta_e = if arm.certified() {
        DEFAULT_ATTITUDE_ERROR_DEG.to_radians()
    } else {
        std::f64::consts::FRAC_PI_2
    };
    let base = config.gains;
    let mut cfg = CertifyConfig {
        mass: m,
        leader_thrust: (43.3, 43.3),
        attitude_error: theta_e,
        gain_sum: vec![base.k1 + base.k2; 2],
    };
    let levels: Vec<Gains<f64>> = if arm.certified() {
        match design_level_gains(&graph, &gamma, &cfg, &base, DEFAULT_KEEP) {
            Ok(g) => g,
            Err(e) => {
                row.error = Some(e.to_string());
                return row;
            }
        }
    } else {
        vec![base; depth + 1]
    };
    cfg.gain_sum = levels.iter().map(|g| g.k1 + g.k2).collect();
    row.deepest_gain_sum = cfg.gain_sum[depth];
    let gains = follower_gains(&graph, &levels);
    let bands: Vec<f64> = gains.iter().map(|g| m * (g.k1 + g.k2)).collect();
    let widest = bands.iter().copied().fold(0.0, f64::max);
    let lower = widest + 0.25 * (config.f_min - widest);
    if arm.floor() {
        config.thrust_floor = Some(ThrustFloor {
            lower,
            upper: config.f_min,
        });
    }
    match certify(&graph, &gamma, &cfg) {
        Ok(c) => {
            let c = if arm.floor() {
                c.with_thrust_floor(lower)
            } else {
                c
            };
            row.certified = c.min_margin();
        }
        Err(e) => {
            row.error = Some(e.to_string());
            return row;
        }
    }
    let heading = HeadingMode::Hybrid(HybridHeading::default());
    let laws: Result<Vec<Controller<f64>>, String> = gains
        .iter()
        .map(|&g| {
            Controller::new(config.params, g, config.f_min)
                .and_then(|c| c.with_heading(heading))
                .map_err(|e| e.to_string())
        })
        .collect();
    let mut f = match laws.and_then(|laws| {
        Formation::with_follower_laws(config, laws, None).map_err(|e| e.to_string())
    }) {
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
        let mut outside = false;
        if arm.certified() {
            for i in 1..=n {
                match f.output(i) {
                    Some(Ok(out)) => {
                        let angle = thrust_axis_error(&out.diagnostics.attitude_error);
                        row.max_attitude_error_deg =
                            row.max_attitude_error_deg.max(angle.to_degrees());
                        outside |= angle > theta_e;
                    }
                    _ => outside = true,
                }
            }
        }
        if outside {
            row.last_outside_theta_s = Some(f.time());
            row.observed_within = f64::INFINITY;
        }
        for (vl, band) in f.virtual_leaders().zip(&bands) {
            let margin = m * vl.feedforward.norm() - band;
            row.observed = row.observed.min(margin);
            if !outside {
                row.observed_within = row.observed_within.min(margin);
            }
        }
        if k % 50 == 0 {
            let states = f.states();
            // The virtual leaders are recorded at the start of the last step (at t0 before
            // any): carry them to the states' time with their velocity (residual
            // ‖v̇‖dt²/2), else the lag ‖v_vt‖dt reads as a tracking error (it grew to
            // 0.96 m by 180 s on depth 2, width 2, every follower alike: the leader speeds
            // up over the horizon).
            let lag = if k == 0 { 0.0 } else { dt };
            let worst = f
                .virtual_leaders()
                .enumerate()
                .map(|(i, vl)| {
                    let target = vl.position + vl.velocity * lag + offsets[i];
                    (states[i + 1].position - target).norm()
                })
                .fold(0.0, f64::max);
            row.final_error_m = worst;
            if worst >= 0.1 {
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
    let arms: Vec<Arm> = Arm::ALL
        .into_iter()
        .filter(|a| rows.iter().any(|r| r.arm == *a))
        .collect();
    let series = |arm: Arm, width: usize| -> Vec<&Row> {
        rows.iter()
            .filter(|r| r.arm == arm && r.width == width)
            .collect()
    };
    let style = |arm: Arm, width: usize| {
        let c = arm.color();
        if width == 2 {
            c.stroke_width(3)
        } else {
            c.mix(0.5).stroke_width(3)
        }
    };
    {
        let mut chart = ChartBuilder::on(&top)
            .caption(
                "Convergence time against graph depth (180 s = not converged or failed)",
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
        for &arm in &arms {
            for width in [2, 3] {
                let pts: Vec<(f64, f64)> = series(arm, width)
                    .iter()
                    .map(|r| (r.depth as f64, r.converged_s.unwrap_or(seconds)))
                    .collect();
                if pts.is_empty() {
                    continue;
                }
                let st = style(arm, width);
                chart
                    .draw_series(LineSeries::new(pts.clone(), st))
                    .map_err(err)?
                    .label(format!("width {width}, {}", arm.label()))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 30, y)], st));
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 5, st.filled())))
                    .map_err(err)?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 18))
            .draw()
            .map_err(err)?;
    }
    // The paper's gains are not certified beyond level 1 (−34.72 N at θ_E = 90°): the axis
    // starts at −15 N so that the floors' and the certified gains' margins stay readable.
    let lo = rows
        .iter()
        .map(|r| r.observed.min(r.certified))
        .filter(|x| x.is_finite())
        .fold(0.0f64, f64::min)
        .max(-40.0);
    let hi = rows
        .iter()
        .map(|r| r.observed.max(r.certified))
        .filter(|x| x.is_finite())
        .fold(0.0f64, f64::max);
    let mut chart = ChartBuilder::on(&bottom)
        .caption(
            "Thrust margin min m‖a_ff‖ − m(k1 + k2) of each follower's own gains: observed (solid), certified (dashed)",
            ("sans-serif", 26),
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
    for &arm in &arms {
        for width in [2, 3] {
            let st = style(arm, width);
            let obs: Vec<(f64, f64)> = series(arm, width)
                .iter()
                .filter(|r| r.observed.is_finite())
                .map(|r| (r.depth as f64, r.observed.max(lo - 2.0)))
                .collect();
            chart
                .draw_series(LineSeries::new(obs.clone(), st))
                .map_err(err)?;
            chart
                .draw_series(obs.iter().map(|&p| Circle::new(p, 5, st.filled())))
                .map_err(err)?;
            let cert: Vec<(f64, f64)> = series(arm, width)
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

fn list<T: std::str::FromStr>(arg: Option<&String>, default: Vec<T>) -> Result<Vec<T>, String>
where
    T::Err: std::fmt::Display,
{
    match arg {
        Some(list) => list
            .split(',')
            .map(|d| d.parse().map_err(err))
            .collect::<Result<_, _>>(),
        None => Ok(default),
    }
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let out = PathBuf::from(args.get(1).map_or("docs/figures", String::as_str));
    let seconds: f64 = args.get(2).map_or(Ok(180.0), |s| s.parse()).map_err(err)?;
    let seed: u64 = args.get(3).map_or(Ok(1), |s| s.parse()).map_err(err)?;
    let depths: Vec<usize> = list(args.get(4), (2..=10).collect())?;
    let widths: Vec<usize> = list(args.get(5), vec![2, 3])?;
    let arms: Vec<Arm> = match args.get(6) {
        Some(list) => list
            .split(',')
            .map(|a| {
                Arm::ALL.into_iter().find(|x| x.name() == a).ok_or_else(|| {
                    format!("unknown arm {a:?} (paper, floor, certified, certified_no_floor)")
                })
            })
            .collect::<Result<_, _>>()?,
        None => Arm::ALL.to_vec(),
    };
    let jobs: Vec<(usize, usize, Arm)> = depths
        .iter()
        .flat_map(|&d| {
            let arms = &arms;
            widths
                .iter()
                .flat_map(move |&w| arms.iter().map(move |&a| (d, w, a)))
        })
        .collect();
    let mut rows: Vec<Row> = jobs
        .par_iter()
        .map(|&(d, w, a)| {
            let r = run(d, w, seed, a, seconds);
            // Each run as it finishes (stderr): a long study shows its progress.
            eprintln!("{r:?}");
            r
        })
        .collect();
    rows.sort_by_key(|r| (r.depth, r.width, Arm::ALL.iter().position(|a| *a == r.arm)));
    println!(
        "| depth | width | arm | deepest k1+k2 | certified margin (N) | observed margin (N) | max ∠(Re3, b3c) (°) | last > θ_E (s) | observed margin after (N) | converged at (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        let conv = match (&r.error, r.converged_s) {
            (Some(e), _) => format!("failed: {e}"),
            (None, Some(t)) => format!("{t:.2}"),
            (None, None) => "not within the horizon".into(),
        };
        let (angle, last, within) = if r.arm.certified() {
            (
                format!("{:.1}", r.max_attitude_error_deg),
                r.last_outside_theta_s
                    .map_or("never".to_string(), |t| format!("{t:.2}")),
                format!("{:.2}", r.observed_within),
            )
        } else {
            ("–".into(), "–".into(), "–".into())
        };
        println!(
            "| {} | {} | {} | {:.3} | {:.2} | {:.2} | {angle} | {last} | {within} | {conv} |",
            r.depth,
            r.width,
            r.arm.name(),
            r.deepest_gain_sum,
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
