//! The settings of the paper's Section V, in one place: the vehicle and gains shared by
//! both simulations, the Section V-A set point and the Section V-B flying leader, and the
//! project's choices where the paper gives no value (docs/errata.md, "Open choices").
//!
//! `scenarios/paper_set_point.toml` and `scenarios/paper_formation.toml` restate these
//! values in the file format; the root test `tests/paper_settings.rs` parses both files
//! and compares them with this module, so the two cannot drift apart.
//!
//! Angles are kept in degrees, as the scenario files give them (`π/5 = 36°`,
//! `π/8 = 22.5°`, `π/4 = 45°`, `π/3 = 60°`, `π/6 = 30°`), and converted with
//! `f64::to_radians` in both places, so a scenario file and this module give bit-identical
//! attitudes. Units: m, m/s, N, N·m, rad/s; `k1, k2` in m/s² (eq. (11)).

use nalgebra::Vector3;
use vtol_control::Gains;
use vtol_dynamics::{SinusoidalTorque, VehicleParams, VehicleState};
use vtol_so3::from_euler;

use crate::graph::{Edge, Graph, GraphError};

/// Mass `m`, kg (Section V).
pub const MASS_KG: f64 = 4.34;
/// Diagonal of the inertia `J`, kg·m² (Section V).
pub const INERTIA_DIAG_KG_M2: [f64; 3] = [0.1, 0.2, 0.3];
/// Gravity `g`, m/s² (Section V).
pub const GRAVITY_M_S2: f64 = 10.0;
/// `k1` of (11), m/s² (Section V-A, reused in V-B).
pub const K1: f64 = 5.0;
/// `k2` of (11), m/s².
pub const K2: f64 = 3.0;
/// `α1` of (16), N·m.
pub const ALPHA1: f64 = 0.5;
/// `α2` of (16), N·m·s.
pub const ALPHA2: f64 = 0.5;

/// `f_min` of Assumption 1, N. Not in the paper (a project choice): it must satisfy
/// `m(k1 + k2) = 34.72 N < f_min` (Theorem 1) and `f_min < f_d` for every leader thrust
/// `f_d` (Assumption 1 is strict: `f_d > f_min`), i.e. below Section V-B's `f0 = 43.3 N`
/// and Section V-A's `m g = 43.4 N`. 43.0 N satisfies both. The controller uses `f_min`
/// only in this check, so the runs do not depend on its value.
pub const F_MIN_N: f64 = 43.0;

// Theorem 1: f_min − m(k1 + k2) > 0; Assumption 1 (strict): f_min < f_d for the V-B
// leader's f0 and the V-A leader's m g. Checked when this crate compiles.
const _: () = assert!(F_MIN_N > MASS_KG * (K1 + K2));
const _: () = assert!(F_MIN_N < FORMATION_LEADER_THRUST_N);
const _: () = assert!(F_MIN_N < MASS_KG * GRAVITY_M_S2);

/// The assumed Fig. 4 graph (the figure is only an image): `1 ← 0`, `2 ← 0`, `3 ← {1, 2}`,
/// as `(child, parent)` pairs. With eq. (28) `λ_31 = 1` (smallest parent index).
pub const FIG4_EDGES: [(usize, usize); 4] = [(1, 0), (2, 0), (3, 1), (3, 2)];
/// `λ_32` of the assumed Fig. 4 graph (the paper gives no λ): the default 0.5.
pub const FIG4_LAMBDA_32: f64 = 0.5;

/// Horizon, s (not in the paper; a project choice).
pub const DURATION_S: f64 = 60.0;
/// Fixed integrator step, s (not in the paper; a project choice).
pub const STEP_S: f64 = 0.001;

/// One follower's initial position `p_i(0)` (m), attitude `Θ_i(0)` (degrees) and desired
/// offset `d_i0` (m); `v_i(0) = ω_i(0) = 0` in both simulations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowerSetting {
    /// `p_i(0)`, m.
    pub position_m: [f64; 3],
    /// `Θ_i(0) = [φ, θ, ψ]`, degrees.
    pub euler_deg: [f64; 3],
    /// `d_i0`, m.
    pub offset_m: [f64; 3],
}

