//! Fresnel equations and the reflection / refraction of a direction about a microfacet normal,
//! in the form every microfacet BSDF here needs them: the relative index `eta = η_inside /
//! η_outside` of the whole interface, and a cosine whose sign says from which side the light
//! comes (Mitsuba 3's `fresnel.h`), so that one call serves both sides.

use crate::geometry::Vec3;

/// The unpolarised Fresnel reflectance of a dielectric interface for light arriving at
/// `cos_theta_i` to the interface normal (positive: from the outside), where `eta` is the index
/// of the inside over the outside.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FresnelDielectric {
    /// The reflectance, 1 under total internal reflection.
    pub reflectance: f32,
    /// The cosine of the refracted direction, with the sign of the side it goes to (so the
    /// opposite sign of `cos_theta_i`); 0 under total internal reflection.
    pub cos_theta_t: f32,
    /// `η_t / η_i`: the index on the far side over the index on the near side.
    pub eta_it: f32,
    /// `η_i / η_t`, its inverse.
    pub eta_ti: f32,
}

/// Fresnel reflectance at `cos_theta_i` for the relative index `eta` (see
/// [`FresnelDielectric`]). An index-matched interface (`eta = 1`) reflects nothing; light at
/// exactly grazing incidence is reflected entirely.
#[inline]
pub fn fresnel(cos_theta_i: f32, eta: f32) -> FresnelDielectric {
    let outside = cos_theta_i >= 0.0;
    let (eta_it, eta_ti) = if outside {
        (eta, 1.0 / eta)
    } else {
        (1.0 / eta, eta)
    };
    let cos_t_sqr = 1.0 - (1.0 - cos_theta_i * cos_theta_i) * eta_ti * eta_ti;
    let cos_i = cos_theta_i.abs();
    let cos_t = cos_t_sqr.max(0.0).sqrt();
    let reflectance = if eta == 1.0 {
        0.0
    } else if cos_i == 0.0 || cos_t_sqr <= 0.0 {
        1.0
    } else {
        let a_s = (cos_i - eta_it * cos_t) / (cos_i + eta_it * cos_t);
        let a_p = (cos_t - eta_it * cos_i) / (cos_t + eta_it * cos_i);
        0.5 * (a_s * a_s + a_p * a_p)
    };
    FresnelDielectric {
        reflectance,
        cos_theta_t: if cos_theta_i > 0.0 { -cos_t } else { cos_t },
        eta_it,
        eta_ti,
    }
}

/// The mirror image of `w` about the unit normal `m` (both pointing away from the surface).
#[inline]
pub fn reflect_about(w: Vec3, m: Vec3) -> Vec3 {
    m * (2.0 * w.dot(m)) - w
}

/// The refraction of `w` through the microfacet of normal `m`, given the signed refracted
/// cosine and `η_i / η_t` that [`fresnel`] returned for `w·m`.
#[inline]
pub fn refract_about(w: Vec3, m: Vec3, cos_theta_t: f32, eta_ti: f32) -> Vec3 {
    m * (w.dot(m) * eta_ti + cos_theta_t) - w * eta_ti
}

/// The hemispherical average of the Fresnel reflectance for light arriving diffusely onto an
/// interface of relative index `eta` (Mitsuba 3's `fresnel_diffuse_reflectance`, its fits by
/// Egan and Hilgeman 1973 for `eta < 1` and by d'Eon and Irving 2011 above): what the smooth
/// plastic's diffuse base keeps reflecting back inside.
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    let inv = 1.0 / eta;
    if eta < 1.0 {
        0.0636 * inv + eta * (eta * -1.4399 + 0.7099) + 0.6681
    } else {
        // Horner's scheme in 1/eta.
        let c = [0.919_317, -3.4793, 6.753_35, -7.809_89, 4.985_54, -1.368_81];
        c.iter().rev().fold(0.0, |acc, &k| acc * inv + k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optics::fresnel_dielectric;

    #[test]
    fn matches_the_two_index_form_from_both_sides() {
        for eta in [1.2f32, 1.5, 2.4] {
            for cos in [1.0f32, 0.8, 0.5, 0.2, 0.05] {
                let outside = fresnel(cos, eta);
                assert!(
                    (outside.reflectance - fresnel_dielectric(cos, 1.0, eta)).abs() < 1e-6,
                    "{eta} {cos}"
                );
                assert!(outside.cos_theta_t < 0.0);
                let inside = fresnel(-cos, eta);
                assert!(
                    (inside.reflectance - fresnel_dielectric(cos, eta, 1.0)).abs() < 1e-6,
                    "{eta} -{cos}"
                );
            }
        }
        // Normal incidence on glass: 4 %.
        assert!((fresnel(1.0, 1.5).reflectance - 0.04).abs() < 1e-6);
        // Index matched: nothing reflects.
        assert_eq!(fresnel(0.3, 1.0).reflectance, 0.0);
    }

    #[test]
    fn refraction_about_a_normal_obeys_snell_and_conserves_length() {
        let m = Vec3::new(0.3, -0.2, 0.93).normalize();
        let w = Vec3::new(-0.5, 0.4, 0.77).normalize();
        for eta in [1.5f32, 1.0 / 1.5] {
            let f = fresnel(w.dot(m), eta);
            if f.reflectance >= 1.0 {
                continue;
            }
            let t = refract_about(w, m, f.cos_theta_t, f.eta_ti);
            assert!((t.length() - 1.0).abs() < 1e-5);
            let sin_i = w.cross(m).length();
            let sin_t = t.cross(m).length();
            assert!((sin_i - f.eta_it * sin_t).abs() < 1e-5, "{eta}");
            assert!(t.dot(m) * w.dot(m) < 0.0, "crosses the facet");
        }
        let r = reflect_about(w, m);
        assert!((r.dot(m) - w.dot(m)).abs() < 1e-6);
        assert!((r.length() - 1.0).abs() < 1e-5);
    }

    #[test]
    fn diffuse_fresnel_reflectance_is_the_hemispherical_average() {
        // 2 ∫ F(cos) cos dcos over [0, 1], by the midpoint rule, against the fits (Mitsuba
        // quotes their relative errors: 0.1 % to 0.6 % for η up to 2).
        for eta in [1.33f32, 1.5, 1.9, 1.0 / 1.33, 1.0 / 1.5] {
            let n = 20_000;
            let mut sum = 0.0f64;
            for i in 0..n {
                let c = (i as f32 + 0.5) / n as f32;
                sum += f64::from(fresnel(c, eta).reflectance * c);
            }
            let exact = 2.0 * sum / n as f64;
            let fit = f64::from(fresnel_diffuse_reflectance(eta));
            assert!(
                (fit - exact).abs() <= 0.01 * exact,
                "η {eta}: fit {fit} vs {exact}"
            );
        }
    }
}
