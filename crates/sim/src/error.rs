//! Error types of `vtol-sim`: every message names the offending field (by its path in the
//! scenario file) or file, and the reason, on one line.

/// A scenario that cannot be read, parsed or accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read {path}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// Not valid TOML.
    #[error("malformed TOML at line {line}, column {column}: {message}")]
    Syntax {
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// Valid TOML, but a field is unknown, missing or of the wrong type.
    #[error("{}: {message}{}", display_path(path), location(*line, *column))]
    Field {
        /// The field's path, e.g. `followers[2].offset_m`.
        path: String,
        /// What is wrong (e.g. "unknown field `foo`, expected one of …").
        message: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// 1-based column, when known.
        column: Option<usize>,
    },
    /// Well-formed, but refused by validation (range, assumption of the paper, graph).
    #[error("{}: {reason}", display_path(path))]
    Invalid {
        /// The field's path, e.g. `gains` or `graph.edges[3].parent`.
        path: String,
        /// Why, with the offending value.
        reason: String,
    },
}

fn display_path(path: &str) -> &str {
    if path.is_empty() || path == "." {
        "scenario"
    } else {
        path
    }
}

fn location(line: Option<usize>, column: Option<usize>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(" (line {l}, column {c})"),
        _ => String::new(),
    }
}

/// 1-based line and column (in characters) of a byte offset into `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before.get(line_start..).map_or(0, |s| s.chars().count()) + 1;
    (line, column)
}

impl ScenarioError {
    /// A validation error at `path`.
    pub fn invalid(path: &str, reason: &str) -> Self {
        Self::Invalid {
            path: path.to_string(),
            reason: reason.to_string(),
        }
    }

    /// A TOML syntax error, located by its span.
    pub(crate) fn from_toml(text: &str, e: &toml::de::Error) -> Self {
        let (line, column) = e
            .span()
            .map_or((1, 1), |span| line_column(text, span.start));
        Self::Syntax {
            line,
            column,
            message: e.message().trim().to_string(),
        }
    }

    /// A serde error (unknown, missing or mistyped field) at `path`.
    pub(crate) fn from_toml_at(text: &str, path: &str, e: &toml::de::Error) -> Self {
        let (line, column) = match e.span() {
            Some(span) => {
                let (l, c) = line_column(text, span.start);
                (Some(l), Some(c))
            }
            None => (None, None),
        };
        Self::Field {
            path: shorten(path),
            message: shorten_quoted(e.message().trim()),
            line,
            column,
        }
    }
}

/// Longest echoed key or value, in characters; longer ones end in `…`.
pub const MAX_ECHO_CHARS: usize = 60;

/// `s` cut to [`MAX_ECHO_CHARS`] characters plus `…` when longer.
pub fn shorten(s: &str) -> String {
    if s.chars().count() <= MAX_ECHO_CHARS {
        s.to_string()
    } else {
        let mut out: String = s.chars().take(MAX_ECHO_CHARS).collect();
        out.push('…');
        out
    }
}

/// `message` with every `` `quoted` `` part (a key or value the parser echoes) shortened.
fn shorten_quoted(message: &str) -> String {
    let mut out = String::new();
    for (k, part) in message.split('`').enumerate() {
        if k > 0 {
            out.push('`');
        }
        if k % 2 == 1 {
            out.push_str(&shorten(part));
        } else {
            out.push_str(part);
        }
    }
    out
}

/// A run that failed: the scenario could not be built or the simulation broke down.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The scenario was refused.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The formation could not be built from a valid-looking scenario.
    #[error("cannot build the formation: {0}")]
    Build(String),
    /// A step of the simulation failed (controller or integrator error).
    #[error("simulation failed at t = {time_s} s: {reason}")]
    Step {
        /// Simulated time of the failing step, s.
        time_s: f64,
        /// The lower crate's error.
        reason: String,
    },
    /// The run was cancelled by the caller's progress callback.
    #[error("run cancelled at t = {time_s} s")]
    Cancelled {
        /// Simulated time when it stopped, s.
        time_s: f64,
    },
    /// A figure of the log or the summary is NaN or infinite: the run is refused rather
    /// than reported as a success.
    #[error("{vehicle}: {quantity} is {value}{}", at_time(*time_s))]
    NonFinite {
        /// `leader`, `follower i`, or `run` for a figure of the whole run.
        vehicle: String,
        /// The log column or summary figure, e.g. `position_m[0]` or `peak_torque_n_m`.
        quantity: String,
        /// The offending value.
        value: f64,
        /// Simulated time of the log row, s; `None` for a summary figure.
        time_s: Option<f64>,
    },
}

fn at_time(t: Option<f64>) -> String {
    t.map_or_else(
        || " in the summary: the run diverged".to_string(),
        |t| format!(" at t = {t} s: the run diverged"),
    )
}

/// Writing or reading outputs failed.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file system operation failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Serialising the scenario copy failed.
    #[error("cannot serialise the scenario: {0}")]
    Scenario(String),
    /// Serialising the summary failed.
    #[error("cannot serialise the summary: {0}")]
    Json(#[from] serde_json::Error),
    /// A CSV log read back (for `plot`) is malformed.
    #[error("{path}, line {line}: {reason}")]
    Csv {
        /// The CSV file.
        path: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// Drawing a figure failed.
    #[error("figure {path}: {reason}")]
    Plot {
        /// The figure file.
        path: String,
        /// The backend's error.
        reason: String,
    },
    /// A run folder's log does not belong to its scenario (another vehicle count, horizon
    /// or log rate): see [`crate::log_match`].
    #[error("{path} is not the log of this folder's scenario.toml: {reason}")]
    LogMismatch {
        /// The log file.
        path: String,
        /// What differs, with both values.
        reason: String,
    },
}

#[cfg(test)]
mod tests {
    use super::line_column;

    #[test]
    fn echoed_keys_are_shortened() {
        let key = "k".repeat(1_000_000);
        let m = super::shorten_quoted(&format!("unknown field `{key}`, expected one of `a`"));
        assert_eq!(
            m,
            format!("unknown field `{}…`, expected one of `a`", "k".repeat(60))
        );
    }

    #[test]
    fn line_column_counts_characters_from_one() {
        let text = "a = 1\nτ = [\n  x";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 4), (1, 5));
        // Line 2 starts at byte 6; `τ` is two bytes but one column.
        assert_eq!(line_column(text, 6), (2, 1));
        assert_eq!(line_column(text, 8), (2, 2));
        // Past the end: clamped to the end.
        assert_eq!(line_column(text, 999), (3, 4));
    }
}
