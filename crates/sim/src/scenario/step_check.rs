//! Is the integrator step fine enough for the gains? [`Scenario::step_warnings`].
//!
//! Near the equilibrium the closed loop is linear with known modes: the position loop of
//! (11) (`σ` has slope 1 at 0, `ė_p = e_v`) gives `ë_p = −k2 ė_p − k1 e_p`, modes the roots
//! of `s² + k2 s + k1`; the attitude loop (the torque's `−α1 e_E − α2 e_ω`, `ė_E ≈ e_ω`,
//! `J ė_ω = τ + …` with the feed-forward cancelled) gives `J ë_E = −α2 ė_E − α1 e_E`, modes
//! the roots of `λ s² + α2 s + α1` for each eigenvalue `λ` of `J`. The integrator maps a
//! mode `s` to `R(dt·s)` per step (`R(z) = 1 + z` for Lie–Euler, `Σ_{k≤4} z^k/k!` for
//! RK4): where `|R(dt·s)| > 1` the discretised loop amplifies that mode and the run is not
//! the continuous one near the equilibrium. This is exact for the linearisation, not a
//! bound for the transients (large errors, `1/‖F‖` in `ω_c`), so it warns, it does not
//! refuse; the step guard (`StepTooLarge`) still refuses a step that rotates too far.

use nalgebra::Complex;
use vtol_dynamics::Method;

use super::Scenario;

impl Scenario {
    /// One warning per closed-loop mode (see the module docs) that the integrator step
    /// amplifies, with `dt`, the mode and `|R(dt·s)|`; empty when the step is fine, or
    /// when the vehicle itself is invalid (validation reports that).
    pub fn step_warnings(&self) -> Vec<String> {
        let dt = self.simulation.integrator.step_s;
        let method = self.simulation.integrator.method;
        let g = &self.gains;
        let mut out = Vec::new();
        let mut check = |what: &str, lead: f64, damping: f64, stiffness: f64| {
            for s in quadratic_roots(lead, damping, stiffness) {
                let amp = amplification(method, s * dt);
                if amp > 1.0 || amp.is_nan() {
                    out.push(format!(
                        "simulation.integrator.step_s = {dt} s is too coarse for the {what}: \
                         its mode s = {:.4} {:+.4}i /s gives |R(dt·s)| = {amp:.4} > 1 \
                         ({method:?}), so the discretised loop amplifies it",
                        s.re, s.im
                    ));
                }
            }
        };
        check("position loop (k1, k2)", 1.0, g.k2, g.k1);
        if let Ok(params) = self.vehicle.params() {
            for lambda in params.inertia().symmetric_eigenvalues().iter() {
                check(
                    &format!("attitude loop (alpha1, alpha2, J eigenvalue {lambda:.4} kg·m²)"),
                    *lambda,
                    g.alpha2,
                    g.alpha1,
                );
            }
        }
        out
    }
}

/// The roots of `a s² + b s + c` (`a > 0`).
fn quadratic_roots(a: f64, b: f64, c: f64) -> [Complex<f64>; 2] {
    let disc = b * b - 4.0 * a * c;
    let re = -b / (2.0 * a);
    if disc >= 0.0 {
        let d = disc.sqrt() / (2.0 * a);
        [Complex::new(re + d, 0.0), Complex::new(re - d, 0.0)]
    } else {
        let d = (-disc).sqrt() / (2.0 * a);
        [Complex::new(re, d), Complex::new(re, -d)]
    }
}

/// `|R(z)|`, the method's stability function on the linear test equation `ẋ = s x`.
fn amplification(method: Method, z: Complex<f64>) -> f64 {
    let one = Complex::new(1.0, 0.0);
    match method {
        Method::LieEuler => (one + z).norm(),
        Method::Rk4 => (one + z * (one + z * (one / 2.0 + z * (one / 6.0 + z / 24.0)))).norm(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_solve_the_quadratic() {
        // Both branches (real and complex roots); residual of a s² + b s + c at 1e-12
        // relative to the coefficients' size.
        for (a, b, c) in [(1.0, 3.0, 5.0), (0.1, 0.5, 0.5), (2.0, 9.0, 1.0)] {
            for s in quadratic_roots(a, b, c) {
                let r = s * s * a + s * b + Complex::new(c, 0.0);
                assert!(r.norm() < 1e-12 * (a + b + c), "{a} {b} {c}: {s}");
            }
        }
    }

    #[test]
    fn stability_functions_match_the_known_intervals() {
        // Real-axis stability intervals, textbook values: Euler [−2, 0], RK4 [−2.785, 0].
        assert!(amplification(Method::LieEuler, Complex::new(-1.99, 0.0)) < 1.0);
        assert!(amplification(Method::LieEuler, Complex::new(-2.01, 0.0)) > 1.0);
        assert!(amplification(Method::Rk4, Complex::new(-2.78, 0.0)) < 1.0);
        assert!(amplification(Method::Rk4, Complex::new(-2.80, 0.0)) > 1.0);
        // Euler amplifies every purely oscillatory mode; RK4 damps i·2.8 (|z| < 2√2).
        assert!(amplification(Method::LieEuler, Complex::new(0.0, 0.1)) > 1.0);
        assert!(amplification(Method::Rk4, Complex::new(0.0, 2.8)) < 1.0);
    }
}

#[cfg(test)]
mod scenario_tests {
    use super::*;

    fn paper_formation() -> Scenario {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/paper_formation.toml"
        );
        Scenario::from_file(std::path::Path::new(path)).expect("paper_formation.toml loads")
    }

    #[test]
    fn the_paper_step_is_fine_for_the_paper_gains() {
        // Section V: k1 = 5, k2 = 3, α = 0.5, J ≥ 0.1 kg·m², RK4 at 1 ms: fastest mode
        // ≈ −3.6 /s, |dt·s| ≈ 0.004, far inside the stability region.
        assert_eq!(paper_formation().step_warnings(), Vec::<String>::new());
    }

    #[test]
    fn stiff_attitude_gains_at_a_coarse_step_warn_with_the_numbers() {
        // α1 = α2 = 50 with λ_min(J) = 0.1: 0.1 s² + 50 s + 50 has a root at ≈ −499 /s;
        // at 10 ms dt·s ≈ −5 lies outside RK4's real interval [−2.785, 0].
        let mut s = paper_formation();
        s.gains.alpha1 = 50.0;
        s.gains.alpha2 = 50.0;
        s.simulation.integrator.step_s = 0.01;
        let w = s.step_warnings();
        // Only the J eigenvalue 0.1 is that stiff: for 0.2 and 0.3, dt·s ≈ −2.5 and −1.7.
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].contains("simulation.integrator.step_s = 0.01"),
            "{}",
            w[0]
        );
        assert!(w[0].contains("attitude loop"), "{}", w[0]);
        // The same gains at 1 ms: dt·s ≈ −0.5, no warning.
        s.simulation.integrator.step_s = 0.001;
        assert_eq!(s.step_warnings(), Vec::<String>::new());
    }
}
