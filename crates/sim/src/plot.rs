//! The figures of Section V (Figs. 5–8 for V-A, 9–12 for V-B) drawn from a run [`Log`] with
//! plotters, as PNG and SVG. Text uses the bundled DejaVu Sans (assets/, Bitstream Vera
//! licence), registered with plotters' `ab_glyph` backend: no system fonts are needed.
//!
//! Every figure has a title, axis labels with units and a legend; agent `a` has the same
//! colour (`agent_colour`) in every figure.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::atomic::{commit, discard, temp_sibling, write_atomic};
use crate::error::OutputError;
use crate::log::{Log, LogRow};
use crate::scenario::{FigureKind, ImageFormat};
use crate::summary::{ATTITUDE_TOLERANCE_DEG, POSITION_TOLERANCE_M};

/// DejaVu Sans (Bitstream Vera licence, see `assets/DejaVuSans-LICENSE.txt`).
static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// Figure size in pixels (PNG) or user units (SVG).
pub const FIGURE_SIZE: (u32, u32) = (1600, 1100);

/// Registers the bundled font as `sans-serif` for plotters (once; every figure calls it).
pub fn register_font() -> Result<(), String> {
    use std::sync::OnceLock;
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err("the bundled font DejaVuSans.ttf could not be loaded".to_string())
    }
}

/// The colour of agent `a`: black for the leader, then the Tableau-10 palette.
pub(crate) fn agent_colour(a: usize) -> RGBColor {
    const PALETTE: [RGBColor; 12] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
        RGBColor(0, 0, 128),
        RGBColor(128, 128, 0),
    ];
    match a.checked_sub(1) {
        None => RGBColor(0, 0, 0),
        Some(k) => PALETTE[k % PALETTE.len()],
    }
}

/// The legend name of agent `a`.
pub(crate) fn agent_name(a: usize) -> String {
    if a == 0 {
        "leader (0)".to_string()
    } else {
        format!("UAV {a}")
    }
}

/// One panel of a time-series figure: what to plot against time.
struct Panel {
    title: &'static str,
    y_label: &'static str,
    value: fn(&LogRow) -> f64,
    /// Followers only (errors are zero for the leader).
    followers_only: bool,
    /// Logarithmic y axis.
    log_y: bool,
    /// A dashed horizontal threshold line.
    threshold: Option<f64>,
}

fn panel(title: &'static str, y_label: &'static str, value: fn(&LogRow) -> f64) -> Panel {
    Panel {
        title,
        y_label,
        value,
        followers_only: false,
        log_y: false,
        threshold: None,
    }
}

fn panels(kind: FigureKind) -> (&'static str, (usize, usize), Vec<Panel>) {
    match kind {
        FigureKind::AnglesPositions => (
            "Euler angles Θ = (φ, θ, ψ) and positions p",
            (3, 2),
            vec![
                panel("roll φ", "φ (deg)", |r| r.euler[0].to_degrees()),
                panel("position x", "x (m)", |r| r.p[0]),
                panel("pitch θ", "θ (deg)", |r| r.euler[1].to_degrees()),
                panel("position y", "y (m)", |r| r.p[1]),
                panel("yaw ψ", "ψ (deg)", |r| r.euler[2].to_degrees()),
                panel("position z (down)", "z (m)", |r| r.p[2]),
            ],
        ),
        FigureKind::Velocities => (
            "Linear velocities v (inertial) and angular velocities ω (body)",
            (3, 2),
            vec![
                panel("velocity vx", "vx (m/s)", |r| r.v[0]),
                panel("angular velocity ωx", "ωx (rad/s)", |r| r.omega[0]),
                panel("velocity vy", "vy (m/s)", |r| r.v[1]),
                panel("angular velocity ωy", "ωy (rad/s)", |r| r.omega[1]),
                panel("velocity vz (down)", "vz (m/s)", |r| r.v[2]),
                panel("angular velocity ωz", "ωz (rad/s)", |r| r.omega[2]),
            ],
        ),
        FigureKind::Inputs => (
            "Control force f and torques τ",
            (2, 2),
            vec![
                panel("thrust f", "f (N)", |r| r.thrust),
                panel("torque τx", "τx (N·m)", |r| r.torque[0]),
                panel("torque τy", "τy (N·m)", |r| r.torque[1]),
                panel("torque τz", "τz (N·m)", |r| r.torque[2]),
            ],
        ),
        FigureKind::Errors => (
            "Errors to the formation goal p₀ + dᵢ₀, R₀ (log scale)",
            (2, 2),
            vec![
                Panel {
                    followers_only: true,
                    log_y: true,
                    threshold: Some(POSITION_TOLERANCE_M),
                    ..panel(
                        "position error ‖pᵢ − p₀ − dᵢ₀‖",
                        "‖e_p‖ (m)",
                        |r| r.position_error_norm(),
                    )
                },
                Panel {
                    followers_only: true,
                    log_y: true,
                    threshold: Some(ATTITUDE_TOLERANCE_DEG),
                    ..panel("attitude error ∠(R₀, Rᵢ)", "angle (deg)", |r| {
                        r.attitude_error_deg
                    })
                },
                Panel {
                    followers_only: true,
                    log_y: true,
                    ..panel(
                        "velocity error ‖vᵢ − v₀‖",
                        "‖e_v‖ (m/s)",
                        |r| r.velocity_error_norm(),
                    )
                },
                Panel {
                    followers_only: true,
                    log_y: true,
                    ..panel(
                        "angular-rate error ‖ωᵢ − Eᵢᵀω₀‖",
                        "‖e_ω‖ (rad/s)",
                        |r| r.rate_error_norm(),
                    )
                },
            ],
        ),
        FigureKind::Trajectories3d => ("3D trajectories", (1, 1), Vec::new()),
    }
}

