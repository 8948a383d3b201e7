//! `[output]`: which files and figures a run writes.

use serde::{Deserialize, Serialize};

/// Which outputs a run writes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// `log.csv`: every agent's state, inputs and errors at the log rate.
    #[serde(default = "yes")]
    pub csv: bool,
    /// `summary.json`: per-follower convergence figures.
    #[serde(default = "yes")]
    pub summary: bool,
    /// Figures to draw (empty: none).
    #[serde(default = "all_figures")]
    pub figures: Vec<FigureKind>,
    /// Image formats for each figure.
    #[serde(default = "all_formats")]
    pub formats: Vec<ImageFormat>,
}

impl Default for Output {
    fn default() -> Self {
        Self {
            csv: true,
            summary: true,
            figures: all_figures(),
            formats: all_formats(),
        }
    }
}

fn yes() -> bool {
    true
}

fn all_figures() -> Vec<FigureKind> {
    FigureKind::ALL.to_vec()
}

fn all_formats() -> Vec<ImageFormat> {
    vec![ImageFormat::Png, ImageFormat::Svg]
}

/// The figures of Section V (Figs. 5–8 and 9–12).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FigureKind {
    /// Euler angles and positions per agent (Figs. 5 and 9).
    AnglesPositions,
    /// Linear and angular velocities (Figs. 6 and 10).
    Velocities,
    /// Thrust and torques (Figs. 7 and 11).
    Inputs,
    /// 3D trajectories (Figs. 8 and 12).
    #[serde(rename = "trajectories_3d")]
    Trajectories3d,
    /// Position and attitude errors to the formation goal, log scale (not in the paper).
    Errors,
}

impl FigureKind {
    /// Every figure, in the paper's order.
    pub const ALL: [FigureKind; 5] = [
        Self::AnglesPositions,
        Self::Velocities,
        Self::Inputs,
        Self::Trajectories3d,
        Self::Errors,
    ];

    /// The file stem of the figure (`angles_positions`, …).
    pub fn file_stem(self) -> &'static str {
        match self {
            Self::AnglesPositions => "angles_positions",
            Self::Velocities => "velocities",
            Self::Inputs => "inputs",
            Self::Trajectories3d => "trajectories_3d",
            Self::Errors => "errors",
        }
    }
}

/// Image formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ImageFormat {
    /// Raster, 1600×… px.
    Png,
    /// Vector.
    Svg,
}

impl ImageFormat {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Png => "png",
            Self::Svg => "svg",
        }
    }
}
