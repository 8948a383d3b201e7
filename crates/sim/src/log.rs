//! The run log: one [`LogRow`] per agent per log instant, in a buffer sized once before the
//! run, and its CSV form (header with units; [`Log::to_csv`] and [`Log::from_csv`], both
//! through the `csv` crate). Every column is described in `docs/log-format.md`.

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
    /// The intermediate attitude `R_c` (5)–(7) of this evaluation as a unit quaternion
    /// `(w, x, y, z)`, `w ≥ 0` (leader: its own attitude `R_0`).
    pub commanded_attitude: [f64; 4],
    /// `e_E` (17) of `E = R_cᵀ R` (leader: 0).
    pub e_e: [f64; 3],
    /// `V_p` (14) (leader: 0).
    pub v_p: f64,
    /// `V_R` (19) (leader: 0).
    pub v_r: f64,
    /// Slack of the lower thrust bound (21), `f − (f_d − m(k1 + k2))`, N, with `f_d` the
    /// leader's thrust at this evaluation (the per-step quantity whose minimum is the
    /// summary's `min_thrust_margin_n`). Leader: `f_d − (f_d − m(k1 + k2))`.
    pub thrust_margin: f64,
    /// Index of the active hybrid-heading reference in
    /// [`vtol_control::HeadingReference::ALL`] (0 = `b1d`; leader: 0).
    pub heading_reference: u8,
    /// Hybrid-heading jumps since the start (leader: 0).
    pub heading_switches: u32,
}

/// Column names of the CSV log, units in the names. The first 31 are the Section V-A/V-B
/// columns of earlier versions (same values, same text); the attitude quaternion follows,
/// then the law's diagnostics (`R_c`, `e_E`, `V_p`, `V_R`, the margin of (21), the hybrid
/// heading state).
pub const CSV_HEADER: [&str; 47] = [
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
    "q_w",
    "q_x",
    "q_y",
    "q_z",
    "rc_q_w",
    "rc_q_x",
    "rc_q_y",
    "rc_q_z",
    "e_e_x",
    "e_e_y",
    "e_e_z",
    "lyap_v_p",
    "lyap_v_r",
    "f_margin_21_n",
    "heading_ref",
    "heading_switches",
];

/// Index of the first column that is a plain number in every row (all but `agent` and
/// `heading_fallback` are read as finite numbers).
const AGENT_COL: usize = 1;
/// Index of `heading_fallback`.
const FALLBACK_COL: usize = 30;
/// Index of `rc_q_w`, the first diagnostics column.
const RC_COL: usize = 35;
/// Index of `heading_ref`.
const HEADING_REF_COL: usize = 45;
/// Index of `heading_switches`.
const HEADING_SWITCHES_COL: usize = 46;

