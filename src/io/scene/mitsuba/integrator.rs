//! `<integrator>`: Mitsuba's integrator types and the path depths they ask for.

use super::reader::Reader;
use super::xml::{El, Loc, Props, Read, quoted};
use super::{check, plugin_type};
use crate::film::LayerKind;
use crate::io::scene::suggest::did_you_mean;
use crate::io::scene::toml::{MAX_DEPTH, MAX_PHOTON_BOUNCES};

/// The depth that stands for Mitsuba's `max_depth = -1` (unbounded): camera rays and photons
/// are followed through this many surface interactions at most.
pub const UNBOUNDED_DEPTH: u32 = MAX_DEPTH;

/// What a Mitsuba `<integrator>` asks of caustic's own integrator.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct IntegratorSettings {
    /// Its `type` (for `moment`, the inner integrator's).
    pub kind: String,
    /// Mitsuba's `max_depth`: -1 unbounded.
    pub max_depth: i64,
    pub rr_depth: u32,
    pub hide_emitters: bool,
    pub direct_only: bool,
    pub second_moment: bool,
    /// No light reaches the camera (`max_depth` 0, or an `aov` without a nested integrator).
    pub no_radiance: bool,
    /// The layers an `aov` integrator asks for.
    pub layers: Vec<LayerKind>,
}

impl Default for IntegratorSettings {
    /// Mitsuba's default integrator: `path`, unbounded, Russian roulette from depth 5.
    fn default() -> Self {
        Self {
            kind: "path".to_string(),
            max_depth: -1,
            rr_depth: 5,
            hide_emitters: false,
            direct_only: false,
            second_moment: false,
            no_radiance: false,
            layers: Vec::new(),
        }
    }
}

/// Mitsuba's light transport integrators: each renders the scene's radiance, which caustic's
/// progressive integrator renders as well.
const PATH_TRACERS: &[&str] = &[
    "path",
    "volpath",
    "volpathmis",
    "ptracer",
    "bdpt",
    "photonmapper",
    "sppm",
];

impl Reader {
    /// `<integrator>`: the settings caustic's integrator takes from it (the algorithm itself
    /// is caustic's).
    pub(super) fn integrator(&mut self, el: El) -> Read<IntegratorSettings> {
        let mut supported = PATH_TRACERS.to_vec();
        supported.extend(["direct", "moment", "aov"]);
        let kind = plugin_type(
            &el,
            "integrator",
            &supported,
            &[
                (
                    "depth",
                    "caustic's image is radiance; it writes the distance as the `depth` layer \
                     of an \"aov\" integrator (`aovs` = \"d:depth\")",
                ),
                ("stokes", "caustic does not trace polarisation"),
                ("prb", "caustic is not a differentiable renderer"),
                ("prb_basic", "caustic is not a differentiable renderer"),
                ("prb_projective", "caustic is not a differentiable renderer"),
                (
                    "direct_projective",
                    "caustic is not a differentiable renderer",
                ),
                ("prbvolpath", "caustic is not a differentiable renderer"),
            ],
        )?;
        if kind == "aov" {
            return self.aov(el);
        }
        if kind == "moment" {
            // The moment integrator renders its nested integrator and its second moment.
            let props = Props::read(el, &["integrator"])?;
            props.finish()?;
            let inner = match props.nested.as_slice() {
                [one] => one.obj,
                [] => {
                    return Err(el.problem(
                        "a \"moment\" integrator needs the <integrator> whose moments it computes",
                    ));
                }
                [_, second, ..] => {
                    return Err(second.site.problem(
                        "a \"moment\" integrator with several nested integrators is not \
                         supported: caustic renders one",
                    ));
                }
            };
            if inner.attr("type").is_some_and(|t| t.value == "moment") {
                return Err(inner.problem("a \"moment\" integrator cannot nest another"));
            }
            let mut settings = self.integrator(inner)?;
            settings.second_moment = true;
            return Ok(settings);
        }
        let props = Props::read(el, &[])?;
        let mut settings = IntegratorSettings {
            kind: kind.to_string(),
            ..IntegratorSettings::default()
        };
        if kind == "direct" {
            // Mitsuba's direct integrator: one bounce of light, as `path` with max_depth 2;
            // its sample counts per strategy are caustic's own choice.
            settings.direct_only = true;
            settings.max_depth = 2;
            for name in ["emitter_samples", "bsdf_samples", "shading_samples"] {
                if let Some((n, loc)) = props.integer(name)? {
                    check(n as f32, &loc, |n| n >= 0.0, "at least 0")?;
                    self.warn(
                        &loc,
                        format!(
                            "`{name}` is approximated: caustic chooses its own samples per light \
                             and per BSDF"
                        ),
                    );
                }
            }
        } else {
            if let Some((d, loc)) = props.integer("max_depth")? {
                if d < -1 {
                    return Err(loc.problem(format!(
                        "`max_depth` must be -1 (unbounded) or at least 0, found {d}"
                    )));
                }
                // 1: only the emitters the camera sees; 0: nothing at all (Mitsuba's path
                // tracers return black), which `max_depth` alone cannot say.
                settings.no_radiance = d == 0;
                settings.max_depth = d;
            }
            if let Some((d, loc)) = props.integer("rr_depth")? {
                check(d as f32, &loc, |d| d >= 1.0, "at least 1")?;
                settings.rr_depth = d.min(i64::from(u32::MAX)) as u32;
            }
            // How the work is split into passes changes nothing in the image.
            props.integer("samples_per_pass")?;
        }
        if let Some((h, _)) = props.boolean("hide_emitters")? {
            settings.hide_emitters = h;
        }
        props.finish()?;
        Ok(settings)
    }
}