type DrawResult = Result<(), String>;

/// A tick label: up to three decimals, trailing zeros dropped (`60`, `2.5`, `0.125`).
fn tick(v: &f64) -> String {
    let text = format!("{v:.3}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    if text == "-0" {
        "0".to_string()
    } else {
        text.to_string()
    }
}

fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// `[lo, hi]` padded by 5 %, never empty.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * (lo.abs() + hi.abs()).max(1e-12) {
        let pad = (lo.abs() * 0.1).max(1e-3);
        return (lo - pad, hi + pad);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// Draws the legend strip: one coloured line and name per agent.
fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, agents: &[usize]) -> DrawResult {
    let (w, h) = area.dim_in_pixel();
    let font = ("sans-serif", 22).into_font();
    // Item: a 36 px line, 8 px gap, the name, 28 px to the next item.
    let widths: Vec<i32> = agents
        .iter()
        .map(|&a| {
            let text = font.box_size(&agent_name(a)).map_or(90, |(tw, _)| tw);
            72 + i32::try_from(text).unwrap_or(90)
        })
        .collect();
    let total: i32 = widths.iter().sum();
    let mut x = ((i32::try_from(w).unwrap_or(0) - total) / 2).max(10);
    let y = i32::try_from(h / 2).unwrap_or(10);
    for (&a, width) in agents.iter().zip(widths) {
        let colour = agent_colour(a);
        area.draw(&PathElement::new(
            vec![(x, y), (x + 36, y)],
            colour.stroke_width(4),
        ))
        .map_err(err)?;
        area.draw(&Text::new(
            agent_name(a),
            (x + 44, y - 11),
            font.clone().color(&BLACK),
        ))
        .map_err(err)?;
        x += width;
    }
    Ok(())
}