fn norm(a: &[f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// The attitude quaternion `(w, x, y, z)` with `w ≥ 0` of `R(φ, θ, ψ) = Rz(ψ) Ry(θ) Rx(φ)`
/// (eq. (8)), body → inertial.
pub fn quaternion_of_euler(euler: &[f64; 3]) -> [f64; 4] {
    let [phi, theta, psi] = *euler;
    let (sr, cr) = (phi / 2.0).sin_cos();
    let (sp, cp) = (theta / 2.0).sin_cos();
    let (sy, cy) = (psi / 2.0).sin_cos();
    let q = [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ];
    if q[0] < 0.0 { q.map(|c| -c) } else { q }
}

/// The unit quaternion `(w, x, y, z)` with `w ≥ 0` of a rotation matrix (body → inertial,
/// Hamilton convention, as [`quaternion_of_euler`]).
pub fn quaternion_of_rotation(r: &nalgebra::Rotation3<f64>) -> [f64; 4] {
    let q = nalgebra::UnitQuaternion::from_rotation_matrix(r);
    let q = [q.w, q.i, q.j, q.k];
    if q[0] < 0.0 { q.map(|c| -c) } else { q }
}

impl LogRow {
    /// The attitude as a unit quaternion `(w, x, y, z)`, `w ≥ 0` (from [`LogRow::euler`]).
    pub fn attitude_quaternion(&self) -> [f64; 4] {
        quaternion_of_euler(&self.euler)
    }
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

    /// The CSV text: a header naming the units, then one line per row. Numbers are in
    /// Rust's shortest round-trip form, so [`Log::from_csv`] gives the rows back bit for bit.
    pub fn to_csv(&self) -> String {
        let mut w = csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(Vec::with_capacity(self.rows.len() * 400 + 400));
        // Writing to a Vec cannot fail; a failure would be a bug in `csv`.
        let _ = w.write_record(CSV_HEADER);
        let mut cells: Vec<String> = Vec::with_capacity(CSV_HEADER.len());
        for r in &self.rows {
            cells.clear();
            cells.push(r.t.to_string());
            cells.push(r.agent.to_string());
            let e_p = r.position_error_norm();
            let e_w = r.rate_error_norm();
            let q = r.attitude_quaternion();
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
                cells.push(x.to_string());
            }
            cells.push(u8::from(r.heading_fallback).to_string());
            cells.extend(q.iter().map(f64::to_string));
            for x in
                r.commanded_attitude
                    .iter()
                    .chain(&r.e_e)
                    .chain([&r.v_p, &r.v_r, &r.thrust_margin])
            {
                cells.push(x.to_string());
            }
            cells.push(r.heading_reference.to_string());
            cells.push(r.heading_switches.to_string());
            let _ = w.write_record(&cells);
        }
        let bytes = w.into_inner().unwrap_or_default();
        String::from_utf8(bytes).unwrap_or_default()
    }

    /// Parses the CSV written by [`Log::to_csv`] (`path` is only used in messages). Refuses
    /// a wrong header, a row of the wrong width, and any cell that is not a finite number
    /// (NaN, inf, malformed), naming the line (1-based, header = line 1) and the column.
    pub fn from_csv(text: &str, path: &str) -> Result<Self, OutputError> {
        let bad = |line: usize, reason: String| OutputError::Csv {
            path: path.to_string(),
            line,
            reason,
        };
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(text.as_bytes());
        let mut records = reader.records();
        let header = match records.next() {
            Some(Ok(h)) => h,
            Some(Err(e)) => return Err(bad(1, e.to_string())),
            None => csv::StringRecord::new(),
        };
        if header.iter().ne(CSV_HEADER.iter().copied()) {
            return Err(bad(
                1,
                format!(
                    "header is not the vtol-sim log header (`{}`…, {} columns)",
                    CSV_HEADER[..3].join(","),
                    CSV_HEADER.len()
                ),
            ));
        }
        let mut rows = Vec::new();
        let mut agents = 0usize;
        for record in records {
            let record = record.map_err(|e| {
                let line = e.position().map_or(0, |p| p.line());
                bad(usize::try_from(line).unwrap_or(usize::MAX), e.to_string())
            })?;
            let lineno = record
                .position()
                .and_then(|p| usize::try_from(p.line()).ok())
                .unwrap_or(0);
            if record.iter().all(|c| c.trim().is_empty()) {
                continue;
            }
            if record.len() != CSV_HEADER.len() {
                return Err(bad(
                    lineno,
                    format!("{} fields, expected {}", record.len(), CSV_HEADER.len()),
                ));
            }
            let mut x = [0.0f64; CSV_HEADER.len()];
            for (i, (f, slot)) in record.iter().zip(x.iter_mut()).enumerate() {
                let f = f.trim();
                let v = f.parse::<f64>().map_err(|_| {
                    bad(
                        lineno,
                        format!("column `{}`: `{f}` is not a number", CSV_HEADER[i]),
                    )
                })?;
                if !v.is_finite() {
                    return Err(bad(
                        lineno,
                        format!("column `{}`: `{f}` is not a finite number", CSV_HEADER[i]),
                    ));
                }
                *slot = v;
            }
            let agent = x[AGENT_COL];
            if !(agent >= 0.0 && agent.fract() == 0.0 && agent < 1e6) {
                return Err(bad(
                    lineno,
                    format!("column `agent`: `{agent}` is not an index"),
                ));
            }
            if x[FALLBACK_COL] != 0.0 && x[FALLBACK_COL] != 1.0 {
                return Err(bad(
                    lineno,
                    format!(
                        "column `heading_fallback`: `{}` is not 0 or 1",
                        x[FALLBACK_COL]
                    ),
                ));
            }
            let heading_ref = x[HEADING_REF_COL];
            if !(heading_ref >= 0.0 && heading_ref.fract() == 0.0 && heading_ref < 6.0) {
                return Err(bad(
                    lineno,
                    format!("column `heading_ref`: `{heading_ref}` is not an index 0…5"),
                ));
            }
            let switches = x[HEADING_SWITCHES_COL];
            if !(switches >= 0.0 && switches.fract() == 0.0 && switches <= f64::from(u32::MAX)) {
                return Err(bad(
                    lineno,
                    format!("column `heading_switches`: `{switches}` is not a count"),
                ));
            }
            // Checked above: small non-negative whole numbers.
            let agent = agent as usize;
            let (heading_ref, switches) = (heading_ref as u8, switches as u32);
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
                heading_fallback: x[FALLBACK_COL] != 0.0,
                commanded_attitude: [x[RC_COL], x[RC_COL + 1], x[RC_COL + 2], x[RC_COL + 3]],
                e_e: a3(RC_COL + 4),
                v_p: x[RC_COL + 7],
                v_r: x[RC_COL + 8],
                thrust_margin: x[RC_COL + 9],
                heading_reference: heading_ref,
                heading_switches: switches,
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

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_log() -> Log {
        let mut log = Log::with_capacity(2, 2);
        for k in 0..2 {
            let t = 0.1 * f64::from(k);
            log.push(LogRow {
                t,
                euler: [0.1, -0.2, 3.0],
                ..LogRow::default()
            });
            log.push(LogRow {
                t,
                agent: 1,
                p: [1.0 / 3.0, -2.5e-9, 1e300],
                euler: [-1.2, 0.7, -2.9],
                thrust: 9.81,
                position_error: [0.1 + 0.2, 0.0, -0.0],
                attitude_error_deg: 149.999_999_999_9,
                heading_fallback: k == 1,
                commanded_attitude: quaternion_of_euler(&[0.3, -0.1, 2.0]),
                e_e: [1e-17, -0.25, 0.5],
                v_p: 12.5 + f64::from(k),
                v_r: 1.0 / 7.0,
                thrust_margin: -0.1,
                heading_reference: 5,
                heading_switches: u32::MAX - k,
                ..LogRow::default()
            });
        }
        log
    }

    #[test]
    fn csv_round_trips_bit_for_bit() {
        let log = sample_log();
        let back = Log::from_csv(&log.to_csv(), "log.csv").unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(back, log);
        assert_eq!(back.to_csv(), log.to_csv());
    }

    #[test]
    fn quaternion_is_the_rotation_of_eq_8() {
        // Against nalgebra's independent quaternion → matrix map and vtol-so3's eq. (8):
        // both are O(1) products of sines/cosines, so 1e-14 is a few ulps of headroom.
        let mut kept = 0;
        for &(phi, theta, psi) in &[(0.1, -0.2, 3.0), (-1.2, 0.7, -2.9), (2.0, 1.5, 0.3)] {
            let [w, x, y, z] = quaternion_of_euler(&[phi, theta, psi]);
            assert!(w >= 0.0);
            let q =
                nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
            let r = vtol_so3::from_euler(phi, theta, psi);
            let diff = (q.to_rotation_matrix().matrix() - r.matrix()).abs().max();
            assert!(diff < 1e-14, "{diff}");
            kept += 1;
        }
        assert_eq!(kept, 3);
    }

    #[test]
    fn non_finite_and_malformed_cells_name_row_and_column() {
        let good = sample_log().to_csv();
        for (bad, what) in [
            ("NaN", "NaN"),
            ("inf", "inf"),
            ("-inf", "-inf"),
            ("1.2.3", "1.2.3"),
        ] {
            // Line 3 (second data row), column `p_y_m` (index 3).
            let text: String = good
                .lines()
                .enumerate()
                .map(|(k, l)| {
                    if k == 2 {
                        let mut c: Vec<&str> = l.split(',').collect();
                        c[3] = bad;
                        c.join(",") + "\n"
                    } else {
                        format!("{l}\n")
                    }
                })
                .collect();
            let e = Log::from_csv(&text, "log.csv").unwrap_err().to_string();
            assert!(e.contains("p_y_m") && e.contains(what), "{e}");
            assert!(e.contains("line 3") || e.contains(":3"), "{e}");
        }
    }

    #[test]
    fn wrong_header_and_width_are_refused() {
        assert!(Log::from_csv("t_s,agent\n0,0\n", "log.csv").is_err());
        let good = sample_log().to_csv();
        let short: String = good
            .lines()
            .enumerate()
            .map(|(k, l)| {
                if k == 1 {
                    "0,0,1\n".to_string()
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        let e = Log::from_csv(&short, "log.csv").unwrap_err().to_string();
        assert!(e.contains("3 fields"), "{e}");
    }

    #[test]
    fn heading_columns_must_be_whole_numbers_in_range() {
        let good = sample_log().to_csv();
        let mut kept = 0;
        for (col, bad, name) in [
            (HEADING_REF_COL, "6", "heading_ref"),
            (HEADING_REF_COL, "1.5", "heading_ref"),
            (HEADING_REF_COL, "-1", "heading_ref"),
            (HEADING_SWITCHES_COL, "4294967296", "heading_switches"),
            (HEADING_SWITCHES_COL, "0.5", "heading_switches"),
        ] {
            let text: String = good
                .lines()
                .enumerate()
                .map(|(k, l)| {
                    if k == 2 {
                        let mut c: Vec<&str> = l.split(',').collect();
                        c[col] = bad;
                        c.join(",") + "\n"
                    } else {
                        format!("{l}\n")
                    }
                })
                .collect();
            let e = Log::from_csv(&text, "log.csv").unwrap_err().to_string();
            assert!(e.contains(name) && e.contains(bad), "{e}");
            kept += 1;
        }
        assert_eq!(kept, 5);
    }

    #[test]
    fn rotation_quaternion_agrees_with_the_euler_one() {
        // Two independent routes to the same unit quaternion (Shepperd's method in
        // nalgebra against the half-angle products of (8)); both are O(1) arithmetic on
        // unit-size numbers, so 1e-14 leaves a few ulps of headroom.
        let mut kept = 0;
        for &(phi, theta, psi) in &[(0.1, -0.2, 3.0), (-1.2, 0.7, -2.9), (3.1, 0.0, -3.1)] {
            let a = quaternion_of_rotation(&vtol_so3::from_euler(phi, theta, psi));
            let b = quaternion_of_euler(&[phi, theta, psi]);
            let d = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            assert!(a[0] >= 0.0 && d < 1e-14, "{a:?} {b:?}");
            kept += 1;
        }
        assert_eq!(kept, 3);
    }
}
