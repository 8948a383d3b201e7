//! `vtol-sim animate`: an animated GIF of the formation in 3D from a run's [`Log`] —
//! each vehicle a small quadrotor cross (arms along body `b1`, `b2`, rotated by its attitude
//! quaternion), its trail, and for each follower its formation slot `p_0 + d_i0 = p_i − e_p`
//! (Theorem 2's goal) as a small ring. Pure Rust (plotters' GIF encoder); written to a
//! temporary sibling and renamed into place, so a failure leaves no partial file.

use std::path::Path;

use plotters::prelude::*;

use crate::atomic::{commit, discard, temp_sibling};
use crate::error::OutputError;
use crate::log::Log;

/// The GIF's file name in a run folder.
pub const GIF_FILE: &str = "formation.gif";

/// What the GIF looks like.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnimationOptions {
    /// Frames per second (1–30).
    pub fps: u32,
    /// Length of the animation, s (the whole run is time-lapsed into it; 0.5–120).
    pub duration_s: f64,
    /// Width and height in pixels (160–1920 × 120–1080).
    pub size: (u32, u32),
}

impl Default for AnimationOptions {
    /// 480×360, 10 fps, 12 s: small enough for the main job.
    fn default() -> Self {
        Self {
            fps: 10,
            duration_s: 12.0,
            size: (480, 360),
        }
    }
}

impl AnimationOptions {
    /// Number of frames, `round(fps · duration)`, at least 2.
    pub fn frames(&self) -> usize {
        // Bounded by `check`: ≤ 30 · 120 frames.
        ((f64::from(self.fps) * self.duration_s).round() as usize).max(2)
    }

    fn check(&self) -> Result<(), String> {
        if !(1..=30).contains(&self.fps) {
            return Err(format!("fps {}: expected 1 to 30", self.fps));
        }
        if !(self.duration_s.is_finite() && (0.5..=120.0).contains(&self.duration_s)) {
            return Err(format!(
                "duration {} s: expected 0.5 to 120 s",
                self.duration_s
            ));
        }
        let (w, h) = self.size;
        if !((160..=1920).contains(&w) && (120..=1080).contains(&h)) {
            return Err(format!("size {w}x{h}: expected 160..1920 x 120..1080"));
        }
        Ok(())
    }
}

/// Rotates body vector `b` by the unit quaternion `q = (w, x, y, z)`: `R(q) b`.
fn rotate(q: [f64; 4], b: [f64; 3]) -> [f64; 3] {
    let [w, x, y, z] = q;
    let u = [x, y, z];
    let cross = |a: [f64; 3], c: [f64; 3]| {
        [
            a[1] * c[2] - a[2] * c[1],
            a[2] * c[0] - a[0] * c[2],
            a[0] * c[1] - a[1] * c[0],
        ]
    };
    // v' = v + 2w (u × v) + 2 u × (u × v).
    let t = cross(u, b);
    let t2 = cross(u, t);
    [0, 1, 2].map(|i| b[i] + 2.0 * w * t[i] + 2.0 * t2[i])
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(0, 0, 0),
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
];

/// Plot coordinates: x, altitude `−z` (vertical), y.
fn plot_xyz(p: [f64; 3]) -> (f64, f64, f64) {
    (p[0], -p[2], p[1])
}