/// A thick polyline split at its local extrema in y. plotters joins the segments of a
/// wide `LineSeries` with unclipped miter corners, which at the sharp spikes of the torque
/// transients shoot far beyond the data (and out of the panel). Between extrema, t and y
/// are both monotone, so every corner is at least 90° and its miter at most √2 half-widths;
/// at an extremum the line is broken, so no spike gets a miter at all.
fn segments(
    points: impl Iterator<Item = (f64, f64)>,
    style: ShapeStyle,
) -> Vec<PathElement<(f64, f64)>> {
    let mut out = Vec::new();
    let mut run: Vec<(f64, f64)> = Vec::new();
    let mut rising: Option<bool> = None;
    for p in points {
        if let Some(&q) = run.last()
            && p.1 != q.1
        {
            let up = p.1 > q.1;
            if rising.is_some_and(|r| r != up) && run.len() > 1 {
                out.push(PathElement::new(std::mem::take(&mut run), style));
                run.push(q);
            }
            rising = Some(up);
        }
        run.push(p);
    }
    if run.len() > 1 {
        out.push(PathElement::new(run, style));
    }
    out
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    log: &Log,
    p: &Panel,
    agents: &[usize],
    t_end: f64,
) -> DrawResult {
    // Log axes: zero and negative values are drawn at the smallest positive value seen
    // (at least 1e-12), so that the curves stay continuous.
    let floor = if p.log_y {
        agents
            .iter()
            .flat_map(|&a| log.agent(a).map(|r| (p.value)(r)))
            .filter(|v| *v > 0.0 && v.is_finite())
            .fold(f64::INFINITY, f64::min)
            .max(1e-12)
    } else {
        0.0
    };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &a in agents {
        for r in log.agent(a) {
            let v = (p.value)(r);
            let v = if p.log_y { v.max(floor) } else { v };
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if let Some(th) = p.threshold {
        lo = lo.min(th);
        hi = hi.max(th);
    }
    let mut builder = ChartBuilder::on(area);
    builder
        .caption(p.title, ("sans-serif", 24))
        .margin(8)
        .margin_right(24)
        .x_label_area_size(48)
        .y_label_area_size(90);
    let x_range = 0.0..t_end.max(1e-9);
    let series = |a: usize| {
        log.agent(a)
            .map(move |r| {
                let v = (p.value)(r);
                (r.t, if p.log_y { v.max(floor) } else { v })
            })
            .filter(|(_, v)| v.is_finite())
    };
    if p.log_y {
        let lo = lo.max(floor);
        let hi = hi.max(lo * 10.0);
        let mut chart = builder
            .build_cartesian_2d(x_range, (lo / 2.0..hi * 2.0).log_scale())
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(p.y_label)
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .x_label_formatter(&tick)
            .max_light_lines(1)
            .label_style(("sans-serif", 18))
            .axis_desc_style(("sans-serif", 20))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(err)?;
        for &a in agents {
            chart
                .draw_series(segments(series(a), agent_colour(a).stroke_width(2)))
                .map_err(err)?;
        }
        if let Some(th) = p.threshold {
            chart
                .draw_series(DashedLineSeries::new(
                    [(0.0, th), (t_end, th)],
                    10,
                    6,
                    RGBColor(90, 90, 90).stroke_width(2),
                ))
                .map_err(err)?;
        }
    } else {
        let (lo, hi) = padded(lo, hi);
        let mut chart = builder.build_cartesian_2d(x_range, lo..hi).map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(p.y_label)
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .max_light_lines(1)
            .label_style(("sans-serif", 18))
            .axis_desc_style(("sans-serif", 20))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(err)?;
        for &a in agents {
            chart
                .draw_series(segments(series(a), agent_colour(a).stroke_width(2)))
                .map_err(err)?;
        }
    }
    Ok(())
}

/// Splits `root` into a title band, a legend strip and the plot area.
fn frame<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    agents: &[usize],
) -> Result<DrawingArea<DB, Shift>, String> {
    root.fill(&WHITE).map_err(err)?;
    let titled = root
        .margin(12, 0, 0, 0)
        .titled(title, ("sans-serif", 34).into_font().color(&BLACK))
        .map_err(err)?;
    let (legend, body) = titled.split_vertically(44);
    draw_legend(&legend, agents)?;
    Ok(body)
}

fn draw_time_series<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    log: &Log,
    kind: FigureKind,
    scenario: &str,
) -> DrawResult {
    let (title, grid, list) = panels(kind);
    let all: Vec<usize> = (0..log.agents()).collect();
    let followers: Vec<usize> = (1..log.agents()).collect();
    let followers_only = list.iter().all(|p| p.followers_only);
    let legend = if followers_only { &followers } else { &all };
    let body = frame(root, &format!("{scenario}: {title}"), legend)?;
    let t_end = log.rows().last().map_or(1.0, |r| r.t);
    let areas = body.split_evenly(grid);
    for (area, p) in areas.iter().zip(&list) {
        let agents = if p.followers_only { &followers } else { &all };
        draw_panel(area, log, p, agents, t_end)?;
    }
    Ok(())
}

