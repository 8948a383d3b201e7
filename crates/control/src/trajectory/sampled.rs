//! A trajectory from timed samples (e.g. a CSV log), interpolated with C⁶ continuity.

use nalgebra::{RealField, Vector3};

use super::spline::{EndCondition, SepticSpline};
use super::waypoints::{flat_of, knots};
use super::{Trajectory, TrajectoryError};
use crate::flat::FlatOutputs;

/// Timed position (and yaw) samples interpolated by the natural septic spline of minimum
/// snap through them: C⁶ (so snap, hence `ä_ff`, is continuous), with free end
/// derivatives (the samples may start and end in motion). The interpolant passes through
/// every sample; noisy samples give large snap (smooth them first). Before the first and
/// after the last sample it holds the end sample at rest (a jump in velocity if the samples
/// end in motion). The file reading belongs to the caller (`vtol-sim`).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledTrajectory<T: RealField + Copy> {
    spline: SepticSpline<T>,
}

impl<T: RealField + Copy> SampledTrajectory<T> {
    /// From `positions[i]` (m) and `yaws[i]` (rad, 0 if `None`, unwrapped) at `times[i]`
    /// (s).
    ///
    /// # Errors
    /// [`TrajectoryError`] for fewer than 2 samples, mismatched lengths, non-finite
    /// entries, non-increasing times.
    ///
    /// # Example
    /// ```
    /// use vtol_control::trajectory::{SampledTrajectory, Trajectory};
    /// use vtol_so3::Vector3;
    ///
    /// // A straight line at 1 m/s, sampled every second.
    /// let times = [0.0, 1.0, 2.0, 3.0];
    /// let p: Vec<_> = times.iter().map(|&t| Vector3::new(t, 0.0, -1.0)).collect();
    /// let s = SampledTrajectory::new(&times, &p, None)?;
    /// assert!((s.sample(1.5).position - Vector3::new(1.5, 0.0, -1.0)).norm() < 1e-9);
    /// assert!(SampledTrajectory::new(&times[..1], &p[..1], None).is_err());
    /// # Ok::<(), vtol_control::TrajectoryError>(())
    /// ```
    pub fn new(
        times: &[T],
        positions: &[Vector3<T>],
        yaws: Option<&[T]>,
    ) -> Result<Self, TrajectoryError> {
        if times.len() < 2 {
            return Err(TrajectoryError::TooFewPoints {
                field: "samples",
                got: times.len(),
                need: 2,
            });
        }
        let values = knots(positions, yaws, times.len())?;
        let spline = SepticSpline::new(times, &values, EndCondition::Natural, "positions")?;
        Ok(Self { spline })
    }

    /// The underlying spline.
    pub fn spline(&self) -> &SepticSpline<T> {
        &self.spline
    }
}

impl<T: RealField + Copy> Trajectory<T> for SampledTrajectory<T> {
    fn sample(&self, t: T) -> FlatOutputs<T> {
        flat_of(&self.spline.evaluate(t))
    }
}
