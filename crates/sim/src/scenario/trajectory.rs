//! The keys for flying a trajectory, rotor drag and disturbance compensation:
//! `[leader] trajectory = { circle | lemniscate | waypoints = {...} }` or
//! `{ csv = "file.csv" }`, `[vehicle] drag_n_s_m`, and the `[compensation]` table; and
//! their conversion into the formation's configuration (`leader_trajectory`, `drag`,
//! `compensation`).
//!
//! A trajectory leader flies its flat outputs exactly (`vtol_formation`'s leader
//! module): its initial state and `inputs` are then not given. Assumption 1 (`f_d >
//! f_min`) is checked along the trajectory at every integrator step of the horizon.
//!
//! The CSV file (path relative to the scenario file when read with
//! [`Scenario::from_file`](super::Scenario::from_file), else to the working folder) has
//! the header `t_s,x_m,y_m,z_m` or `t_s,x_m,y_m,z_m,yaw_rad` and one timed sample per row
//! (at most [`MAX_CSV_SAMPLES`], the file at most [`MAX_CSV_BYTES`]), interpolated by
//! `SampledTrajectory` (C⁶, so snap is continuous).

use std::path::Path;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use vtol_control::disturbance::IntegralAction;
use vtol_control::trajectory::{Circle, Lemniscate, MinimumSnap, SampledTrajectory, YawMode};
use vtol_control::{ControlError, Controller, Gains, Trajectory, TrajectoryError};
use vtol_dynamics::{LinearDrag, VehicleParams};
use vtol_formation::{Compensation, FormationConfig};

use super::{LeaderInputsSpec, Scenario};
use crate::error::ScenarioError;

/// The most waypoints of a `waypoints` trajectory.
pub const MAX_WAYPOINTS: usize = 10_000;
/// The most samples (rows) of a `csv` trajectory.
pub const MAX_CSV_SAMPLES: usize = 100_000;
/// The largest `csv` trajectory file, bytes.
pub const MAX_CSV_BYTES: u64 = 16 << 20;
/// The most instants at which Assumption 1 is checked along a trajectory.
const MAX_THRUST_CHECKS: usize = 1_000_000;

/// A trajectory for the leader (`[leader] trajectory`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum TrajectorySpec {
    /// A horizontal circle `c + r [cos θ, sin θ, 0]`, `θ = ω t + φ`.
    Circle(CircleSpec),
    /// The lemniscate of Gerono `c + a [sin θ, ½ sin 2θ, 0]`.
    Lemniscate(LemniscateSpec),
    /// Minimum snap through timed waypoints, rest to rest.
    Waypoints(WaypointsSpec),
    /// Timed samples from a CSV file (see the [module docs](self)).
    Csv(String),
}

/// How a circle or lemniscate sets the yaw.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum YawSpec {
    /// `ψ` constant, rad.
    FixedRad(f64),
    /// The nose along the horizontal velocity.
    AlongVelocity,
}

impl Default for YawSpec {
    fn default() -> Self {
        Self::FixedRad(0.0)
    }
}

/// `trajectory = { circle = {...} }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleSpec {
    /// `c`, m.
    pub center_m: [f64; 3],
    /// `r`, m.
    pub radius_m: f64,
    /// `ω`, rad/s.
    pub angular_rate_rad_s: f64,
    /// `φ`, rad.
    #[serde(default)]
    pub phase_rad: f64,
    /// The yaw (default fixed 0).
    #[serde(default)]
    pub yaw: YawSpec,
}

/// `trajectory = { lemniscate = {...} }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LemniscateSpec {
    /// `c`, m.
    pub center_m: [f64; 3],
    /// `a`, m (half-width).
    pub amplitude_m: f64,
    /// `ω`, rad/s.
    pub angular_rate_rad_s: f64,
    /// `φ`, rad.
    #[serde(default)]
    pub phase_rad: f64,
    /// The yaw (default fixed 0).
    #[serde(default)]
    pub yaw: YawSpec,
}

