//! The run log: one [`LogRow`] per agent per log instant, in a buffer sized once before the
//! run, and its CSV form (header with units; [`Log::to_csv`] and [`Log::from_csv`]).

use crate::error::OutputError;

/// One agent at one log instant. Errors are to the formation goal of Theorem 2:
/// `e_p = p_i − (p_0 + d_i0)`, attitude error angle `∠(R_0, R_i)`, `e_v = v_i − v_0` and
/// `e_ω = ω_i − E_iᵀ ω_0` with `E_i = R_0ᵀ R_i` (body-frame rate error, as in (4b)).
/// For the leader (agent 0) all errors are zero.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LogRow {
    /// Simulated time, s.
    pub t: f64,
    /// Agent index: 0 the leader, `1…n` the followers.
    pub agent: usize,
    /// Position `p`, m (inertial, z down).
    pub p: [f64; 3],
    /// Velocity `v`, m/s (inertial).
    pub v: [f64; 3],
    /// Euler angles `Θ = [φ, θ, ψ]`, rad (Z-Y-X, eq. (8)).
    pub euler: [f64; 3],
    /// Angular velocity `ω`, rad/s (body).
    pub omega: [f64; 3],
    /// Thrust `f`, N.
    pub thrust: f64,
    /// Torque `τ`, N·m (body).
    pub torque: [f64; 3],
    /// `e_p = p_i − (p_0 + d_i0)`, m.
    pub position_error: [f64; 3],
    /// Attitude error angle `∠(R_0, R_i)`, degrees.
    pub attitude_error_deg: f64,
    /// `e_v = v_i − v_0`, m/s.
    pub velocity_error: [f64; 3],
    /// `e_ω = ω_i − (R_0ᵀ R_i)ᵀ ω_0`, rad/s.
    pub rate_error: [f64; 3],
    /// Whether Remark 4's heading fallback was active for this evaluation.
    pub heading_fallback: bool,
}

/// Column names of the CSV log, units in the names.
pub const CSV_HEADER: [&str; 31] = [
    "t_s",
    "agent",
    "p_x_m",
    "p_y_m",
    "p_z_m",
    "v_x_m_s",
    "v_y_m_s",
    "v_z_m_s",
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "omega_x_rad_s",
    "omega_y_rad_s",
    "omega_z_rad_s",
    "f_n",
    "tau_x_n_m",
    "tau_y_n_m",
    "tau_z_n_m",
    "e_p_x_m",
    "e_p_y_m",
    "e_p_z_m",
    "e_p_norm_m",
    "e_att_deg",
    "e_v_x_m_s",
    "e_v_y_m_s",
    "e_v_z_m_s",
    "e_omega_x_rad_s",
    "e_omega_y_rad_s",
    "e_omega_z_rad_s",
    "e_omega_norm_rad_s",
    "heading_fallback",
];

