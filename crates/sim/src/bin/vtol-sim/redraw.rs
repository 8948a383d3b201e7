//! `vtol-sim plot` and `vtol-sim animate`: figures and GIFs redrawn from a finished
//! run's folder.

use std::path::Path;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use vtol_sim::animate::{AnimationOptions, GIF_FILE, write_frame_png, write_gif};
use vtol_sim::output::{LOG_FILE, SCENARIO_FILE};
use vtol_sim::plot::{FIGURE_SIZE, draw_figure_sized};
use vtol_sim::scenario::{FigureKind, ImageFormat};
use vtol_sim::{Log, Scenario};

use crate::{Failure, bad_input, failed};

/// `vtol-sim animate RUN_DIR`: the GIF (and optionally one frame as a PNG still).
pub(crate) fn animate(
    dir: &Path,
    options: &AnimationOptions,
    out: Option<&Path>,
    still: Option<usize>,
    quiet: bool,
) -> Result<(), Failure> {
    let log = read_run_log(dir)?;
    let path = out.map_or_else(|| dir.join(GIF_FILE), Path::to_path_buf);
    if let Some(n) = still {
        let png = path.with_extension("png");
        write_frame_png(&png, &log, options, n).map_err(|e| bad_input(e.to_string()))?;
        if !quiet {
            outln!("wrote {}", png.display());
        }
    }
    let started = Instant::now();
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(options.frames() as u64)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} frames {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let frames = write_gif(&path, &log, options, &mut |k, _| bar.set_position(k as u64))
        .map_err(|e| bad_input(e.to_string()))?;
    bar.finish_and_clear();
    if !quiet {
        outln!(
            "wrote {} ({frames} frames, {} fps) in {:.1} s",
            path.display(),
            options.fps,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}

/// A run folder's log: checked against its scenario.toml when there is one
/// ([`vtol_sim::log_match`]), otherwise read within the largest log a scenario may write.
fn read_run_log(dir: &Path) -> Result<Log, Failure> {
    let log_path = dir.join(LOG_FILE);
    let scenario_path = dir.join(SCENARIO_FILE);
    if scenario_path.exists() {
        let s = Scenario::from_file(&scenario_path).map_err(bad_input)?;
        return vtol_sim::log_match::read_log_of(&s, &log_path).map_err(bad_input);
    }
    let limit = vtol_sim::log_match::MAX_LOG_CSV_BYTES;
    let text = vtol_sim::bounded::read_to_string_at_most(&log_path, limit)
        .map_err(|e| bad_input(format!("cannot read {}: {e}", log_path.display())))?;
    Log::from_csv(&text, &log_path.display().to_string()).map_err(bad_input)
}

/// `vtol-sim plot RUN_DIR`: the figures redrawn from the run's log.
pub(crate) fn plot(
    dir: &Path,
    figures: &[FigureKind],
    formats: &[ImageFormat],
    size: Option<(u32, u32)>,
    to: Option<&Path>,
    quiet: bool,
) -> Result<(), Failure> {
    let size = size.unwrap_or(FIGURE_SIZE);
    let scenario_path = dir.join(SCENARIO_FILE);
    let s = Scenario::from_file(&scenario_path).map_err(bad_input)?;
    // Only the log of this scenario's run (vehicles, horizon, log rate), read bounded.
    let log = vtol_sim::log_match::read_log_of(&s, &dir.join(LOG_FILE)).map_err(bad_input)?;
    let kinds = if figures.is_empty() {
        s.output.figures.clone()
    } else {
        figures.to_vec()
    };
    let formats = if formats.is_empty() {
        s.output.formats.clone()
    } else {
        formats.to_vec()
    };
    let target = to.unwrap_or(dir);
    std::fs::create_dir_all(target)
        .map_err(|e| failed(format!("cannot create {}: {e}", target.display())))?;
    let mut count = 0;
    for &kind in &kinds {
        for &format in &formats {
            let path = target.join(format!("{}.{}", kind.file_stem(), format.extension()));
            draw_figure_sized(&path, &log, kind, format, &s.name, size).map_err(failed)?;
            count += 1;
        }
    }
    if !quiet {
        outln!("wrote {count} figures to {}", target.display());
    }
    Ok(())
}