impl FollowerSetting {
    /// The initial state: at rest at `p_i(0)` with attitude `Θ_i(0)`.
    #[must_use]
    pub fn initial_state(&self) -> VehicleState<f64> {
        VehicleState::at_rest(v3(self.position_m), attitude_deg(self.euler_deg))
    }

    /// `d_i0`.
    #[must_use]
    pub fn offset(&self) -> Vector3<f64> {
        v3(self.offset_m)
    }
}

/// Section V-A (set point): the leader's position `p_0`, m.
pub const SET_POINT_LEADER_POSITION_M: [f64; 3] = [0.0, 0.0, 0.0];
/// Section V-A: the leader's attitude `Θ_0 = [0, 0, π/4]`, degrees.
pub const SET_POINT_LEADER_EULER_DEG: [f64; 3] = [0.0, 0.0, 45.0];
/// Section V-A: followers 1–3.
pub const SET_POINT_FOLLOWERS: [FollowerSetting; 3] = [
    FollowerSetting {
        position_m: [60.0, -85.0, 60.0],
        euler_deg: [36.0, 0.0, 0.0],
        offset_m: [20.0, -20.0, -15.0],
    },
    FollowerSetting {
        position_m: [-70.0, -65.0, -50.0],
        euler_deg: [36.0, 22.5, 45.0],
        offset_m: [-20.0, -20.0, -15.0],
    },
    FollowerSetting {
        position_m: [-80.0, 80.0, 0.0],
        euler_deg: [60.0, 0.0, 30.0],
        offset_m: [-20.0, 20.0, -15.0],
    },
];

/// Section V-B (flying leader): `p_0(0)`, m.
pub const FORMATION_LEADER_POSITION_M: [f64; 3] = [0.0, 0.0, 0.0];
/// Section V-B: `v_0(0)`, m/s.
pub const FORMATION_LEADER_VELOCITY_M_S: [f64; 3] = [0.45, 0.55, 0.5];
/// Section V-B: `Θ_0(0) = [0, 0, π/3]`, degrees.
pub const FORMATION_LEADER_EULER_DEG: [f64; 3] = [0.0, 0.0, 60.0];
/// Section V-B: the leader's thrust `f0`, N.
pub const FORMATION_LEADER_THRUST_N: f64 = 43.3;
/// Section V-B: the amplitude of `τ0 = [a sin(w t), 0, a cos(w t)]`, N·m.
pub const FORMATION_LEADER_TORQUE_AMPLITUDE_N_M: f64 = 1e-4;
/// Section V-B: the angular frequency `w` of `τ0`, rad/s.
pub const FORMATION_LEADER_TORQUE_FREQUENCY_RAD_S: f64 = 0.01;
/// Section V-B: followers 1–3.
pub const FORMATION_FOLLOWERS: [FollowerSetting; 3] = [
    FollowerSetting {
        position_m: [0.0, 30.0, -40.0],
        euler_deg: [36.0, 22.5, 45.0],
        offset_m: [-20.0, -20.0, -8.0],
    },
    FollowerSetting {
        position_m: [-50.0, 30.0, -20.0],
        euler_deg: [36.0, 0.0, 0.0],
        offset_m: [-40.0, -30.0, -15.0],
    },
    FollowerSetting {
        position_m: [-30.0, 0.0, -30.0],
        euler_deg: [60.0, 0.0, 0.0],
        offset_m: [25.0, -25.0, -15.0],
    },
];

fn v3(a: [f64; 3]) -> Vector3<f64> {
    Vector3::new(a[0], a[1], a[2])
}

/// The rotation of Euler angles `Θ = [φ, θ, ψ]` given in degrees (eq. (8)).
///
/// # Example
/// ```
/// let r = vtol_formation::paper::attitude_deg([0.0, 0.0, 90.0]);
/// assert!((r * vtol_so3::Vector3::x() - vtol_so3::Vector3::y()).norm() < 1e-15);
/// ```
pub fn attitude_deg(euler_deg: [f64; 3]) -> nalgebra::Rotation3<f64> {
    let [phi, theta, psi] = euler_deg.map(f64::to_radians);
    from_euler(phi, theta, psi)
}

