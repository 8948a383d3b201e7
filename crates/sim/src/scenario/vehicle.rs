//! `[vehicle]`: the vehicle model shared by every agent (eq. (1)), and its conversion to
//! `VehicleParams`.

use nalgebra::Matrix3;
use serde::{Deserialize, Serialize};
use vtol_dynamics::VehicleParams;

use super::agents::v3;
use crate::error::ScenarioError;

/// Mass, inertia and gravity (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// `m`, kg.
    pub mass_kg: f64,
    /// `J`, kg·m², body frame.
    pub inertia_kg_m2: Inertia,
    /// `g`, m/s² (along +e3, the inertial z axis points down).
    pub gravity_m_s2: f64,
    /// Linear rotor drag `F = −R D Rᵀ v` on the followers, `D = diag(…)` in N·s/m
    /// (absent: none; the leader (2) is drag-free).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag_n_s_m: Option<[f64; 3]>,
}

/// The inertia matrix, either by its diagonal or in full (row-major, must be symmetric).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum Inertia {
    /// `J = diag(Jxx, Jyy, Jzz)`.
    Diagonal([f64; 3]),
    /// The full symmetric matrix, rows first.
    Full([[f64; 3]; 3]),
}

impl Vehicle {
    /// The validated [`VehicleParams`].
    pub fn params(&self) -> Result<VehicleParams<f64>, ScenarioError> {
        let inertia = match &self.inertia_kg_m2 {
            Inertia::Diagonal(d) => Matrix3::from_diagonal(&v3(*d)),
            Inertia::Full(rows) => Matrix3::from_fn(|r, c| rows[r][c]),
        };
        VehicleParams::new(self.mass_kg, inertia, self.gravity_m_s2).map_err(|e| {
            let field = match &e {
                vtol_dynamics::DynamicsError::InvalidParameter { field, .. } => match *field {
                    "mass" => "vehicle.mass_kg",
                    "inertia" => "vehicle.inertia_kg_m2",
                    "gravity" => "vehicle.gravity_m_s2",
                    _ => "vehicle",
                },
                _ => "vehicle",
            };
            ScenarioError::invalid(field, &e.to_string())
        })
    }
}
