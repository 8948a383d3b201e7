//! What one fuzz input goes through: parse, validate, and a short run (shared by the fuzz
//! driver and the corpus regression test `tests/fuzz_corpus.rs`).

use vtol_sim::Scenario;

/// Integrator steps of the short run (the horizon is cut to this many steps).
pub const STEPS: usize = 20;

/// How an input ended (all of these are fine; a panic, abort or hang is not).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    /// `Scenario::from_toml_str` refused it.
    ParseError,
    /// `Scenario::validate` or `setup::build` (the formation and its first step) refused it.
    Invalid,
    /// The short run returned an error.
    RunError,
    /// The short run finished with finite figures.
    Ran,
    /// The short run returned `Ok` with a non-finite figure in its summary or log: a
    /// defect (no `Ok` with NaN/∞), reported like a crash.
    NonFiniteOk,
}

/// Parse, validate, the derived counts, then the run cut to [`STEPS`] steps.
pub fn exercise(text: &str) -> Outcome {
    let Ok(s) = Scenario::from_toml_str(text) else {
        return Outcome::ParseError;
    };
    let sim = &s.simulation;
    let (steps, _, _) = (sim.steps(), sim.log_every(), sim.hold_every());
    // `vtol-sim validate`: the data, then the formation and its first step.
    if s.validate().is_err() || vtol_sim::setup::check_runnable(&s).is_err() {
        return Outcome::Invalid;
    }
    let mut short = s.clone();
    let k = steps.min(STEPS);
    short.simulation.duration_s = sim.integrator.step_s * k as f64;
    match vtol_sim::run(&short) {
        Err(_) => Outcome::RunError,
        Ok(run) => {
            let text = format!("{:?} {:?}", run.summary, run.log);
            if has_non_finite(&text) {
                Outcome::NonFiniteOk
            } else {
                Outcome::Ran
            }
        }
    }
}

/// True when a `Debug` dump shows a NaN or an infinite float (`NaN`, `inf`, `-inf` as a
/// whole token outside the quoted strings: a scenario named "inf" is not a figure).
pub fn has_non_finite(dump: &str) -> bool {
    let mut unquoted = String::with_capacity(dump.len());
    let (mut quoted, mut escaped) = (false, false);
    for c in dump.chars() {
        if quoted {
            match (escaped, c) {
                (true, _) => escaped = false,
                (false, '\\') => escaped = true,
                (false, '"') => quoted = false,
                _ => {}
            }
            continue;
        }
        if c == '"' {
            quoted = true;
            unquoted.push(' ');
        } else {
            unquoted.push(c);
        }
    }
    unquoted
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '.'))
        .any(|tok| tok == "NaN" || tok == "inf")
}
