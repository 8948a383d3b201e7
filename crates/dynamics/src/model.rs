//! Vehicle parameters, state and the right-hand side of eq. (1).

use nalgebra::{Matrix3, RealField, Rotation3, Vector3};
use vtol_so3::{all_finite, to_f64};

use crate::error::DynamicsError;

/// Mass `m` (kg), inertia `J` (kg·m², body frame) and gravity `g` (m/s²), validated.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct VehicleParams<T: RealField + Copy> {
    mass: T,
    inertia: Matrix3<T>,
    #[cfg_attr(feature = "serde", serde(skip))]
    inertia_inv: Matrix3<T>,
    gravity: T,
    /// The diagonals of `J` and `J⁻¹` when both are diagonal (the paper's vehicle), for
    /// the products with 3 terms instead of 9 ([`VehicleParams::inertia_mul`]).
    #[cfg_attr(feature = "serde", serde(skip))]
    diagonal: Option<(Vector3<T>, Vector3<T>)>,
}

/// The smallest accepted ratio λ_min(J) / λ_max(J) of the inertia's eigenvalues (the
/// inverse of its condition number): below it `J⁻¹` in (1b) amplifies rounding by more
/// than 10⁶, and the vehicle is no longer a rigid body a quadrotor could be (a real body
/// has each principal moment at most the sum of the other two).
pub const MIN_INERTIA_EIGEN_RATIO: f64 = 1e-6;

/// The diagonal of `m` if every off-diagonal entry is exactly zero.
fn diagonal_of<T: RealField + Copy>(m: &Matrix3<T>) -> Option<Vector3<T>> {
    let off_zero = (0..3).all(|r| (0..3).all(|c| r == c || m[(r, c)] == T::zero()));
    off_zero.then(|| m.diagonal())
}

impl<T: RealField + Copy> VehicleParams<T> {
    /// Checks `m > 0` finite, `J` finite, symmetric, positive definite and not nearly
    /// singular (λ_min / λ_max ≥ [`MIN_INERTIA_EIGEN_RATIO`]), `g` finite.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] naming the first field that fails (`mass`,
    /// `inertia`, `gravity`).
    ///
    /// ```
    /// use vtol_dynamics::{DynamicsError, VehicleParams};
    /// use vtol_so3::{Matrix3, Vector3};
    ///
    /// let j = Matrix3::from_diagonal(&Vector3::new(0.1, 0.2, 0.3));
    /// let params = VehicleParams::new(4.34, j, 9.81).unwrap();
    /// assert_eq!(params.mass(), 4.34);
    /// let bad = VehicleParams::new(-1.0, j, 9.81);
    /// assert!(matches!(bad, Err(DynamicsError::InvalidParameter { field: "mass", .. })));
    /// ```
    pub fn new(mass: T, inertia: Matrix3<T>, gravity: T) -> Result<Self, DynamicsError> {
        if !(mass.is_finite() && mass > T::zero()) {
            return Err(DynamicsError::InvalidParameter {
                field: "mass",
                reason: "must be finite and > 0",
                value: to_f64(mass),
            });
        }
        // The laws divide by m (f/m in (1a), F = f/m in (12)): 1/m must be finite too.
        if !(T::one() / mass).is_finite() {
            return Err(DynamicsError::InvalidParameter {
                field: "mass",
                reason: "too small: 1/m overflows",
                value: to_f64(mass),
            });
        }
        if !all_finite(&inertia) {
            return Err(DynamicsError::InvalidParameter {
                field: "inertia",
                reason: "entries must be finite",
                value: f64::NAN,
            });
        }
        let asym = (inertia - inertia.transpose()).amax();
        let tol = inertia.amax() * nalgebra::convert::<f64, T>(1e-9);
        if asym > tol {
            return Err(DynamicsError::InvalidParameter {
                field: "inertia",
                reason: "must be symmetric (value: max |J − Jᵀ|)",
                value: to_f64(asym),
            });
        }
        // Positive definite ⇔ a Cholesky factorisation exists.
        let Some(chol) = inertia.cholesky() else {
            let min_eig = inertia.symmetric_eigenvalues().min();
            return Err(DynamicsError::InvalidParameter {
                field: "inertia",
                reason: "must be positive definite (value: smallest eigenvalue)",
                value: to_f64(min_eig),
            });
        };
        // Near-singular: bounded condition number (checked after positive definiteness,
        // so the eigenvalues are positive and λ_max > 0).
        let eig = inertia.symmetric_eigenvalues();
        let ratio = eig.min() / eig.max();
        // (`is_finite` first: a NaN ratio is refused too.)
        if !ratio.is_finite() || ratio < nalgebra::convert::<f64, T>(MIN_INERTIA_EIGEN_RATIO) {
            return Err(DynamicsError::InvalidParameter {
                field: "inertia",
                reason: "nearly singular: smallest / largest eigenvalue below \
                         MIN_INERTIA_EIGEN_RATIO = 1e-6 (value: the ratio)",
                value: to_f64(ratio),
            });
        }
        if !gravity.is_finite() {
            return Err(DynamicsError::InvalidParameter {
                field: "gravity",
                reason: "must be finite",
                value: to_f64(gravity),
            });
        }
        let inertia_inv = chol.inverse();
        // A subnormal or tiny eigenvalue passes Cholesky but leaves J⁻¹ (and so ω̇ (1b))
        // infinite: refuse it here, naming the field.
        if !all_finite(&inertia_inv) {
            return Err(DynamicsError::InvalidParameter {
                field: "inertia",
                reason: "smallest eigenvalue too small: J⁻¹ overflows (value: smallest eigenvalue)",
                value: to_f64(inertia.symmetric_eigenvalues().min()),
            });
        }
        Ok(Self {
            mass,
            inertia,
            inertia_inv,
            gravity,
            diagonal: diagonal_of(&inertia).zip(diagonal_of(&inertia_inv)),
        })
    }

