//! The figures of a sweep: a histogram of the convergence times, and the initial attitude
//! error `max_i ∠E_i(0)` against the convergence time (plotters, the bundled font).

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::scenario::ImageFormat;
use crate::sweep::sample::SampleOutcome;

/// The two figures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepFigure {
    /// Histogram of convergence times (`convergence_times.*`).
    ConvergenceTimes,
    /// `∠E(0)` vs convergence time (`attitude_vs_convergence.*`).
    AttitudeVsConvergence,
}

impl SweepFigure {
    /// Both figures.
    pub const ALL: [SweepFigure; 2] = [Self::ConvergenceTimes, Self::AttitudeVsConvergence];

    /// The file stem.
    pub fn file_stem(self) -> &'static str {
        match self {
            Self::ConvergenceTimes => "convergence_times",
            Self::AttitudeVsConvergence => "attitude_vs_convergence",
        }
    }
}

/// Figure size, pixels.
pub const SIZE: (u32, u32) = (1200, 800);

type DrawResult = Result<(), String>;

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

const BLUE_: RGBColor = RGBColor(31, 119, 180);
const RED_: RGBColor = RGBColor(214, 39, 40);

fn histogram<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    outcomes: &[SampleOutcome],
) -> DrawResult {
    let times: Vec<f64> = outcomes
        .iter()
        .filter_map(|o| o.convergence_time_s)
        .collect();
    let max = times.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = times.iter().copied().fold(f64::INFINITY, f64::min);
    // Bins over [⌊min⌋, ⌈max⌉] (the whole seconds around the data), 2√n of them (Rice
    // rule), between 5 and 40.
    let (lo, hi) = if times.is_empty() {
        (0.0, 1.0)
    } else {
        (min.floor(), (max.ceil()).max(min.floor() + 1.0))
    };
    let bins = ((2.0 * (times.len() as f64).sqrt()).ceil() as usize).clamp(5, 40);
    let width = (hi - lo) / bins as f64;
    let mut counts = vec![0u32; bins];
    for t in &times {
        let k = (((t - lo) / width) as usize).min(bins - 1);
        if let Some(c) = counts.get_mut(k) {
            *c += 1;
        }
    }
    let top = counts.iter().copied().max().unwrap_or(0).max(1);
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 30))
        .margin(16)
        .margin_right(32)
        .x_label_area_size(56)
        .y_label_area_size(80)
        .build_cartesian_2d(lo..hi, 0.0..f64::from(top) * 1.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("convergence time (s)")
        .y_desc("samples")
        .y_label_formatter(&|v| format!("{v:.0}"))
        .label_style(("sans-serif", 20))
        .axis_desc_style(("sans-serif", 22))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(counts.iter().enumerate().map(|(k, &c)| {
            let x0 = lo + k as f64 * width;
            Rectangle::new(
                [(x0, 0.0), (x0 + width, f64::from(c))],
                BLUE_.mix(0.8).filled(),
            )
        }))
        .map_err(err)?;
    // White outlines separate neighbouring bars.
    chart
        .draw_series(counts.iter().enumerate().map(|(k, &c)| {
            let x0 = lo + k as f64 * width;
            Rectangle::new(
                [(x0, 0.0), (x0 + width, f64::from(c))],
                WHITE.stroke_width(2),
            )
        }))
        .map_err(err)?;
    Ok(())
}

fn scatter<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    outcomes: &[SampleOutcome],
    horizon_s: f64,
) -> DrawResult {
    let ok: Vec<(f64, f64)> = outcomes
        .iter()
        .filter_map(|o| Some((o.initial_attitude_error_deg?, o.convergence_time_s?)))
        .collect();
    let not: Vec<(f64, f64)> = outcomes
        .iter()
        .filter(|o| o.convergence_time_s.is_none())
        .filter_map(|o| Some((o.initial_attitude_error_deg?, horizon_s)))
        .collect();
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 30))
        .margin(16)
        .margin_right(32)
        .x_label_area_size(56)
        .y_label_area_size(80)
        .build_cartesian_2d(0.0..180.0, 0.0..horizon_s.max(1e-3) * 1.05)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("initial attitude error max ∠E(0) (deg)")
        .y_desc("convergence time (s)")
        .label_style(("sans-serif", 20))
        .axis_desc_style(("sans-serif", 22))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    chart
        .draw_series(ok.iter().map(|&p| Circle::new(p, 5, BLUE_.filled())))
        .map_err(err)?
        .label(format!("converged ({})", ok.len()))
        .legend(|(x, y)| Circle::new((x + 10, y), 5, BLUE_.filled()));
    chart
        .draw_series(not.iter().map(|&p| Cross::new(p, 7, RED_.stroke_width(2))))
        .map_err(err)?
        .label(format!("not converged ({}), at the horizon", not.len()))
        .legend(|(x, y)| Cross::new((x + 10, y), 7, RED_.stroke_width(2)));
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 20))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(err)?;
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: SweepFigure,
    scenario: &str,
    outcomes: &[SampleOutcome],
    horizon_s: f64,
) -> DrawResult {
    root.fill(&WHITE).map_err(err)?;
    let converged = outcomes.iter().filter(|o| o.converged).count();
    match figure {
        SweepFigure::ConvergenceTimes => histogram(
            root,
            &format!(
                "{scenario}: convergence time, {converged}/{} samples converged",
                outcomes.len()
            ),
            outcomes,
        ),
        SweepFigure::AttitudeVsConvergence => scatter(
            root,
            &format!("{scenario}: initial attitude error vs convergence time"),
            outcomes,
            horizon_s,
        ),
    }
}

/// Draws `figure` to `path` (not atomically: the caller writes to a temporary path).
pub fn draw_figure(
    path: &Path,
    figure: SweepFigure,
    format: ImageFormat,
    scenario: &str,
    outcomes: &[SampleOutcome],
    horizon_s: f64,
) -> Result<(), String> {
    crate::plot::register_font()?;
    match format {
        ImageFormat::Png => {
            let root = BitMapBackend::new(path, SIZE).into_drawing_area();
            draw(&root, figure, scenario, outcomes, horizon_s)?;
            root.present().map_err(err)
        }
        ImageFormat::Svg => {
            let root = SVGBackend::new(path, SIZE).into_drawing_area();
            draw(&root, figure, scenario, outcomes, horizon_s)?;
            root.present().map_err(err)
        }
    }
}
