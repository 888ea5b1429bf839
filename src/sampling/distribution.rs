//! Piecewise-constant distributions in one and two dimensions (pbrt-v4's
//! `PiecewiseConstant1D`/`2D`, Mitsuba's `DiscreteDistribution`/`DiscreteDistribution2D`).
//!
//! A [`Distribution1D`] is built from `n` non-negative weights: as a discrete distribution it
//! picks index `i` with probability `w_i / Σw` (a light by its power); as a continuous one it
//! is the density on [0, 1) that is constant on each of the `n` equal cells, proportional to
//! its weight. A [`Distribution2D`] is the same over the unit square, from a grid of weights
//! (an environment map's texels, weighted by luminance × sin θ by the caller), sampled as a
//! marginal distribution over rows and a conditional one within the row.
//!
//! Sums are accumulated in f64, so that millions of cells of very different weights still
//! give a cumulative table that ends at exactly 1 and cells of zero weight are never chosen.

use crate::geometry::Vec2;

/// Why a distribution could not be built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DistributionError {
    /// There are no weights.
    #[error("a distribution needs at least one weight")]
    Empty,
    /// A weight is negative, infinite or NaN.
    #[error("weight {index} is not a finite non-negative number")]
    BadWeight {
        /// The weight, counted from 0 (row-major for a grid).
        index: usize,
    },
    /// Every weight is zero: nothing can be sampled.
    #[error("every weight is zero")]
    Zero,
    /// The grid's size does not match the number of weights.
    #[error("{found} weights for a {width} × {height} grid")]
    Shape {
        /// How many weights were given.
        found: usize,
        /// Cells in a row.
        width: usize,
        /// Rows.
        height: usize,
    },
}

/// A discrete / piecewise-constant distribution over `n` cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution1D {
    /// The weights as given.
    weights: Vec<f32>,
    /// `cdf[i]`: the share of cells `0..i` (`cdf[0] = 0`, `cdf[n] = 1`), `n + 1` entries.
    cdf: Vec<f32>,
    /// Σ weights.
    sum: f64,
}

impl Distribution1D {
    /// The distribution of `weights` (non-negative, finite, not all zero).
    pub fn new(weights: &[f32]) -> Result<Self, DistributionError> {
        if weights.is_empty() {
            return Err(DistributionError::Empty);
        }
        if let Some(index) = weights.iter().position(|w| !(w.is_finite() && *w >= 0.0)) {
            return Err(DistributionError::BadWeight { index });
        }
        let mut cdf = Vec::with_capacity(weights.len() + 1);
        let mut sum = 0.0f64;
        cdf.push(0.0f64);
        for &w in weights {
            sum += f64::from(w);
            cdf.push(sum);
        }
        if sum <= 0.0 {
            return Err(DistributionError::Zero);
        }
        let cdf: Vec<f32> = cdf.iter().map(|&c| (c / sum) as f32).collect();
        let mut out = Self {
            weights: weights.to_vec(),
            cdf,
            sum,
        };
        // Rounding may leave the last entry a hair off 1.
        *out.cdf.last_mut().expect("n + 1 entries") = 1.0;
        Ok(out)
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// Whether there are no cells (never: construction needs one).
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// Σ weights.
    pub fn sum(&self) -> f64 {
        self.sum
    }

    /// The integral of the step function with these weights over [0, 1): the mean weight.
    pub fn integral(&self) -> f32 {
        (self.sum / self.len() as f64) as f32
    }

    /// The cell holding the uniform number `u` in [0, 1): the `i` with
    /// `cdf[i] <= u < cdf[i + 1]`, which has positive weight.
    #[inline]
    fn find(&self, u: f32) -> usize {
        // The first entry above u, less one; cells of zero weight have cdf[i] = cdf[i + 1] and
        // so are never the answer.
        let i = self.cdf.partition_point(|&c| c <= u);
        i.clamp(1, self.len()) - 1
    }

    /// Picks a cell with probability `w_i / Σw` from the uniform `u` in [0, 1). Returns the
    /// cell, its probability and `u` rescaled to [0, 1) within the cell, for reuse.
    #[inline]
    pub fn sample_discrete(&self, u: f32) -> (usize, f32, f32) {
        let i = self.find(u);
        let (lo, hi) = (self.cdf[i], self.cdf[i + 1]);
        let rest = if hi > lo {
            ((u - lo) / (hi - lo)).clamp(0.0, ONE_BELOW)
        } else {
            0.0
        };
        (i, self.pmf(i), rest)
    }

    /// The probability of cell `i` as [`sample_discrete`](Self::sample_discrete) picks it.
    #[inline]
    pub fn pmf(&self, i: usize) -> f32 {
        (f64::from(self.weights[i]) / self.sum) as f32
    }

    /// A point of [0, 1) from the piecewise-constant density, from the uniform `u`: returns
    /// the point, its density and its cell.
    #[inline]
    pub fn sample_continuous(&self, u: f32) -> (f32, f32, usize) {
        let (i, _, rest) = self.sample_discrete(u);
        let x = ((i as f32 + rest) / self.len() as f32).min(ONE_BELOW);
        (x, self.pdf_cell(i), i)
    }

    /// The continuous density at `x` in [0, 1) (0 outside).
    #[inline]
    pub fn pdf(&self, x: f32) -> f32 {
        if !(0.0..1.0).contains(&x) {
            return 0.0;
        }
        self.pdf_cell(((x * self.len() as f32) as usize).min(self.len() - 1))
    }

    /// The continuous density on cell `i`: its weight over the mean weight.
    #[inline]
    fn pdf_cell(&self, i: usize) -> f32 {
        (f64::from(self.weights[i]) * self.len() as f64 / self.sum) as f32
    }
}

/// The largest f32 below 1.
const ONE_BELOW: f32 = 1.0 - f32::EPSILON / 2.0;

/// A piecewise-constant distribution over the unit square from a `width × height` grid of
/// weights (row-major, row 0 at `v` in [0, 1/height)), sampled as rows by their total weight
/// and then a cell within the row.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution2D {
    width: usize,
    height: usize,
    /// One distribution over the cells of each row; `None` for a row of zero weight (never
    /// chosen).
    rows: Vec<Option<Distribution1D>>,
    /// The distribution over rows, by their total weight.
    marginal: Distribution1D,
}

