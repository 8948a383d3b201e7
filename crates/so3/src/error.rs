//! The error type of `vtol-so3`.

/// What can go wrong when building rotations or attitude errors from raw numbers.
///
/// Values are reported as `f64` whatever the scalar type, so the error is not generic.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum So3Error {
    /// An input entry is NaN or infinite.
    #[error("non-finite entry in {what}")]
    NonFinite {
        /// Which input held the non-finite value.
        what: &'static str,
    },
    /// `‖MᵀM − I‖` (max-abs entry) exceeds the tolerance.
    #[error("matrix is not orthonormal: max |MᵀM − I| = {deviation:e} > tolerance {tolerance:e}")]
    NotOrthonormal {
        /// Largest entry of `|MᵀM − I|`.
        deviation: f64,
        /// The tolerance that was asked for.
        tolerance: f64,
    },
    /// The determinant is negative: a reflection, not a rotation.
    #[error("matrix has det = {det} < 0 (a reflection, not a rotation)")]
    Reflection {
        /// The determinant found.
        det: f64,
    },
    /// `tr E ≤ −1`: outside the domain D of Lemma 4, where `e_E` (17) and Ψ (19) blow up.
    #[error("attitude error outside D = {{tr E > -1}}: tr E = {trace}")]
    OutsideDomain {
        /// The trace of the error rotation.
        trace: f64,
    },
    /// The singular value decomposition did not converge.
    #[error("singular value decomposition did not converge")]
    SvdFailed,
}