/// Writes the GIF of `log` to `path`, calling `progress(frame, frames)` after each frame.
/// Returns the number of frames.
///
/// # Errors
/// [`OutputError::Plot`] for bad options, an empty log or a drawing failure;
/// [`OutputError::Io`] when the file cannot be moved into place.
pub fn write_gif(
    path: &Path,
    log: &Log,
    options: &AnimationOptions,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<usize, OutputError> {
    let plot_err = |reason: String| OutputError::Plot {
        path: path.display().to_string(),
        reason,
    };
    options.check().map_err(plot_err)?;
    let instants = log.instants();
    if instants < 2 {
        return Err(plot_err(format!(
            "the log holds {instants} instant(s); an animation needs at least 2"
        )));
    }
    let tmp = temp_sibling(path);
    let frames = options.frames();
    let result = draw(&tmp, log, options, frames, progress).map_err(plot_err);
    if let Err(e) = result {
        discard(&tmp);
        return Err(e);
    }
    commit(&tmp, path)?;
    Ok(frames)
}

/// Writes frame `frame` (0-based, of [`AnimationOptions::frames`]) of the animation as a
/// PNG still (for documentation).
///
/// # Errors
/// As [`write_gif`].
pub fn write_frame_png(
    path: &Path,
    log: &Log,
    options: &AnimationOptions,
    frame: usize,
) -> Result<(), OutputError> {
    let plot_err = |reason: String| OutputError::Plot {
        path: path.display().to_string(),
        reason,
    };
    options.check().map_err(plot_err)?;
    let scene = Scene::new(log).map_err(plot_err)?;
    let frames = options.frames();
    let tmp = temp_sibling(path);
    let drawn = (|| {
        let root = BitMapBackend::new(&tmp, options.size).into_drawing_area();
        scene.frame(&root, frame.min(frames - 1), frames)?;
        root.present().map_err(|e| e.to_string())
    })();
    if let Err(e) = drawn {
        discard(&tmp);
        return Err(plot_err(e));
    }
    commit(&tmp, path)
}

fn draw(
    path: &Path,
    log: &Log,
    options: &AnimationOptions,
    frames: usize,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<(), String> {
    let scene = Scene::new(log)?;
    let delay_ms = 1000 / options.fps;
    let root = BitMapBackend::gif(path, options.size, delay_ms)
        .map_err(|e| e.to_string())?
        .into_drawing_area();
    for f in 0..frames {
        scene.frame(&root, f, frames)?;
        root.present().map_err(|e| e.to_string())?;
        progress(f + 1, frames);
    }
    Ok(())
}

/// The log and its plot box.
struct Scene<'a> {
    log: &'a Log,
    bounds: [(f64, f64); 3],
    arm: f64,
}

impl<'a> Scene<'a> {
    fn new(log: &'a Log) -> Result<Self, String> {
        crate::plot::register_font()?;
        let instants = log.instants();
        if instants < 2 {
            return Err(format!(
                "the log holds {instants} instant(s); an animation needs at least 2"
            ));
        }
        // Bounds over positions and slots, padded by 10 % (and ≥ 0.5 m).
        let mut b = [(f64::INFINITY, f64::NEG_INFINITY); 3];
        for r in log.rows() {
            let slot = [0, 1, 2].map(|i| r.p[i] - r.position_error[i]);
            for p in [r.p, slot] {
                let (x, h, y) = plot_xyz(p);
                for (bi, v) in b.iter_mut().zip([x, h, y]) {
                    bi.0 = bi.0.min(v);
                    bi.1 = bi.1.max(v);
                }
            }
        }
        let bounds = b.map(|(lo, hi)| {
            let pad = (0.1 * (hi - lo)).max(0.5);
            (lo - pad, hi + pad)
        });
        let span = bounds.iter().map(|(lo, hi)| hi - lo).fold(0.0, f64::max);
        Ok(Self {
            log,
            bounds,
            arm: 0.03 * span,
        })
    }

    /// Draws frame `f` of `frames` on `root`.
    fn frame<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, plotters::coord::Shift>,
        f: usize,
        frames: usize,
    ) -> Result<(), String> {
        let err = |e: &dyn std::fmt::Display| e.to_string();
        let (log, b, arm) = (self.log, self.bounds, self.arm);
        let agents = log.agents();
        let rows = log.rows();
        // Instant shown in frame f: the run time-lapsed evenly over the frames.
        let k = (f * (log.instants() - 1)) / (frames - 1).max(1);
        root.fill(&WHITE).map_err(|e| err(&e))?;
        let t = rows.get(k * agents).map_or(0.0, |r| r.t);
        let mut chart = ChartBuilder::on(root)
            .caption(format!("t = {t:.1} s"), ("sans-serif", 16))
            .margin(8)
            .build_cartesian_3d(b[0].0..b[0].1, b[1].0..b[1].1, b[2].0..b[2].1)
            .map_err(|e| err(&e))?;
        chart.with_projection(|mut pb| {
            pb.yaw = 0.7;
            pb.pitch = 0.35;
            pb.scale = 0.85;
            pb.into_matrix()
        });
        chart
            .configure_axes()
            .label_style(("sans-serif", 10))
            .max_light_lines(2)
            .draw()
            .map_err(|e| err(&e))?;
        for a in 0..agents {
            let colour = COLOURS[a % COLOURS.len()];
            let trail = log
                .agent(a)
                .take(k + 1)
                .step_by((k / 200).max(1))
                .map(|r| plot_xyz(r.p));
            chart
                .draw_series(LineSeries::new(trail, colour.mix(0.5)))
                .map_err(|e| err(&e))?;
            let Some(r) = rows.get(k * agents + a) else {
                continue;
            };
            let q = r.attitude_quaternion();
            // Quadrotor cross: arms ±b1 and ±b2 of length `arm`, rotated by R(q).
            for axis in [[arm, 0.0, 0.0], [0.0, arm, 0.0]] {
                let d = rotate(q, axis);
                let lo = [0, 1, 2].map(|i| r.p[i] - d[i]);
                let hi = [0, 1, 2].map(|i| r.p[i] + d[i]);
                chart
                    .draw_series(LineSeries::new(
                        [plot_xyz(lo), plot_xyz(hi)],
                        colour.stroke_width(3),
                    ))
                    .map_err(|e| err(&e))?;
            }
            if a > 0 {
                let slot = [0, 1, 2].map(|i| r.p[i] - r.position_error[i]);
                chart
                    .draw_series(std::iter::once(Circle::new(
                        plot_xyz(slot),
                        4,
                        colour.stroke_width(1),
                    )))
                    .map_err(|e| err(&e))?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotate_matches_the_rotation_matrix_of_eq_8() {
        // Against vtol-so3's eq. (8); O(1) arithmetic, 1e-14 is a few ulps of headroom.
        let e = [0.3, -0.4, 2.0];
        let q = crate::log::quaternion_of_euler(&e);
        let r = vtol_so3::from_euler(e[0], e[1], e[2]);
        let mut kept = 0;
        for b in [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.2, -0.7, 0.5]] {
            let v = rotate(q, b);
            let w = r * nalgebra::Vector3::from(b);
            for i in 0..3 {
                assert!((v[i] - w[i]).abs() < 1e-14, "{v:?} vs {w:?}");
            }
            kept += 1;
        }
        assert_eq!(kept, 3);
    }

    #[test]
    fn bad_options_are_refused() {
        let log = Log::with_capacity(1, 0);
        let path = std::env::temp_dir().join("vtol-animate-bad.gif");
        let o = AnimationOptions {
            fps: 0,
            ..AnimationOptions::default()
        };
        assert!(write_gif(&path, &log, &o, &mut |_, _| ()).is_err());
        let e = write_gif(&path, &log, &AnimationOptions::default(), &mut |_, _| ())
            .unwrap_err()
            .to_string();
        assert!(e.contains("instant"), "{e}");
        assert!(!path.exists());
    }
}
