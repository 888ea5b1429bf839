//! The rules for Mitsuba 0.6's plugins, one method per element kind: what each 0.6 plugin and
//! parameter becomes in the Mitsuba 3 vocabulary caustic's readers take (the table of
//! `docs/mitsuba.md`, "Mitsuba 0.5/0.6 scenes").

use super::{NodeId, Outcome, Upgrade, num};
use crate::io::scene::mitsuba::NAMED_IORS;
use crate::io::scene::mitsuba::document::Read;
use crate::numbers::{finite, list_items};
use crate::spectrum::NamedConductor;

/// Why the progressive integrator's sampling replaces a 0.6 integrator's sampling parameters.
const OWN_SAMPLING: &str = "they choose how Mitsuba 0.6 samples light paths, and caustic's \
                            progressive integrator renders the same expected image by its own \
                            sampling";

impl Upgrade<'_> {
    /// `<integrator>`: 0.6's light transport algorithms as the Mitsuba 3 types caustic reads
    /// (all rendered by caustic's progressive integrator), their sampling parameters dropped.
    pub(super) fn integrator(&mut self, id: NodeId) -> Read<Outcome> {
        let kind = self.kind(id);
        if let Some(p) = self.take(id, "strict_normals") {
            if self
                .attr(p, "value")
                .is_some_and(|v| v.eq_ignore_ascii_case("true"))
            {
                self.warn(
                    p,
                    "`strictNormals` is approximated: caustic does not discard the light paths \
                     whose geometric and shading normals disagree (the images differ only on \
                     surfaces with shading normals, such as smooth meshes)",
                );
            }
        }
        match kind.as_str() {
            "volpath_simple" => self.set_kind(id, "volpath"),
            "bdpt" => {
                self.drop_sampling_params(id, &["light_image", "sample_direct"], OWN_SAMPLING)
            }
            "ptracer" => {
                self.drop_sampling_params(id, &["granularity", "brute_force"], OWN_SAMPLING)
            }
            "photonmapper" => self.drop_sampling_params(
                id,
                &[
                    "direct_samples",
                    "glossy_samples",
                    "global_photons",
                    "caustic_photons",
                    "volume_photons",
                    "global_lookup_radius",
                    "caustic_lookup_radius",
                    "lookup_size",
                    "granularity",
                ],
                OWN_SAMPLING,
            ),
            "ppm" | "sppm" => {
                self.set_kind(id, "sppm");
                self.drop_sampling_params(
                    id,
                    &[
                        "photon_count",
                        "initial_radius",
                        "alpha",
                        "granularity",
                        "max_passes",
                    ],
                    OWN_SAMPLING,
                );
            }
            "pssmlt" | "mlt" | "erpt" => {
                // Markov chain methods render the same expected image as path tracing.
                self.set_kind(id, "path");
                self.drop_sampling_params(
                    id,
                    &[
                        "bidirectional",
                        "direct_samples",
                        "luminance_samples",
                        "two_stage",
                        "p_large",
                        "bidirectional_mutation",
                        "lens_perturbation",
                        "multi_chain_perturbation",
                        "caustic_perturbation",
                        "manifold_perturbation",
                        "lambda",
                        "num_chains",
                        "max_chains",
                        "chain_length",
                    ],
                    OWN_SAMPLING,
                );
            }
            "vpl" => {
                self.set_kind(id, "path");
                self.take(id, "shadow_map_resolution");
                self.take(id, "clamping");
                self.warn(
                    id,
                    "the \"vpl\" integrator (virtual point lights, clamped) is approximated by \
                     path tracing: caustic renders the light it would converge to without the \
                     clamping's loss of short-range indirect light",
                );
            }
            "adaptive" | "irrcache" => {
                let inner = self.child(id, |c| self.tag(c) == "integrator");
                let Some(inner) = inner else {
                    return Err(self.problem(
                        id,
                        format!(
                            "an \"{kind}\" integrator needs the <integrator> it wraps nested \
                             inside it"
                        ),
                    ));
                };
                let how = if kind == "adaptive" {
                    "the \"adaptive\" integrator (samples until an error bound) is read as the \
                     integrator it wraps: caustic renders the passes `--spp`, `--passes`, \
                     `--time` or `--until` ask for"
                } else {
                    "the \"irrcache\" integrator (indirect light interpolated from a cache) is \
                     read as the integrator it wraps: caustic computes the indirect light at \
                     every pixel, which the cache approximates"
                };
                self.warn(id, how);
                return Ok(Outcome::Replace(inner));
            }
            "ao" => {
                return Err(self.problem(
                    id,
                    "the Mitsuba 0.6 \"ao\" integrator (ambient occlusion) has no counterpart in \
                     caustic, whose image is radiance",
                ));
            }
            "field" | "multichannel" => {
                return Err(self.problem(
                    id,
                    format!(
                        "the Mitsuba 0.6 \"{kind}\" integrator has no counterpart in caustic: its \
                         image is radiance (`--layers` writes depth, normals, positions and \
                         albedo beside it)"
                    ),
                ));
            }
            _ => {}
        }
        Ok(Outcome::Keep)
    }

    /// `<sensor>`: 0.6's cameras; the shutter times only matter for animated transforms.
    pub(super) fn sensor(&mut self, id: NodeId) -> Read<Outcome> {
        match self.kind(id).as_str() {
            "spherical" => {
                return Err(self.problem(
                    id,
                    "the Mitsuba 0.6 \"spherical\" sensor (a latitude-longitude panorama) has no \
                     counterpart in caustic, whose cameras are perspective, thin lens and \
                     orthographic",
                ));
            }
            "perspective_rdist" => {
                return Err(self.problem(
                    id,
                    "the Mitsuba 0.6 \"perspective_rdist\" sensor (radial lens distortion `kc`) \
                     has no counterpart in caustic",
                ));
            }
            _ => {}
        }
        self.take(id, "shutter_open");
        self.take(id, "shutter_close");
        Ok(Outcome::Keep)
    }

    /// `<film>`: `hdrfilm`'s 0.6 options, and `ldrfilm` as `hdrfilm` with its tonemapping
    /// options as warnings (caustic writes what `-o` names).
    pub(super) fn film(&mut self, id: NodeId) -> Read<Outcome> {
        let kind = self.kind(id);
        match kind.as_str() {
            "hdrfilm" | "tiledhdrfilm" => {
                self.set_kind(id, "hdrfilm");
                // Exporters write ldrfilm's `gamma` into hdrfilms too; 0.6 ignores it there.
                if let Some(p) = self.take(id, "gamma") {
                    self.warn(
                        p,
                        "`gamma` is not read by an hdrfilm (Mitsuba 0.6 ignores it too, with a \
                         warning): the film holds linear radiance",
                    );
                }
            }
            "ldrfilm" => {
                self.set_kind(id, "hdrfilm");
                self.take(id, "file_format");
                self.warn(
                    id,
                    "an \"ldrfilm\" (8-bit PNG or JPEG) is read as \"hdrfilm\": caustic writes the \
                     image `-o` names, a .png sRGB-encoded and clamped as ldrfilm's default \
                     tonemapping writes it, an .exr in linear radiance",
                );
                let method = self.string_param(id, "tonemap_method");
                if let Some((m, p)) = &method {
                    let p = *p;
                    self.remove_child(id, p);
                    if !m.eq_ignore_ascii_case("gamma") {
                        self.warn(
                            p,
                            format!(
                                "`tonemapMethod` \"{m}\" is not applied: caustic writes the \
                                 radiance with the sRGB curve only; tonemap the .exr it writes"
                            ),
                        );
                    }
                }
                if let Some((g, p)) = self.number_param(id, "gamma")? {
                    self.remove_child(id, p);
                    if g != -1.0 {
                        self.warn(
                            p,
                            format!(
                                "`gamma` {} is approximated: caustic encodes a .png with the \
                                 sRGB curve (ldrfilm's `gamma` -1)",
                                num(g)
                            ),
                        );
                    }
                }
                if let Some((e, p)) = self.number_param(id, "exposure")? {
                    self.remove_child(id, p);
                    if e != 0.0 {
                        self.warn(
                            p,
                            format!(
                                "`exposure` {} is not applied to the rendered radiance: pass \
                                 `--exposure {}` to scale a .png as ldrfilm does",
                                num(e),
                                num(e)
                            ),
                        );
                    }
                }
                for name in ["key", "burn"] {
                    if let Some(p) = self.take(id, name) {
                        self.warn(
                            p,
                            format!(
                                "`{name}` (of ldrfilm's Reinhard tonemapping) is not applied: \
                                 caustic writes the radiance unmapped"
                            ),
                        );
                    }
                }
            }
            "mfilm" => {
                return Err(self.problem(
                    id,
                    "the Mitsuba 0.6 \"mfilm\" (MATLAB/Mathematica text output) has no \
                     counterpart in caustic: use an \"hdrfilm\" and `-o image.exr` or `.pfm`",
                ));
            }
            _ => {}
        }
        self.take(id, "attach_log");
        if let Some(p) = self.param(id, "high_quality_edges") {
            self.set_attr(p, "name", "sample_border");
        }
        if let Some((format, p)) = self.string_param(id, "pixel_format") {
            let mapped = match format.to_ascii_lowercase().as_str() {
                "luminancealpha" => "luminance_alpha",
                "spectrum" => "rgb",
                "spectrumalpha" => "rgba",
                _ => "",
            };
            if !mapped.is_empty() {
                self.set_attr(p, "value", mapped);
            }
        }
        Ok(Outcome::Keep)
    }

    /// `<sampler>`: 0.6's low-discrepancy samplers as `independent` with the sample count 0.6
    /// uses (the pattern is caustic's, which the reader's warning says).
    pub(super) fn sampler(&mut self, id: NodeId) -> Read<Outcome> {
        let kind = self.kind(id);
        match kind.as_str() {
            // How many dimensions are stratified (`depth` before 0.5) changes the noise only.
            "stratified" => {
                self.take(id, "dimension");
                self.take(id, "depth");
            }
            "ldsampler" => {
                self.take(id, "dimension");
                self.take(id, "depth");
                self.set_kind(id, "independent");
                // Mitsuba 0.6 rounds the count up to a power of two.
                if let Some((n, p)) = self.number_param(id, "sample_count")? {
                    if (1.0..=f64::from(1u32 << 30)).contains(&n) {
                        let rounded = (n as u32).next_power_of_two();
                        self.set_attr(p, "value", &rounded.to_string());
                    }
                }
            }
            "halton" | "hammersley" | "sobol" => {
                self.take(id, "scramble");
                self.set_kind(id, "independent");
            }
            _ => {}
        }
        Ok(Outcome::Keep)
    }

    /// `<emitter>`: 0.6's emitters; the sky models have no counterpart.
    pub(super) fn emitter(&mut self, id: NodeId) -> Read<Outcome> {
        // How often an emitter is chosen for sampling changes noise, not the image.
        self.take(id, "sampling_weight");
        let kind = self.kind(id);
        match kind.as_str() {
            "sunsky" | "sun" | "sky" => {
                return Err(self.problem(
                    id,
                    format!(
                        "the Mitsuba 0.6 \"{kind}\" emitter (Preetham sun, Hosek–Wilkie sky) has \
                         no counterpart in caustic, which has no sky model: render the sky into \
                         an equirectangular image for an \"envmap\" and give the sun as a \
                         \"directional\" emitter"
                    ),
                ));
            }
            "collimated" => {
                return Err(self.problem(
                    id,
                    "the Mitsuba 0.6 \"collimated\" emitter (a beam of zero width) has no \
                     counterpart in caustic",
                ));
            }
            "envmap" => {
                self.take(id, "cache");
                if let Some((g, p)) = self.number_param(id, "gamma")? {
                    let high_dynamic_range =
                        self.string_param(id, "filename").is_some_and(|(f, _)| {
                            let f = f.to_ascii_lowercase();
                            [".exr", ".hdr", ".pfm", ".rgbe"]
                                .iter()
                                .any(|e| f.ends_with(e))
                        });
                    if g == -1.0 || (g == 1.0 && high_dynamic_range) {
                        self.remove_child(id, p);
                    } else {
                        return Err(self.problem(
                            p,
                            format!(
                                "`gamma` {} of an environment map has no counterpart in caustic, \
                                 which decodes 8-bit images with the sRGB curve and floating-point \
                                 ones as they are: convert the image",
                                num(g)
                            ),
                        ));
                    }
                }
            }
            _ => {}
        }
        Ok(Outcome::Keep)
    }

    /// `<shape>`: 0.6's meshes' normal options; the shapes caustic lacks.
    pub(super) fn shape(&mut self, id: NodeId) -> Read<Outcome> {
        let kind = self.kind(id);
        match kind.as_str() {
            "obj" | "ply" | "serialized" => {
                // Merging an OBJ's groups into one mesh, and the sRGB flag of vertex colours
                // nothing reads, change nothing in the image.
                self.take(id, "collapse");
                self.take(id, "srgb");
                if let Some((angle, p)) = self.number_param(id, "max_smooth_angle")? {
                    self.remove_child(id, p);
                    if angle <= 0.0 {
                        if self.param(id, "face_normals").is_none() {
                            self.add_param(id, p, "boolean", "face_normals", "true");
                        }
                    } else {
                        self.warn(
                            p,
                            format!(
                                "`maxSmoothAngle` {} is approximated: caustic does not split the \
                                 mesh's normals at creases sharper than it; the file's normals \
                                 are used, or smooth ones computed over the whole mesh",
                                num(angle)
                            ),
                        );
                    }
                }
            }
            "hair" | "heightfield" => {
                return Err(self.problem(
                    id,
                    format!(
                        "the Mitsuba 0.6 \"{kind}\" shape has no counterpart in caustic (no {})",
                        if kind == "hair" {
                            "hair fibres"
                        } else {
                            "height fields: give the surface as a mesh"
                        }
                    ),
                ));
            }
            _ => {}
        }
        Ok(Outcome::Keep)
    }

    /// `<medium>`: removed when it is a no-op (a homogeneous medium that neither absorbs nor
    /// scatters); a homogeneous one kept with 0.6's names as Mitsuba 3's (`sigmaS`, `sigmaA`,
    /// `sigmaT` and `albedo` as they are, `density` as `scale`); 0.6's named measured media
    /// (`material`) and its other kinds refused.
    pub(super) fn medium(&mut self, id: NodeId) -> Read<Outcome> {
        if self.medium_is_void(id)? {
            return Ok(Outcome::Remove);
        }
        if self.kind(id) != "homogeneous" {
            return Err(self.problem(
                id,
                format!(
                    "a Mitsuba 0.6 {} has no counterpart in caustic, which reads homogeneous \
                     media only",
                    self.describe(id)
                ),
            ));
        }
        if let Some(p) = self.param(id, "material") {
            return Err(self.problem(
                p,
                "0.6's measured media by name (`material`) are not in caustic: give `sigmaS` \
                 and `sigmaA` (or `sigmaT` and `albedo`)",
            ));
        }
        let given = ["sigma_s", "sigma_a", "sigma_t", "albedo"]
            .iter()
            .any(|n| self.param(id, n).is_some());
        if !given {
            return Err(self.problem(
                id,
                "a Mitsuba 0.6 homogeneous medium without `sigmaS`/`sigmaA` (or `sigmaT` and \
                 `albedo`) takes 0.6's default material, which caustic does not have: give the \
                 coefficients",
            ));
        }
        if let Some(p) = self.param(id, "density") {
            self.set_attr(p, "name", "scale");
        }
        Ok(Outcome::Keep)
    }

    /// A `<ref name="interior">` or `name="exterior"` naming a medium: removed with a medium
    /// that changes nothing, else kept.
    pub(super) fn medium_ref(&mut self, id: NodeId) -> Read<Outcome> {
        let target = self.resolved(id);
        if target == id || self.tag(target) != "medium" {
            return Ok(Outcome::Keep);
        }
        if self.medium_is_void(target)? {
            return Ok(Outcome::Remove);
        }
        Ok(Outcome::Keep)
    }

    /// Whether a `<medium>` is homogeneous with no extinction (every coefficient given as 0).
    fn medium_is_void(&self, id: NodeId) -> Read<bool> {
        if self.kind(id) != "homogeneous" || self.param(id, "material").is_some() {
            return Ok(false);
        }
        let zero = |name: &str| -> Option<bool> {
            let p = self.param(id, name)?;
            Some(self.constant_color(p).is_some_and(|c| c == [0.0; 3]))
        };
        Ok(zero("density") == Some(true)
            || zero("sigma_t") == Some(true)
            || (zero("sigma_a") == Some(true) && zero("sigma_s") == Some(true)))
    }

    /// `<texture>`: `bitmap`'s 0.6 options and every 2D texture's `uoffset`, `voffset`,
    /// `uscale`, `vscale` (as `to_uv`); 0.6's other textures.
    pub(super) fn texture(&mut self, id: NodeId, parent: Option<NodeId>) -> Read<Outcome> {
        let kind = self.kind(id);
        match kind.as_str() {
            "bitmap" => self.bitmap(id)?,
            "checkerboard" => {}
            "vertexcolors" => {
                self.set_kind(id, "mesh_attribute");
                self.add_param(id, id, "string", "name", "vertex_color");
                self.warn(
                    id,
                    "a \"vertexcolors\" texture is read as Mitsuba 3's \"mesh_attribute\" \
                     `vertex_color` (the mesh's vertex colours, interpolated)",
                );
            }
            "scale" => {
                let inner = self.child_texture(id);
                let scale = self.number_param(id, "scale")?;
                match (inner, scale) {
                    (Some(inner), None) | (Some(inner), Some((1.0, _))) => {
                        // A scale of one: the texture itself, under the scale's name.
                        if let Some(name) = self.attr(id, "name").map(str::to_string) {
                            self.set_attr(inner, "name", &name);
                        }
                        return Ok(Outcome::Replace(inner));
                    }
                    _ => {
                        let inside = parent
                            .map_or(String::new(), |p| format!(" inside {}", self.describe(p)));
                        return Err(self.problem(
                            id,
                            format!(
                                "a \"scale\" texture{inside} has no counterpart in caustic \
                                 (only a \"bumpmap\" scales its height texture, by its own \
                                 `scale`): give the scaled values in the texture itself"
                            ),
                        ));
                    }
                }
            }
            "gridtexture" | "curvature" | "wireframe" => {
                return Err(self.problem(
                    id,
                    format!(
                        "the Mitsuba 0.6 \"{kind}\" texture has no counterpart in caustic: give \
                         it as a \"bitmap\""
                    ),
                ));
            }
            _ => return Ok(Outcome::Keep),
        }
        self.uv_transform(id)?;
        Ok(Outcome::Keep)
    }

    /// `bitmap`'s 0.6 filtering, wrap modes, gamma, channel and cache.
    fn bitmap(&mut self, id: NodeId) -> Read<()> {
        let filter = self.string_param(id, "filter_type");
        let anisotropy = self.take(id, "max_anisotropy");
        match &filter {
            Some((f, _)) if f.eq_ignore_ascii_case("nearest") => {}
            _ => {
                let at = filter.as_ref().map_or(id, |(_, p)| *p);
                let written = filter
                    .as_ref()
                    .map_or("ewa", |(f, _)| f.as_str())
                    .to_string();
                match filter {
                    Some((_, p)) => self.set_attr(p, "value", "bilinear"),
                    None => self.add_param(id, id, "string", "filter_type", "bilinear"),
                }
                self.warn(
                    at,
                    format!(
                        "the bitmap's \"{written}\" filtering{} (Mitsuba 0.6's default is \
                         \"ewa\") is approximated by bilinear lookups without MIP-mapping, as \
                         Mitsuba 3 filters: the same where a texel covers a pixel or more, \
                         sharper (and noisier) where the texture is minified",
                        if anisotropy.is_some() {
                            " and its `maxAnisotropy`"
                        } else {
                            ""
                        }
                    ),
                );
            }
        }
        // Wrap modes: one for both axes, as Mitsuba 3 has.
        let mut modes = Vec::new();
        for name in ["wrap_mode", "wrap_mode_u", "wrap_mode_v"] {
            if let Some((m, p)) = self.string_param(id, name) {
                let lower = m.to_ascii_lowercase();
                if matches!(lower.as_str(), "zero" | "one") {
                    return Err(self.problem(
                        p,
                        format!(
                            "the wrap mode \"{m}\" (black or white outside [0, 1]) has no \
                             counterpart in caustic, which repeats, mirrors or clamps"
                        ),
                    ));
                }
                self.remove_child(id, p);
                modes.push((lower, p));
            }
        }
        if let Some((first, p)) = modes.first().cloned() {
            if let Some((other, q)) = modes.iter().find(|(m, _)| *m != first) {
                return Err(self.problem(
                    *q,
                    format!(
                        "different wrap modes along u and v (\"{first}\", \"{other}\") have no \
                         counterpart in caustic, which wraps both axes alike"
                    ),
                ));
            }
            self.add_param(id, p, "string", "wrap_mode", &first);
        }
        if let Some((g, p)) = self.number_param(id, "gamma")? {
            self.remove_child(id, p);
            if g == 1.0 {
                self.add_param(id, p, "boolean", "raw", "true");
            } else if (1.8..=2.6).contains(&g) {
                self.warn(
                    p,
                    format!(
                        "`gamma` {} is approximated by the sRGB curve, with which caustic decodes \
                         8-bit images",
                        num(g)
                    ),
                );
            } else if g != -1.0 {
                return Err(self.problem(
                    p,
                    format!(
                        "`gamma` {} has no counterpart in caustic, which decodes 8-bit images \
                         with the sRGB curve (-1) or as they are (1)",
                        num(g)
                    ),
                ));
            }
        }
        if let Some(p) = self.param(id, "channel") {
            return Err(self.problem(
                p,
                "`channel` (one channel of the image as a greyscale texture) has no counterpart \
                 in caustic: give that channel as an image of its own",
            ));
        }
        // The MIP map cache file on disk.
        self.take(id, "cache");
        Ok(())
    }

    /// `uoffset`, `voffset`, `uscale`, `vscale`: 0.6 looks a texture up at `uv · scale +
    /// offset`, which is Mitsuba 3's `to_uv` of a scale followed by a translation.
    fn uv_transform(&mut self, id: NodeId) -> Read<()> {
        let mut value = |name: &str, default: f64| -> Read<(f64, Option<NodeId>)> {
            match self.number_param(id, name)? {
                None => Ok((default, None)),
                Some((v, p)) => {
                    self.remove_child(id, p);
                    Ok((v, Some(p)))
                }
            }
        };
        let (uo, a) = value("uoffset", 0.0)?;
        let (vo, b) = value("voffset", 0.0)?;
        let (us, c) = value("uscale", 1.0)?;
        let (vs, d) = value("vscale", 1.0)?;
        let Some(at) = a.or(b).or(c).or(d) else {
            return Ok(());
        };
        if let Some(p) = self.param(id, "to_uv") {
            return Err(self.problem(
                p,
                "a texture takes `uoffset`/`voffset`/`uscale`/`vscale` or `to_uv`, not both",
            ));
        }
        let scale = self.new_node(at, "scale", &[("x", &num(us)), ("y", &num(vs))], Vec::new());
        let translate = self.new_node(
            at,
            "translate",
            &[("x", &num(uo)), ("y", &num(vo))],
            Vec::new(),
        );
        let transform = self.new_node(
            at,
            "transform",
            &[("name", "to_uv")],
            vec![scale, translate],
        );
        self.doc.nodes[id as usize].children.push(transform);
        Ok(())
    }

    /// `<bsdf>`: 0.6's materials as caustic's nearest Mitsuba 3 ones.
    pub(super) fn bsdf(&mut self, id: NodeId) -> Read<Outcome> {
        if let Some(p) = self.take(id, "ensure_energy_conservation") {
            if self
                .attr(p, "value")
                .is_some_and(|v| v.eq_ignore_ascii_case("false"))
            {
                self.warn(
                    p,
                    "`ensureEnergyConservation` false is approximated: caustic's BSDFs always \
                     conserve energy (it changes nothing for reflectances that sum to at most 1)",
                );
            }
        }
        let kind = self.kind(id);
        match kind.as_str() {
            "roughdiffuse" => {
                self.set_kind(id, "diffuse");
                self.take(id, "use_fast_approx");
                let alpha = self.take(id, "alpha");
                let flat = match alpha {
                    Some(p) => self.constant_color(p) == Some([0.0; 3]),
                    None => false,
                };
                if !flat {
                    self.warn(
                        alpha.unwrap_or(id),
                        "a \"roughdiffuse\" (Oren–Nayar) BSDF is approximated by a Lambertian \
                         \"diffuse\" one of the same reflectance: caustic has no Oren–Nayar \
                         model (the default `alpha` 0.2 mostly brightens surfaces seen at \
                         grazing angles toward the light)",
                    );
                }
            }
            "roughdielectric" | "roughconductor" | "roughplastic" => {
                self.microfacet_distribution(id)?;
                if kind == "roughconductor" {
                    self.conductor(id)?;
                }
            }
            "conductor" => self.conductor(id)?,
            "coating" | "roughcoating" => self.coating(id, &kind)?,
            "phong" => self.phong(id)?,
            "mixturebsdf" => self.mixture(id)?,
            "bumpmap" => self.bump_scale(id)?,
            "ward" | "irawan" | "hk" | "dipole" | "sssbsdf" | "difftrans" => {
                let what = match kind.as_str() {
                    "ward" => "the anisotropic Ward model",
                    "irawan" => "Irawan's woven cloth model",
                    "hk" => "Hanrahan–Krueger layered scattering",
                    "difftrans" => "diffuse transmission",
                    _ => "subsurface scattering",
                };
                return Err(self.problem(
                    id,
                    format!(
                        "the Mitsuba 0.6 \"{kind}\" BSDF ({what}) has no counterpart in caustic"
                    ),
                ));
            }
            _ => {}
        }
        Ok(Outcome::Keep)
    }

    /// A microfacet `distribution`: 0.6's `phong` and `as` (Ashikhmin–Shirley) as Beckmann, of
    /// which 0.6 reads their `alpha` as the equivalent roughness.
    fn microfacet_distribution(&mut self, id: NodeId) -> Read<()> {
        if let Some((d, p)) = self.string_param(id, "distribution") {
            let lower = d.to_ascii_lowercase();
            if lower == "phong" || lower == "as" {
                self.set_attr(p, "value", "beckmann");
                self.warn(
                    p,
                    format!(
                        "the \"{d}\" microfacet distribution is approximated by Beckmann's of \
                         the same `alpha` (Mitsuba 0.6 reads its roughness as Beckmann's); the \
                         highlights differ slightly in shape"
                    ),
                );
            }
        }
        Ok(())
    }

    /// A conductor's 0.6 defaults and exterior index: copper when nothing is given (Mitsuba 3
    /// makes a perfect mirror), and `extEta` divided into `eta` and `k`.
    fn conductor(&mut self, id: NodeId) -> Read<()> {
        let named = self.string_param(id, "material");
        let (eta, k) = (self.param(id, "eta"), self.param(id, "k"));
        if named.is_none() && eta.is_none() && k.is_none() {
            self.add_param(id, id, "string", "material", "Cu");
        }
        let Some(ext) = self.take(id, "ext_eta") else {
            return Ok(());
        };
        let ext_value = match self.tag(ext) {
            "string" => {
                let name = self.attr(ext, "value").unwrap_or("").to_ascii_lowercase();
                NAMED_IORS
                    .iter()
                    .find(|(n, _)| *n == name)
                    .map(|&(_, v)| f64::from(v))
                    .ok_or_else(|| {
                        self.problem(
                            ext,
                            format!("`extEta`: unknown material {name:?}; give a <float>"),
                        )
                    })?
            }
            _ => self.number(ext)?,
        };
        if ext_value <= 0.0 {
            return Err(self.problem(ext, "`extEta` must be greater than 0"));
        }
        if ext_value == 1.0 {
            return Ok(());
        }
        let divide = |c: [f32; 3]| c.map(|v| v / ext_value as f32);
        let rgb = |c: [f32; 3]| format!("{}, {}, {}", c[0], c[1], c[2]);
        match self.string_param(id, "material") {
            Some((name, p)) if !name.eq_ignore_ascii_case("none") => {
                let Some(conductor) = NamedConductor::find(&name) else {
                    return Ok(()); // the reader names the unknown material
                };
                let (e, kk) = conductor.rgb();
                self.remove_child(id, p);
                self.add_param(id, p, "rgb", "eta", &rgb(divide([e.x, e.y, e.z])));
                self.add_param(id, p, "rgb", "k", &rgb(divide([kk.x, kk.y, kk.z])));
            }
            Some(_) => {} // a perfect mirror
            None => {
                for p in [eta, k].into_iter().flatten() {
                    let Some(c) = self.constant_color(p) else {
                        return Err(self.problem(
                            p,
                            "`extEta` other than 1 needs `eta` and `k` as <rgb> or <float> \
                             constants, which caustic divides by it",
                        ));
                    };
                    self.doc.nodes[p as usize].tag = "rgb".to_string();
                    self.set_attr(p, "value", &rgb(divide(c)));
                }
            }
        }
        Ok(())
    }

    /// `coating` and `roughcoating` over a diffuse base: Mitsuba's `plastic` and `roughplastic`
    /// (a dielectric layer over a diffuse base, as they are); over anything else, an error.
    fn coating(&mut self, id: NodeId, kind: &str) -> Read<()> {
        let nested: Vec<NodeId> = self
            .node(id)
            .children
            .iter()
            .copied()
            .filter(|&c| {
                self.tag(c) == "bsdf"
                    || (self.tag(c) == "ref" && self.tag(self.resolved(c)) == "bsdf")
            })
            .collect();
        let [site] = nested.as_slice() else {
            return Err(self.problem(
                id,
                format!(
                    "a \"{kind}\" needs one nested <bsdf> (the coated material), found {}",
                    nested.len()
                ),
            ));
        };
        let site = *site;
        let base = self.resolved(site);
        self.visit(base, Some(id))?;
        let base_kind = self.kind(base);
        if base_kind != "diffuse" {
            return Err(self.problem(
                site,
                format!(
                    "a \"{kind}\" over {} has no counterpart in caustic: it coats only a diffuse \
                     base (as Mitsuba's \"plastic\")",
                    self.describe(base)
                ),
            ));
        }
        if let Some(p) = self.param(id, "sigma_a") {
            if self.constant_color(p) != Some([0.0; 3]) {
                return Err(self.problem(
                    p,
                    "`sigmaA` (absorption inside the coating) has no counterpart in caustic's \
                     plastic: it would darken and tint the base",
                ));
            }
        }
        self.take(id, "sigma_a");
        self.take(id, "thickness");
        self.remove_child(id, site);
        let reflectance = self.param(base, "reflectance");
        if let Some(r) = reflectance {
            let copy = self.copy_as(r, "diffuse_reflectance");
            self.doc.nodes[id as usize].children.push(copy);
        }
        if self.param(id, "int_ior").is_none() {
            // 0.6's coating defaults to BK7; Mitsuba's plastic to polypropylene.
            self.add_param(id, id, "string", "int_ior", "bk7");
        }
        let rough = kind == "roughcoating";
        self.set_kind(id, if rough { "roughplastic" } else { "plastic" });
        if rough {
            self.microfacet_distribution(id)?;
        }
        self.warn(
            id,
            format!(
                "a \"{kind}\" over a diffuse base is approximated by Mitsuba's \"{}\": the same \
                 layers, with the light reflected back inside the coating onto the base added \
                 (Mitsuba 0.6's coating leaves it out, so this one is a little brighter)",
                if rough { "roughplastic" } else { "plastic" }
            ),
        );
        Ok(())
    }

    /// A copy of the parameter `p` under another name (its children shared).
    fn copy_as(&mut self, p: NodeId, name: &str) -> NodeId {
        let node = self.node(p);
        let tag = node.tag.clone();
        let attrs: Vec<(String, String)> = node
            .attrs
            .iter()
            .filter(|a| a.name != "name")
            .map(|a| (a.name.clone(), a.value.clone()))
            .collect();
        let children = node.children.clone();
        let mut all: Vec<(&str, &str)> = vec![("name", name)];
        all.extend(attrs.iter().map(|(a, v)| (a.as_str(), v.as_str())));
        let copy = self.new_node(p, &tag, &all, children);
        // The copy's value still has to be upgraded (an <srgb>) when the original was not yet.
        self.visited.remove(&copy);
        copy
    }

    /// `phong` (a Lambertian plus a normalised Phong lobe of exponent n): a `blendbsdf` of a
    /// `diffuse` and a Beckmann `roughconductor` mirror of roughness √(2 / (n + 2)), weighted
    /// so that each keeps its reflectance.
    fn phong(&mut self, id: NodeId) -> Read<()> {
        let children = self.node(id).children.clone();
        for c in children {
            self.visit(c, Some(id))?;
        }
        let color = |s: &Self, name: &str, default: f32| -> Read<[f32; 3]> {
            match s.param(id, name) {
                None => Ok([default; 3]),
                Some(p) => s.constant_color(p).ok_or_else(|| {
                    s.problem(
                        p,
                        format!(
                            "a textured `{}` of a \"phong\" BSDF has no counterpart in caustic \
                             (its Phong lobe is approximated by a blend of fixed weight)",
                            s.written_name(p)
                        ),
                    )
                }),
            }
        };
        let mut kd = color(self, "diffuse_reflectance", 0.5)?;
        let mut ks = color(self, "specular_reflectance", 0.2)?;
        let exponent = match self.number_param(id, "exponent")? {
            None => 30.0,
            Some((n, p)) => {
                if self.tag(p) != "float" && self.tag(p) != "integer" || n < 0.0 {
                    return Err(self.problem(p, "`exponent` must be a number of at least 0"));
                }
                n
            }
        };
        // Mitsuba 0.6 scales both down when they sum past one.
        let total = (0..3).map(|i| kd[i] + ks[i]).fold(0.0f32, f32::max);
        if total > 1.0 {
            kd = kd.map(|v| v / total);
            ks = ks.map(|v| v / total);
        }
        let (md, ms) = (
            kd.iter().copied().fold(0.0f32, f32::max),
            ks.iter().copied().fold(0.0f32, f32::max),
        );
        let alpha = (2.0 / (exponent + 2.0)).sqrt();
        for name in ["diffuse_reflectance", "specular_reflectance", "exponent"] {
            self.take(id, name);
        }
        let rgb = |c: [f32; 3]| format!("{}, {}, {}", c[0], c[1], c[2]);
        let w = if md + ms > 0.0 { ms / (md + ms) } else { 0.0 };
        let diffuse_rgb = if w < 1.0 {
            kd.map(|v| v / (1.0 - w))
        } else {
            kd
        };
        let specular_rgb = if w > 0.0 { ks.map(|v| v / w) } else { ks };
        if diffuse_rgb.iter().chain(&specular_rgb).any(|&v| v > 1.0) {
            return Err(self.problem(
                id,
                "this \"phong\" BSDF's colours have no blend of a diffuse and a glossy part with \
                 reflectances of at most 1 (give the diffuse and specular reflectances the same \
                 hue)",
            ));
        }
        let reflectance = self.new_node(
            id,
            "rgb",
            &[("name", "reflectance"), ("value", &rgb(diffuse_rgb))],
            Vec::new(),
        );
        let diffuse = self.new_node(id, "bsdf", &[("type", "diffuse")], vec![reflectance]);
        let params = [
            ("string", "distribution", "beckmann".to_string()),
            ("float", "alpha", num(alpha)),
            ("string", "material", "none".to_string()),
            ("rgb", "specular_reflectance", rgb(specular_rgb)),
        ];
        let glossy_params: Vec<NodeId> = params
            .iter()
            .map(|(tag, name, value)| {
                self.new_node(id, tag, &[("name", name), ("value", value)], Vec::new())
            })
            .collect();
        let glossy = self.new_node(id, "bsdf", &[("type", "roughconductor")], glossy_params);
        self.set_kind(id, "blendbsdf");
        self.add_param(id, id, "float", "weight", &num(w.into()));
        self.doc.nodes[id as usize]
            .children
            .extend([diffuse, glossy]);
        self.warn(
            id,
            format!(
                "a \"phong\" BSDF is approximated by a \"blendbsdf\" (weight {}) of a \"diffuse\" \
                 and a Beckmann \"roughconductor\" mirror of `alpha` √(2 / (exponent + 2)) = {}: \
                 caustic has no Phong lobe; the reflectances are kept, the highlight's shape \
                 differs slightly",
                num(w.into()),
                num(alpha)
            ),
        );
        Ok(())
    }

    /// `mixturebsdf` with `weights` summing to one: nested `blendbsdf`s (exact); weights that
    /// sum to less (absorption) or more have no counterpart.
    fn mixture(&mut self, id: NodeId) -> Read<()> {
        let Some((list, wp)) = self.string_param(id, "weights") else {
            return Err(self.problem(id, "a \"mixturebsdf\" needs its `weights`"));
        };
        let weights: Vec<f64> = list_items(&list)
            .map(|t| finite::<f64>(t).filter(|w| *w >= 0.0))
            .collect::<Option<Vec<f64>>>()
            .ok_or_else(|| {
                self.attr_loc(wp, "value").problem(format!(
                    "`weights` must be numbers of at least 0, found {list:?}"
                ))
            })?;
        let nested: Vec<NodeId> = self
            .node(id)
            .children
            .iter()
            .copied()
            .filter(|&c| self.tag(c) == "bsdf" || self.tag(c) == "ref")
            .collect();
        if nested.len() != weights.len() || nested.len() < 2 {
            return Err(self.problem(
                wp,
                format!(
                    "a \"mixturebsdf\" needs one weight for each of its nested BSDFs (at least \
                     two): {} weights, {} BSDFs",
                    weights.len(),
                    nested.len()
                ),
            ));
        }
        let sum: f64 = weights.iter().sum();
        if (sum - 1.0).abs() > 1e-4 {
            return Err(self.problem(
                wp,
                format!(
                    "`weights` summing to {} (not 1) have no counterpart in caustic's blends, \
                     which weigh two BSDFs by w and 1 − w",
                    num(sum)
                ),
            ));
        }
        // blend(…blend(b1, b2, w2 / (w1 + w2))…, bn, wn / (w1 + … + wn))
        self.remove_child(id, wp);
        for &n in &nested {
            self.remove_child(id, n);
        }
        let mut acc = nested[0];
        let mut acc_weight = weights[0];
        for (i, (&b, &w)) in nested.iter().zip(&weights).enumerate().skip(1) {
            acc_weight += w;
            let weight = if acc_weight > 0.0 {
                w / acc_weight
            } else {
                0.0
            };
            let weight_param = self.new_node(
                wp,
                "float",
                &[("name", "weight"), ("value", &num(weight))],
                Vec::new(),
            );
            if i + 1 == nested.len() {
                self.set_kind(id, "blendbsdf");
                self.doc.nodes[id as usize]
                    .children
                    .extend([weight_param, acc, b]);
            } else {
                acc = self.new_node(
                    id,
                    "bsdf",
                    &[("type", "blendbsdf")],
                    vec![weight_param, acc, b],
                );
            }
        }
        Ok(())
    }

    /// A `bumpmap` whose height texture is 0.6's `scale` texture: the bump map's own `scale`.
    fn bump_scale(&mut self, id: NodeId) -> Read<()> {
        let scaled = self.child(id, |c| self.tag(c) == "texture" && self.kind(c) == "scale");
        let Some(scaled) = scaled else {
            return Ok(());
        };
        let inner = self.child_texture(scaled);
        let Some(inner) = inner else {
            return Err(self.problem(scaled, "a \"scale\" texture needs the texture it scales"));
        };
        let scale = self.number_param(scaled, "scale")?.map_or(1.0, |(s, _)| s);
        let children: Vec<NodeId> = self
            .node(id)
            .children
            .iter()
            .map(|&c| if c == scaled { inner } else { c })
            .collect();
        self.doc.nodes[id as usize].children = children;
        if self.param(id, "scale").is_none() {
            self.add_param(id, scaled, "float", "scale", &num(scale));
        }
        Ok(())
    }
}
