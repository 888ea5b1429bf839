//! Reflection and refraction directions and Fresnel equations.

use crate::color::Rgb;
use crate::geometry::Vec3;

/// Mirror reflection of the incident direction `d` (pointing at the surface) about the unit
/// normal `n` (either side): `d - 2 (d·n) n`. Equivalent to the seed's `R = 2(N·L)N − L` with
/// `L = -d`.
#[inline]
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    d - n * (2.0 * d.dot(n))
}

/// Refraction of the unit incident direction `d` through a surface with unit normal `n`, going
/// from index `n1` into index `n2` (Snell: `n1 sin θ1 = n2 sin θ2`). `n` may face either way.
/// `None` means total internal reflection.
#[inline]
pub fn refract(d: Vec3, n: Vec3, n1: f32, n2: f32) -> Option<Vec3> {
    // Orient the normal against the incident direction.
    let (n, cos_i) = {
        let c = -d.dot(n);
        if c >= 0.0 { (n, c) } else { (-n, -c) }
    };
    let eta = n1 / n2;
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i).max(0.0);
    if sin2_t > 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some((d * eta + n * (eta * cos_i - cos_t)).normalize())
}

/// Unpolarised Fresnel reflectance of a dielectric interface, for light arriving from the side
/// of index `n1` at `cos_i = |cos θ_i|` onto index `n2`. 1 under total internal reflection.
pub fn fresnel_dielectric(cos_i: f32, n1: f32, n2: f32) -> f32 {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let eta = n1 / n2;
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
    let rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t);
    0.5 * (rs * rs + rp * rp)
}

/// Unpolarised Fresnel reflectance of a conductor of complex relative index `η + ik` (per
/// channel) at `cos_i = cos θ_i` (Mitsuba 3's `fresnel_conductor`, exact).
pub fn fresnel_conductor(cos_i: f32, eta: Rgb, k: Rgb) -> Rgb {
    let cos_i = cos_i.clamp(0.0, 1.0);
    let channel = |eta: f32, k: f32| {
        let cos2 = cos_i * cos_i;
        let sin2 = 1.0 - cos2;
        let sin4 = sin2 * sin2;
        let temp = eta * eta - k * k - sin2;
        let a2_plus_b2 = (temp * temp + 4.0 * k * k * eta * eta).max(0.0).sqrt();
        let a = (0.5 * (a2_plus_b2 + temp)).max(0.0).sqrt();
        let term1 = a2_plus_b2 + cos2;
        let term2 = 2.0 * cos_i * a;
        let rs = (term1 - term2) / (term1 + term2);
        let term3 = a2_plus_b2 * cos2 + sin4;
        let term4 = term2 * sin2;
        let rp = rs * (term3 - term4) / (term3 + term4);
        0.5 * (rs + rp)
    };
    Rgb::new(
        channel(eta.x, k.x),
        channel(eta.y, k.y),
        channel(eta.z, k.z),
    )
}

/// Mitsuba's named indices of refraction (`include/mitsuba/render/ior.h`), matched without
/// regard to case.
pub const NAMED_IORS: &[(&str, f32)] = &[
    ("vacuum", 1.0),
    ("helium", 1.000036),
    ("hydrogen", 1.000132),
    ("air", 1.000277),
    ("carbon dioxide", 1.00045),
    ("water", 1.3330),
    ("acetone", 1.36),
    ("ethanol", 1.361),
    ("carbon tetrachloride", 1.461),
    ("glycerol", 1.4729),
    ("benzene", 1.501),
    ("silicone oil", 1.52045),
    ("bromine", 1.661),
    ("water ice", 1.31),
    ("fused quartz", 1.458),
    ("pyrex", 1.470),
    ("acrylic glass", 1.49),
    ("polypropylene", 1.49),
    ("bk7", 1.5046),
    ("sodium chloride", 1.544),
    ("amber", 1.55),
    ("pet", 1.5750),
    ("diamond", 2.419),
];

#[cfg(test)]
mod tests {
    use super::*;

    fn dir_from_angle(theta_deg: f32) -> Vec3 {
        let t = theta_deg.to_radians();
        // Incident direction pointing down onto the plane y = 0, in the xy plane.
        Vec3::new(t.sin(), -t.cos(), 0.0)
    }