impl Reader {
    /// `<integrator type="aov">`: its nested integrator's radiance is the image, and the
    /// arbitrary output variables of `aovs` become caustic's render layers where caustic has
    /// them (Mitsuba writes them as extra channels of the same EXR, as caustic's layers are).
    fn aov(&mut self, el: El) -> Read<IntegratorSettings> {
        let props = Props::read(el, &["integrator"])?;
        let mut settings = match props.nested.as_slice() {
            // Mitsuba's aov integrator without a nested one returns no radiance.
            [] => IntegratorSettings {
                no_radiance: true,
                ..IntegratorSettings::default()
            },
            [first, rest @ ..] => {
                if let Some(second) = rest.first() {
                    self.warn(
                        &second.site.loc(),
                        "only the first nested integrator is rendered: Mitsuba writes each \
                         into its own channels, caustic renders one image",
                    );
                }
                self.integrator(first.obj)?
            }
        };
        let (list, loc) = props.string("aovs")?.ok_or_else(|| {
            props.missing("string", "aovs").problem(
                "an \"aov\" integrator needs its `aovs`, a list of <name>:<type> pairs such as \
                 \"dd.y:depth,nn:sh_normal\"",
            )
        })?;
        let list = list.to_string();
        for layer in self.aov_layers(&list, &loc)? {
            if !settings.layers.contains(&layer) {
                settings.layers.push(layer);
            }
        }
        settings.layers.sort();
        props.finish()?;
        Ok(settings)
    }

    /// The layers of Mitsuba's `aovs` list (`name:type` pairs separated by commas or spaces),
    /// with one warning at `loc` for how they differ from Mitsuba's channels and for the AOVs
    /// caustic has no layer for.
    fn aov_layers(&mut self, list: &str, loc: &Loc) -> Read<Vec<LayerKind>> {
        let mut layers = Vec::new();
        let mut written = Vec::new();
        let mut missing = Vec::new();
        for token in list.split([',', ' ']).filter(|t| !t.is_empty()) {
            let (name, kind) = match token.split(':').collect::<Vec<_>>().as_slice() {
                [name, kind] if !name.is_empty() && !kind.is_empty() => (*name, *kind),
                _ => {
                    return Err(loc.problem(format!(
                        "{token:?} is not a <name>:<type> pair (such as \"dd.y:depth\")"
                    )));
                }
            };
            let (layer, how) = match kind {
                "depth" => (
                    LayerKind::Depth,
                    "`depth.Y` (from the near plane, not the pinhole)",
                ),
                "position" => (LayerKind::Position, "`position.R/G/B`"),
                "sh_normal" => (LayerKind::Normal, "`normal.R/G/B`"),
                "geo_normal" => (LayerKind::Normal, "`normal.R/G/B` (the shading normal)"),
                "albedo" => (
                    LayerKind::Albedo,
                    "`albedo.R/G/B` (of the first diffuse or glossy surface, seen through \
                     mirrors and glass)",
                ),
                "uv" | "dp_du" | "dp_dv" | "duv_dx" | "duv_dy" | "prim_index" | "shape_index"
                | "boundary_test" => {
                    missing.push(format!("`{token}`"));
                    continue;
                }
                other => {
                    return Err(loc.problem(format!(
                        "unknown AOV type {other:?}{} in {token:?}; Mitsuba's are {}",
                        did_you_mean(other, AOV_TYPES.iter().copied(), "`"),
                        quoted(AOV_TYPES.iter().copied())
                    )));
                }
            };
            written.push(format!("`{name}:{kind}` as {how}"));
            layers.push(layer);
        }
        let mut parts = Vec::new();
        if !written.is_empty() {
            parts.push(format!(
                "the AOVs are written as caustic's layers, with caustic's channel names: {}",
                written.join(", ")
            ));
        }
        if !missing.is_empty() {
            parts.push(format!(
                "{} {} left out: caustic has no such layer",
                missing.join(", "),
                if missing.len() == 1 { "is" } else { "are" }
            ));
        }
        if !parts.is_empty() {
            self.warn(loc, parts.join("; "));
        }
        Ok(layers)
    }
}

/// The AOV types of Mitsuba 3's `aov` integrator.
const AOV_TYPES: &[&str] = &[
    "albedo",
    "depth",
    "position",
    "uv",
    "geo_normal",
    "sh_normal",
    "dp_du",
    "dp_dv",
    "duv_dx",
    "duv_dy",
    "prim_index",
    "shape_index",
    "boundary_test",
];

/// Caustic's camera depth and photon bounces for Mitsuba's `max_depth` (the longest path, in
/// segments from the camera to the light; -1 for unbounded). A path that ends on a diffuse
/// surface seen by the camera and lit by a light has two segments, so both limits are one less
/// than Mitsuba's: 1 (the emitters seen directly) is a camera depth of 0, no scattering; 0
/// too (with the integrator settings' `no_radiance`).
pub fn depths(max_depth: i64) -> (u32, u32) {
    if max_depth < 0 {
        return (UNBOUNDED_DEPTH, UNBOUNDED_DEPTH);
    }
    let d = (max_depth - 1).max(0) as u64;
    (
        d.min(MAX_DEPTH as u64) as u32,
        d.min(MAX_PHOTON_BOUNCES as u64) as u32,
    )
}
