//! Minimum-snap piecewise polynomials through timed waypoints (rest to rest).

use alloc::vec::Vec;

use nalgebra::{RealField, Vector3};

use super::spline::{EndCondition, SepticSpline, channels};
use super::{Trajectory, TrajectoryError};
use crate::flat::FlatOutputs;

/// The trajectory of minimum snap `∫ ‖x⁗‖² dt` (and minimum yaw snap) through waypoints at
/// given times, from rest to rest: piecewise septics, continuous up to the 6th derivative
/// at the waypoints (so up to snap, as the law needs), with zero velocity, acceleration
/// and jerk at the first and last waypoint; a hover there before and after. See
/// [`SepticSpline`] for the solve.
#[derive(Debug, Clone, PartialEq)]
pub struct MinimumSnap<T: RealField + Copy> {
    spline: SepticSpline<T>,
}

/// `[x, y, z, ψ]` per waypoint, the yaws unwrapped (a step over ±π becomes continuous).
pub(crate) fn knots<T: RealField + Copy>(
    positions: &[Vector3<T>],
    yaws: Option<&[T]>,
    expected: usize,
) -> Result<Vec<[T; 4]>, TrajectoryError> {
    if positions.len() != expected {
        return Err(TrajectoryError::LengthMismatch {
            field: "positions",
            got: positions.len(),
            expected,
        });
    }
    if let Some(y) = yaws
        && y.len() != expected
    {
        return Err(TrajectoryError::LengthMismatch {
            field: "yaws",
            got: y.len(),
            expected,
        });
    }
    let two_pi = T::two_pi();
    let mut prev: Option<T> = None;
    let mut out = Vec::with_capacity(expected);
    for (i, p) in positions.iter().enumerate() {
        let mut yaw = yaws.map_or(T::zero(), |y| y[i]);
        if !yaw.is_finite() {
            return Err(TrajectoryError::NonFinite {
                field: "yaws",
                index: i,
            });
        }
        if let Some(q) = prev {
            // Nearest representative of `yaw` to the previous one.
            yaw -= two_pi * ((yaw - q) / two_pi).round();
        }
        prev = Some(yaw);
        out.push(channels(p, yaw));
    }
    Ok(out)
}

/// Flat outputs from the spline's derivatives.
pub(crate) fn flat_of<T: RealField + Copy>(d: &[[T; 4]; 5]) -> FlatOutputs<T> {
    let v = |n: usize| Vector3::new(d[n][0], d[n][1], d[n][2]);
    FlatOutputs {
        position: v(0),
        velocity: v(1),
        acceleration: v(2),
        jerk: v(3),
        snap: v(4),
        yaw: d[0][3],
        yaw_rate: d[1][3],
        yaw_acceleration: d[2][3],
    }
}

impl<T: RealField + Copy> MinimumSnap<T> {
    /// Through `positions[i]` (m) with yaw `yaws[i]` (rad; 0 throughout if `None`) at
    /// `times[i]` (s, strictly increasing).
    ///
    /// # Errors
    /// [`TrajectoryError`] for fewer than 2 waypoints, mismatched lengths, non-finite
    /// entries, non-increasing times.
    ///
    /// # Example
    /// ```
    /// use vtol_control::trajectory::{MinimumSnap, Trajectory};
    /// use vtol_so3::Vector3;
    ///
    /// let p = [Vector3::zeros(), Vector3::new(4.0, 0.0, -2.0), Vector3::new(4.0, 4.0, -2.0)];
    /// let m = MinimumSnap::new(&[0.0, 4.0, 8.0], &p, None)?;
    /// // Through every waypoint, at rest at both ends.
    /// for (t, want) in [(0.0, p[0]), (4.0, p[1]), (8.0, p[2])] {
    ///     assert!((m.sample(t).position - want).norm() < 1e-9);
    /// }
    /// assert!(m.sample(8.0).velocity.norm() < 1e-9);
    /// assert!(MinimumSnap::new(&[0.0, 0.0], &p[..2], None).is_err()); // times must increase
    /// # Ok::<(), vtol_control::TrajectoryError>(())
    /// ```
    pub fn new(
        times: &[T],
        positions: &[Vector3<T>],
        yaws: Option<&[T]>,
    ) -> Result<Self, TrajectoryError> {
        if positions.len() < 2 {
            return Err(TrajectoryError::TooFewPoints {
                field: "waypoints",
                got: positions.len(),
                need: 2,
            });
        }
        let values = knots(positions, yaws, times.len())?;
        let spline = SepticSpline::new(times, &values, EndCondition::Rest, "positions")?;
        Ok(Self { spline })
    }

    /// The underlying spline.
    pub fn spline(&self) -> &SepticSpline<T> {
        &self.spline
    }
}

impl<T: RealField + Copy> Trajectory<T> for MinimumSnap<T> {
    fn sample(&self, t: T) -> FlatOutputs<T> {
        flat_of(&self.spline.evaluate(t))
    }
}