    /// The paper's Section V vehicle: `m = 4.34 kg`, `J = diag(0.1, 0.2, 0.3) kg·m²`,
    /// `g = 10 m/s²`.
    ///
    /// # Panics
    /// Never: the paper's values pass [`VehicleParams::new`]'s checks in any `RealField`
    /// whose conversion from `f64` is finite.
    ///
    /// ```
    /// use vtol_dynamics::VehicleParams;
    ///
    /// let p = VehicleParams::<f64>::paper();
    /// assert_eq!((p.mass(), p.gravity(), p.inertia()[(2, 2)]), (4.34, 10.0, 0.3));
    /// ```
    #[must_use]
    pub fn paper() -> Self {
        let c = |x: f64| nalgebra::convert::<f64, T>(x);
        Self::new(
            c(4.34),
            Matrix3::from_diagonal(&Vector3::new(c(0.1), c(0.2), c(0.3))),
            c(10.0),
        )
        .expect("the paper's parameters are valid")
    }

    /// Mass `m` (kg).
    pub fn mass(&self) -> T {
        self.mass
    }
    /// Inertia `J` (kg·m², body frame).
    pub fn inertia(&self) -> &Matrix3<T> {
        &self.inertia
    }
    /// `J⁻¹`, computed once at construction.
    pub fn inertia_inv(&self) -> &Matrix3<T> {
        &self.inertia_inv
    }
    /// Gravity `g` (m/s², along +e₃, i.e. down).
    pub fn gravity(&self) -> T {
        self.gravity
    }

    /// `J v` (body frame). For a diagonal `J`, 3 products instead of 9, with the same
    /// values for finite `v` (the skipped terms are exact zeros; only the sign of a zero
    /// entry can differ).
    #[inline(always)]
    pub fn inertia_mul(&self, v: &Vector3<T>) -> Vector3<T> {
        match &self.diagonal {
            Some((d, _)) => v.component_mul(d),
            None => self.inertia * v,
        }
    }

    /// `J⁻¹ v` (body frame), as [`VehicleParams::inertia_mul`].
    #[inline(always)]
    pub fn inertia_inv_mul(&self, v: &Vector3<T>) -> Vector3<T> {
        match &self.diagonal {
            Some((_, d)) => v.component_mul(d),
            None => self.inertia_inv * v,
        }
    }

    /// `ω̇ = J⁻¹ ((Jω)^∧ ω + τ)`, eq. (1b).
    ///
    /// ```
    /// use vtol_dynamics::VehicleParams;
    /// use vtol_so3::Vector3;
    ///
    /// // ω̇ = J⁻¹ τ at rest: a 0.1 N·m roll torque on J₁₁ = 0.1 kg·m² gives 1 rad/s².
    /// let p = VehicleParams::<f64>::paper();
    /// let w_dot = p.angular_acceleration(&Vector3::zeros(), &Vector3::new(0.1, 0.0, 0.0));
    /// assert!((w_dot - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
    /// ```
    #[inline]
    pub fn angular_acceleration(&self, omega: &Vector3<T>, torque: &Vector3<T>) -> Vector3<T> {
        self.inertia_inv_mul(&(self.inertia_mul(omega).cross(omega) + torque))
    }
}

