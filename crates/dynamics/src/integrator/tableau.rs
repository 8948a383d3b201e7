//! Butcher tableaux of the explicit Runge–Kutta methods lifted to SO(3) × ℝ⁹ (RKMK).

/// An explicit Runge–Kutta tableau with at most `W` stages (`stages ≤ W`); unused
/// entries are zero. `error` holds `b − b̂` of an embedded pair (zero for fixed methods).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tableau<const W: usize> {
    pub(crate) stages: usize,
    pub(crate) a: [[f64; W]; W],
    pub(crate) b: [f64; W],
    pub(crate) c: [f64; W],
    pub(crate) error: [f64; W],
}

/// Explicit Euler (one stage): on the group, Lie–Euler `R⁺ = R exp(dt ω)`.
pub(crate) const EULER: Tableau<4> = Tableau {
    stages: 1,
    a: [[0.0; 4]; 4],
    b: [1.0, 0.0, 0.0, 0.0],
    c: [0.0; 4],
    error: [0.0; 4],
};

/// The classical fourth-order Runge–Kutta method.
pub(crate) const RK4: Tableau<4> = Tableau {
    stages: 4,
    a: [
        [0.0, 0.0, 0.0, 0.0],
        [0.5, 0.0, 0.0, 0.0],
        [0.0, 0.5, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 0.5, 1.0],
    error: [0.0; 4],
};

/// Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, *Solving ODEs I*, Table 5.2): the
/// solution is the fifth-order one (local extrapolation); `error = b − b̂` with `b̂` the
/// embedded fourth-order weights.
pub(crate) const DORMAND_PRINCE: Tableau<7> = Tableau {
    stages: 7,
    a: [
        [0.0; 7],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
        [
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
            0.0,
            0.0,
            0.0,
        ],
        [
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
            0.0,
            0.0,
        ],
        [
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
            0.0,
        ],
    ],
    b: [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ],
    c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    error: [
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ],
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Row sums of `a` equal `c`, weights sum to 1 and error weights to 0 (consistency);
    /// round-off of the f64 fractions is ~1e-16, so 1e-14 is a safe bound.
    fn consistent<const W: usize>(t: &Tableau<W>) {
        for s in 0..t.stages {
            let row: f64 = t.a[s].iter().sum();
            assert!((row - t.c[s]).abs() < 1e-14, "row {s}: {row} vs {}", t.c[s]);
        }
        assert!((t.b.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        assert!(t.error.iter().sum::<f64>().abs() < 1e-14);
    }

    #[test]
    fn tableaux_are_consistent() {
        consistent(&EULER);
        consistent(&RK4);
        consistent(&DORMAND_PRINCE);
        // Fifth-order condition Σ b c⁴ = 1/5 and fourth-order Σ b̂ c³ = 1/4.
        let dp = &DORMAND_PRINCE;
        let b5: f64 = (0..7).map(|i| dp.b[i] * dp.c[i].powi(4)).sum();
        assert!((b5 - 0.2).abs() < 1e-14);
        let b4: f64 = (0..7)
            .map(|i| (dp.b[i] - dp.error[i]) * dp.c[i].powi(3))
            .sum();
        assert!((b4 - 0.25).abs() < 1e-14);
    }
}
