//! RGB to smooth spectra, after Jakob & Hanika 2019 ("A Low-Dimensional Function Space for
//! Efficient Spectral Upsampling"), which Mitsuba 3's spectral variants use: a reflectance is
//! `s(λ) = S(c₀ t² + c₁ t + c₂)` with `t = (λ − 360) / 470` and the sigmoid
//! `S(x) = ½ + x / (2 √(1 + x²))`, its three coefficients chosen so that the spectrum under D65,
//! seen by the CIE 1931 observer, is the linear sRGB colour asked for. Such spectra are smooth,
//! bounded by [0, 1], and flat for greys.
//!
//! **Where the coefficients come from.** The `rgb2spec` crate (a port of the paper's code) ships
//! no table: it fits the paper's full 3 × 64³ table (786 432 Gauss–Newton fits) at run time or
//! loads one from a file. caustic needs less, because it upsamples *homogeneously*: a colour
//! `c` becomes `max(c) · s_{c / max(c)}(λ)`, so only colours whose largest channel is one are
//! ever fitted, three faces of the cube ([`Table`]: 3 × 64² fits, warm-started from their
//! neighbours, about 0.1 s on first use in a release build), interpolated bilinearly. Being
//! homogeneous (`upsample(k c) = k upsample(c)`) is what lets a camera path upsample the RGB
//! weight of a scattering (`albedo × a scalar`) exactly as it would the albedo alone. The
//! fit integrates against this crate's own CIE 1931 and D65 tables ([`super::cie`], Mitsuba's),
//! so that a spectrum converted back ([`super::sampled::to_rgb`]) gives the colour it came
//! from, within 1 % over the sRGB gamut (tested). It differs from Mitsuba's table for colours
//! that are not at full brightness (Mitsuba fits `(0.5, 0.25, 0.1)` itself, caustic half of
//! `(1, 0.5, 0.2)`'s spectrum): both are smooth and both give the colour back.

use std::sync::OnceLock;

/// Grid points along each of a face's two axes.
const RESOLUTION: usize = 64;

/// Wavelength steps of the fit's quadrature, 2 nm.
const FIT_STEPS: usize = 236;

/// A smooth reflectance spectrum: the sigmoid of a quadratic in normalised wavelength.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SigmoidPolynomial {
    /// c₀, c₁, c₂ (of t², t, 1).
    pub coefficients: [f32; 3],
}

impl SigmoidPolynomial {
    /// A flat spectrum of one.
    pub const ONE: Self = Self {
        coefficients: [0.0, 0.0, f32::INFINITY],
    };

    /// The spectrum's value at `lambda` nm, in [0, 1].
    #[inline]
    pub fn at(&self, lambda: f32) -> f32 {
        let [c0, c1, c2] = self.coefficients;
        if c2.is_infinite() {
            return if c2 > 0.0 { 1.0 } else { 0.0 };
        }
        let t = (lambda - 360.0) * (1.0 / 470.0);
        sigmoid(c0 * t * t + c1 * t + c2)
    }
}

#[inline]
fn sigmoid(x: f32) -> f32 {
    if x.is_infinite() {
        return if x > 0.0 { 1.0 } else { 0.0 };
    }
    0.5 + x / (2.0 * (1.0 + x * x).sqrt())
}

/// The smooth spectrum of a colour whose largest channel is one (others in [0, 1]).
pub fn sigmoid_for(rgb: [f32; 3]) -> SigmoidPolynomial {
    if rgb[0] == rgb[1] && rgb[1] == rgb[2] {
        return SigmoidPolynomial::ONE;
    }
    table().lookup(rgb)
}

/// The fitted coefficients over the three faces of the RGB cube where one channel is one.
pub struct Table {
    /// `[face][j][i]`, face = the channel that is one, (i, j) the other two in channel order,
    /// each `index / (RESOLUTION − 1)`.
    coefficients: Vec<[f32; 3]>,
}

/// The table, fitted on first use.
pub fn table() -> &'static Table {
    static TABLE: OnceLock<Table> = OnceLock::new();
    TABLE.get_or_init(Table::fit)
}

impl Table {
    fn fit() -> Self {
        let weights = Quadrature::new();
        let n = RESOLUTION;
        let mut coefficients = vec![[0.0f32; 3]; 3 * n * n];
        for face in 0..3 {
            // Breadth first from the face's middle, each cell starting from the solution of
            // the neighbour that reached it: Gauss–Newton converges from nearby.
            let mut solution: Vec<Option<[f64; 3]>> = vec![None; n * n];
            let mut queue = std::collections::VecDeque::new();
            let start = (n / 2, n / 2);
            queue.push_back((start, [0.0f64; 3]));
            let mut seen = vec![false; n * n];
            seen[start.1 * n + start.0] = true;
            while let Some(((i, j), guess)) = queue.pop_front() {
                let target = face_colour(face, i, j);
                let c = weights.solve(target, guess);
                solution[j * n + i] = Some(c);
                for (di, dj) in [(1i32, 0i32), (-1, 0), (0, 1), (0, -1)] {
                    let (ni, nj) = (i as i32 + di, j as i32 + dj);
                    if ni < 0 || nj < 0 || ni >= n as i32 || nj >= n as i32 {
                        continue;
                    }
                    let k = nj as usize * n + ni as usize;
                    if !seen[k] {
                        seen[k] = true;
                        queue.push_back(((ni as usize, nj as usize), c));
                    }
                }
            }
            for (k, c) in solution.into_iter().enumerate() {
                let c = c.unwrap_or_default();
                coefficients[face * n * n + k] = c.map(|v| v as f32);
            }
        }
        Self { coefficients }
    }

