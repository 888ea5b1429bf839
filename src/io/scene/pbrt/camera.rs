//! The rendering options: `Camera`, `Film`, `Sampler`, `PixelFilter`, `Integrator` (and the
//! accepted no-ops `Accelerator`, `ColorSpace "srgb"`), with pbrt-v4's defaults.

use super::params::{Params, unknown_type};
use super::state::{CameraKind, CameraSpec, Film, IntegratorSpec, Reader};
use super::transform::{apply_point, apply_vector};
use crate::camera::{Camera, Crop, Handedness, Projection};
use crate::filter::Filter;
use crate::geometry::shape::Shape;
use crate::geometry::{Aabb, Vec3};
use crate::io::scene::suggest::did_you_mean;
use crate::plugin::{Read, Site};
use crate::scene::{Integrator, RenderSettings};
use glam::Mat4;

/// The parameters of pbrt-v4's projective cameras (its `ProjectiveCamera`): the orthographic
/// camera's, and the perspective one's besides its `fov`.
const PROJECTIVE: &[&str] = &[
    "lensradius",
    "focaldistance",
    "frameaspectratio",
    "screenwindow",
    "shutteropen",
    "shutterclose",
];

/// pbrt-v4's integrators and what caustic renders each with.
const INTEGRATORS: &[&str] = &[
    "path",
    "volpath",
    "bdpt",
    "mlt",
    "sppm",
    "lightpath",
    "simplepath",
    "randomwalk",
    "simplevolpath",
    "ambientocclusion",
    "aov",
];

const SAMPLERS: &[&str] = &[
    "zsobol",
    "halton",
    "sobol",
    "paddedsobol",
    "pmj02bn",
    "stratified",
    "independent",
];

impl Reader {
    /// `Camera "type"` placed by `world_from_camera` (the inverse of the current transform).
    pub(super) fn camera(
        &mut self,
        ty: &str,
        at: &Site,
        p: &Params,
        world_from_camera: Mat4,
    ) -> Read<()> {
        if let Some(first) = &self.options.camera {
            return Err(at.problem(format!(
                "a second Camera (the first is at byte {}): caustic renders one view",
                first.at.offset
            )));
        }
        let projection = match ty {
            "perspective" => {
                p.check_known(&[&["fov"], PROJECTIVE].concat())?;
                let fov = p.angle("fov", 90.0)?;
                let lens_radius = p.float_in("lensradius", 0.0, |r| r >= 0.0, "at least 0")?;
                let focal_distance =
                    p.float_in("focaldistance", 1e6, |d| d > 0.0, "greater than 0")?;
                CameraKind::Perspective {
                    fov,
                    lens_radius,
                    focal_distance,
                }
            }
            "orthographic" => {
                p.check_known(PROJECTIVE)?;
                if let Some((r, at)) = p.float("lensradius")? {
                    if r != 0.0 {
                        return Err(at.problem(
                            "an orthographic camera with a lens (depth of field) is not \
                             supported: caustic's orthographic camera is a pinhole",
                        ));
                    }
                }
                p.float("focaldistance")?;
                CameraKind::Orthographic
            }
            "realistic" | "spherical" => {
                return Err(at.problem(format!(
                    "the camera \"{ty}\" is not supported: caustic has perspective (with a thin \
                     lens) and orthographic cameras"
                )));
            }
            other => {
                return Err(at.problem(format!(
                    "unknown camera \"{other}\"{}; pbrt-v4's are \"perspective\", \
                     \"orthographic\", \"realistic\", \"spherical\"",
                    did_you_mean(other, ["perspective", "orthographic"], "\"")
                )));
            }
        };
        for window in ["screenwindow", "frameaspectratio"] {
            if let Some(param) = p.get(window) {
                return Err(param.decl.problem(format!(
                    "`{window}` is not read: caustic's image spans the field of view on its \
                     shorter side, as pbrt's default does"
                )));
            }
        }
        for shutter in ["shutteropen", "shutterclose"] {
            // Without motion the shutter changes nothing.
            p.float(shutter)?;
        }
        p.finish()?;
        if !world_from_camera.is_finite() {
            return Err(at.problem("the camera transform is not invertible"));
        }
        self.options.camera = Some(CameraSpec {
            world_from_camera,
            projection,
            at: at.clone(),
        });
        Ok(())
    }

