//! A baseline: the geometric tracking controller on SE(3) of T. Lee, M. Leok and
//! N. H. McClamroch, "Geometric tracking control of a quadrotor UAV on SE(3)", IEEE CDC
//! 2010, behind the same [`TrackingLaw`](crate::TrackingLaw) trait as the paper's law.
//!
//! # Frame
//! Lee 2010 uses the frame of this project: inertial `e3` **down**, gravity `+g e3`, thrust
//! `f` along `−R e3`, `m ẍ = m g e3 − f R e3`, `J Ω̇ + Ω × JΩ = M` (body frame). So its
//! equations are used as printed; only `ẍ_d` is read from the [`TrackingReference`]:
//! `ẍ_d = g e3 − a_ff`, `x⃛_d = −ȧ_ff`, `x⁗_d = −ä_ff` (`v̇_d = g e3 − a_ff`).
//!
//! # The law (eqs. (11)–(16) of Lee 2010, in the reference's terms)
//! - `e_x = x − x_d`, `e_v = v − v_d`.
//! - `X = −A = kx e_x + kv e_v + m a_ff` (Lee's `A = −kx e_x − kv e_v − m g e3 + m ẍ_d`),
//!   `b3d = X/‖X‖`, `b2d = (b3d × b1d)/‖b3d × b1d‖`, `R_d = [b2d × b3d, b2d, b3d]`
//!   ([`desired`]).
//! - `f = X · R e3` (`= −A · R e3`).
//! - `e_R = ½ (R_dᵀR − RᵀR_d)^∨`, `e_Ω = Ω − RᵀR_d Ω_d`, `Ψ = ½ tr(I − R_dᵀR)`.
//! - `M = −K_R e_R − K_Ω e_Ω + Ω × JΩ − J(Ω̂ RᵀR_d Ω_d − RᵀR_d Ω̇_d)`, `K_R`, `K_Ω`
//!   positive diagonal ([`LeeGains`]).
//!
//! # Rates along the true dynamics (`Ω_d`, `Ω̇_d`, `ḟ`, `f̈`)
//! `Ω_d`, `Ω̇_d` need `Ẋ`, `Ẍ`, and a formation child needs `ḟ`, `f̈`. As in the paper's
//! controller they are evaluated along the closed loop, with this evaluation's own inputs
//! (`b3 = R e3`):
//! - `ė_x = e_v`, `ė_v = a_ff − (f/m) b3`, `ḃ3 = R (Ω × e3)`;
//! - `Ẋ = kx e_v + kv ė_v + m ȧ_ff`, `ḟ = Ẋ·b3 + X·ḃ3`;
//! - `ë_v = ȧ_ff − (ḟ/m) b3 − (f/m) ḃ3`, `Ẍ = kx ė_v + kv ë_v + m ä_ff`;
//! - `R_d`, `Ω_d`, `Ω̇_d` from the jet `(X, Ẋ, Ẍ)` and `(b1d, ḃ1d, b̈1d)`; then `M`;
//! - `Ω̇ = J⁻¹(M − Ω × JΩ)`, `b̈3 = R (Ω × (Ω × e3) + Ω̇ × e3)`,
//!   `f̈ = Ẍ·b3 + 2 Ẋ·ḃ3 + X·b̈3`.
//!
//! No step needs a later one (`Ẋ` needs `f`, `Ẍ` needs `ḟ`, `f̈` needs `M`): no algebraic
//! loop. Unlike the paper's `f = m‖F‖`, Lee's `f` depends on the attitude, so `f̈` depends
//! on the moment actually applied.
//!
//! # Lyapunov argument (Proposition 1 of Lee 2010, per-axis gains)
//! With exact `Ω_d`, `Ω̇_d`, `d/dt(RᵀR_dΩ_d) = −Ω̂RᵀR_dΩ_d + RᵀR_dΩ̇_d`, so the moment gives
//! `J ė_Ω = −K_R e_R − K_Ω e_Ω`, and with `E = R_dᵀR`: `Ė = E ê_Ω`, `Ψ̇ = e_R·e_Ω`,
//! `ė_R = C(E) e_Ω` with `C = ½(tr(E)I − Eᵀ)`, `‖C‖ ≤ 1`. Take
//! `V = Ψ + ½ e_Ω·K_R⁻¹J e_Ω + c e_R·e_Ω` ([`attitude_lyapunov`]). When `K_R⁻¹J` is
//! symmetric (scalar `kR`, or diagonal `J`; then `kR V` is Lee's `V₂`),
//! `V̇ = −e_Ω·K_R⁻¹K_Ω e_Ω + c(ė_R·e_Ω + e_R·J⁻¹(−K_R e_R − K_Ω e_Ω)) ≤ −zᵀWz`,
//! `z = [‖e_R‖, ‖e_Ω‖]`, `W = [[c a, −c b/2], [−c b/2, d − c]]` with the constants of
//! [`AttitudeBounds`]. `W > 0` for `c < 4ad/(4a + b²)`; `V` is positive definite on `Ψ < 2`
//! for `c² < μ` (`½‖e_R‖² ≤ Ψ`). Domain ([`in_attraction_region`]): `Ψ(0) < 2` and
//! `½ e_Ω(0)·K_R⁻¹J e_Ω(0) < 2 − Ψ(0)`; then the `c = 0` function is non-increasing and
//! keeps `Ψ < 2`, and `(e_R, e_Ω) → 0` exponentially. Lee's Propositions 2–3 then give the
//! position error's exponential convergence (for `Ψ(0) < 1`, with bounds on `e_x(0)`) and
//! the almost-global exponential attractiveness for `Ψ(0) < 2`: the attitude enters
//! `Ψ < 1` in finite time, while `e_x`, `e_v` stay bounded.
//!
//! The attitude part holds for any reference; `tests/lee_lyapunov.rs` checks `V̇ ≤ −zᵀWz`
//! along flown trajectories and convergence from random initial conditions in the region.
//!
//! # Saturated feedback ([`LeeFeedback::Saturated`])
//! Lee's `X` grows linearly with `e_x`: from the paper's Section V initial errors (~100 m)
//! it asks for kilonewtons and negative thrust. The variant
//! `X = kx σ(e_x) + kv σ(e_v) + m a_ff`, with the paper's `σ(x) = x/√(1 + xᵀx)` of (11),
//! keeps everything else (`R_d`, `M`, the attitude argument above) and:
//! - has the same linearisation (`σ(x) = x + O(‖x‖³)`), so the small-signal gains and
//!   bandwidths are those of the linear law;
//! - is bounded: `‖σ(x)‖ < 1`, so `‖X‖ < kx + kv + m‖a_ff‖` and `f = X·Re3` too, for any
//!   error;
//! - never loses its thrust direction when `kx + kv < m inf‖a_ff‖` (the paper's condition
//!   of Theorem 1 on `k1 + k2`, scaled by `m`): `‖X‖ > m‖a_ff‖ − kx − kv > 0`, so `b3d`,
//!   `Ω_d`, `Ω̇_d` stay bounded for every error (the linear law's `X` vanishes somewhere on
//!   every large enough error);
//! - translational Lyapunov function, the paper's `V_p` (14) scaled by `m`:
//!   `V_x = kx (√(1 + e_xᵀe_x) − 1) + ½ m e_vᵀe_v`. With `m ė_v = m a_ff − f Re3
//!   = −kx σ(e_x) − kv σ(e_v) + Δ`, `Δ = X − (X·Re3) Re3`,
//!   `V̇_x = kx σ(e_x)·e_v + e_v·(−kx σ(e_x) − kv σ(e_v) + Δ) = −kv e_v·σ(e_v) + e_v·Δ`.
//!   `‖Δ‖ = ‖X‖ sin∠(Re3, b3d) ≤ ‖X‖ s(Ψ)` with `s(Ψ) = √(Ψ(2 − Ψ))` (the sine of the
//!   rotation angle of `R_dᵀR`) for `Ψ ≤ 1`, `1` otherwise.
//!   So `V̇_x ≤ −kv e_v·σ(e_v) + ‖e_v‖ X̄ s(Ψ)`, `X̄ = kx + kv + m sup‖a_ff‖` a constant
//!   (the linear law's `‖X‖` grows with `e_x`, which is why Lee needs bounds on `e_x(0)`).
//!   With `‖e_v‖ ≤ √(2V_x/m)`: `d√V_x/dt ≤ X̄ s(Ψ(t))/√(2m)`. In the attraction region
//!   above, `Ψ → 0` exponentially, so `s(Ψ(t))` is integrable and `√V_x` stays bounded by
//!   `√V_x(0) + X̄ ∫ s/√(2m)`: `e_x`, `e_v` are bounded for every initial position error.
//!   Then `∫ kv e_v·σ(e_v) < ∞` with `ë_v` bounded gives `e_v → 0` (Barbalat), and
//!   `ė_v → 0` with `Δ → 0` gives `σ(e_x) → 0`: `(e_x, e_v) → 0` from every initial
//!   condition in the attitude attraction region, with no bound on `e_x(0)`.
//!
//! `tests/lee_saturated.rs` checks `V̇_x = −kv e_v·σ(e_v) + e_v·Δ` and the bound with `s(Ψ)`
//! (property test), the bounds on `‖X‖`, the match with the linear law at small errors,
//! the rates against finite differences, and convergence from 150 m position errors.
//!
//! # Domain of the law
//! `f`, `M` are defined whenever `X ≠ 0` and `b1d ∦ b3d`
//! ([`ControlError::LeeVanishingThrustVector`], [`ControlError::LeeHeadingSingular`]
//! otherwise). `f` may be negative (e.g. upside down): Lee's model allows it; a real rotor
//! does not (see `vtol_dynamics`' allocation).
//!
//! [`TrackingReference`]: crate::TrackingReference
//! [`ControlError::LeeVanishingThrustVector`]: crate::ControlError::LeeVanishingThrustVector
//! [`ControlError::LeeHeadingSingular`]: crate::ControlError::LeeHeadingSingular

mod controller;
pub mod desired;
mod feedback;
mod gains;
mod lyapunov;

pub use controller::{LeeController, LeeDiagnostics, LeeOutput};
pub use desired::DesiredAttitude;
pub use feedback::LeeFeedback;
pub use gains::LeeGains;
pub use lyapunov::{AttitudeBounds, attitude_lyapunov, in_attraction_region};
