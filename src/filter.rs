//! Pixel reconstruction filters: the weight a sample at offset `(dx, dy)` (in pixels) from a
//! pixel's centre gives that pixel, as Mitsuba 3's `rfilter` plugins define them.
//!
//! Every filter is separable, `eval(dx, dy) = f(dx) · f(dy)`, and zero outside `radius()`. The
//! film divides each pixel's weighted sum by the sum of the weights, so a filter's overall
//! scale does not matter; its shape does (a Gaussian blurs more than a box, Mitchell and
//! Lanczos sharpen with negative lobes).

use std::f32::consts::PI;

/// A reconstruction filter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Filter {
    /// Equal weight within half a pixel (Mitsuba's `box`, radius 0.5): each sample counts for
    /// the pixel it falls in. Caustic's default.
    #[default]
    Box,
    /// A triangle, `1 − |x|/radius` (Mitsuba's `tent`, radius 1).
    Tent {
        /// Support radius in pixels.
        radius: f32,
    },
    /// A Gaussian of standard deviation `stddev`, cut at 4σ and shifted down to reach 0 there
    /// (Mitsuba's `gaussian`, σ = 0.5: Mitsuba's default filter).
    Gaussian {
        /// Standard deviation in pixels.
        stddev: f32,
    },
    /// The cubic of Mitchell and Netravali with parameters `b` and `c`, radius 2 (Mitsuba's
    /// `mitchell`, B = C = 1/3; `catmullrom` is B = 0, C = 1/2).
    Mitchell {
        /// The B parameter.
        b: f32,
        /// The C parameter.
        c: f32,
    },
    /// A sinc windowed by a wider sinc, `sinc(x) sinc(x / lobes)` for `|x| < lobes` (Mitsuba's
    /// `lanczos`, 3 lobes).
    Lanczos {
        /// Lobes on each side; also the radius in pixels.
        lobes: u32,
    },
}

impl Filter {
    /// The plugin names of Mitsuba's filters, each of which [`Self::mitsuba_default`] knows.
    pub const MITSUBA_NAMES: [&str; 6] = [
        "box",
        "tent",
        "gaussian",
        "mitchell",
        "catmullrom",
        "lanczos",
    ];

    /// Mitsuba's defaults of each filter, by its plugin name.
    pub fn mitsuba_default(name: &str) -> Option<Filter> {
        Some(match name {
            "box" => Filter::Box,
            "tent" => Filter::Tent { radius: 1.0 },
            "gaussian" => Filter::Gaussian { stddev: 0.5 },
            "mitchell" => Filter::Mitchell {
                b: 1.0 / 3.0,
                c: 1.0 / 3.0,
            },
            "catmullrom" => Filter::Mitchell { b: 0.0, c: 0.5 },
            "lanczos" => Filter::Lanczos { lobes: 3 },
            _ => return None,
        })
    }

    /// Half the width of the filter's support, in pixels: `eval` is zero beyond it.
    pub fn radius(&self) -> f32 {
        match *self {
            Filter::Box => 0.5,
            Filter::Tent { radius } => radius,
            Filter::Gaussian { stddev } => 4.0 * stddev,
            Filter::Mitchell { .. } => 2.0,
            Filter::Lanczos { lobes } => lobes as f32,
        }
    }

    /// The weight of a sample at offset `(dx, dy)` pixels from a pixel's centre.
    #[inline]
    pub fn eval(&self, dx: f32, dy: f32) -> f32 {
        self.eval_1d(dx) * self.eval_1d(dy)
    }

    /// The filter along one axis.
    pub fn eval_1d(&self, x: f32) -> f32 {
        let x = x.abs();
        if x > self.radius() {
            return 0.0;
        }
        match *self {
            Filter::Box => 1.0,
            Filter::Tent { radius } => (1.0 - x / radius).max(0.0),
            Filter::Gaussian { stddev } => {
                let alpha = -1.0 / (2.0 * stddev * stddev);
                let cut = (alpha * (4.0 * stddev).powi(2)).exp();
                ((alpha * x * x).exp() - cut).max(0.0)
            }
            Filter::Mitchell { b, c } => {
                let (x2, x3) = (x * x, x * x * x);
                let v = if x < 1.0 {
                    (12.0 - 9.0 * b - 6.0 * c) * x3
                        + (-18.0 + 12.0 * b + 6.0 * c) * x2
                        + (6.0 - 2.0 * b)
                } else {
                    (-b - 6.0 * c) * x3
                        + (6.0 * b + 30.0 * c) * x2
                        + (-12.0 * b - 48.0 * c) * x
                        + (8.0 * b + 24.0 * c)
                };
                v / 6.0
            }
            Filter::Lanczos { lobes } => {
                let sinc = |t: f32| {
                    if t < 1e-5 {
                        1.0
                    } else {
                        (PI * t).sin() / (PI * t)
                    }
                };
                sinc(x) * sinc(x / lobes as f32)
            }
        }
    }
}