    /// The options besides the camera.
    pub(super) fn option(&mut self, name: &str, ty: &str, at: &Site, p: &Params) -> Read<()> {
        match name {
            "Film" => self.film(ty, at, p),
            "Sampler" => self.sampler(ty, at, p),
            "PixelFilter" => self.filter(ty, at, p),
            "Integrator" => self.integrator(ty, at, p),
            "Accelerator" => {
                // The acceleration structure changes the speed, not the image.
                if !["bvh", "kdtree"].contains(&ty) {
                    return Err(at.problem(format!(
                        "unknown accelerator \"{ty}\"; pbrt-v4's are \"bvh\" and \"kdtree\""
                    )));
                }
                for n in [
                    "maxnodeprims",
                    "splitmethod",
                    "intersectcost",
                    "traversalcost",
                    "emptybonus",
                    "maxprims",
                    "maxdepth",
                ] {
                    p.get(n);
                }
                Ok(())
            }
            "ColorSpace" => {
                if ty != "srgb" {
                    return Err(at.problem(format!(
                        "the colour space \"{ty}\" is not supported: caustic renders in linear \
                         sRGB (pbrt's \"srgb\")"
                    )));
                }
                p.finish()
            }
            _ => Err(at.problem(format!(
                "Option \"{ty}\" is not read: caustic takes its rendering options from the \
                 directives and its command line"
            ))),
        }
    }

