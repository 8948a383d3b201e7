//! Ready-made vehicles with gains: the paper's and a small quadrotor.

use nalgebra::{Matrix3, RealField, Vector3};
use vtol_dynamics::VehicleParams;

use crate::controller::Controller;
use crate::design::{DesignSpec, ThrustRange, attitude_gains, position_gains};
use crate::error::ControlError;
use crate::gains::{AttitudeGains, Gains};

/// A vehicle with gains for it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Preset<T: RealField + Copy> {
    /// Mass, inertia, gravity.
    pub params: VehicleParams<T>,
    /// `k1`, `k2` (and the smallest α's).
    pub gains: Gains<T>,
    /// Per-axis `α1`, `α2`.
    pub attitude: AttitudeGains<T>,
    /// The largest thrust the vehicle produces, N.
    pub max_thrust: T,
}

fn c<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert::<f64, T>(x)
}

impl<T: RealField + Copy> Preset<T> {
    /// The paper's Section V vehicle and gains (4.34 kg, `k1 = 5, k2 = 3, α1 = α2 = 0.5`);
    /// no thrust limit is stated, twice the weight is assumed.
    ///
    /// # Example
    /// ```
    /// use vtol_control::presets::Preset;
    ///
    /// let p = Preset::<f64>::paper();
    /// assert_eq!((p.params.mass(), p.gains.k1, p.max_thrust), (4.34, 5.0, 2.0 * 43.4));
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        let gains = Gains::paper();
        Self {
            params: VehicleParams::paper(),
            gains,
            attitude: AttitudeGains::isotropic(gains.alpha1, gains.alpha2),
            max_thrust: c(86.8),
        }
    }

    /// A 0.5 kg quadrotor (`J = diag(2.5, 2.5, 4.5)·10⁻³ kg·m²`, `g = 9.81`, thrust to
    /// weight 2), designed with [`crate::design`]: position 2 rad/s, `ζ = 0.9`
    /// (`k1 = 4`, `k2 = 3.6`, `m(k1+k2) = 3.8 N < m g = 4.9 N`); attitude 20, 20, 8 rad/s
    /// with `ζ = 0.8, 0.8, 0.9` (`α1 = (4, 4, 1.152)`, `α2 = (0.08, 0.08, 0.0648)`).
    ///
    /// # Example
    /// ```
    /// use vtol_control::presets::Preset;
    ///
    /// let p = Preset::<f64>::small_quadrotor();
    /// assert_eq!(p.params.mass(), 0.5);
    /// // Theorem 1 holds for a hover with margin: m(k1 + k2) = 3.8 N < m g = 4.905 N.
    /// assert!(p.params.mass() * (p.gains.k1 + p.gains.k2) < p.params.mass() * p.params.gravity());
    /// ```
    #[must_use]
    pub fn small_quadrotor() -> Self {
        let j = Matrix3::from_diagonal(&Vector3::new(c(2.5e-3), c(2.5e-3), c(4.5e-3)));
        let params = VehicleParams::new(c(0.5), j, c(9.81)).expect("valid parameters");
        let spec = Self::small_quadrotor_spec();
        let (k1, k2) =
            position_gains(spec.position_bandwidth, spec.position_damping).expect("valid spec");
        let attitude = attitude_gains(&params, &spec.attitude_bandwidth, &spec.attitude_damping)
            .expect("valid spec");
        Self {
            params,
            gains: Gains {
                k1,
                k2,
                alpha1: attitude.alpha1_min(),
                alpha2: attitude.alpha2.min(),
            },
            attitude,
            max_thrust: c(9.81),
        }
    }

    /// The design targets of [`Preset::small_quadrotor`].
    ///
    /// # Example
    /// ```
    /// use vtol_control::presets::Preset;
    ///
    /// let spec = Preset::<f64>::small_quadrotor_spec();
    /// assert_eq!((spec.position_bandwidth, spec.position_damping), (2.0, 0.9));
    /// ```
    #[must_use]
    pub fn small_quadrotor_spec() -> DesignSpec<T> {
        DesignSpec {
            position_bandwidth: c(2.0),
            position_damping: c(0.9),
            attitude_bandwidth: Vector3::new(c(20.0), c(20.0), c(8.0)),
            attitude_damping: Vector3::new(c(0.8), c(0.8), c(0.9)),
        }
    }

    /// The controller for a reference whose thrust stays above `f_min` (Assumption 1;
    /// `m g` for a hover), with the per-axis gains.
    ///
    /// # Errors
    /// As [`Controller::new`] and [`Controller::with_attitude_gains`].
    ///
    /// # Example
    /// ```
    /// use vtol_control::presets::Preset;
    ///
    /// let p = Preset::<f64>::small_quadrotor();
    /// let law = p.controller(p.params.mass() * p.params.gravity())?;
    /// assert_eq!(law.attitude_gains(), &p.attitude);
    /// assert!(p.controller(1.0).is_err()); // f_min below m(k1 + k2)
    /// # Ok::<(), vtol_control::ControlError>(())
    /// ```
    pub fn controller(&self, f_min: T) -> Result<Controller<T>, ControlError> {
        Controller::new(self.params, self.gains, f_min)?.with_attitude_gains(self.attitude)
    }

    /// The thrust range for a hover: `f_d = m g`, up to [`Preset::max_thrust`].
    ///
    /// # Example
    /// ```
    /// use vtol_control::presets::Preset;
    ///
    /// let p = Preset::<f64>::paper();
    /// let t = p.hover_thrust();
    /// let hover = p.params.mass() * p.params.gravity();
    /// assert_eq!((t.reference_min, t.reference_max, t.vehicle_max), (hover, hover, p.max_thrust));
    /// ```
    pub fn hover_thrust(&self) -> ThrustRange<T> {
        let w = self.params.mass() * self.params.gravity();
        ThrustRange {
            reference_min: w,
            reference_max: w,
            vehicle_max: self.max_thrust,
        }
    }
}
