//! Closed horizontal curves flown at a constant angular rate: the circle and the
//! lemniscate of Gerono, with derivatives up to snap in closed form.

use nalgebra::{RealField, Vector3};
use vtol_so3::to_f64;

use super::{Trajectory, TrajectoryError, YawMode, finite, yaw_along_velocity};
use crate::flat::FlatOutputs;

/// `[sin(kθ)]⁽ⁿ⁾` for `n = 0..4` with `θ = ω t + φ`: `sin`, `kω cos`, `−(kω)² sin`,
/// `−(kω)³ cos`, `(kω)⁴ sin`.
fn sin_jet<T: RealField + Copy>(k: T, omega: T, theta: T) -> [T; 5] {
    let (s, c) = (k * theta).sin_cos();
    let w = k * omega;
    let w2 = w * w;
    [s, w * c, -w2 * s, -w2 * w * c, w2 * w2 * s]
}

/// `[cos(kθ)]⁽ⁿ⁾` for `n = 0..4`: `cos`, `−kω sin`, `−(kω)² cos`, `(kω)³ sin`, `(kω)⁴ cos`.
fn cos_jet<T: RealField + Copy>(k: T, omega: T, theta: T) -> [T; 5] {
    let (s, c) = (k * theta).sin_cos();
    let w = k * omega;
    let w2 = w * w;
    [c, -w * s, -w2 * c, w2 * w * s, w2 * w2 * c]
}

/// Flat outputs from the horizontal offsets `x⁽ⁿ⁾`, `y⁽ⁿ⁾` (n = 0..4) around `center`.
fn planar<T: RealField + Copy>(
    center: &Vector3<T>,
    x: [T; 5],
    y: [T; 5],
    yaw: &YawMode<T>,
) -> FlatOutputs<T> {
    let z = T::zero();
    let v = |n: usize| Vector3::new(x[n], y[n], z);
    let mut flat = FlatOutputs::hover(center + v(0), z);
    flat.velocity = v(1);
    flat.acceleration = v(2);
    flat.jerk = v(3);
    flat.snap = v(4);
    let (yaw, rate, acc) = match yaw {
        YawMode::Fixed(psi) => (*psi, z, z),
        // Never `None` for a validated source (horizontal speed bounded away from 0).
        YawMode::AlongVelocity => {
            yaw_along_velocity(&flat.velocity, &flat.acceleration, &flat.jerk).unwrap_or((z, z, z))
        }
    };
    flat.yaw = yaw;
    flat.yaw_rate = rate;
    flat.yaw_acceleration = acc;
    flat
}

/// Checks the common parameters of the periodic curves.
fn validate<T: RealField + Copy>(
    center: &Vector3<T>,
    size: T,
    angular_rate: T,
    phase: T,
    yaw: &YawMode<T>,
) -> Result<(), TrajectoryError> {
    for (i, c) in center.iter().enumerate() {
        if !c.is_finite() {
            return Err(TrajectoryError::NonFinite {
                field: "center",
                index: i,
            });
        }
    }
    finite("angular_rate", angular_rate)?;
    finite("phase", phase)?;
    if !(size.is_finite() && size > T::zero()) {
        return Err(TrajectoryError::InvalidParameter {
            field: "radius",
            reason: "must be finite and > 0",
            value: to_f64(size),
        });
    }
    match yaw {
        YawMode::Fixed(psi) => {
            finite("yaw", *psi)?;
        }
        YawMode::AlongVelocity if angular_rate == T::zero() => {
            return Err(TrajectoryError::InvalidParameter {
                field: "angular_rate",
                reason: "must be non-zero for the yaw along the velocity",
                value: 0.0,
            });
        }
        YawMode::AlongVelocity => {}
    }
    Ok(())
}

/// A horizontal circle `p = c + r [cos θ, sin θ, 0]`, `θ = ω t + φ`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Circle<T: RealField + Copy> {
    center: Vector3<T>,
    radius: T,
    angular_rate: T,
    phase: T,
    yaw: YawMode<T>,
}

