//! [`Scenario::validate`]: everything serde cannot check, on the data alone — ranges,
//! Assumption 1's `f_d > f_min`, Assumption 2's acyclic graph and the λ's of eq. (28),
//! whole numbers of integrator steps, finite numbers everywhere. Theorem 1's gain condition
//! is the controller's (`vtol_control::Controller::new`) and Lemma 4's domain needs the
//! formation: both are checked when it is built ([`crate::setup::build`]).

use vtol_formation::{EdgeWeights, Graph, GraphError, LambdaConfig, gamma_weights, lambda_weights};

use super::{ControlMode, Inertia, LeaderInputsSpec, Scenario, whole_multiple};
use crate::error::ScenarioError;

impl Scenario {
    /// Checks everything serde cannot: ranges, the paper's assumptions, the graph.
    /// Finiteness is checked first, so the range checks below see no NaN.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        check_finite(self)?;
        if self.name.is_empty()
            || !self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(ScenarioError::invalid(
                "name",
                &format!(
                    "{:?}: use ASCII letters, digits, `_` and `-` (it names the output folder)",
                    self.name
                ),
            ));
        }
        let params = self.vehicle.params()?;
        self.validate_thrust_bound()?;
        self.validate_gains(params)?;
        super::heading::heading_mode(
            self.simulation.heading,
            self.simulation.hybrid_heading.as_ref(),
        )?;
        self.lee_gains()?;
        let dt = self.simulation.integrator.step_s;
        let leader = self.leader.initial_state()?;
        check_first_rotation(
            "leader.angular_velocity_rad_s",
            &leader.angular_velocity,
            dt,
        )?;
        if self.followers.is_empty() || self.followers.len() > MAX_FOLLOWERS {
            return Err(ScenarioError::invalid(
                "followers",
                &format!(
                    "has {} entries: at least one follower is needed, at most MAX_FOLLOWERS \
                     = {MAX_FOLLOWERS}",
                    self.followers.len()
                ),
            ));
        }
        if self.graph.edges.len() > MAX_EDGES {
            return Err(ScenarioError::invalid(
                "graph.edges",
                &format!(
                    "has {} entries, at most MAX_EDGES = {MAX_EDGES}",
                    self.graph.edges.len()
                ),
            ));
        }
        for (k, f) in self.followers.iter().enumerate() {
            let path = format!("followers[{k}]");
            if f.id != k + 1 {
                return Err(ScenarioError::invalid(
                    &format!("{path}.id"),
                    &format!(
                        "is {}, expected {} (followers are listed in order 1…n)",
                        f.id,
                        k + 1
                    ),
                ));
            }
            let state = f.initial_state(k)?;
            check_first_rotation(
                &format!("{path}.angular_velocity_rad_s"),
                &state.angular_velocity,
                dt,
            )?;
        }
        let (graph, _) = self.graph()?;
        if let Some(faults) = &self.faults {
            faults.validate(&graph)?;
        }
        self.validate_simulation()?;
        // Per-level gains need the graph; the floor's band needs the gains.
        self.level_gains()?;
        self.thrust_floor()?;
        if let Some(sweep) = &self.sweep {
            sweep.validate()?;
        }
        Ok(())
    }

    /// Assumption 1: the leader's thrust stays above `f_min` (`f_d > f_min`). The gains and
    /// Theorem 1's `f_min − m(k1 + k2) > 0` are the controller's to check.
    fn validate_thrust_bound(&self) -> Result<(), ScenarioError> {
        if self.leader.trajectory.is_some() {
            // Along the trajectory, when it is built (`setup`).
            return super::trajectory::check_leader(self);
        }
        let g = &self.gains;
        let f0 = self.leader.inputs.thrust(&self.vehicle);
        if f0 <= g.f_min_n {
            return Err(ScenarioError::invalid(
                "leader.inputs",
                &format!(
                    "leader thrust f0 = {f0} N is not above gains.f_min_n = {} N (Assumption 1)",
                    g.f_min_n
                ),
            ));
        }
        Ok(())
    }

    /// Theorem 1's gain condition, as the controller checks it when the formation is built
    /// (`vtol_control::Controller::new`), so that `validate` refuses what `run` would.
    fn validate_gains(
        &self,
        params: vtol_dynamics::VehicleParams<f64>,
    ) -> Result<(), ScenarioError> {
        use vtol_control::ControlError;
        let g = &self.gains;
        let gains = vtol_control::Gains {
            k1: g.k1,
            k2: g.k2,
            alpha1: g.alpha1,
            alpha2: g.alpha2,
        };
        vtol_control::Controller::new(params, gains, g.f_min_n)
            .map(|_| ())
            .map_err(|e| {
                let path = match &e {
                    ControlError::InvalidGain { name, .. } => format!("gains.{name}"),
                    ControlError::InvalidThrustBound { .. } => "gains.f_min_n".to_string(),
                    _ => "gains".to_string(),
                };
                ScenarioError::invalid(&path, &e.to_string())
            })
    }

    /// The validated [`Graph`] (Assumption 2) and λ configuration (eq. (28)).
    ///
    /// An explicit `lambda = 1` on the edge to a follower's smallest-index parent only
    /// restates eq. (28) and is accepted; any other value there is refused.
    pub fn graph(&self) -> Result<(Graph, LambdaConfig), ScenarioError> {
        let n = self.followers.len();
        let edges: Vec<vtol_formation::Edge> = self
            .graph
            .edges
            .iter()
            .map(|e| vtol_formation::Edge::new(e.child, e.parent))
            .collect();
        let graph = Graph::new(n, &edges).map_err(|e| {
            let at = |child: usize, parent: usize| {
                self.graph
                    .edges
                    .iter()
                    .position(|x| x.child == child && x.parent == parent)
                    .map_or("graph.edges".to_string(), |k| format!("graph.edges[{k}]"))
            };
            let path = match &e {
                GraphError::NodeOutOfRange { child, parent, .. }
                | GraphError::InvalidWeight { child, parent, .. }
                | GraphError::DuplicateEdge { child, parent } => at(*child, *parent),
                GraphError::SelfLoop { node } => at(*node, *node),
                GraphError::LeaderHasParent { parent } => at(0, *parent),
                _ => "graph.edges".to_string(),
            };
            let reason = match &e {
                GraphError::Cycle { .. } => {
                    format!("{e}: the graph must be acyclic (Assumption 2)")
                }
                _ => e.to_string(),
            };
            ScenarioError::invalid(&path, &reason)
        })?;
        // Named as the scenario key (the default λ is tied to no edge).
        let default = self.graph.default_lambda;
        let mut config = LambdaConfig::new(default).map_err(|_| {
            ScenarioError::invalid(
                "graph.default_lambda",
                &format!("is {default:e}, must be in (0, 1) (λ of eq. (28))"),
            )
        })?;
        for (k, e) in self.graph.edges.iter().enumerate() {
            let Some(lambda) = e.lambda else { continue };
            let first = graph.parents(e.child).first() == Some(&e.parent);
            if first && lambda == 1.0 {
                continue;
            }
            let path = format!("graph.edges[{k}].lambda");
            if first {
                return Err(ScenarioError::invalid(
                    &path,
                    &format!(
                        "is {lambda}: {} is the smallest-index parent of {}, whose λ is 1 by \
                         eq. (28)",
                        e.parent, e.child
                    ),
                ));
            }
            config = config
                .with_override(e.child, e.parent, lambda)
                .map_err(|err| ScenarioError::invalid(&path, &err.to_string()))?;
        }
        lambda_weights(&graph, &config)
            .map_err(|err| ScenarioError::invalid("graph.edges", &err.to_string()))?;
        Ok((graph, config))
    }

    /// The validated [`Graph`] and its weights `γ_ij` (30), from the λ of [`Scenario::graph`].
    pub fn gamma(&self) -> Result<(Graph, EdgeWeights), ScenarioError> {
        let (graph, lambda) = self.graph()?;
        let lambda = lambda_weights(&graph, &lambda)
            .map_err(|err| ScenarioError::invalid("graph.edges", &err.to_string()))?;
        Ok((graph, gamma_weights(&lambda)))
    }

    fn validate_simulation(&self) -> Result<(), ScenarioError> {
        let s = &self.simulation;
        if s.duration_s <= 0.0 {
            return Err(ScenarioError::invalid(
                "simulation.duration_s",
                &format!("is {}, must be > 0", s.duration_s),
            ));
        }
        let h = s.integrator.step_s;
        if h <= 0.0 || whole_multiple(s.duration_s, h).is_none() {
            return Err(ScenarioError::invalid(
                "simulation.integrator.step_s",
                &format!(
                    "is {h}, must be > 0 and divide duration_s = {} into whole steps",
                    s.duration_s
                ),
            ));
        }
        let steps = s.steps();
        if steps > MAX_STEPS {
            return Err(ScenarioError::invalid(
                "simulation.duration_s",
                &format!(
                    "is {} s: {steps} steps of {h} s, more than MAX_STEPS = {MAX_STEPS}",
                    s.duration_s
                ),
            ));
        }
        if s.log_rate_hz <= 0.0 || whole_multiple(1.0 / s.log_rate_hz, h).is_none() {
            return Err(ScenarioError::invalid(
                "simulation.log_rate_hz",
                &format!(
                    "is {}, its period must be a whole number (≥ 1) of integrator steps ({h} s)",
                    s.log_rate_hz
                ),
            ));
        }
        let agents = self.followers.len() + 1;
        let rows = (steps / s.log_every().max(1))
            .checked_add(1)
            .and_then(|n| n.checked_mul(agents));
        if rows.is_none_or(|r| r > MAX_LOG_ROWS) {
            return Err(ScenarioError::invalid(
                "simulation.log_rate_hz",
                &format!(
                    "is {} Hz: the log would hold more than MAX_LOG_ROWS = {MAX_LOG_ROWS} \
                     rows ({agents} agents over {} s)",
                    s.log_rate_hz, s.duration_s
                ),
            ));
        }
        if let ControlMode::ZeroOrderHold { rate_hz } = s.control
            && (rate_hz <= 0.0 || whole_multiple(1.0 / rate_hz, h).is_none())
        {
            return Err(ScenarioError::invalid(
                "simulation.control.zero_order_hold.rate_hz",
                &format!(
                    "is {rate_hz}, its period must be a whole number (≥ 1) of integrator \
                     steps ({h} s)"
                ),
            ));
        }
        Ok(())
    }
}

