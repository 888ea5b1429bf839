//! Pearson's chi-square goodness-of-fit test, for checking that a sampling routine draws from
//! the density it reports (as pbrt-v4's and Mitsuba's sampling tests do): histogram the
//! samples, integrate the density over the same bins, and reject when the p-value of the
//! difference is below [`SIGNIFICANCE`].
//!
//! Cells expected to receive fewer than [`MIN_EXPECTED`] samples are pooled into one, as
//! Mitsuba's `ChiSquareTest` does, so that the statistic's chi-square law holds; a cell of
//! zero expectation that receives a sample fails outright.

/// p-values below this reject the fit (tests use fixed seeds, so a pass is reproducible).
pub const SIGNIFICANCE: f64 = 0.01;

/// Cells expecting fewer samples than this are pooled.
pub const MIN_EXPECTED: f64 = 5.0;

/// Expected counts of `n` samples in `bins` equal bins of [0, 1) under `pdf`, integrated by
/// the midpoint rule on 1024 steps a bin (fine enough for densities with jumps).
pub fn expected_1d(bins: usize, n: f64, pdf: impl Fn(f64) -> f64) -> Vec<f64> {
    const STEPS: usize = 1024;
    (0..bins)
        .map(|b| {
            let sum: f64 = (0..STEPS)
                .map(|s| pdf((b as f64 + (s as f64 + 0.5) / STEPS as f64) / bins as f64))
                .sum();
            n * sum / (STEPS * bins) as f64
        })
        .collect()
}

/// Expected counts of `n` samples on a `bx × by` grid of the unit square (row-major) under
/// `pdf(u, v)`, by the midpoint rule on 48 × 48 steps a cell.
pub fn expected_2d(bx: usize, by: usize, n: f64, pdf: impl Fn(f64, f64) -> f64) -> Vec<f64> {
    const STEPS: usize = 48;
    let mut out = Vec::with_capacity(bx * by);
    for j in 0..by {
        for i in 0..bx {
            let mut sum = 0.0;
            for t in 0..STEPS {
                for s in 0..STEPS {
                    let u = (i as f64 + (s as f64 + 0.5) / STEPS as f64) / bx as f64;
                    let v = (j as f64 + (t as f64 + 0.5) / STEPS as f64) / by as f64;
                    sum += pdf(u, v);
                }
            }
            out.push(n * sum / (STEPS * STEPS * bx * by) as f64);
        }
    }
    out
}

/// The p-value of the observed counts against the expected ones, pooling sparse cells; `Err`
/// names the first cell that received samples it could not have.
pub fn p_value(observed: &[f64], expected: &[f64]) -> Result<f64, String> {
    assert_eq!(observed.len(), expected.len());
    let mut cells: Vec<(f64, f64)> = Vec::new();
    let (mut pooled_o, mut pooled_e) = (0.0, 0.0);
    for (i, (&o, &e)) in observed.iter().zip(expected).enumerate() {
        if e <= 0.0 {
            if o > 0.0 {
                return Err(format!("cell {i}: {o} samples where none can fall"));
            }
            continue;
        }
        if e < MIN_EXPECTED {
            pooled_o += o;
            pooled_e += e;
        } else {
            cells.push((o, e));
        }
    }
    if pooled_e > 0.0 {
        cells.push((pooled_o, pooled_e));
    }
    if cells.len() < 2 {
        return Ok(1.0);
    }
    let statistic: f64 = cells.iter().map(|(o, e)| (o - e) * (o - e) / e).sum();
    let dof = (cells.len() - 1) as f64;
    Ok(gamma_q(dof / 2.0, statistic / 2.0))
}

/// Panics unless the counts fit at [`SIGNIFICANCE`].
pub fn assert_fits(observed: &[f64], expected: &[f64], what: &str) {
    match p_value(observed, expected) {
        Ok(p) => assert!(
            p >= SIGNIFICANCE,
            "{what}: chi-square test rejects the fit, p = {p:.3e}\nobserved {observed:?}\nexpected {expected:?}"
        ),
        Err(e) => panic!("{what}: {e}"),
    }
}

/// The regularised upper incomplete gamma function `Q(a, x) = Γ(a, x) / Γ(a)`: the series
/// for `x < a + 1`, Lentz's continued fraction otherwise (Numerical Recipes §6.2).
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let ln_prefix = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..10_000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-15 {
                break;
            }
        }
        1.0 - sum * ln_prefix.exp()
    } else {
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-15 {
                break;
            }
        }
        ln_prefix.exp() * h
    }
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, n = 9: about 15 digits).
fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_functions_hit_known_values() {
        // Γ(5) = 24, Γ(1/2) = √π.
        assert!((ln_gamma(5.0) - 24f64.ln()).abs() < 1e-12);
        assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-12);
        // Q(1, x) = e^-x; the chi-square law with 2 degrees of freedom at 5.991 is 0.05.
        for x in [0.1, 1.0, 3.0, 20.0] {
            assert!((gamma_q(1.0, x) - (-x).exp()).abs() < 1e-12, "{x}");
        }
        assert!((gamma_q(1.0, 5.991 / 2.0) - 0.05).abs() < 1e-4);
        // 10 degrees of freedom: 18.307 is the 5 % point.
        assert!((gamma_q(5.0, 18.307 / 2.0) - 0.05).abs() < 1e-4);
    }

    #[test]
    fn the_test_rejects_a_wrong_density() {
        // Counts drawn from a ramp against a uniform expectation.
        let observed: Vec<f64> = (0..10).map(|i| 1000.0 + 40.0 * i as f64).collect();
        let total: f64 = observed.iter().sum();
        let uniform = vec![total / 10.0; 10];
        assert!(p_value(&observed, &uniform).unwrap() < 1e-6);
        // And accepts the right one.
        assert!(p_value(&observed, &observed).unwrap() > 0.99);
        // Samples where the density is zero fail outright.
        assert!(p_value(&[1.0, 9.0], &[0.0, 10.0]).is_err());
    }
}