fn draw_3d<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    log: &Log,
    scenario: &str,
) -> DrawResult {
    let all: Vec<usize> = (0..log.agents()).collect();
    let body = frame(
        root,
        &format!("{scenario}: 3D trajectories (○ start, ● end; altitude = −z)"),
        &all,
    )?;
    let mut bounds = [(f64::INFINITY, f64::NEG_INFINITY); 3];
    for r in log.rows() {
        // Plot axes: x, altitude −z (vertical), y.
        for (b, v) in bounds.iter_mut().zip([r.p[0], -r.p[2], r.p[1]]) {
            if v.is_finite() {
                b.0 = b.0.min(v);
                b.1 = b.1.max(v);
            }
        }
    }
    let [bx, bh, by] = bounds.map(|(lo, hi)| padded(lo, hi));
    let mut chart = ChartBuilder::on(&body)
        .margin(20)
        .build_cartesian_3d(bx.0..bx.1, bh.0..bh.1, by.0..by.1)
        .map_err(err)?;
    chart.with_projection(|mut pb| {
        pb.yaw = 0.7;
        pb.pitch = 0.35;
        pb.scale = 0.85;
        pb.into_matrix()
    });
    chart
        .configure_axes()
        .label_style(("sans-serif", 18))
        .light_grid_style(RGBColor(230, 230, 230))
        .max_light_lines(4)
        .x_formatter(&tick)
        .y_formatter(&tick)
        .z_formatter(&tick)
        .draw()
        .map_err(err)?;
    let font = ("sans-serif", 24).into_font();
    let mid = |b: (f64, f64)| 0.5 * (b.0 + b.1);
    let out = |b: (f64, f64), k: f64| b.1 + k * (b.1 - b.0);
    let under = |b: (f64, f64), k: f64| b.0 - k * (b.1 - b.0);
    // Axis titles just outside the box, next to each axis' tick labels.
    let labels = [
        ("x (m)", (mid(bx), under(bh, 0.12), out(by, 0.25))),
        (
            "altitude −z (m)",
            (under(bx, 0.05), out(bh, 0.08), out(by, 0.0)),
        ),
        ("y (m)", (out(bx, 0.25), under(bh, 0.12), mid(by))),
    ];
    for (text, at) in labels {
        chart
            .draw_series(std::iter::once(Text::new(text, at, font.clone())))
            .map_err(err)?;
    }
    for &a in &all {
        let colour = agent_colour(a);
        // The 3D projection rounds to whole pixels; skipping points closer than ~3 px
        // keeps that rounding from showing as a zigzag on long, smooth paths.
        let min_step = 0.004 * (bx.1 - bx.0).max(bh.1 - bh.0).max(by.1 - by.0);
        let mut points: Vec<(f64, f64, f64)> = Vec::new();
        let rows: Vec<(f64, f64, f64)> = log
            .agent(a)
            .map(|r| (r.p[0], -r.p[2], r.p[1]))
            .filter(|p| p.0.is_finite() && p.1.is_finite() && p.2.is_finite())
            .collect();
        for (k, &q) in rows.iter().enumerate() {
            let far = points.last().is_none_or(|&l: &(f64, f64, f64)| {
                ((q.0 - l.0).powi(2) + (q.1 - l.1).powi(2) + (q.2 - l.2).powi(2)).sqrt() >= min_step
            });
            if far || k + 1 == rows.len() {
                points.push(q);
            }
        }
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(3),
            ))
            .map_err(err)?;
        if let (Some(&first), Some(&last)) = (points.first(), points.last()) {
            chart
                .draw_series([
                    Circle::new(first, 7, colour.stroke_width(3)),
                    Circle::new(last, 7, colour.filled()),
                ])
                .map_err(err)?;
        }
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    log: &Log,
    kind: FigureKind,
    scenario: &str,
) -> DrawResult {
    match kind {
        FigureKind::Trajectories3d => draw_3d(root, log, scenario),
        _ => draw_time_series(root, log, kind, scenario),
    }
}

/// Draws one figure to `path` (format by `format`) at [`FIGURE_SIZE`], atomically.
pub fn draw_figure(
    path: &Path,
    log: &Log,
    kind: FigureKind,
    format: ImageFormat,
    scenario: &str,
) -> Result<(), OutputError> {
    draw_figure_sized(path, log, kind, format, scenario, FIGURE_SIZE)
}

/// As [`draw_figure`], at `size` pixels (width, height); each at least 400×300.
pub fn draw_figure_sized(
    path: &Path,
    log: &Log,
    kind: FigureKind,
    format: ImageFormat,
    scenario: &str,
    size: (u32, u32),
) -> Result<(), OutputError> {
    let size = (size.0.max(400), size.1.max(300));
    let fail = |reason: String| OutputError::Plot {
        path: path.display().to_string(),
        reason,
    };
    register_font().map_err(fail)?;
    match format {
        ImageFormat::Png => {
            let tmp = temp_sibling(path);
            let result = (|| {
                let root = BitMapBackend::new(&tmp, size).into_drawing_area();
                draw(&root, log, kind, scenario)?;
                root.present().map_err(err)
            })();
            match result {
                Ok(()) => commit(&tmp, path),
                Err(reason) => {
                    discard(&tmp);
                    Err(fail(reason))
                }
            }
        }
        ImageFormat::Svg => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
                draw(&root, log, kind, scenario).map_err(fail)?;
                root.present().map_err(|e| fail(e.to_string()))?;
            }
            write_atomic(path, text.as_bytes())
        }
    }
}

/// Draws `figures` × `formats` into `dir`; returns the files written.
pub fn draw_all(
    dir: &Path,
    scenario: &str,
    log: &Log,
    figures: &[FigureKind],
    formats: &[ImageFormat],
) -> Result<Vec<PathBuf>, OutputError> {
    let mut files = Vec::new();
    for &kind in figures {
        for &format in formats {
            let path = dir.join(format!("{}.{}", kind.file_stem(), format.extension()));
            draw_figure(&path, log, kind, format, scenario)?;
            files.push(path);
        }
    }
    Ok(files)
}