#[cfg(feature = "serde")]
impl<'de, T> serde::Deserialize<'de> for VehicleParams<T>
where
    T: RealField + Copy + serde::Deserialize<'de>,
{
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Raw<T: RealField + Copy> {
            mass: T,
            inertia: Matrix3<T>,
            gravity: T,
        }
        let raw = Raw::<T>::deserialize(d)?;
        Self::new(raw.mass, raw.inertia, raw.gravity).map_err(serde::de::Error::custom)
    }
}

/// The state `(p, v, R, ω)` of one vehicle: position (m) and velocity (m/s) in the
/// inertial frame, attitude body→inertial, body angular velocity (rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct VehicleState<T: RealField + Copy> {
    /// `p`, m, inertial frame.
    pub position: Vector3<T>,
    /// `v = ṗ`, m/s, inertial frame.
    pub velocity: Vector3<T>,
    /// `R`, body → inertial.
    pub attitude: Rotation3<T>,
    /// `ω`, rad/s, body frame.
    pub angular_velocity: Vector3<T>,
}

impl<T: RealField + Copy> VehicleState<T> {
    /// At rest at `position` with attitude `attitude`.
    ///
    /// ```
    /// use vtol_dynamics::VehicleState;
    /// use vtol_so3::{Rotation3, Vector3};
    ///
    /// let s = VehicleState::at_rest(Vector3::new(1.0, 2.0, -3.0), Rotation3::<f64>::identity());
    /// assert_eq!(s.velocity, Vector3::zeros());
    /// assert!(s.is_finite());
    /// ```
    pub fn at_rest(position: Vector3<T>, attitude: Rotation3<T>) -> Self {
        Self {
            position,
            velocity: Vector3::zeros(),
            attitude,
            angular_velocity: Vector3::zeros(),
        }
    }

    /// True when every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        all_finite_parts(&[
            self.position.as_slice(),
            self.velocity.as_slice(),
            self.attitude.matrix().as_slice(),
            self.angular_velocity.as_slice(),
        ])
    }
}

/// True when every entry of every slice is finite (no NaN, no ±∞). Branch-free (`&`, not
/// `&&`, of each entry's test): cheaper than a short-circuiting test per entry on the hot
/// paths that check whole states and messages, and without a long floating-point
/// dependency chain.
///
/// ```
/// use vtol_dynamics::all_finite_parts;
///
/// assert!(all_finite_parts(&[&[1.0, 2.0], &[3.0]]));
/// assert!(!all_finite_parts(&[&[1.0], &[f64::NAN]]));
/// ```
#[inline]
pub fn all_finite_parts<T: RealField + Copy>(parts: &[&[T]]) -> bool {
    parts.iter().fold(true, |ok, part| {
        ok & part.iter().fold(true, |ok, x| ok & x.is_finite())
    })
}

/// Control inputs: collective thrust `f` (N, along `−R e₃`) and body torque `τ` (N·m).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Inputs<T: RealField + Copy> {
    /// `f`, N.
    pub thrust: T,
    /// `τ`, N·m, body frame.
    pub torque: Vector3<T>,
}

impl<T: RealField + Copy> Inputs<T> {
    /// True when thrust and torque are finite.
    pub fn is_finite(&self) -> bool {
        all_finite_parts(&[core::slice::from_ref(&self.thrust), self.torque.as_slice()])
    }
}

/// The time derivative of a [`VehicleState`]: `ṗ`, `v̇`, the body rate `ω` (so that
/// `Ṙ = R ω̂`) and `ω̇`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateDerivative<T: RealField + Copy> {
    /// `ṗ = v`.
    pub position_dot: Vector3<T>,
    /// `v̇ = g e₃ − (f/m) R e₃`.
    pub velocity_dot: Vector3<T>,
    /// `ω` in `Ṙ = R ω̂`.
    pub body_rate: Vector3<T>,
    /// `ω̇ = J⁻¹((Jω)^∧ ω + τ)`.
    pub angular_acceleration: Vector3<T>,
}