    fn film(&mut self, ty: &str, at: &Site, p: &Params) -> Read<()> {
        match ty {
            "rgb" => {}
            "gbuffer" | "spectral" => self.warn(
                at,
                format!(
                    "Film \"{ty}\" is read as \"rgb\": caustic writes the RGB image (its \
                     --layers option writes the geometric layers)"
                ),
            ),
            other => {
                return Err(at.problem(format!(
                    "unknown film \"{other}\"{}; pbrt-v4's are \"rgb\", \"gbuffer\", \"spectral\"",
                    did_you_mean(other, ["rgb", "gbuffer", "spectral"], "\"")
                )));
            }
        }
        p.check_known(&[
            "xresolution",
            "yresolution",
            "filename",
            "cropwindow",
            "pixelbounds",
            "diagonal",
            "iso",
            "whitebalance",
            "sensor",
            "savefp16",
            "maxcomponentvalue",
            "writefp16",
            "nbuckets",
            "lambdamin",
            "lambdamax",
        ])?;
        let size = |name: &str, default: i64| -> Read<u32> {
            match p.integer(name)? {
                None => Ok(default as u32),
                Some((v, at)) if (1..=1 << 16).contains(&v) => {
                    let _ = at;
                    Ok(v as u32)
                }
                Some((v, at)) => Err(at.problem(format!(
                    "`{name}` must be between 1 and 65536 pixels, found {v}"
                ))),
            }
        };
        let width = size("xresolution", 1280)?;
        let height = size("yresolution", 720)?;
        // The output path is caustic's command line's; the file name changes nothing drawn.
        p.string("filename")?;
        p.float("diagonal")?;
        for n in ["savefp16", "writefp16"] {
            p.boolean(n)?;
        }
        for n in ["nbuckets", "lambdamin", "lambdamax"] {
            p.get(n);
        }
        if let Some((iso, iso_at)) = p.float("iso")? {
            if iso != 100.0 {
                return Err(iso_at.problem(
                    "`iso` other than 100 scales the image: caustic's film is pbrt's default \
                     sensor at ISO 100 (scale the lights instead)",
                ));
            }
        }
        if let Some((wb, wb_at)) = p.float("whitebalance")? {
            if wb != 0.0 {
                return Err(wb_at.problem("`whitebalance` is not supported"));
            }
        }
        if let Some((s, s_at)) = p.string("sensor")? {
            if s != "cie1931" {
                return Err(s_at.problem(format!(
                    "the sensor \"{s}\" is not supported: caustic's film is pbrt's default \
                     \"cie1931\" sensor"
                )));
            }
        }
        if let Some((m, m_at)) = p.float("maxcomponentvalue")? {
            self.warn(
                &m_at,
                format!("`maxcomponentvalue` ({m}) is not applied: caustic does not clamp samples"),
            );
        }
        let mut crop = None;
        if let Some((v, param)) = p.numbers("cropwindow", &["float"])? {
            let ok = v.len() == 4
                && v.iter().all(|x| (0.0..=1.0).contains(x))
                && v[0] < v[1]
                && v[2] < v[3];
            if !ok {
                return Err(param.at.problem(
                    "`cropwindow` is four fractions x0 x1 y0 y1 in [0, 1], x0 < x1 and y0 < y1",
                ));
            }
            crop = Some([v[0] as f32, v[1] as f32, v[2] as f32, v[3] as f32]);
        }
        if let Some((v, param)) = p.numbers("pixelbounds", &["integer"])? {
            let ok = v.len() == 4
                && v[0] >= 0.0
                && v[2] >= 0.0
                && v[0] < v[1]
                && v[2] < v[3]
                && v[1] <= f64::from(width)
                && v[3] <= f64::from(height);
            if !ok || crop.is_some() {
                return Err(param.at.problem(
                    "`pixelbounds` is four pixel bounds x0 x1 y0 y1 within the film (and not \
                     with `cropwindow`)",
                ));
            }
            let (w, h) = (f64::from(width), f64::from(height));
            crop = Some([
                (v[0] / w) as f32,
                (v[1] / w) as f32,
                (v[2] / h) as f32,
                (v[3] / h) as f32,
            ]);
        }
        p.finish()?;
        self.options.film = Some(Film {
            width,
            height,
            crop,
        });
        Ok(())
    }

    fn sampler(&mut self, ty: &str, at: &Site, p: &Params) -> Read<()> {
        if !SAMPLERS.contains(&ty) {
            return Err(unknown_type("sampler", ty, SAMPLERS, "pbrt-v4's are", at));
        }
        // Every sampler converges to the same image; caustic's own stratified sampler takes
        // their place.
        if ty != "stratified" {
            self.warn(
                at,
                format!(
                    "the \"{ty}\" sampler is approximated by caustic's stratified pattern with \
                     the same sample count: the same expected image, different noise"
                ),
            );
        }
        p.check_known(&[
            "pixelsamples",
            "seed",
            "randomization",
            "xsamples",
            "ysamples",
            "jitter",
        ])?;
        let spp = if ty == "stratified" {
            let n = |name: &str| -> Read<i64> {
                match p.integer(name)? {
                    None => Ok(4),
                    Some((v, at)) if v >= 1 => {
                        let _ = at;
                        Ok(v)
                    }
                    Some((v, at)) => {
                        Err(at.problem(format!("`{name}` must be at least 1, found {v}")))
                    }
                }
            };
            let (x, y) = (n("xsamples")?, n("ysamples")?);
            p.boolean("jitter")?;
            x.saturating_mul(y)
        } else {
            match p.integer("pixelsamples")? {
                None => 16,
                Some((v, at)) if v >= 1 => {
                    let _ = at;
                    v
                }
                Some((v, at)) => {
                    return Err(at.problem(format!("`pixelsamples` must be at least 1, found {v}")));
                }
            }
        };
        if spp > i64::from(u32::MAX) {
            return Err(at.problem(format!("{spp} samples per pixel are too many")));
        }
        if let Some((s, _)) = p.integer("seed")? {
            self.options.seed = Some(s as u64);
        }
        p.string("randomization")?;
        p.finish()?;
        self.options.spp = Some(spp as u32);
        Ok(())
    }

