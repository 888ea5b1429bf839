//! `<integrator>`: Mitsuba's integrator types and the path depths they ask for.

use super::xml::{El, Props, Read};
use super::{Reader, check, plugin_type};
use crate::io::scene_toml::{MAX_DEPTH, MAX_PHOTON_BOUNCES};

/// The depth that stands for Mitsuba's `max_depth = -1` (unbounded): camera rays and photons
/// are followed through this many surface interactions at most.
pub const UNBOUNDED_DEPTH: u32 = MAX_DEPTH;

impl Reader {
    /// `<integrator>`: its `max_depth` (the rest of Mitsuba's integrator is replaced by ours).
    pub(super) fn integrator(&mut self, el: El) -> Read<Option<i64>> {
        plugin_type(
            &el,
            "integrator",
            &[
                "path",
                "volpath",
                "volpathmis",
                "ptracer",
                "bdpt",
                "photonmapper",
                "sppm",
            ],
            &[
                (
                    "direct",
                    "it leaves out indirect light and caustics, which caustic always renders",
                ),
                ("aov", "caustic renders radiance only"),
                ("depth", "caustic renders radiance only"),
                ("moment", "caustic renders radiance only"),
                ("stokes", "caustic does not trace polarisation"),
            ],
        )?;
        let props = Props::read(el, &[])?;
        let max_depth =
            match props.integer("max_depth")? {
                None => None,
                Some((d, loc)) => {
                    if d < -1 {
                        return Err(loc.problem(format!(
                            "`max_depth` must be -1 (unbounded) or at least 0, found {d}"
                        )));
                    }
                    if d == 0 || d == 1 {
                        return Err(loc.problem(format!(
                        "`max_depth` = {d} renders {}; caustic always computes direct light, so it \
                         needs -1 or at least 2",
                        if d == 0 { "nothing" } else { "only the emitters seen directly" }
                    )));
                    }
                    Some(d)
                }
            };
        // Russian roulette and the pass structure are caustic's own.
        if let Some((d, loc)) = props.integer("rr_depth")? {
            check(d as f32, &loc, |d| d >= 1.0, "at least 1")?;
        }
        props.integer("samples_per_pass")?;
        if let Some((true, loc)) = props.boolean("hide_emitters")? {
            return Err(loc.problem(
                "`hide_emitters` = true is not supported: caustic shows emitters the camera sees",
            ));
        }
        props.finish()?;
        Ok(max_depth)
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
