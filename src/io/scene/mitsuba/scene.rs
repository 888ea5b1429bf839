//! The walk over `<scene>`: its children in order, and the [`Scene`] they make.

use super::depths;
use super::document::Loc;
use super::integrator::IntegratorSettings;
use super::reader::Reader;
use super::sensor::SensorSettings;
use super::xml::{El, Read};
use crate::color::Rgb;
use crate::geometry::shape::Shape;
use crate::geometry::{Aabb, Vec3};
use crate::io::scene::suggest::did_you_mean;
use crate::material::Material;
use crate::scene::{Integrator, Object, RenderSettings, Scene};

impl Reader {
    /// The root `<scene>` and everything in it.
    pub(super) fn scene(&mut self, root: El) -> Read<Scene> {
        self.version(root)?;
        let Children { sensor, integrator } = self.children(root)?;
        let Some((sensor, _)) = sensor else {
            return Err(root.problem(
                "the scene has no <sensor type=\"perspective\">: caustic needs a camera",
            ));
        };

        let mut settings = self.settings(&sensor, integrator.map(|(s, _)| s).unwrap_or_default());
        let null_surfaces = (self.materials.iter()).any(|m| matches!(m, Material::Null(_)));
        if !self.media.is_empty() || null_surfaces {
            // Media (and the null surfaces that bound them) are rendered by the combined
            // integrator's volumetric paths, as Mitsuba's `volpath` renders them.
            settings.integrator = Integrator::Vcm;
        }

        self.check_far_clip(&sensor);
        Ok(Scene {
            camera: sensor.camera,
            background: Rgb::ZERO,
            lights: std::mem::take(&mut self.lights),
            materials: std::mem::take(&mut self.materials),
            objects: std::mem::take(&mut self.objects),
            settings,
            media: std::mem::take(&mut self.media),
            camera_medium: self.camera_medium,
            accel: Default::default(),
        })
    }

    /// The root's `version`: Mitsuba 3's, or an older one read as Mitsuba 3 reads it.
    fn version(&mut self, root: El) -> Read<()> {
        if root.tag() != "scene" {
            return Err(root.problem(format!(
                "the root element must be <scene version=\"3.0.0\">, found <{}>",
                root.tag()
            )));
        }
        root.check_attrs(&["version"], &["version"])?;
        let version = root.required("version")?;
        let parts: Vec<Option<u32>> = version
            .value
            .split('.')
            .map(|p| p.trim().parse().ok())
            .collect();
        match parts.as_slice() {
            [Some(major), Some(_), Some(_)] if *major >= 2 => {}
            [Some(_), Some(_), Some(_)] => {
                // Read as Mitsuba 0.6 meant them: names upgraded as the tree is built
                // (`document::upgrade_legacy`), plugins and parameters by the `legacy` pass;
                // each approximation is a warning of its own.
                let loc = Loc {
                    offset: version.value_at,
                    ..root.loc()
                };
                self.warn(
                    &loc,
                    format!(
                        "a Mitsuba {} scene: read as Mitsuba 0.6 reads it, its names and \
                         plugins upgraded to Mitsuba 3's (`maxDepth` as `max_depth`, \
                         `ldrfilm` as `hdrfilm`)",
                        version.value
                    ),
                );
            }
            _ => {
                return Err(root.attr_problem(
                    version,
                    format!(
                        "`version` must be three numbers such as \"3.0.0\", found {}",
                        version.shown()
                    ),
                ));
            }
        }

        Ok(())
    }