fn norm(a: &[f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

impl LogRow {
    /// `‖e_p‖`, m.
    pub fn position_error_norm(&self) -> f64 {
        norm(&self.position_error)
    }
    /// `‖e_v‖`, m/s.
    pub fn velocity_error_norm(&self) -> f64 {
        norm(&self.velocity_error)
    }
    /// `‖e_ω‖`, rad/s.
    pub fn rate_error_norm(&self) -> f64 {
        norm(&self.rate_error)
    }
    /// `‖τ‖`, N·m.
    pub fn torque_norm(&self) -> f64 {
        norm(&self.torque)
    }
}

/// All agents' rows, time-major: row `k · agents + a` is agent `a` at the `k`-th instant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Log {
    agents: usize,
    rows: Vec<LogRow>,
}

impl Log {
    /// An empty log for `agents` agents (leader included) with room for `instants` instants,
    /// allocated once.
    pub fn with_capacity(agents: usize, instants: usize) -> Self {
        Self {
            agents,
            rows: Vec::with_capacity(agents.saturating_mul(instants)),
        }
    }

    /// Number of agents, leader included.
    pub fn agents(&self) -> usize {
        self.agents
    }

    /// Number of logged instants.
    pub fn instants(&self) -> usize {
        self.rows.len().checked_div(self.agents).unwrap_or(0)
    }

    /// Every row, time-major.
    pub fn rows(&self) -> &[LogRow] {
        &self.rows
    }

    /// Appends a row (within the preallocated capacity during a run).
    pub fn push(&mut self, row: LogRow) {
        self.rows.push(row);
    }

    /// Agent `a`'s rows, in time order.
    pub fn agent(&self, a: usize) -> impl Iterator<Item = &LogRow> + '_ {
        let n = self.agents.max(1);
        self.rows.iter().skip(a).step_by(n)
    }

    /// The CSV text: a header naming the units, then one line per row.
    pub fn to_csv(&self) -> String {
        use std::fmt::Write;
        let mut out = String::with_capacity(self.rows.len() * 300 + 400);
        out.push_str(&CSV_HEADER.join(","));
        out.push('\n');
        for r in &self.rows {
            let _ = write!(out, "{},{}", r.t, r.agent);
            let e_p = r.position_error_norm();
            let e_w = r.rate_error_norm();
            for x in
                r.p.iter()
                    .chain(&r.v)
                    .chain(&r.euler)
                    .chain(&r.omega)
                    .chain(std::iter::once(&r.thrust))
                    .chain(&r.torque)
                    .chain(&r.position_error)
                    .chain([&e_p, &r.attitude_error_deg])
                    .chain(&r.velocity_error)
                    .chain(&r.rate_error)
                    .chain(std::iter::once(&e_w))
            {
                let _ = write!(out, ",{x}");
            }
            let _ = writeln!(out, ",{}", u8::from(r.heading_fallback));
        }
        out
    }

    /// Parses the CSV written by [`Log::to_csv`] (`path` is only used in messages).
    pub fn from_csv(text: &str, path: &str) -> Result<Self, OutputError> {
        let bad = |line: usize, reason: String| OutputError::Csv {
            path: path.to_string(),
            line,
            reason,
        };
        let mut lines = text.lines();
        let header = lines.next().unwrap_or_default();
        if header.split(',').ne(CSV_HEADER.iter().copied()) {
            return Err(bad(
                1,
                format!(
                    "header is not the vtol-sim log header (`{}`…)",
                    CSV_HEADER[..3].join(",")
                ),
            ));
        }
        let mut rows = Vec::new();
        let mut agents = 0usize;
        for (k, line) in lines.enumerate() {
            let lineno = k + 2;
            if line.trim().is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() != CSV_HEADER.len() {
                return Err(bad(
                    lineno,
                    format!("{} fields, expected {}", fields.len(), CSV_HEADER.len()),
                ));
            }
            let mut x = [0.0f64; 31];
            for (i, (f, slot)) in fields.iter().zip(x.iter_mut()).enumerate() {
                *slot = f.trim().parse::<f64>().map_err(|_| {
                    bad(
                        lineno,
                        format!("column `{}`: `{f}` is not a number", CSV_HEADER[i]),
                    )
                })?;
            }
            let agent = x[1];
            if !(agent >= 0.0 && agent.fract() == 0.0 && agent < 1e6) {
                return Err(bad(lineno, format!("agent `{agent}` is not an index")));
            }
            // Checked above: a small non-negative whole number.
            let agent = agent as usize;
            agents = agents.max(agent + 1);
            let a3 = |i: usize| [x[i], x[i + 1], x[i + 2]];
            rows.push(LogRow {
                t: x[0],
                agent,
                p: a3(2),
                v: a3(5),
                euler: a3(8),
                omega: a3(11),
                thrust: x[14],
                torque: a3(15),
                position_error: a3(18),
                attitude_error_deg: x[22],
                velocity_error: a3(23),
                rate_error: a3(26),
                heading_fallback: x[30] != 0.0,
            });
        }
        if agents == 0 || rows.len() % agents != 0 {
            return Err(bad(
                1,
                format!(
                    "{} rows do not fill whole instants of {agents} agents",
                    rows.len()
                ),
            ));
        }
        for (k, r) in rows.iter().enumerate() {
            if r.agent != k % agents {
                return Err(bad(
                    k + 2,
                    format!("agent {} out of order (expected {})", r.agent, k % agents),
                ));
            }
        }
        Ok(Self { agents, rows })
    }
}