impl Distribution2D {
    /// The distribution of a grid of weights, `width` cells a row (non-negative, finite, not
    /// all zero).
    pub fn new(weights: &[f32], width: usize, height: usize) -> Result<Self, DistributionError> {
        if width == 0 || height == 0 {
            return Err(DistributionError::Empty);
        }
        if weights.len() != width * height {
            return Err(DistributionError::Shape {
                found: weights.len(),
                width,
                height,
            });
        }
        let mut rows = Vec::with_capacity(height);
        let mut totals = Vec::with_capacity(height);
        for (r, row) in weights.chunks_exact(width).enumerate() {
            match Distribution1D::new(row) {
                Ok(d) => {
                    totals.push(d.sum() as f32);
                    rows.push(Some(d));
                }
                Err(DistributionError::Zero) => {
                    totals.push(0.0);
                    rows.push(None);
                }
                Err(DistributionError::BadWeight { index }) => {
                    return Err(DistributionError::BadWeight {
                        index: r * width + index,
                    });
                }
                Err(e) => return Err(e),
            }
        }
        let marginal = Distribution1D::new(&totals)?;
        Ok(Self {
            width,
            height,
            rows,
            marginal,
        })
    }

    /// Cells in a row.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.height
    }

    /// A point of the unit square from the density, from two uniform numbers: returns the
    /// point `(u, v)` (u along a row, v across rows) and its density.
    #[inline]
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (v, pdf_v, row) = self.marginal.sample_continuous(u.y);
        let d = self.rows[row]
            .as_ref()
            .expect("the marginal never picks a row of zero weight");
        let (x, pdf_u, _) = d.sample_continuous(u.x);
        (Vec2::new(x, v), pdf_v * pdf_u)
    }

    /// The density at `p` in the unit square (0 outside).
    #[inline]
    pub fn pdf(&self, p: Vec2) -> f32 {
        let row = self.marginal.pdf(p.y);
        if row == 0.0 {
            return 0.0;
        }
        let r = ((p.y * self.height as f32) as usize).min(self.height - 1);
        self.rows[r].as_ref().map_or(0.0, |d| row * d.pdf(p.x))
    }

    /// The density on cell `(x, y)`.
    pub fn pdf_cell(&self, x: usize, y: usize) -> f32 {
        self.pdf(Vec2::new(
            (x as f32 + 0.5) / self.width as f32,
            (y as f32 + 0.5) / self.height as f32,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampling::chi2;
    use crate::sampling::{Rng, hammersley};
    use std::f32::consts::PI;

    #[test]
    fn discrete_sampling_matches_the_weights() {
        let w = [1.0, 0.0, 3.0, 0.5, 0.0, 5.5];
        let d = Distribution1D::new(&w).unwrap();
        let n = 200_000;
        let mut counts = vec![0.0; w.len()];
        for i in 0..n {
            let u = Rng::for_item(1, 0, i).next_f32();
            let (k, p, rest) = d.sample_discrete(u);
            assert!((0.0..1.0).contains(&rest));
            assert_eq!(p, d.pmf(k));
            counts[k] += 1.0;
        }
        // Cells of zero weight are never picked.
        assert_eq!((counts[1], counts[4]), (0.0, 0.0));
        let expected: Vec<f64> = w.iter().map(|x| f64::from(*x) / 10.0 * n as f64).collect();
        chi2::assert_fits(&counts, &expected, "discrete");
        let total: f32 = (0..w.len()).map(|i| d.pmf(i)).sum();
        assert!((total - 1.0).abs() < 1e-6);
    }

    #[test]
    fn continuous_density_integrates_to_one_and_fits_its_samples() {
        let w: Vec<f32> = (0..37).map(|i| ((i * 7919) % 13) as f32).collect();
        let d = Distribution1D::new(&w).unwrap();
        // The density integrates to 1 (midpoint rule, exact for a step function on its cells).
        let n = w.len() * 8;
        let integral: f64 = (0..n)
            .map(|i| f64::from(d.pdf((i as f32 + 0.5) / n as f32)))
            .sum::<f64>()
            / n as f64;
        assert!((integral - 1.0).abs() < 1e-5, "{integral}");
        assert!((d.integral() - w.iter().sum::<f32>() / 37.0).abs() < 1e-5);
        // Histogram on bins finer than the cells (and not aligned with them).
        let bins = 101;
        let samples = 300_000u32;
        let mut counts = vec![0.0; bins];
        for i in 0..samples {
            let (u, _) = hammersley(i, samples, (0.37, 0.0));
            let (x, pdf, cell) = d.sample_continuous(u);
            assert!((0.0..1.0).contains(&x));
            assert_eq!(pdf, d.pdf(x), "density reported at {x}");
            assert_eq!(cell, (x * 37.0) as usize);
            counts[((x * bins as f32) as usize).min(bins - 1)] += 1.0;
        }
        let expected = chi2::expected_1d(bins, samples as f64, |x| f64::from(d.pdf(x as f32)));
        chi2::assert_fits(&counts, &expected, "continuous");
    }

    #[test]
    fn two_dimensional_samples_fit_the_density() {
        // A small "environment map": weights with empty rows and cells, and a hot spot.
        let (w, h) = (12, 7);
        let mut weights: Vec<f32> = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                (1.0 + ((x * 3 + y * 5) % 7) as f32) * ((y as f32 + 0.5) / h as f32 * PI).sin()
            })
            .collect();
        for x in 0..w {
            weights[2 * w + x] = 0.0;
        }
        weights[5 * w + 3] = 40.0;
        let d = Distribution2D::new(&weights, w, h).unwrap();
        // Integrates to 1 over the square (midpoint rule on a grid that refines the cells:
        // exact for a step function).
        let n = 84;
        let mut integral = 0.0f64;
        for j in 0..n {
            for i in 0..n {
                let p = Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                integral += f64::from(d.pdf(p));
            }
        }
        integral /= (n * n) as f64;
        assert!((integral - 1.0).abs() < 1e-4, "{integral}");
        assert_eq!(d.pdf_cell(4, 2), 0.0);
        // Histogram on a grid finer than and offset from the cells.
        let (bx, by) = (25, 17);
        let samples = 400_000u64;
        let mut counts = vec![0.0; bx * by];
        for i in 0..samples {
            let mut rng = Rng::for_item(9, 0, i);
            let (p, pdf) = d.sample(Vec2::new(rng.next_f32(), rng.next_f32()));
            assert!(
                pdf > 0.0 && (pdf - d.pdf(p)).abs() <= 1e-5 * pdf,
                "{p} {pdf}"
            );
            let (cx, cy) = (
                ((p.x * bx as f32) as usize).min(bx - 1),
                ((p.y * by as f32) as usize).min(by - 1),
            );
            counts[cy * bx + cx] += 1.0;
        }
        let expected = chi2::expected_2d(bx, by, samples as f64, |u, v| {
            f64::from(d.pdf(Vec2::new(u as f32, v as f32)))
        });
        chi2::assert_fits(&counts, &expected, "2D");
    }

    #[test]
    fn bad_weights_are_refused() {
        assert_eq!(Distribution1D::new(&[]), Err(DistributionError::Empty));
        assert_eq!(
            Distribution1D::new(&[0.0, 0.0]),
            Err(DistributionError::Zero)
        );
        assert_eq!(
            Distribution1D::new(&[1.0, -1.0]),
            Err(DistributionError::BadWeight { index: 1 })
        );
        assert_eq!(
            Distribution2D::new(&[1.0, 1.0, f32::NAN, 1.0], 2, 2),
            Err(DistributionError::BadWeight { index: 2 })
        );
        assert!(matches!(
            Distribution2D::new(&[1.0; 5], 2, 2),
            Err(DistributionError::Shape { .. })
        ));
    }

    #[test]
    fn extreme_uniform_numbers_stay_in_range() {
        let d = Distribution1D::new(&[0.0, 1.0, 0.0, 2.0, 0.0]).unwrap();
        for u in [0.0, f32::EPSILON, 0.5, ONE_BELOW] {
            let (i, p, rest) = d.sample_discrete(u);
            assert!(p > 0.0 && (0.0..1.0).contains(&rest), "{u}: {i} {p} {rest}");
            let (x, pdf, _) = d.sample_continuous(u);
            assert!((0.0..1.0).contains(&x) && pdf > 0.0, "{u}: {x} {pdf}");
        }
    }
}