/// The first number out of its bounds: path, value, limit and the limit's name.
struct Bounds {
    bad: Option<(String, f64, f64, &'static str)>,
}

impl Bounds {
    fn check(&mut self, path: &str, x: f64, (max, name): (f64, &'static str)) {
        if self.bad.is_none() && (x.is_nan() || x.abs() > max) {
            self.bad = Some((path.to_string(), x, max, name));
        }
    }

    fn check3(&mut self, path: &str, a: &[f64; 3], lim: (f64, &'static str)) {
        for (k, &x) in a.iter().enumerate() {
            self.check(&format!("{path}[{k}]"), x, lim);
        }
    }
}

/// The first integrator step turns an agent by `|ω(0)|·dt`, which must stay below π
/// (the attitude update `R exp(dt ω̂)` of eq. (1c) is one-to-one only there); the error
/// names `path`, the agent's `angular_velocity_rad_s`.
pub fn check_first_rotation(
    path: &str,
    omega: &nalgebra::Vector3<f64>,
    dt: f64,
) -> Result<(), ScenarioError> {
    let angle = omega.norm() * dt;
    if angle.is_finite() && angle < core::f64::consts::PI {
        return Ok(());
    }
    Err(ScenarioError::invalid(
        path,
        &format!(
            "|ω|·dt = {angle:.3e} rad over one step of {dt:e} s (simulation.integrator.step_s): \
             must be below π"
        ),
    ))
}

/// Most followers (graph nodes) of a scenario.
pub const MAX_FOLLOWERS: usize = 10_000;
/// The most bytes of scenario text parsed or read from a file (16 MiB): the largest valid
/// scenario ([`MAX_FOLLOWERS`] followers, [`MAX_EDGES`] edges) takes a few MiB.
pub const MAX_SCENARIO_BYTES: u64 = 16 << 20;
/// Most entries of `graph.edges`.
pub const MAX_EDGES: usize = 100_000;
/// Most integrator steps of a run (`duration_s / step_s`).
pub const MAX_STEPS: usize = 100_000_000;
/// Most rows of a run's log (agents × log instants; a row is about 250 bytes).
pub const MAX_LOG_ROWS: usize = 4_000_000;

/// Largest accepted magnitude of a position, offset, or other length, m.
pub const MAX_LENGTH_M: f64 = 1e6;
/// Largest accepted magnitude of a velocity, m/s.
pub const MAX_SPEED_M_S: f64 = 1e4;
/// Largest accepted magnitude of an angular velocity or frequency, rad/s.
pub const MAX_RATE_RAD_S: f64 = 1e4;
/// Largest accepted magnitude of an angle given in radians (degrees: × 180/π).
pub const MAX_ANGLE_RAD: f64 = 1e3;
/// Largest accepted mass, kg, and inertia entry, kg·m².
pub const MAX_MASS: f64 = 1e6;
/// Largest accepted gain (`k1`, `k2`, `alpha1`, `alpha2`), λ, thrust bound, force (N) or
/// torque (N·m), and gravity (m/s²).
pub const MAX_GAIN: f64 = 1e6;
/// Largest accepted time (duration, step, period), s, and rate, Hz.
pub const MAX_TIME_S: f64 = 1e9;

/// Every number in the scenario must be finite (TOML allows `nan` and `inf`) and within
/// a physically meaningful magnitude (the `MAX_*` limits of this module, named in the
/// message), so that no product the run forms can overflow to infinity.
fn check_finite(s: &Scenario) -> Result<(), ScenarioError> {
    let mut b = Bounds { bad: None };
    const L: (f64, &str) = (MAX_LENGTH_M, "MAX_LENGTH_M");
    const V: (f64, &str) = (MAX_SPEED_M_S, "MAX_SPEED_M_S");
    const W: (f64, &str) = (MAX_RATE_RAD_S, "MAX_RATE_RAD_S");
    const A: (f64, &str) = (MAX_ANGLE_RAD, "MAX_ANGLE_RAD");
    const AD: (f64, &str) = (
        MAX_ANGLE_RAD * 180.0 / core::f64::consts::PI,
        "MAX_ANGLE_RAD",
    );
    const M: (f64, &str) = (MAX_MASS, "MAX_MASS");
    const G: (f64, &str) = (MAX_GAIN, "MAX_GAIN");
    const T: (f64, &str) = (MAX_TIME_S, "MAX_TIME_S");
    b.check("vehicle.mass_kg", s.vehicle.mass_kg, M);
    b.check("vehicle.gravity_m_s2", s.vehicle.gravity_m_s2, G);
    match &s.vehicle.inertia_kg_m2 {
        Inertia::Diagonal(d) => b.check3("vehicle.inertia_kg_m2.diagonal", d, M),
        Inertia::Full(rows) => {
            for (r, row) in rows.iter().enumerate() {
                b.check3(&format!("vehicle.inertia_kg_m2.full[{r}]"), row, M);
            }
        }
    }
    let g = &s.gains;
    b.check("gains.k1", g.k1, G);
    b.check("gains.k2", g.k2, G);
    b.check("gains.alpha1", g.alpha1, G);
    b.check("gains.alpha2", g.alpha2, G);
    b.check("gains.f_min_n", g.f_min_n, G);
    let l = &s.leader;
    b.check3("leader.position_m", &l.position_m, L);
    b.check3("leader.velocity_m_s", &l.velocity_m_s, V);
    if let Some(a) = &l.euler_rad {
        b.check3("leader.euler_rad", a, A);
    }
    if let Some(a) = &l.euler_deg {
        b.check3("leader.euler_deg", a, AD);
    }
    b.check3(
        "leader.angular_velocity_rad_s",
        &l.angular_velocity_rad_s,
        W,
    );
    match &l.inputs {
        LeaderInputsSpec::Hover => {}
        LeaderInputsSpec::Constant {
            thrust_n,
            torque_n_m,
        } => {
            b.check("leader.inputs.constant.thrust_n", *thrust_n, G);
            b.check3("leader.inputs.constant.torque_n_m", torque_n_m, G);
        }
        LeaderInputsSpec::SinusoidalTorque {
            thrust_n,
            amplitude_n_m,
            angular_frequency_rad_s,
        } => {
            b.check("leader.inputs.sinusoidal_torque.thrust_n", *thrust_n, G);
            b.check(
                "leader.inputs.sinusoidal_torque.amplitude_n_m",
                *amplitude_n_m,
                G,
            );
            b.check(
                "leader.inputs.sinusoidal_torque.angular_frequency_rad_s",
                *angular_frequency_rad_s,
                W,
            );
        }
    }
    b.check("graph.default_lambda", s.graph.default_lambda, G);
    for (k, e) in s.graph.edges.iter().enumerate() {
        if let Some(l) = e.lambda {
            b.check(&format!("graph.edges[{k}].lambda"), l, G);
        }
    }
    for (k, f) in s.followers.iter().enumerate() {
        let p = format!("followers[{k}]");
        b.check3(&format!("{p}.position_m"), &f.position_m, L);
        b.check3(&format!("{p}.velocity_m_s"), &f.velocity_m_s, V);
        if let Some(a) = &f.euler_rad {
            b.check3(&format!("{p}.euler_rad"), a, A);
        }
        if let Some(a) = &f.euler_deg {
            b.check3(&format!("{p}.euler_deg"), a, AD);
        }
        b.check3(
            &format!("{p}.angular_velocity_rad_s"),
            &f.angular_velocity_rad_s,
            W,
        );
        b.check3(&format!("{p}.offset_m"), &f.offset_m, L);
    }
    let sim = &s.simulation;
    b.check("simulation.duration_s", sim.duration_s, T);
    b.check("simulation.integrator.step_s", sim.integrator.step_s, T);
    b.check("simulation.log_rate_hz", sim.log_rate_hz, T);
    if let ControlMode::ZeroOrderHold { rate_hz } = sim.control {
        b.check("simulation.control.zero_order_hold.rate_hz", rate_hz, T);
    }
    match b.bad {
        Some((path, x, max, name)) if x.is_finite() => Err(ScenarioError::invalid(
            &path,
            &format!("is {x:e}: its magnitude must be at most {name} = {max:e}"),
        )),
        Some((path, x, _, _)) => Err(ScenarioError::invalid(
            &path,
            &format!("is {x}: numbers must be finite"),
        )),
        None => Ok(()),
    }
}