impl<T: RealField + Copy> Circle<T> {
    /// A circle of `radius` (m, > 0) about `center`, flown at `angular_rate` ω (rad/s,
    /// positive: from x towards y)
    /// from the angle `phase` φ (rad). [`YawMode::AlongVelocity`] needs `ω ≠ 0` (then
    /// `ψ = θ ± π/2`, `ψ̇ = ω`).
    ///
    /// # Errors
    /// [`TrajectoryError`] naming the field for a non-finite entry, a radius that is not `> 0`,
    /// or [`YawMode::AlongVelocity`] with `ω = 0`.
    ///
    /// # Example
    /// ```
    /// use vtol_control::trajectory::{Circle, Trajectory, YawMode};
    /// use vtol_so3::Vector3;
    ///
    /// // 2 m about (0, 0, −5) at 0.5 rad/s, nose along the velocity.
    /// let c = Circle::<f64>::new(Vector3::new(0.0, 0.0, -5.0), 2.0, 0.5, 0.0, YawMode::AlongVelocity)?;
    /// let s = c.sample(1.0);
    /// assert!(((s.position - Vector3::new(0.0, 0.0, -5.0)).norm() - 2.0).abs() < 1e-12);
    /// // Centripetal acceleration r ω² = 0.5 m/s², speed r ω = 1 m/s.
    /// assert!((s.acceleration.norm() - 0.5).abs() < 1e-12 && (s.velocity.norm() - 1.0).abs() < 1e-12);
    /// assert!(Circle::<f64>::new(Vector3::zeros(), -1.0, 0.5, 0.0, YawMode::Fixed(0.0)).is_err());
    /// # Ok::<(), vtol_control::TrajectoryError>(())
    /// ```
    pub fn new(
        center: Vector3<T>,
        radius: T,
        angular_rate: T,
        phase: T,
        yaw: YawMode<T>,
    ) -> Result<Self, TrajectoryError> {
        validate(&center, radius, angular_rate, phase, &yaw)?;
        Ok(Self {
            center,
            radius,
            angular_rate,
            phase,
            yaw,
        })
    }
}

impl<T: RealField + Copy> Trajectory<T> for Circle<T> {
    fn sample(&self, t: T) -> FlatOutputs<T> {
        let theta = self.angular_rate * t + self.phase;
        let one = T::one();
        let x = cos_jet(one, self.angular_rate, theta).map(|c| c * self.radius);
        let y = sin_jet(one, self.angular_rate, theta).map(|s| s * self.radius);
        planar(&self.center, x, y, &self.yaw)
    }
}

/// The lemniscate of Gerono (a figure eight) `p = c + a [sin θ, ½ sin 2θ, 0]`,
/// `θ = ω t + φ`: through the centre diagonally, lobes at `x = ±a`. The horizontal speed
/// `a|ω|·‖[cos θ, cos 2θ]‖` never vanishes (`cos θ = 0` gives `cos 2θ = −1`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Lemniscate<T: RealField + Copy> {
    center: Vector3<T>,
    amplitude: T,
    angular_rate: T,
    phase: T,
    yaw: YawMode<T>,
}

impl<T: RealField + Copy> Lemniscate<T> {
    /// A lemniscate of half-width `amplitude` (m, > 0) about `center` at `angular_rate`
    /// (rad/s, one figure eight per `2π/ω`) from `phase` (rad). [`YawMode::AlongVelocity`]
    /// needs `ω ≠ 0`.
    ///
    /// # Errors
    /// As [`Circle::new`] (`amplitude` for the radius).
    ///
    /// # Example
    /// ```
    /// use vtol_control::trajectory::{Lemniscate, Trajectory, YawMode};
    /// use vtol_so3::Vector3;
    ///
    /// let l = Lemniscate::<f64>::new(Vector3::zeros(), 3.0, 0.4, 0.0, YawMode::Fixed(0.0))?;
    /// // Gerono's figure eight: |x| ≤ a, and it is periodic in 2π/ω.
    /// let period = 2.0 * std::f64::consts::PI / 0.4;
    /// let (a, b) = (l.sample(1.3), l.sample(1.3 + period));
    /// assert!(a.position.x.abs() <= 3.0 && (a.position - b.position).norm() < 1e-12);
    /// # Ok::<(), vtol_control::TrajectoryError>(())
    /// ```
    pub fn new(
        center: Vector3<T>,
        amplitude: T,
        angular_rate: T,
        phase: T,
        yaw: YawMode<T>,
    ) -> Result<Self, TrajectoryError> {
        validate(&center, amplitude, angular_rate, phase, &yaw)?;
        Ok(Self {
            center,
            amplitude,
            angular_rate,
            phase,
            yaw,
        })
    }
}

impl<T: RealField + Copy> Trajectory<T> for Lemniscate<T> {
    fn sample(&self, t: T) -> FlatOutputs<T> {
        let theta = self.angular_rate * t + self.phase;
        let one = T::one();
        let half = self.amplitude * nalgebra::convert::<f64, T>(0.5);
        let x = sin_jet(one, self.angular_rate, theta).map(|s| s * self.amplitude);
        let y = sin_jet(one + one, self.angular_rate, theta).map(|s| s * half);
        planar(&self.center, x, y, &self.yaw)
    }
}