/// `trajectory = { waypoints = {...} }`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaypointsSpec {
    /// The waypoint times, s (strictly increasing).
    pub times_s: Vec<f64>,
    /// The waypoints, m.
    pub positions_m: Vec<[f64; 3]>,
    /// The yaw at each waypoint, rad (default 0 throughout).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaws_rad: Option<Vec<f64>>,
}

/// The `[compensation]` table: what every follower compensates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompensationSpec {
    /// The followers' model of their rotor drag, fed forward along the reference,
    /// N·s/m per body axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag_feedforward_n_s_m: Option<[f64; 3]>,
    /// A saturated integral action.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub integral: Option<IntegralSpec>,
}

/// `integral = { gain = …, bound_m_s2 = … }`: `ż = γ σ(e_p)`, `d̂ = D σ(z/D)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegralSpec {
    /// `γ`, below `k1 k2`.
    pub gain: f64,
    /// `D`, m/s²; Theorem 1 then needs `f_min − m(k1 + k2 + D) > 0`.
    pub bound_m_s2: f64,
}

const LEADER_STATE_KEYS: &str = "position_m, velocity_m_s, euler_rad, euler_deg, \
                                 angular_velocity_rad_s, inputs";

/// With `[leader] trajectory`, the initial state and `inputs` must be left out (the
/// trajectory gives them); called by `Scenario::validate`.
pub(crate) fn check_leader(s: &Scenario) -> Result<(), ScenarioError> {
    let l = &s.leader;
    let given = l.position_m != [0.0; 3]
        || l.velocity_m_s != [0.0; 3]
        || l.euler_rad.is_some()
        || l.euler_deg.is_some()
        || l.angular_velocity_rad_s != [0.0; 3]
        || l.inputs != LeaderInputsSpec::Hover;
    if given {
        return Err(ScenarioError::invalid(
            "leader.trajectory",
            &format!(
                "give `trajectory` or the leader's state and inputs ({LEADER_STATE_KEYS}), not both"
            ),
        ));
    }
    Ok(())
}

/// Resolves a relative `csv` path against the folder `base` of the scenario file.
pub(crate) fn resolve_paths(s: &mut Scenario, base: &Path) {
    if let Some(TrajectorySpec::Csv(path)) = &mut s.leader.trajectory
        && Path::new(path.as_str()).is_relative()
    {
        *path = base.join(path.as_str()).display().to_string();
    }
}

/// Sets the configuration's leader trajectory, drag and compensation from `s`.
pub(crate) fn apply(s: &Scenario, config: &mut FormationConfig<f64>) -> Result<(), ScenarioError> {
    let params = config.params;
    if let Some(spec) = &s.leader.trajectory {
        let traj = build(spec)?;
        check_thrust(s, &params, traj.as_ref())?;
        config.leader_trajectory = Some(traj);
    }
    if let Some(d) = s.vehicle.drag_n_s_m {
        config.drag = Some(
            LinearDrag::new(v3(d))
                .map_err(|e| ScenarioError::invalid("vehicle.drag_n_s_m", &e.to_string()))?,
        );
    }
    if let Some(c) = &s.compensation {
        config.compensation = compensation(c, params, config.gains, config.f_min)?;
    }
    Ok(())
}

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