/// The right-hand side of eq. (1) / (25) for one vehicle.
///
/// ```
/// use vtol_dynamics::{Inputs, VehicleParams, VehicleState};
/// use vtol_so3::{Rotation3, Vector3};
///
/// let params = VehicleParams::<f64>::paper();
/// let state = VehicleState::at_rest(Vector3::zeros(), Rotation3::identity());
/// let hover = Inputs { thrust: params.mass() * params.gravity(), torque: Vector3::zeros() };
/// use vtol_dynamics::rhs;
///
/// // Hover balances gravity: v̇ = g e₃ − (f/m) R e₃ = 0 (eq. (1)).
/// let d = rhs(&params, &state, &hover);
/// assert!(d.velocity_dot.norm() < 1e-14);
/// ```
#[inline]
pub fn rhs<T: RealField + Copy>(
    params: &VehicleParams<T>,
    state: &VehicleState<T>,
    inputs: &Inputs<T>,
) -> StateDerivative<T> {
    // `R e₃` is the third column of `R`; `g e₃ − (f/m) R e₃` written out (a generic
    // product with `e₃` would multiply by its zeros).
    let r = state.attitude.matrix();
    let f_m = inputs.thrust / params.mass;
    StateDerivative {
        position_dot: state.velocity,
        velocity_dot: Vector3::new(
            -(r[(0, 2)] * f_m),
            -(r[(1, 2)] * f_m),
            params.gravity - r[(2, 2)] * f_m,
        ),
        body_rate: state.angular_velocity,
        angular_acceleration: params.angular_acceleration(&state.angular_velocity, &inputs.torque),
    }
}

/// [`rhs`] with an external force `force` (N, inertial frame) on the centre of mass, e.g.
/// wind or a contact: `v̇ = g e₃ − (f/m) R e₃ + force/m`. A disturbance torque can be
/// added to `inputs.torque` directly.
///
/// ```
/// use vtol_dynamics::{Inputs, VehicleParams, VehicleState};
/// use vtol_so3::{Rotation3, Vector3};
///
/// let params = VehicleParams::<f64>::paper();
/// let state = VehicleState::at_rest(Vector3::zeros(), Rotation3::identity());
/// let hover = Inputs { thrust: params.mass() * params.gravity(), torque: Vector3::zeros() };
/// use vtol_dynamics::rhs_with_force;
///
/// // A 4.34 N side force on the 4.34 kg vehicle: 1 m/s² along x.
/// let d = rhs_with_force(&params, &state, &hover, &Vector3::new(4.34, 0.0, 0.0));
/// assert!((d.velocity_dot - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-14);
/// ```
#[inline]
pub fn rhs_with_force<T: RealField + Copy>(
    params: &VehicleParams<T>,
    state: &VehicleState<T>,
    inputs: &Inputs<T>,
    force: &Vector3<T>,
) -> StateDerivative<T> {
    let mut d = rhs(params, state, inputs);
    d.velocity_dot += force / params.mass;
    d
}

/// Linear rotor drag: the force `F_drag = −R D Rᵀ v` (N, inertial frame) of a diagonal
/// drag matrix `D = diag(d_x, d_y, d_z)` (N·s/m) on the body-frame velocity `Rᵀ v`, as
/// common quadrotor simulators model blade flapping and induced drag. Add it to the
/// external force of [`rhs_with_force`] (or `MultiStepper::with_force`, whose force
/// closure sees the stage state); the drag-free [`rhs`] is untouched.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LinearDrag<T: RealField + Copy> {
    /// `(d_x, d_y, d_z)`, N·s/m, body axes.
    coefficients: Vector3<T>,
}

impl<T: RealField + Copy> LinearDrag<T> {
    /// Checks that every coefficient is finite and `≥ 0`.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidParameter`] for a coefficient that is negative or not finite.
    pub fn new(coefficients: Vector3<T>) -> Result<Self, DynamicsError> {
        for c in coefficients.iter() {
            if !(c.is_finite() && *c >= T::zero()) {
                return Err(DynamicsError::InvalidParameter {
                    field: "drag coefficients",
                    reason: "must be finite and >= 0",
                    value: to_f64(*c),
                });
            }
        }
        Ok(Self { coefficients })
    }

    /// `(d_x, d_y, d_z)`, N·s/m.
    pub fn coefficients(&self) -> &Vector3<T> {
        &self.coefficients
    }

    /// `F_drag = −R D Rᵀ v`, N, inertial frame, for `state`.
    #[inline]
    pub fn force(&self, state: &VehicleState<T>) -> Vector3<T> {
        let r = state.attitude;
        -(r * r
            .inverse_transform_vector(&state.velocity)
            .component_mul(&self.coefficients))
    }
}
