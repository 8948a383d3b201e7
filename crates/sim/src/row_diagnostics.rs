//! The law's internals a follower's log row carries (`R_c`, `e_E`, `V_p`, `V_R`, heading
//! state), read from the formation's recorded evaluation, for either law a follower flies.
//!
//! - The paper's law (`vtol_control::Controller`): `R_c` of (5)–(7), `e_E` of (17), `V_p` of (14),
//!   `V_R` of (19) and the hybrid heading's state, from `Diagnostics`.
//! - Lee 2010 ([`LeeController`]): its counterparts, so that no column is a placeholder:
//!   `R_d` for `R_c`, `e_R` for `e_E`, `½ kx‖e_x‖² + ½ m‖e_v‖²` (the quadratic part of
//!   Lee's translational function) for `V_p`, `Ψ + ½ e_Ω·K_R⁻¹J e_Ω`
//!   ([`vtol_control::lee::attitude_lyapunov`] with `c = 0`) for `V_R`; the heading state
//!   is the primary one with no switches (Lee has no hybrid heading).

use nalgebra::{Rotation3, Vector3};
use vtol_control::lee::attitude_lyapunov;
use vtol_control::{AnyLaw, AnyOutput, HeadingState, LeeController, LeeOutput};
use vtol_formation::{Formation, FormationError};

/// The diagnostics columns of one follower's log row.
#[derive(Debug, Clone, Copy)]
pub struct RowDiagnostics {
    /// `R_c` (the paper's law) or `R_d` (Lee).
    pub commanded: Rotation3<f64>,
    /// `e_E` or `e_R`.
    pub e_e: Vector3<f64>,
    /// `V_p` (14), or Lee's counterpart (module docs).
    pub v_p: f64,
    /// `V_R` (19), or Lee's counterpart (module docs).
    pub v_r: f64,
    /// The hybrid heading's state (the primary reference for Lee).
    pub heading: HeadingState,
}

/// A formation whose followers' recorded evaluations give [`RowDiagnostics`].
pub trait RecordedDiagnostics {
    /// Follower `i`'s (`1..=n`) diagnostics at its last recorded evaluation; `None` for
    /// an index out of range.
    fn row_diagnostics(&self, follower: usize) -> Option<Result<RowDiagnostics, FormationError>>;
}

impl RecordedDiagnostics for Formation<f64> {
    fn row_diagnostics(&self, follower: usize) -> Option<Result<RowDiagnostics, FormationError>> {
        Some(self.output(follower)?.map(|o| {
            let d = o.diagnostics;
            RowDiagnostics {
                commanded: d.intermediate_attitude,
                e_e: d.e_e,
                v_p: d.v_p,
                v_r: d.v_r,
                heading: d.heading,
            }
        }))
    }
}

impl RecordedDiagnostics for Formation<f64, AnyLaw<f64>> {
    fn row_diagnostics(&self, follower: usize) -> Option<Result<RowDiagnostics, FormationError>> {
        let law = self.follower_law(follower)?;
        Some(self.any_output(follower)?.and_then(|out| match (out, law) {
            (AnyOutput::Peng(o), _) => {
                let d = o.diagnostics;
                Ok(RowDiagnostics {
                    commanded: d.intermediate_attitude,
                    e_e: d.e_e,
                    v_p: d.v_p,
                    v_r: d.v_r,
                    heading: d.heading,
                })
            }
            (AnyOutput::Lee(o), AnyLaw::Lee(c)) => Ok(lee_row(c, &o)),
            // `AnyLaw::evaluate` gives a Lee output only for a Lee law.
            (AnyOutput::Lee(_), AnyLaw::Peng(_)) => Err(FormationError::InvalidConfig {
                field: "followers",
                reason: "a Lee output from the paper's law (value: the follower)",
                value: follower as f64,
            }),
        }))
    }
}

/// Lee's counterparts of the paper's columns (see the module docs).
fn lee_row(c: &LeeController<f64>, o: &LeeOutput<f64>) -> RowDiagnostics {
    let d = &o.diagnostics;
    let m = c.params().mass();
    let kx = c.gains().kx;
    RowDiagnostics {
        commanded: d.desired_attitude,
        e_e: d.e_r,
        v_p: 0.5 * kx * d.position_error.norm_squared() + 0.5 * m * d.velocity_error.norm_squared(),
        v_r: attitude_lyapunov(c.params(), c.gains(), d, 0.0),
        heading: HeadingState::PRIMARY,
    }
}