    fn filter(&mut self, ty: &str, at: &Site, p: &Params) -> Read<()> {
        p.check_known(&["xradius", "yradius", "sigma", "B", "C", "tau"])?;
        let radius = |default: f32| -> Read<f32> {
            let x = p.float_in("xradius", default, |r| r > 0.0, "greater than 0")?;
            let y = p.float_in("yradius", default, |r| r > 0.0, "greater than 0")?;
            if x != y {
                return Err(p.missing("yradius").problem(
                    "`xradius` and `yradius` must be equal: caustic's filters are radial",
                ));
            }
            Ok(x)
        };
        let filter = match ty {
            "box" => {
                let r = radius(0.5)?;
                if r != 0.5 {
                    self.warn(at, format!("a box filter of radius {r} is read as radius 0.5 (each sample counts for its pixel)"));
                }
                Filter::Box
            }
            "triangle" => Filter::Tent {
                radius: radius(2.0)?,
            },
            "gaussian" => {
                let r = radius(1.5)?;
                let sigma = p.float_in("sigma", 0.5, |s| s > 0.0, "greater than 0")?;
                if (r - 3.0 * sigma).abs() > 1e-3 && (r - 4.0 * sigma).abs() > 1e-3 {
                    self.warn(
                        at,
                        format!(
                            "the Gaussian filter is cut at 4σ ({}) rather than at its radius {r}",
                            4.0 * sigma
                        ),
                    );
                }
                Filter::Gaussian { stddev: sigma }
            }
            "mitchell" => {
                let r = radius(2.0)?;
                if r != 2.0 {
                    self.warn(at, format!("the Mitchell filter has radius 2, not {r}"));
                }
                let b = p.float("B")?.map_or(1.0 / 3.0, |v| v.0);
                let c = p.float("C")?.map_or(1.0 / 3.0, |v| v.0);
                Filter::Mitchell { b, c }
            }
            "sinc" => {
                let r = radius(4.0)?;
                let tau = p.float_in("tau", 3.0, |t| t >= 1.0, "at least 1")?;
                if (r - tau).abs() > 1e-3 || tau.fract() != 0.0 {
                    self.warn(
                        at,
                        format!(
                            "the windowed sinc is read as caustic's Lanczos filter of {} lobes \
                             and that radius (pbrt's has radius {r}, τ = {tau})",
                            tau.round()
                        ),
                    );
                }
                Filter::Lanczos {
                    lobes: tau.round() as u32,
                }
            }
            other => {
                return Err(at.problem(format!(
                    "unknown filter \"{other}\"{}; pbrt-v4's are \"box\", \"gaussian\", \
                     \"mitchell\", \"sinc\", \"triangle\"",
                    did_you_mean(
                        other,
                        ["box", "gaussian", "mitchell", "sinc", "triangle"],
                        "\""
                    )
                )));
            }
        };
        p.finish()?;
        self.options.filter = Some(filter);
        Ok(())
    }