/// Bins of the table a [`FilterSampler`] draws offsets from, over the filter's diameter.
const SAMPLER_BINS: usize = 256;

/// Filter importance sampling (pbrt-v4's): a camera sample's offset from its pixel's centre is
/// drawn with density proportional to `|f|` along each axis, and the sample carries the weight
/// `f / (pdf · ∫f)` per axis — exactly 1 where `f` is positive and the table is exact, ±(∫|f| /
/// ∫f) through negative lobes. The mean of `weight · L` over a pixel's samples then estimates
/// `∫ f L / ∫ f`, what a film that splats every sample with the filter converges to, without
/// splatting: each pixel stays its own samples' business, so passes and threads never share a
/// pixel, and a pass of one sample per pixel is already an unbiased filtered estimate.
#[derive(Clone, Debug)]
pub struct FilterSampler {
    filter: Filter,
    radius: f32,
    /// Cumulative `|f|` over the bins, normalised to end at 1.
    cdf: Vec<f32>,
    /// `∫f` along one axis.
    integral: f32,
}

impl FilterSampler {
    /// Tabulates `filter`.
    pub fn new(filter: Filter) -> Self {
        let radius = filter.radius();
        let width = 2.0 * radius / SAMPLER_BINS as f32;
        // Each bin's |f| by a fine midpoint rule, so the table's mass is the filter's.
        let mut mass = vec![0.0f64; SAMPLER_BINS];
        let mut integral = 0.0f64;
        const SUB: usize = 16;
        for (i, m) in mass.iter_mut().enumerate() {
            for j in 0..SUB {
                let x = -radius + width * (i as f32 + (j as f32 + 0.5) / SUB as f32);
                let f = f64::from(filter.eval_1d(x)) * f64::from(width) / SUB as f64;
                *m += f.abs();
                integral += f;
            }
        }
        let total: f64 = mass.iter().sum();
        let mut running = 0.0;
        let cdf = mass
            .iter()
            .map(|m| {
                running += m;
                (running / total) as f32
            })
            .collect();
        Self {
            filter,
            radius,
            cdf,
            integral: integral as f32,
        }
    }

    /// Whether offsets are uniform over the pixel with weight 1 (the box filter).
    pub fn is_box(&self) -> bool {
        self.filter == Filter::Box
    }

