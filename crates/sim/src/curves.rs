//! A grid of line-plot panels from plain `(t, y)` series (any source, not a run [`Log`]):
//! used by the facade's `compare_controllers` example for its error curves. Same bundled
//! font and palette as [`crate::plot`]; SVG or PNG by the file extension.
//!
//! [`Log`]: crate::log::Log

use std::path::Path;

use plotters::prelude::*;

use crate::plot::{agent_colour, register_font};

/// One line: a legend label and its points `(t, y)`.
#[derive(Debug, Clone, Copy)]
pub struct Curve<'a> {
    /// Legend label.
    pub label: &'a str,
    /// `(t, y)` points, in time order.
    pub points: &'a [(f64, f64)],
}

/// One panel: a title, the y-axis label and its curves (curve `i` has the `i`-th colour in
/// every panel). The y axis is logarithmic from `y_floor` up (values below it are drawn at
/// it), suited to errors that converge over orders of magnitude.
#[derive(Debug, Clone)]
pub struct Panel<'a> {
    /// Panel title.
    pub title: String,
    /// Y-axis label with its unit.
    pub y_label: &'a str,
    /// Lower end of the logarithmic y axis (`> 0`).
    pub y_floor: f64,
    /// The lines.
    pub curves: Vec<Curve<'a>>,
}

/// Draws `panels` in a grid of `columns` columns to `path` (`.svg`, otherwise PNG), each
/// panel `panel_size` pixels. Errors (as text): no panels, a non-positive `y_floor`, no
/// finite point, or a drawing/IO failure.
pub fn draw_panels(
    path: &Path,
    columns: usize,
    panel_size: (u32, u32),
    panels: &[Panel<'_>],
) -> Result<(), String> {
    if panels.is_empty() || columns == 0 {
        return Err("no panels to draw".into());
    }
    register_font()?;
    let rows = panels.len().div_ceil(columns);
    let size = (panel_size.0 * columns as u32, panel_size.1 * rows as u32);
    let svg = path.extension().is_some_and(|e| e == "svg");
    if svg {
        let root = SVGBackend::new(path, size).into_drawing_area();
        draw(&root, rows, columns, panels)?;
        root.present().map_err(|e| e.to_string())
    } else {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        draw(&root, rows, columns, panels)?;
        root.present().map_err(|e| e.to_string())
    }
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    rows: usize,
    columns: usize,
    panels: &[Panel<'_>],
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    for (area, panel) in root.split_evenly((rows, columns)).iter().zip(panels) {
        if !(panel.y_floor > 0.0 && panel.y_floor.is_finite()) {
            return Err(format!("panel {:?}: y_floor must be > 0", panel.title));
        }
        let finite = panel
            .curves
            .iter()
            .flat_map(|c| c.points.iter())
            .filter(|(t, y)| t.is_finite() && y.is_finite());
        let (mut t_max, mut y_max) = (0.0f64, panel.y_floor);
        for &(t, y) in finite {
            t_max = t_max.max(t);
            y_max = y_max.max(y);
        }
        if t_max <= 0.0 {
            return Err(format!("panel {:?}: no finite points", panel.title));
        }
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..t_max, (panel.y_floor..y_max * 2.0).log_scale())
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("t (s)")
            .y_desc(panel.y_label)
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(e)?;
        for (i, c) in panel.curves.iter().enumerate() {
            let colour = agent_colour(i + 1);
            let floor = panel.y_floor;
            let points = c
                .points
                .iter()
                .filter(|(t, y)| t.is_finite() && y.is_finite())
                .map(move |&(t, y)| (t, y.max(floor)));
            chart
                .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                .map_err(e)?
                .label(c.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(e)?;
    }
    Ok(())
}
