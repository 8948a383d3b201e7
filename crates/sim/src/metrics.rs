//! Tracking-error statistics of one follower over a run: RMS and maximum of the position
//! error `‖p_i − (p_0 + d_i0)‖` and RMS of the attitude error `∠(R_0, R_i)`, over the
//! whole run and over its second half (`t ≥ duration/2`, where a converging follower
//! shows its steady error), from the logged instants.

use crate::log::Log;

/// The error statistics of one follower (see the [module docs](self)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ErrorMetrics {
    /// RMS position error over the run, m.
    pub rms_position_error_m: f64,
    /// RMS position error over the second half, m.
    pub rms_position_error_second_half_m: f64,
    /// Largest position error over the run, m.
    pub max_position_error_m: f64,
    /// Largest position error over the second half, m.
    pub max_position_error_second_half_m: f64,
    /// RMS attitude error over the run, degrees.
    pub rms_attitude_error_deg: f64,
    /// RMS attitude error over the second half, degrees.
    pub rms_attitude_error_second_half_deg: f64,
}

/// Running sums of squares and the maximum of one quantity.
#[derive(Default, Clone, Copy)]
struct Acc {
    sum_sq: f64,
    max: f64,
    n: usize,
}

impl Acc {
    fn add(&mut self, x: f64) {
        self.sum_sq += x * x;
        self.max = self.max.max(x);
        self.n += 1;
    }

    fn rms(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }
}

/// The [`ErrorMetrics`] of agent `agent` (a follower) of `log`, for a run of `duration_s`.
pub fn error_metrics(log: &Log, agent: usize, duration_s: f64) -> ErrorMetrics {
    let half = 0.5 * duration_s;
    let (mut p, mut p2, mut a, mut a2) = (
        Acc::default(),
        Acc::default(),
        Acc::default(),
        Acc::default(),
    );
    for r in log.agent(agent) {
        let e = r.position_error_norm();
        p.add(e);
        a.add(r.attitude_error_deg);
        if r.t >= half {
            p2.add(e);
            a2.add(r.attitude_error_deg);
        }
    }
    ErrorMetrics {
        rms_position_error_m: p.rms(),
        rms_position_error_second_half_m: p2.rms(),
        max_position_error_m: p.max,
        max_position_error_second_half_m: p2.max,
        rms_attitude_error_deg: a.rms(),
        rms_attitude_error_second_half_deg: a2.rms(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::LogRow;

    #[test]
    fn rms_and_max_over_the_run_and_its_second_half() {
        let mut log = Log::with_capacity(2, 4);
        // Errors 3, 4 in the first half, 0, 2 in the second (t ≥ 1.5 of a 3 s run).
        for (t, e, att) in [
            (0.0, 3.0, 2.0),
            (1.0, 4.0, 2.0),
            (2.0, 0.0, 1.0),
            (3.0, 2.0, 1.0),
        ] {
            log.push(LogRow {
                t,
                agent: 0,
                ..LogRow::default()
            });
            log.push(LogRow {
                t,
                agent: 1,
                position_error: [0.0, e, 0.0],
                attitude_error_deg: att,
                ..LogRow::default()
            });
        }
        let m = error_metrics(&log, 1, 3.0);
        assert!((m.rms_position_error_m - (29.0_f64 / 4.0).sqrt()).abs() < 1e-15);
        assert!((m.rms_position_error_second_half_m - 2.0_f64.sqrt()).abs() < 1e-15);
        assert_eq!(m.max_position_error_m, 4.0);
        assert_eq!(m.max_position_error_second_half_m, 2.0);
        assert!((m.rms_attitude_error_deg - 2.5_f64.sqrt()).abs() < 1e-15);
        assert_eq!(m.rms_attitude_error_second_half_deg, 1.0);
    }
}