    /// The children of `<scene>` in document order: the shapes, lights and materials go into
    /// the reader; the sensor and the integrator are returned.
    fn children<'a>(&mut self, root: El<'a>) -> Read<Children<'a>> {
        let mut sensor: Option<(SensorSettings, El)> = None;
        let mut integrator: Option<(IntegratorSettings, El)> = None;
        let mut shared_area: Vec<El> = Vec::new();
        let mut render_parts: Vec<El> = Vec::new();
        for child in root.children()? {
            match child.tag() {
                "bsdf" => {
                    self.bsdf(child)?;
                }
                "shape" => self.shape(child)?,
                // An area emitter with an `id` is defined here for the one shape whose
                // <ref> names it (read there); checked below that one does.
                "emitter" if child.attr("type").is_some_and(|t| t.value == "area") => {
                    if child.attr("id").is_none() {
                        return Err(child.problem(
                            "an area emitter outside a <shape> needs an `id`, and a shape whose \
                             <ref> names it: nest it in the <shape> that emits, or refer to it \
                             from there",
                        ));
                    }
                    shared_area.push(child);
                }
                "emitter" => {
                    let light = self.emitter(child)?;
                    self.lights.push(light);
                }
                "sensor" => {
                    only_one(&child, sensor.as_ref(), ": caustic renders one view")?;
                    sensor = Some((self.sensor(child)?, child));
                }
                "integrator" => {
                    only_one(&child, integrator.as_ref(), "")?;
                    integrator = Some((self.integrator(child)?, child));
                }
                // Read (and its file checked) here; used where a <ref> names it.
                "texture" => {
                    self.texture(child)?;
                }
                // A sampler, film or filter with an `id`, defined here for the sensor (or film)
                // whose <ref> names it, as Mitsuba reads its documentation's scenes; checked
                // below that one does.
                "sampler" | "film" | "rfilter" => {
                    if child.attr("id").is_none() {
                        return Err(child.problem(format!(
                            "a <{}> outside the <sensor> needs an `id`, and a <ref> to it in {}",
                            child.tag(),
                            if child.tag() == "rfilter" {
                                "the <film>"
                            } else {
                                "the <sensor>"
                            }
                        )));
                    }
                    render_parts.push(child);
                }
                // Read (and checked) here; used where a shape or the sensor names it.
                "medium" => {
                    self.medium(child)?;
                }
                "phase" | "volume" => {
                    return Err(child.problem(format!(
                        "a <{}> belongs in the <medium> that uses it",
                        child.tag()
                    )));
                }
                "ref" => {
                    return Err(child.problem(
                        "a <ref> directly in <scene> is not supported: refer to objects from inside \
                         the shapes that use them",
                    ));
                }
                other => {
                    let known = [
                        "default",
                        "include",
                        "path",
                        "alias",
                        "bsdf",
                        "shape",
                        "emitter",
                        "texture",
                        "sensor",
                        "integrator",
                        "sampler",
                        "film",
                        "rfilter",
                        "medium",
                    ];
                    return Err(child.problem(format!(
                        "unknown element <{other}>{} in <scene>, which takes {}",
                        did_you_mean(other, known, "`"),
                        known.map(|k| format!("<{k}>")).join(", ")
                    )));
                }
            }
        }
        self.check_named(&shared_area, &render_parts)?;
        Ok(Children { sensor, integrator })
    }

    /// That each area emitter, sampler, film and filter defined at the top level is named by
    /// the shape, sensor or film that uses it: Mitsuba would drop it silently.
    fn check_named(&self, shared_area: &[El], render_parts: &[El]) -> Read<()> {
        if let Some(unused) = shared_area
            .iter()
            .find(|e| !self.area_users.contains_key(&e.id()))
        {
            return Err(unused.problem(
                "this area emitter lights no shape: an area emitter outside a <shape> must be \
                 named by a <ref> in the shape that emits",
            ));
        }
        if let Some(unused) = render_parts
            .iter()
            .find(|e| !self.render_parts_used.contains(&e.id()))
        {
            return Err(unused.problem(format!(
                "this <{}> is used by no {}: one defined outside it must be named by a <ref> \
                 there",
                unused.tag(),
                if unused.tag() == "rfilter" {
                    "<film>"
                } else {
                    "<sensor>"
                }
            )));
        }
        Ok(())
    }

    /// The far clipping plane: exact when nothing lies beyond it, else approximated (caustic
    /// does not clip), with a warning.
    fn check_far_clip(&mut self, sensor: &SensorSettings) {
        let (far, far_loc) = &sensor.far_clip;
        let eye = sensor.camera.position;
        let farthest = self
            .objects
            .iter()
            .filter_map(|o| o.shape.bounds())
            .flat_map(|b| {
                (0..8).map(move |i| {
                    Vec3::new(
                        if i & 1 == 0 { b.min.x } else { b.max.x },
                        if i & 2 == 0 { b.min.y } else { b.max.y },
                        if i & 4 == 0 { b.min.z } else { b.max.z },
                    )
                })
            })
            .map(|c| (c - eye).length())
            .fold(0.0f32, f32::max);
        if farthest > *far {
            self.warn(
                far_loc,
                format!(
                    "`far_clip` ({far}) is approximated: the scene reaches {farthest:.4} from the \
                     camera, and caustic does not clip what lies beyond"
                ),
            );
        }
    }

    /// The render settings a Mitsuba scene's sensor and integrator ask for.
    fn settings(&self, sensor: &SensorSettings, mitsuba: IntegratorSettings) -> RenderSettings {
        let mut settings = RenderSettings {
            // Caustic's progressive integrator renders what every Mitsuba light transport
            // integrator renders.
            integrator: Integrator::Progressive,
            samples_per_pixel: sensor.samples_per_pixel,
            filter: sensor.filter,
            rr_depth: mitsuba.rr_depth,
            hide_emitters: mitsuba.hide_emitters,
            direct_only: mitsuba.direct_only,
            second_moment: mitsuba.second_moment,
            requested_integrator: Some(mitsuba.kind.clone()),
            no_radiance: mitsuba.no_radiance,
            layers: mitsuba.layers.clone(),
            ..RenderSettings::default()
        };
        if let Some(seed) = sensor.seed {
            settings.seed = seed;
        }
        let (camera_depth, photon_bounces) = depths(mitsuba.max_depth);
        settings.max_depth = camera_depth;
        settings.max_photon_bounces = photon_bounces;
        settings.gather_radius = default_gather_radius(&self.objects);

        settings
    }
}

