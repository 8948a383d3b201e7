//! The per-sample CSV of a sweep (`samples.csv`): one line per sample, units in the
//! header, empty cells for figures a failed sample does not have. Numbers are written in
//! Rust's shortest round-trip form, so [`from_csv`] of [`to_csv`] gives the outcomes back
//! bit for bit (what `vtol-sim merge` relies on).

use crate::sweep::sample::SampleOutcome;

/// The header of `samples.csv`.
pub const HEADER: [&str; 15] = [
    "sample",
    "converged",
    "convergence_time_s",
    "initial_attitude_error_deg",
    "initial_position_error_m",
    "peak_position_error_m",
    "peak_attitude_error_deg",
    "final_position_error_m",
    "final_attitude_error_deg",
    "min_thrust_margin_n",
    "peak_torque_n_m",
    "heading_fallback",
    "attitude_draws",
    "orphaned",
    "error",
];

fn opt(x: Option<f64>) -> String {
    x.map_or_else(String::new, |v| v.to_string())
}

/// A CSV cell: quoted (with `""` for `"`) when it holds a comma, quote or line break.
fn quote(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The CSV text of `outcomes`.
pub fn to_csv(outcomes: &[SampleOutcome]) -> String {
    let mut out = HEADER.join(",");
    out.push('\n');
    for o in outcomes {
        let cells = [
            o.sample.to_string(),
            u8::from(o.converged).to_string(),
            opt(o.convergence_time_s),
            opt(o.initial_attitude_error_deg),
            opt(o.initial_position_error_m),
            opt(o.peak_position_error_m),
            opt(o.peak_attitude_error_deg),
            opt(o.final_position_error_m),
            opt(o.final_attitude_error_deg),
            opt(o.min_thrust_margin_n),
            opt(o.peak_torque_n_m),
            u8::from(o.heading_fallback).to_string(),
            o.attitude_draws.to_string(),
            o.orphaned
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(";"),
            quote(o.error.as_deref().unwrap_or("")),
        ];
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// Splits one CSV record into cells (RFC 4180 quoting, one line per record).
fn split(line: &str) -> Result<Vec<String>, String> {
    let mut cells = Vec::new();
    let mut cell = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                cell.push('"');
                chars.next();
            }
            (true, '"') => quoted = false,
            (true, c) => cell.push(c),
            (false, '"') if cell.is_empty() => quoted = true,
            (false, ',') => cells.push(std::mem::take(&mut cell)),
            (false, c) => cell.push(c),
        }
    }
    if quoted {
        return Err("unterminated quoted cell".into());
    }
    cells.push(cell);
    Ok(cells)
}

/// Parses `samples.csv` text; the error is `line N: reason`.
pub fn from_csv(text: &str) -> Result<Vec<SampleOutcome>, String> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h == HEADER.join(",") => {}
        _ => return Err("line 1: not a samples.csv header".into()),
    }
    let mut out = Vec::new();
    for (k, line) in lines {
        let at = |reason: String| format!("line {}: {reason}", k + 1);
        let cells = split(line).map_err(at)?;
        if cells.len() != HEADER.len() {
            return Err(at(format!(
                "{} cells, expected {}",
                cells.len(),
                HEADER.len()
            )));
        }
        let cell = |i: usize| cells.get(i).map_or("", String::as_str);
        let float = |i: usize| -> Result<Option<f64>, String> {
            let c = cell(i);
            if c.is_empty() {
                return Ok(None);
            }
            c.parse::<f64>()
                .map(Some)
                .map_err(|_| at(format!("{}: {c:?} is not a number", HEADER[i])))
        };
        let int = |i: usize| -> Result<usize, String> {
            cell(i)
                .parse::<usize>()
                .map_err(|_| at(format!("{}: {:?} is not a count", HEADER[i], cell(i))))
        };
        let flag = |i: usize| -> Result<bool, String> {
            match cell(i) {
                "0" => Ok(false),
                "1" => Ok(true),
                c => Err(at(format!("{}: {c:?} is not 0 or 1", HEADER[i]))),
            }
        };
        out.push(SampleOutcome {
            sample: int(0)?,
            converged: flag(1)?,
            convergence_time_s: float(2)?,
            initial_attitude_error_deg: float(3)?,
            initial_position_error_m: float(4)?,
            peak_position_error_m: float(5)?,
            peak_attitude_error_deg: float(6)?,
            final_position_error_m: float(7)?,
            final_attitude_error_deg: float(8)?,
            min_thrust_margin_n: float(9)?,
            peak_torque_n_m: float(10)?,
            heading_fallback: flag(11)?,
            attitude_draws: int(12)?,
            orphaned: if cell(13).is_empty() {
                Vec::new()
            } else {
                cell(13)
                    .split(';')
                    .map(|x| {
                        x.parse::<usize>()
                            .map_err(|_| at(format!("orphaned: {x:?} is not a follower")))
                    })
                    .collect::<Result<_, _>>()?
            },
            error: Some(cell(14).to_string()).filter(|e| !e.is_empty()),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_bit_for_bit() {
        let mut a = SampleOutcome::failed(3, 7, "bad, \"really\" bad".into());
        a.initial_attitude_error_deg = Some(0.1 + 0.2);
        let b = SampleOutcome {
            sample: 4,
            converged: true,
            convergence_time_s: Some(29.95),
            initial_attitude_error_deg: Some(149.999_999_999_9),
            initial_position_error_m: Some(1e-300),
            peak_position_error_m: Some(f64::MAX),
            peak_attitude_error_deg: Some(-0.0),
            final_position_error_m: Some(3.4e-7),
            final_attitude_error_deg: Some(2.0 / 3.0),
            min_thrust_margin_n: Some(-1.5),
            peak_torque_n_m: Some(12.25),
            heading_fallback: true,
            attitude_draws: 5,
            orphaned: vec![3, 5],
            error: None,
        };
        let v = vec![a, b];
        let text = to_csv(&v);
        assert_eq!(from_csv(&text), Ok(v));
    }

    #[test]
    fn malformed_csv_names_the_line() {
        assert!(from_csv("x\n").is_err());
        let h = HEADER.join(",");
        let e = from_csv(&format!("{h}\n1,2\n")).unwrap_err();
        assert!(e.starts_with("line 2:"), "{e}");
        let e = from_csv(&format!("{h}\n1,1,x,,,,,,,,,0,1,,\n")).unwrap_err();
        assert!(e.contains("convergence_time_s"), "{e}");
    }
}