fn compensation(
    c: &CompensationSpec,
    params: VehicleParams<f64>,
    gains: Gains<f64>,
    f_min: f64,
) -> Result<Compensation<f64>, ScenarioError> {
    let drag = match c.drag_feedforward_n_s_m {
        Some(d) if d.iter().all(|x| x.is_finite() && *x >= 0.0) => Some(v3(d)),
        Some(d) => {
            return Err(ScenarioError::invalid(
                "compensation.drag_feedforward_n_s_m",
                &format!("{d:?}: every coefficient must be finite and >= 0"),
            ));
        }
        None => None,
    };
    let integral = match &c.integral {
        None => None,
        Some(i) => {
            // Theorem 1 for the gains alone is reported as `gains` by the formation.
            let controller = Controller::new(params, gains, f_min)
                .map_err(|e| ScenarioError::invalid("gains", &e.to_string()))?;
            Some(
                IntegralAction::new(&controller, i.gain, i.bound_m_s2).map_err(|e| {
                    let field = match &e {
                        ControlError::IntegralGainTooLarge { .. } => "gain",
                        ControlError::InvalidGain { name, .. } if *name == "integral_gain" => {
                            "gain"
                        }
                        _ => "bound_m_s2",
                    };
                    ScenarioError::invalid(
                        &format!("compensation.integral.{field}"),
                        &format!(
                            "{e} (Theorem 1 with the integral bound: f_min - m(k1 + k2 + D) > 0)"
                        ),
                    )
                })?,
            )
        }
    };
    Ok(Compensation { drag, integral })
}

/// The trajectory source of `spec`.
pub fn build(spec: &TrajectorySpec) -> Result<Box<dyn Trajectory<f64> + Send>, ScenarioError> {
    let yaw = |y: YawSpec| match y {
        YawSpec::FixedRad(psi) => YawMode::Fixed(psi),
        YawSpec::AlongVelocity => YawMode::AlongVelocity,
    };
    Ok(match spec {
        TrajectorySpec::Circle(c) => Box::new(
            Circle::new(
                v3(c.center_m),
                c.radius_m,
                c.angular_rate_rad_s,
                c.phase_rad,
                yaw(c.yaw),
            )
            .map_err(|e| source_error("circle", &e))?,
        ),
        TrajectorySpec::Lemniscate(c) => Box::new(
            Lemniscate::new(
                v3(c.center_m),
                c.amplitude_m,
                c.angular_rate_rad_s,
                c.phase_rad,
                yaw(c.yaw),
            )
            .map_err(|e| source_error("lemniscate", &e))?,
        ),
        TrajectorySpec::Waypoints(w) => {
            if w.positions_m.len() > MAX_WAYPOINTS {
                return Err(ScenarioError::invalid(
                    "leader.trajectory.waypoints.positions_m",
                    &format!(
                        "has {} entries, at most MAX_WAYPOINTS = {MAX_WAYPOINTS}",
                        w.positions_m.len()
                    ),
                ));
            }
            let ps: Vec<Vector3<f64>> = w.positions_m.iter().map(|p| v3(*p)).collect();
            Box::new(
                MinimumSnap::new(&w.times_s, &ps, w.yaws_rad.as_deref())
                    .map_err(|e| source_error("waypoints", &e))?,
            )
        }
        TrajectorySpec::Csv(path) => Box::new(read_csv(Path::new(path))?),
    })
}

/// A trajectory source's error, with the scenario key of its field.
fn source_error(kind: &str, e: &TrajectoryError) -> ScenarioError {
    let field = match e {
        TrajectoryError::NonFinite { field, .. }
        | TrajectoryError::TooFewPoints { field, .. }
        | TrajectoryError::LengthMismatch { field, .. }
        | TrajectoryError::InvalidParameter { field, .. } => *field,
        TrajectoryError::NonIncreasingTimes { .. } => "times",
        _ => "",
    };
    let key = match (kind, field) {
        (_, "center") => "center_m",
        ("lemniscate", "radius") => "amplitude_m",
        (_, "radius") => "radius_m",
        (_, "angular_rate") => "angular_rate_rad_s",
        (_, "phase") => "phase_rad",
        (_, "yaw") => "yaw",
        ("csv", "times") => "t_s",
        ("csv", "yaws") => "yaw_rad",
        ("csv", _) => "samples",
        (_, "times") => "times_s",
        (_, "yaws") => "yaws_rad",
        _ => "positions_m",
    };
    let path = if kind == "csv" {
        format!("leader.trajectory.csv (column {key})")
    } else {
        format!("leader.trajectory.{kind}.{key}")
    };
    ScenarioError::invalid(&path, &e.to_string())
}