/// Refuses `child`, a second `<sensor>` or `<integrator>` after the `first`, saying `why`.
fn only_one<T>(child: &El, first: Option<&(T, El)>, why: &str) -> Read<()> {
    match first {
        None => Ok(()),
        Some((_, first)) => Err(child.problem(format!(
            "the scene has a second <{}> (the first is at {}){why}",
            child.tag(),
            child.place_of(first)
        ))),
    }
}

/// The sensor and the integrator of a scene, each with its element.
struct Children<'a> {
    sensor: Option<(SensorSettings, El<'a>)>,
    integrator: Option<(IntegratorSettings, El<'a>)>,
}

/// The gather radius: 5% of the diagonal of the scene's solid objects (flat rectangles and
/// disks are left out when there are others, as unbounded planes are in TOML scenes: a Mitsuba
/// floor is a large rectangle that would otherwise set the radius).
fn default_gather_radius(objects: &[Object]) -> f32 {
    let flat = |o: &&Object| matches!(o.shape, Shape::Rectangle(_) | Shape::Disk(_));
    let solid = objects
        .iter()
        .filter(|o| !flat(o))
        .filter_map(|o| o.shape.bounds())
        .fold(Aabb::EMPTY, Aabb::union);
    let bounds = if solid.is_empty() {
        objects
            .iter()
            .filter_map(|o| o.shape.bounds())
            .fold(Aabb::EMPTY, Aabb::union)
    } else {
        solid
    };
    let r = if bounds.is_empty() {
        0.05
    } else {
        0.05 * (bounds.max - bounds.min).length()
    };
    if r > 0.0 && r.is_finite() { r } else { 0.05 }
}