    /// An offset along one axis from a uniform number, with its weight.
    #[inline]
    fn sample_1d(&self, u: f32) -> (f32, f32) {
        let bin = self.cdf.partition_point(|&c| c <= u).min(SAMPLER_BINS - 1);
        let start = if bin == 0 { 0.0 } else { self.cdf[bin - 1] };
        let mass = self.cdf[bin] - start;
        let within = if mass > 0.0 {
            ((u - start) / mass).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let width = 2.0 * self.radius / SAMPLER_BINS as f32;
        let x = -self.radius + width * (bin as f32 + within);
        // The table's density at x: the bin's share of the mass over its width.
        let pdf = mass / width;
        let f = self.filter.eval_1d(x);
        if pdf <= 0.0 || self.integral == 0.0 {
            return (x, 0.0);
        }
        (x, f / (pdf * self.integral))
    }

    /// How far from a pixel's centre, in pixels, the filter reaches.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// The weight with which a value at the offset `(dx, dy)` from a pixel's centre counts
    /// in that pixel when it is splatted rather than sampled (light tracing): the normalised
    /// filter `f(dx) f(dy) / (∫f)²`, so that splatting estimates what the pixel's samples do.
    #[inline]
    pub fn splat_weight(&self, dx: f32, dy: f32) -> f32 {
        if self.is_box() {
            return if dx.abs() <= 0.5 && dy.abs() <= 0.5 {
                1.0
            } else {
                0.0
            };
        }
        if self.integral == 0.0 || dx.abs() > self.radius || dy.abs() > self.radius {
            return 0.0;
        }
        self.filter.eval_1d(dx) * self.filter.eval_1d(dy) / (self.integral * self.integral)
    }

    /// An offset `(dx, dy)` in pixels from two uniform numbers, with the sample's weight.
    #[inline]
    pub fn sample(&self, u: f32, v: f32) -> (f32, f32, f32) {
        if self.is_box() {
            return (u - 0.5, v - 0.5, 1.0);
        }
        let (dx, wx) = self.sample_1d(u);
        let (dy, wy) = self.sample_1d(v);
        (dx, dy, wx * wy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: [&str; 6] = Filter::MITSUBA_NAMES;

    /// ∫ f over the support, by the midpoint rule.
    fn integral(f: &Filter) -> f64 {
        let r = f.radius() as f64;
        let n = 20_000;
        let h = 2.0 * r / n as f64;
        (0..n)
            .map(|i| f.eval_1d((-r + (i as f64 + 0.5) * h) as f32) as f64 * h)
            .sum()
    }

    #[test]
    fn mitsubas_defaults_and_radii() {
        let radii: Vec<f32> = ALL
            .iter()
            .map(|n| Filter::mitsuba_default(n).unwrap().radius())
            .collect();
        assert_eq!(radii, [0.5, 1.0, 2.0, 2.0, 2.0, 3.0]);
        assert_eq!(Filter::mitsuba_default("bilinear"), None);
        assert_eq!(Filter::default(), Filter::Box);
    }

    #[test]
    fn every_filter_is_zero_outside_its_support_and_peaks_at_the_centre() {
        for name in ALL {
            let f = Filter::mitsuba_default(name).unwrap();
            let r = f.radius();
            for x in [r * 1.0001, r + 0.5, 10.0 * r] {
                assert_eq!(f.eval_1d(x), 0.0, "{name} at {x}");
                assert_eq!(f.eval(x, 0.0), 0.0, "{name} at {x}");
                assert_eq!(f.eval(0.0, -x), 0.0, "{name} at {x}");
            }
            let peak = f.eval(0.0, 0.0);
            assert!(peak > 0.0);
            for i in 1..50 {
                let x = r * i as f32 / 50.0;
                assert!(f.eval(x, 0.0) <= peak, "{name} at {x}");
                assert_eq!(f.eval_1d(x), f.eval_1d(-x), "{name} is symmetric");
            }
            // Continuous at the edge of the support (no step where the weight is cut), but
            // for the box, whose step is its definition.
            if name != "box" {
                assert!(f.eval_1d(r * 0.9999).abs() < 2e-3, "{name}");
            }
        }
    }

    #[test]
    fn integrals_are_the_analytic_ones() {
        let close = |f: Filter, expected: f64| {
            let i = integral(&f);
            assert!((i - expected).abs() < 1e-4, "{f:?}: {i} vs {expected}");
        };
        close(Filter::Box, 1.0);
        close(Filter::Tent { radius: 1.0 }, 1.0);
        close(Filter::Tent { radius: 2.5 }, 2.5);
        // The Mitchell–Netravali cubics integrate to 1 for every B and C.
        close(Filter::mitsuba_default("mitchell").unwrap(), 1.0);
        close(Filter::mitsuba_default("catmullrom").unwrap(), 1.0);
        close(Filter::Mitchell { b: 1.0, c: 0.0 }, 1.0);
        // Gaussian: σ√(2π) erf(4/√2) less the cut's rectangle, 2 · 4σ · e^(−8).
        let s = 0.5f64;
        let erf_4_over_sqrt2 = 0.999_936_657_516_334_3;
        close(
            Filter::Gaussian { stddev: 0.5 },
            s * (2.0 * std::f64::consts::PI).sqrt() * erf_4_over_sqrt2 - 8.0 * s * (-8.0f64).exp(),
        );
        // Lanczos: close to 1, with negative lobes.
        let l = Filter::mitsuba_default("lanczos").unwrap();
        assert!((integral(&l) - 1.0).abs() < 0.02);
        assert!(l.eval_1d(1.5) < 0.0);
        // Catmull–Rom interpolates: 1 at the centre, 0 at the neighbours.
        let cr = Filter::mitsuba_default("catmullrom").unwrap();
        assert!((cr.eval_1d(0.0) - 1.0).abs() < 1e-6 && cr.eval_1d(1.0).abs() < 1e-6);
    }

    #[test]
    fn importance_sampling_integrates_against_the_filter() {
        // E[w · g(x)] = ∫ f g / ∫ f for a test function g, for every filter.
        for name in ALL {
            let f = Filter::mitsuba_default(name).unwrap();
            let sampler = FilterSampler::new(f);
            let g = |x: f32| 1.0 + 0.5 * x + 0.3 * x * x;
            let n = 200_000;
            let mut estimate = 0.0f64;
            for i in 0..n {
                let u = (i as f32 + 0.5) / n as f32;
                let (x, w) = sampler.sample_1d(u);
                assert!(x.abs() <= f.radius() + 1e-4, "{name}: {x}");
                estimate += f64::from(w * g(x));
            }
            estimate /= n as f64;
            let r = f.radius() as f64;
            let steps = 100_000;
            let h = 2.0 * r / steps as f64;
            let (mut num, mut den) = (0.0, 0.0);
            for i in 0..steps {
                let x = (-r + (i as f64 + 0.5) * h) as f32;
                num += f64::from(f.eval_1d(x) * g(x)) * h;
                den += f64::from(f.eval_1d(x)) * h;
            }
            let want = num / den;
            assert!(
                (estimate - want).abs() < 2e-3 * want,
                "{name}: {estimate} vs {want}"
            );
        }
        // The box filter keeps the plain uniform offsets.
        let b = FilterSampler::new(Filter::Box);
        assert_eq!(b.sample(0.25, 0.75), (-0.25, 0.25, 1.0));
    }
}