    /// The interpolated coefficients for a colour whose largest channel is one.
    fn lookup(&self, rgb: [f32; 3]) -> SigmoidPolynomial {
        let face = if rgb[0] >= rgb[1] && rgb[0] >= rgb[2] {
            0
        } else if rgb[1] >= rgb[2] {
            1
        } else {
            2
        };
        let (a, b) = match face {
            0 => (rgb[1], rgb[2]),
            1 => (rgb[0], rgb[2]),
            _ => (rgb[0], rgb[1]),
        };
        let n = RESOLUTION;
        let scale = (n - 1) as f32;
        let (x, y) = (a.clamp(0.0, 1.0) * scale, b.clamp(0.0, 1.0) * scale);
        let (i, j) = ((x as usize).min(n - 2), (y as usize).min(n - 2));
        let (fx, fy) = (x - i as f32, y - j as f32);
        let at = |i: usize, j: usize| self.coefficients[face * n * n + j * n + i];
        let (c00, c10, c01, c11) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
        let mut c = [0.0f32; 3];
        for k in 0..3 {
            let bottom = c00[k] + (c10[k] - c00[k]) * fx;
            let top = c01[k] + (c11[k] - c01[k]) * fx;
            c[k] = bottom + (top - bottom) * fy;
        }
        SigmoidPolynomial { coefficients: c }
    }
}

/// The colour of grid cell (i, j) of `face`.
fn face_colour(face: usize, i: usize, j: usize) -> [f64; 3] {
    let s = (RESOLUTION - 1) as f64;
    let (a, b) = (i as f64 / s, j as f64 / s);
    match face {
        0 => [1.0, a, b],
        1 => [a, 1.0, b],
        _ => [a, b, 1.0],
    }
}

/// The fit's quadrature: at each wavelength step, its normalised position and the weights
/// that turn a reflectance there into linear sRGB under D65.
struct Quadrature {
    t: Vec<f64>,
    rgb: Vec<[f64; 3]>,
}

impl Quadrature {
    fn new() -> Self {
        let (lo, hi) = (super::cie::MIN, super::cie::MAX);
        let dl = (hi - lo) / FIT_STEPS as f64;
        let mut t = Vec::with_capacity(FIT_STEPS);
        let mut rgb = Vec::with_capacity(FIT_STEPS);
        for k in 0..FIT_STEPS {
            let lambda = lo + (k as f64 + 0.5) * dl;
            let bar = super::xyz_bar(lambda);
            let w = super::d65(lambda) * dl * super::cie::Y_NORMALIZATION;
            t.push((lambda - lo) / (hi - lo));
            rgb.push(super::xyz_to_srgb(bar.map(|c| c * w)));
        }
        Self { t, rgb }
    }

    /// The colour of the sigmoid polynomial `c` and its derivatives by the coefficients.
    fn colour(&self, c: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
        let mut out = [0.0; 3];
        let mut jac = [[0.0; 3]; 3];
        for (t, w) in self.t.iter().zip(&self.rgb) {
            let x = c[0] * t * t + c[1] * t + c[2];
            let root = (1.0 + x * x).sqrt();
            let s = 0.5 + x / (2.0 * root);
            let ds = 1.0 / (2.0 * root * root * root);
            let dx = [t * t, *t, 1.0];
            for ch in 0..3 {
                out[ch] += w[ch] * s;
                for k in 0..3 {
                    jac[ch][k] += w[ch] * ds * dx[k];
                }
            }
        }
        (out, jac)
    }

    /// Gauss–Newton (with step halving) from `guess` to the coefficients of `target`.
    fn solve(&self, target: [f64; 3], guess: [f64; 3]) -> [f64; 3] {
        let mut c = guess;
        let residual =
            |rgb: [f64; 3]| -> f64 { (0..3).map(|k| (rgb[k] - target[k]).powi(2)).sum::<f64>() };
        let (mut rgb, mut jac) = self.colour(c);
        let mut r = residual(rgb);
        for _ in 0..60 {
            if r < 1e-14 {
                break;
            }
            let diff = [rgb[0] - target[0], rgb[1] - target[1], rgb[2] - target[2]];
            let Some(step) = solve3(jac, diff) else {
                break;
            };
            let mut scale = 1.0;
            let mut improved = false;
            for _ in 0..12 {
                let trial = [
                    c[0] - scale * step[0],
                    c[1] - scale * step[1],
                    c[2] - scale * step[2],
                ];
                let (t_rgb, t_jac) = self.colour(trial);
                let t_r = residual(t_rgb);
                if t_r < r {
                    (c, rgb, jac, r) = (trial, t_rgb, t_jac, t_r);
                    improved = true;
                    break;
                }
                scale *= 0.5;
            }
            if !improved {
                break;
            }
        }
        c
    }
}

/// Solves `a x = b` for a 3 × 3 matrix by Cramer's rule; `None` if it is singular.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    if d.abs() < 1e-300 || !d.is_finite() {
        return None;
    }
    let mut x = [0.0; 3];
    for (col, xi) in x.iter_mut().enumerate() {
        let mut m = a;
        for row in 0..3 {
            m[row][col] = b[row];
        }
        *xi = det(m) / d;
    }
    Some(x)
}