    fn integrator(&mut self, ty: &str, at: &Site, p: &Params) -> Read<()> {
        if !INTEGRATORS.contains(&ty) {
            return Err(unknown_type(
                "integrator",
                ty,
                INTEGRATORS,
                "pbrt-v4's are",
                at,
            ));
        }
        let integrator = match ty {
            "ambientocclusion" | "aov" | "mlt" => {
                return Err(at.problem(format!(
                    "the integrator \"{ty}\" is not supported: caustic renders radiance with \
                     path tracing and photon mapping (\"path\", \"bdpt\", \"sppm\")"
                )));
            }
            // Every path of these is one of the bidirectional techniques.
            "bdpt" | "lightpath" => Integrator::Vcm,
            _ => Integrator::Progressive,
        };
        p.check_known(&[
            "maxdepth",
            "regularize",
            "lightsampler",
            "visualizestrategies",
            "visualizeweights",
            "photonsperiteration",
            "radius",
            "seed",
            "samplelights",
            "samplebsdf",
        ])?;
        let max_depth = match p.integer("maxdepth")? {
            None => 5,
            Some((d, _)) => d,
        };
        if let Some((true, r_at)) = p.boolean("regularize")? {
            self.warn(
                &r_at,
                "`regularize` is not applied: caustic does not roughen specular paths",
            );
        }
        p.string("lightsampler")?;
        for n in ["visualizestrategies", "visualizeweights"] {
            if let Some((true, v_at)) = p.boolean(n)? {
                return Err(v_at.problem(format!("`{n}` is not supported")));
            }
        }
        for n in ["samplelights", "samplebsdf"] {
            if let Some((false, s_at)) = p.boolean(n)? {
                self.warn(&s_at, format!("`{n}` false is not applied: caustic samples both lights and BSDFs (the image is the same, less noisy)"));
            }
        }
        let photons_per_pass = match p.integer("photonsperiteration")? {
            Some((n, _)) if n > 0 => Some(n as u64),
            _ => None,
        };
        let radius = match p.float("radius")? {
            Some((r, r_at)) if r <= 0.0 => {
                return Err(r_at.problem(format!("`radius` must be greater than 0, found {r}")));
            }
            Some((r, _)) => Some(r),
            None => None,
        };
        if let Some((s, _)) = p.integer("seed")? {
            self.options.seed = Some(s as u64);
        }
        p.finish()?;
        self.options.integrator = Some(IntegratorSpec {
            integrator,
            name: ty.to_string(),
            max_depth,
            photons_per_pass,
            radius,
        });
        Ok(())
    }

    /// The camera the options give (pbrt's defaults where none is given).
    pub(super) fn build_camera(&mut self, end: &Site) -> Read<Camera> {
        let Some(spec) = &self.options.camera else {
            return Err(end.problem(
                "the scene has no Camera: caustic needs one (Camera \"perspective\" before \
                 WorldBegin)",
            ));
        };
        let film = self.options.film.take().unwrap_or(Film {
            width: 1280,
            height: 720,
            crop: None,
        });
        let w = spec.world_from_camera;
        let position = apply_point(&w, Vec3::ZERO);
        let forward = apply_vector(&w, Vec3::Z);
        let up = apply_vector(&w, Vec3::Y);
        let right = apply_vector(&w, Vec3::X);
        let (f, u, r) = (forward.length(), up.length(), right.length());
        let orthogonal = f > 0.0
            && u > 0.0
            && r > 0.0
            && (forward / f).dot(up / u).abs() < 1e-3
            && (forward / f).dot(right / r).abs() < 1e-3
            && (up / u).dot(right / r).abs() < 1e-3
            && (f - u).abs() <= 1e-3 * f
            && (f - r).abs() <= 1e-3 * f;
        if !orthogonal || !position.is_finite() {
            return Err(spec.at.problem(
                "the camera transform must be a rotation, translation and uniform scale (a \
                 shear or unequal scale would distort the view)",
            ));
        }
        let handedness = if right.dot(forward.cross(up)) > 0.0 {
            Handedness::Right
        } else {
            Handedness::Left
        };
        let aspect = film.width as f32 / film.height as f32;
        let projection = match spec.projection {
            CameraKind::Perspective {
                fov,
                lens_radius,
                focal_distance,
            } => {
                // pbrt's `fov` spans the shorter image side.
                let fov_y = if aspect >= 1.0 {
                    fov
                } else {
                    2.0 * ((fov.to_radians() * 0.5).tan() / aspect)
                        .atan()
                        .to_degrees()
                };
                if lens_radius > 0.0 {
                    // The camera space may be scaled: distances along the view scale with it.
                    Projection::ThinLens {
                        fov_y_degrees: fov_y,
                        aperture_radius: lens_radius * f,
                        focus_distance: focal_distance * f,
                    }
                } else {
                    Projection::Perspective {
                        fov_y_degrees: fov_y,
                    }
                }
            }
            CameraKind::Orthographic => Projection::Orthographic {
                // pbrt's screen window is [-1, 1] on the shorter side.
                half_height: f * if aspect >= 1.0 { 1.0 } else { 1.0 / aspect },
            },
        };
        let mut camera = Camera::pinhole(
            position,
            position + forward / f,
            up / u,
            60.0,
            film.width,
            film.height,
        );
        camera.projection = projection;
        camera.handedness = handedness;
        if let Some([x0, x1, y0, y1]) = film.crop {
            // pbrt's pixel bounds of a crop window: from ceil(res · x0) to ceil(res · x1).
            let px = |res: u32, a: f32| (res as f32 * a).ceil().min(res as f32);
            let (px0, px1) = (px(film.width, x0), px(film.width, x1));
            let (py0, py1) = (px(film.height, y0), px(film.height, y1));
            if px1 <= px0 || py1 <= py0 {
                return Err(spec.at.problem("the crop window holds no pixel"));
            }
            camera.width = (px1 - px0) as u32;
            camera.height = (py1 - py0) as u32;
            camera.crop = Some(Crop {
                film_aspect: aspect,
                x: (px0 / film.width as f32, px1 / film.width as f32),
                y: (py0 / film.height as f32, py1 / film.height as f32),
            });
        }
        Ok(camera)
    }

