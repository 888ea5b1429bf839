//! `<integrator>`: Mitsuba's integrator types and the path depths they ask for.

use super::xml::{El, Props, Read};
use super::{Reader, check, plugin_type};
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
        supported.extend(["direct", "moment"]);
        let kind = plugin_type(
            &el,
            "integrator",
            &supported,
            &[
                (
                    "aov",
                    "caustic writes radiance only, not arbitrary output variables (depth, \
                     normals, positions)",
                ),
                ("depth", "caustic renders radiance only"),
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
                if d == 0 || d == 1 {
                    return Err(loc.problem(format!(
                        "`max_depth` = {d} renders {}; caustic always computes direct light, so \
                         it needs -1 or at least 2",
                        if d == 0 {
                            "nothing"
                        } else {
                            "only the emitters seen directly"
                        }
                    )));
                }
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

/// Caustic's camera depth and photon bounces for Mitsuba's `max_depth` (the longest path, in
/// segments from the camera to the light; -1 for unbounded). A path that ends on a diffuse
/// surface seen by the camera and lit by a light has two segments, so both limits are one less
/// than Mitsuba's.
pub fn depths(max_depth: i64) -> (u32, u32) {
    if max_depth < 0 {
        return (UNBOUNDED_DEPTH, UNBOUNDED_DEPTH);
    }
    let d = (max_depth - 1).max(1) as u64;
    (
        d.min(MAX_DEPTH as u64) as u32,
        d.min(MAX_PHOTON_BOUNCES as u64) as u32,
    )
}