/// The Section V vehicle: `m`, `J`, `g` above.
///
/// # Example
/// ```
/// use vtol_formation::paper;
///
/// assert_eq!((paper::vehicle().mass(), paper::vehicle().gravity()), (paper::MASS_KG, paper::GRAVITY_M_S2));
/// assert_eq!(paper::gains().k1 + paper::gains().k2, paper::K1 + paper::K2);
/// ```
#[must_use]
pub fn vehicle() -> VehicleParams<f64> {
    VehicleParams::new(
        MASS_KG,
        nalgebra::Matrix3::from_diagonal(&v3(INERTIA_DIAG_KG_M2)),
        GRAVITY_M_S2,
    )
    .expect("the paper's vehicle is valid")
}

/// The Section V gains `k1, k2, α1, α2`.
#[must_use]
pub fn gains() -> Gains<f64> {
    Gains {
        k1: K1,
        k2: K2,
        alpha1: ALPHA1,
        alpha2: ALPHA2,
    }
}

/// The assumed Fig. 4 graph over the leader and three followers.
///
/// # Errors
/// None in practice: the edges are [`FIG4_EDGES`], a valid DAG (checked by the tests).
///
/// # Example
/// ```
/// let g = vtol_formation::paper::fig4_graph()?;
/// assert_eq!((g.followers(), g.parents(3)), (3, &[1, 2][..]));
/// # Ok::<(), vtol_formation::GraphError>(())
/// ```
pub fn fig4_graph() -> Result<Graph, GraphError> {
    let edges: Vec<Edge> = FIG4_EDGES.iter().map(|&(c, p)| Edge::new(c, p)).collect();
    Graph::new(3, &edges)
}

/// Section V-B's leader at `t = 0`: `p_0(0)`, `v_0(0)`, `Θ_0(0)` above, `ω_0(0) = 0`.
///
/// # Example
/// ```
/// use vtol_formation::paper;
///
/// let s = paper::formation_leader_state();
/// assert_eq!(s.velocity, vtol_so3::Vector3::from(paper::FORMATION_LEADER_VELOCITY_M_S));
/// assert_eq!(s.attitude, paper::attitude_deg(paper::FORMATION_LEADER_EULER_DEG));
/// ```
#[must_use]
pub fn formation_leader_state() -> VehicleState<f64> {
    let mut leader = VehicleState::at_rest(
        v3(FORMATION_LEADER_POSITION_M),
        attitude_deg(FORMATION_LEADER_EULER_DEG),
    );
    leader.velocity = v3(FORMATION_LEADER_VELOCITY_M_S);
    leader
}

/// Section V-B's leader inputs: `f0`, `τ0 = [a sin(w t), 0, a cos(w t)]`.
#[must_use]
pub fn formation_leader_schedule() -> SinusoidalTorque<f64> {
    SinusoidalTorque {
        thrust: FORMATION_LEADER_THRUST_N,
        amplitude: FORMATION_LEADER_TORQUE_AMPLITUDE_N_M,
        frequency: FORMATION_LEADER_TORQUE_FREQUENCY_RAD_S,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lower_crate_paper_values_agree_with_this_module() {
        // `VehicleParams::paper`, `Gains::paper` and `SinusoidalTorque::paper` (lower crates,
        // which cannot use this module) restate the same values.
        assert_eq!(vehicle(), VehicleParams::paper());
        assert_eq!(gains(), Gains::paper());
        assert_eq!(formation_leader_schedule(), SinusoidalTorque::paper());
    }

    #[test]
    fn degrees_are_the_papers_fractions_of_pi() {
        use std::f64::consts::PI;
        // The paper prints π/3, π/4, π/5, π/8, π/6; the degree values convert to them to
        // within a few ulps (to_radians rounds once more than π/k does).
        for (deg, rad) in [
            (FORMATION_LEADER_EULER_DEG[2], PI / 3.0),
            (SET_POINT_LEADER_EULER_DEG[2], PI / 4.0),
            (FORMATION_FOLLOWERS[0].euler_deg[0], PI / 5.0),
            (FORMATION_FOLLOWERS[0].euler_deg[1], PI / 8.0),
            (SET_POINT_FOLLOWERS[2].euler_deg[2], PI / 6.0),
        ] {
            assert!(
                (deg.to_radians() - rad).abs() <= 4.0 * f64::EPSILON,
                "{deg}°"
            );
        }
    }
}