    #[test]
    fn reflection_mirrors_the_angle_and_keeps_the_tangent() {
        for theta in [0.0f32, 10.0, 45.0, 80.0] {
            let d = dir_from_angle(theta);
            let r = reflect(d, Vec3::Y);
            assert!((r.x - d.x).abs() < 1e-6);
            assert!((r.y + d.y).abs() < 1e-6);
            // Either normal orientation gives the same result.
            assert!((reflect(d, -Vec3::Y) - r).length() < 1e-6);
        }
    }

    #[test]
    fn refraction_obeys_snell_law() {
        for theta in [0.0f32, 15.0, 30.0, 60.0, 85.0] {
            for (n1, n2) in [(1.0f32, 1.5f32), (1.0, 1.25), (1.33, 1.0)] {
                let d = dir_from_angle(theta);
                let Some(t) = refract(d, Vec3::Y, n1, n2) else {
                    let critical = (n2 / n1).asin().to_degrees();
                    assert!(n1 > n2 && theta > critical);
                    continue;
                };
                let sin_i = d.x;
                let sin_t = t.x;
                assert!(
                    (n1 * sin_i - n2 * sin_t).abs() < 1e-5,
                    "θ {theta}, {n1}->{n2}"
                );
                assert!(t.y < 0.0, "stays on the far side");
                assert!((t.length() - 1.0).abs() < 1e-5);
            }
        }
    }

    #[test]
    fn refraction_at_80_degrees_matches_mitsuba_oracle() {
        let d = dir_from_angle(80.0);
        let t = refract(d, Vec3::Y, 1.0, 1.5).unwrap();
        let angle = (t.x as f64).asin().to_degrees();
        assert!((angle - 41.036_410_525_203_35).abs() < 1e-4, "{angle}");
    }

    #[test]
    fn total_internal_reflection_beyond_the_critical_angle() {
        let critical = (1.0f32 / 1.5).asin().to_degrees();
        assert!(refract(dir_from_angle(critical - 0.5), Vec3::Y, 1.5, 1.0).is_some());
        assert!(refract(dir_from_angle(critical + 0.5), Vec3::Y, 1.5, 1.0).is_none());
        assert_eq!(
            fresnel_dielectric((critical + 0.5).to_radians().cos(), 1.5, 1.0),
            1.0
        );
    }

    #[test]
    fn equal_indices_leave_the_direction_unchanged() {
        for theta in [0.0f32, 33.0, 89.0] {
            let d = dir_from_angle(theta);
            let t = refract(d, Vec3::Y, 1.4, 1.4).unwrap();
            assert!((t - d).length() < 1e-6);
        }
    }

    #[test]
    fn fresnel_at_normal_incidence_is_the_closed_form() {
        let r = fresnel_dielectric(1.0, 1.0, 1.5);
        assert!((r - 0.04).abs() < 1e-6);
        // Reciprocity at normal incidence.
        assert!((fresnel_dielectric(1.0, 1.5, 1.0) - 0.04).abs() < 1e-6);
        // Grazing incidence reflects everything.
        assert!((fresnel_dielectric(0.0, 1.0, 1.5) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn conductor_fresnel_reduces_to_the_closed_forms() {
        // Normal incidence: ((η − 1)² + k²) / ((η + 1)² + k²).
        let (eta, k) = (Rgb::new(0.2, 1.1, 2.5), Rgb::new(3.0, 2.0, 0.5));
        let r = fresnel_conductor(1.0, eta, k);
        for c in 0..3 {
            let (n, kk) = (eta[c], k[c]);
            let want = ((n - 1.0).powi(2) + kk * kk) / ((n + 1.0).powi(2) + kk * kk);
            assert!((r[c] - want).abs() < 1e-5, "{c}: {} vs {want}", r[c]);
        }
        // Without absorption it is the dielectric's, at every angle.
        for cos in [1.0f32, 0.8, 0.5, 0.2, 0.05] {
            let r = fresnel_conductor(cos, Rgb::splat(1.5), Rgb::ZERO);
            let d = fresnel_dielectric(cos, 1.0, 1.5);
            assert!((r.x - d).abs() < 1e-5, "cos {cos}: {} vs {d}", r.x);
        }
        // Grazing incidence reflects everything.
        assert!(
            (fresnel_conductor(0.0, eta, k) - Rgb::ONE)
                .abs()
                .max_element()
                < 1e-5
        );
    }
}