/// Reads and interpolates a CSV trajectory (see the [module docs](self)).
pub fn read_csv(path: &Path) -> Result<SampledTrajectory<f64>, ScenarioError> {
    let field = "leader.trajectory.csv";
    let io = |e: &dyn std::fmt::Display| ScenarioError::Io {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    let len = std::fs::metadata(path).map_err(|e| io(&e))?.len();
    if len > MAX_CSV_BYTES {
        return Err(ScenarioError::invalid(
            field,
            &format!(
                "{}: {len} bytes, at most MAX_CSV_BYTES = {MAX_CSV_BYTES}",
                path.display()
            ),
        ));
    }
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| io(&e))?;
    let headers = reader.headers().map_err(|e| io(&e))?.clone();
    let names: Vec<&str> = headers.iter().collect();
    let with_yaw = match names.as_slice() {
        ["t_s", "x_m", "y_m", "z_m"] => false,
        ["t_s", "x_m", "y_m", "z_m", "yaw_rad"] => true,
        _ => {
            return Err(ScenarioError::invalid(
                field,
                &format!(
                    "{}: the header must be `t_s,x_m,y_m,z_m` or `t_s,x_m,y_m,z_m,yaw_rad`, got `{}`",
                    path.display(),
                    names.join(",")
                ),
            ));
        }
    };
    let (mut times, mut positions, mut yaws) = (Vec::new(), Vec::new(), Vec::new());
    for (row, record) in reader.records().enumerate() {
        if row >= MAX_CSV_SAMPLES {
            return Err(ScenarioError::invalid(
                field,
                &format!(
                    "{}: more than MAX_CSV_SAMPLES = {MAX_CSV_SAMPLES} rows",
                    path.display()
                ),
            ));
        }
        let record = record.map_err(|e| {
            ScenarioError::invalid(field, &format!("{}: row {}: {e}", path.display(), row + 1))
        })?;
        let value = |k: usize| -> Result<f64, ScenarioError> {
            let text = record.get(k).unwrap_or("");
            let x: f64 = text.parse().map_err(|_| {
                ScenarioError::invalid(
                    field,
                    &format!(
                        "{}: row {}, column {}: `{text}` is not a number",
                        path.display(),
                        row + 1,
                        names.get(k).copied().unwrap_or("?")
                    ),
                )
            })?;
            Ok(x)
        };
        let t = value(0)?;
        let p = Vector3::new(value(1)?, value(2)?, value(3)?);
        let y = if with_yaw { value(4)? } else { 0.0 };
        times.push(t);
        positions.push(p);
        yaws.push(y);
    }
    SampledTrajectory::new(&times, &positions, Some(&yaws)).map_err(|e| {
        let base = source_error("csv", &e);
        match base {
            ScenarioError::Invalid { path: p, reason } => ScenarioError::Invalid {
                path: p,
                reason: format!("{}: {reason}", path.display()),
            },
            other => other,
        }
    })
}

/// Assumption 1 along the trajectory: `f_d(t) > f_min` at every integrator step of the
/// horizon (and a flat leader exists there).
fn check_thrust(
    s: &Scenario,
    params: &VehicleParams<f64>,
    traj: &dyn Trajectory<f64>,
) -> Result<(), ScenarioError> {
    let dt = s.simulation.integrator.step_s;
    let n = s.simulation.steps().min(MAX_THRUST_CHECKS);
    let stride = (s.simulation.steps() / n.max(1)).max(1);
    let f_min = s.gains.f_min_n;
    for k in 0..=n {
        let t = (k * stride) as f64 * dt;
        let (_, u) = traj.sample(t).leader(params).map_err(|e| {
            ScenarioError::invalid("leader.trajectory", &format!("at t = {t} s: {e}"))
        })?;
        if u.thrust <= f_min {
            return Err(ScenarioError::invalid(
                "leader.trajectory",
                &format!(
                    "leader thrust f_d = {} N at t = {t} s is not above gains.f_min_n = {f_min} N \
                     (Assumption 1)",
                    u.thrust
                ),
            ));
        }
    }
    Ok(())
}