    /// The render settings the options ask for.
    pub(super) fn settings(&self) -> RenderSettings {
        let spec = self.options.integrator.as_ref();
        let mut settings = RenderSettings {
            integrator: spec.map_or(Integrator::Progressive, |s| s.integrator),
            samples_per_pixel: self.options.spp.unwrap_or(16),
            filter: self
                .options
                .filter
                .unwrap_or(Filter::Gaussian { stddev: 0.5 }),
            requested_integrator: Some(format!(
                "pbrt {}",
                spec.map_or("volpath", |s| s.name.as_str())
            )),
            photons_per_pass: spec.and_then(|s| s.photons_per_pass),
            initial_radius: spec.and_then(|s| s.radius),
            ..RenderSettings::default()
        };
        if let Some(seed) = self.options.seed {
            settings.seed = seed;
        }
        // pbrt's `maxdepth` counts scattering events; Mitsuba's `max_depth` counts path
        // segments, one more.
        let max_depth = spec.map_or(5, |s| s.max_depth);
        let mitsuba_depth = if max_depth < 0 { -1 } else { max_depth + 1 };
        let (camera_depth, photon_bounces) = crate::io::scene::mitsuba::depths(mitsuba_depth);
        settings.max_depth = camera_depth;
        settings.max_photon_bounces = photon_bounces;
        settings.gather_radius = gather_radius(&self.objects);
        settings
    }
}

/// The gather radius: 5% of the diagonal of the scene's solid objects (flat ones left out when
/// there are others), as for Mitsuba scenes.
fn gather_radius(objects: &[crate::scene::Object]) -> f32 {
    let flat = |o: &&crate::scene::Object| matches!(o.shape, Shape::Rectangle(_) | Shape::Disk(_));
    let bounds = |it: &mut dyn Iterator<Item = &crate::scene::Object>| {
        it.filter_map(|o| o.shape.bounds())
            .fold(Aabb::EMPTY, Aabb::union)
    };
    let mut solid = bounds(&mut objects.iter().filter(|o| !flat(o)));
    if solid.is_empty() {
        solid = bounds(&mut objects.iter());
    }
    let r = if solid.is_empty() {
        0.05
    } else {
        0.05 * (solid.max - solid.min).length()
    };
    if r > 0.0 && r.is_finite() { r } else { 0.05 }
}
