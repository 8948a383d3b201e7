//! The error type of `vtol-dynamics`.

/// Bad parameters, states or inputs. Values are reported as `f64`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// A vehicle parameter is out of range; `field` names it.
    #[error("invalid vehicle parameter `{field}`: {reason}")]
    InvalidParameter {
        /// The parameter's name (`mass`, `inertia`, `gravity`, …).
        field: &'static str,
        /// Why it was refused, with the offending value.
        reason: &'static str,
        /// The offending value (for matrices, the offending entry or eigenvalue).
        value: f64,
    },
    /// A state or input holds NaN or ±∞; `what` names it.
    #[error("non-finite {what}")]
    NonFinite {
        /// Which quantity was not finite.
        what: &'static str,
    },
}
