//! Rendering, end to end: one pass (photon pass, photon map, camera pass, with phase
//! timings), and a whole render of many passes as [`RenderOptions`] schedule it.
//!
//! ```no_run
//! use caustic::render::RenderOptions;
//! let scene = caustic::io::scene::load_scene(std::path::Path::new("scenes/seed-spheres-pbr.toml"))?;
//! let done = RenderOptions::new()
//!     .passes(16)
//!     .threads(2)
//!     .render_with(&scene, |update| {
//!         eprintln!("{} passes, error {:?}", update.accumulator.passes(), update.error_estimate)
//!     })?;
//! caustic::io::image::write_image(&done.image(), std::path::Path::new("out.exr"), 0.0)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::color::sanitize;
use crate::film::{Image, Layer, LayerKind};
use crate::geometry::shape::Shape;
use crate::geometry::{Aabb, Vec3};
use crate::integrator::passes::{
    self, PassContext, PassImage, PassRenderer, PassUpdate, RunOutcome, Schedule, StopReason,
    default_passes, pass_seed,
};
pub use crate::integrator::passes::{PhaseTimes, RenderStats};
use crate::integrator::photon::{Maps, PhotonMapping};
use crate::integrator::whitted::{Caustics, Whitted};
use crate::light::Light;
use crate::photon::illumination::IlluminationMap;
use crate::photon::map::PhotonMap;
use crate::photon::trace::trace_stored;
use crate::progress::Progress;
use crate::sampling::{Rng, hammersley};
use crate::scene::{Integrator, Scene};
use rayon::prelude::*;
use std::ops::Range;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

/// Side of the square image tiles the camera pass hands out to threads.
pub const TILE: u32 = 16;

/// Random-stream domain of the camera pass.
const DOMAIN_PIXELS: u64 = 2;

/// A finished render.
pub struct Rendered {
    /// The linear image.
    pub image: Image,
    /// Counts and timings.
    pub stats: RenderStats,
}

fn millis(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

/// Renders `scene` on the current rayon thread pool: for `"progressive"` all of the scene's
/// passes (their mean); for the others one pass — pass 0, with the scene's own seed — which is
/// a whole render. [`RenderOptions`] renders any number of passes of any integrator.
pub fn render(scene: &Scene, progress: &Progress) -> Rendered {
    let start = Instant::now();
    let settings = &scene.settings;
    if settings.integrator == Integrator::Progressive {
        let passes = settings
            .passes
            .unwrap_or_else(|| default_passes(settings))
            .max(1);
        let rays_before = crate::counters::rays_traced();
        let (image, totals) = crate::integrator::progressive::render_all(scene, passes, progress);
        let total_ms = millis(start);
        return Rendered {
            image,
            stats: RenderStats {
                photons_emitted: totals.photons_emitted,
                photons_stored: totals.photons_stored,
                width: scene.camera.width,
                height: scene.camera.height,
                samples_per_pixel: passes,
                threads: rayon::current_num_threads(),
                camera_rays: crate::counters::rays_traced() - rays_before,
                passes: Some(totals.passes),
                initial_radius: Some(totals.initial_radius),
                radius: Some(totals.final_radius),
                times: PhaseTimes {
                    camera_pass_ms: total_ms,
                    total_ms,
                    ..PhaseTimes::default()
                },
                ..RenderStats::default()
            },
        };
    }

    render_once(scene, &PassContext::new(progress)).expect("a pass that may not stop completes")
}

/// Renders `scene` once with the scene's seed (`"whitted"` or `"photon-mapping"`); `None` if
/// `context` said to stop during the camera pass.
fn render_once(scene: &Scene, context: &PassContext<'_>) -> Option<Rendered> {
    let progress = context.progress;
    let start = Instant::now();
    let settings = &scene.settings;

    let global_photons = if settings.integrator == Integrator::PhotonMapping && settings.global_map
    {
        settings.global_photons
    } else {
        0
    };
    let bar = progress.phase("photons", settings.photons + global_photons);
    let pass = trace_stored(scene, settings.photons, &|n| bar.inc(n));
    bar.finish_and_clear();
    let photon_tracing_ms = millis(start);

    let build_start = Instant::now();
    let mut pass = pass;
    let caustic = &pass.caustic;
    let illumination =
        build_illumination_maps(scene, caustic.iter().zip(caustic.objects().iter().copied()));
    pass.caustic.drop_objects();
    let photons_stored = pass.caustic.len() as u64;
    let global_photons_stored = pass.global.len() as u64;
    let physical = settings.integrator == Integrator::PhotonMapping;
    let (map, global) = rayon::join(
        || PhotonMap::from_stored(pass.caustic),
        || (physical && settings.global_map).then(|| PhotonMap::from_stored(pass.global)),
    );
    let tree_build_ms = millis(build_start);

    let camera_start = Instant::now();
    let (image, camera_rays) = match settings.integrator {
        Integrator::Whitted => {
            let whitted = Whitted::new(
                scene,
                Caustics {
                    map: &map,
                    illumination: &illumination,
                },
            );
            camera_pass(scene, context, |ray, _rng, scratch| {
                whitted.radiance(ray, scratch)
            })?
        }
        // `render` and `ProgressivePasses` render progressive scenes; `RepeatedRender`, the only
        // other caller, is made for the two integrators above.
        Integrator::Progressive => unreachable!("progressive passes are not rendered here"),
        Integrator::PhotonMapping => {
            let pm = PhotonMapping::new(
                scene,
                Maps {
                    caustic: &map,
                    global: global.as_ref(),
                },
            );
            camera_pass(scene, context, |ray, rng, scratch| {
                pm.radiance(ray, rng, scratch)
            })?
        }
    };
    let camera_pass_ms = millis(camera_start);
    let bytes_per_photon = map.bytes_per_photon();

    Some(Rendered {
        image,
        stats: RenderStats {
            photons_emitted: pass.emitted,
            photons_stored,
            global_photons_stored,
            width: scene.camera.width,
            height: scene.camera.height,
            samples_per_pixel: settings.samples_per_pixel,
            threads: rayon::current_num_threads(),
            camera_rays,
            bytes_per_photon,
            passes: None,
            initial_radius: None,
            radius: None,
            times: PhaseTimes {
                photon_tracing_ms,
                tree_build_ms,
                camera_pass_ms,
                total_ms: millis(start),
            },
        },
    })
}

/// The illumination map of every plane that asks for one (indexed like the scene's objects),
/// from the caustic photons and the object each landed on.
pub fn build_illumination_maps(
    scene: &Scene,
    photons: impl IntoIterator<Item = (crate::photon::Photon, u32)>,
) -> Vec<Option<IlluminationMap>> {
    let rays = scene.camera.rays();
    let bounds = scene.bounds();
    let (focus, limit) = if bounds.is_empty() {
        (scene.camera.look_at, 1e3)
    } else {
        let lights = scene
            .lights
            .iter()
            .filter_map(Light::position)
            .fold(bounds, Aabb::grow);
        (bounds.center(), 2.0 * (lights.max - lights.min).length())
    };
    let mut maps: Vec<Option<IlluminationMap>> = scene
        .objects
        .iter()
        .map(|o| match (&o.shape, o.map_scale) {
            (Shape::Plane(plane), Some(scale)) => Some(IlluminationMap::over_visible_extent(
                plane,
                scale,
                &rays,
                (scene.camera.width, scene.camera.height),
                focus,
                limit,
            )),
            _ => None,
        })
        .collect();
    for (photon, object) in photons {
        if let Some(Some(map)) = maps.get_mut(object as usize) {
            map.splat(&photon);
        }
    }
    maps
}

/// A rendered tile: its corner, its pixels row by row, and the rays it traced.
type Tile = (u32, u32, Vec<Vec3>, u64);

/// Runs `radiance` for every sample of every pixel, tile by tile in parallel, and returns the
/// image with the number of rays traced. Each pixel's samples come from a generator seeded by
/// the pixel's coordinates, so the image does not depend on how tiles are spread over threads.
/// `None` if `context` said to stop (asked once per tile).
pub fn camera_pass<F>(scene: &Scene, context: &PassContext<'_>, radiance: F) -> Option<(Image, u64)>
where
    F: Fn(&crate::geometry::Ray, &mut Rng, &mut Vec<crate::photon::map::Neighbor>) -> Vec3 + Sync,
{
    let (width, height) = (scene.camera.width, scene.camera.height);
    let spp = scene.settings.samples_per_pixel.max(1);
    let seed = scene.settings.seed;
    let rays = scene.camera.rays();
    let tiles_x = width.div_ceil(TILE);
    let tiles_y = height.div_ceil(TILE);
    let bar = context.progress.phase("camera", (tiles_x * tiles_y) as u64);
    let tiles: Option<Vec<Tile>> = (0..tiles_x * tiles_y)
        .into_par_iter()
        .map_init(Vec::new, |scratch, tile| {
            if context.should_stop() {
                return None;
            }
            let x0 = (tile % tiles_x) * TILE;
            let y0 = (tile / tiles_x) * TILE;
            let x1 = (x0 + TILE).min(width);
            let y1 = (y0 + TILE).min(height);
            let mut out = Vec::with_capacity(((x1 - x0) * (y1 - y0)) as usize);
            let rays_before = crate::counters::rays_traced();
            for y in y0..y1 {
                for x in x0..x1 {
                    let pixel = y as u64 * width as u64 + x as u64;
                    let mut rng = Rng::for_item(seed, DOMAIN_PIXELS, pixel);
                    let offset = (rng.next_f32(), rng.next_f32());
                    let mut sum = Vec3::ZERO;
                    for s in 0..spp {
                        let (u, v) = if spp == 1 {
                            (0.5, 0.5)
                        } else {
                            hammersley(s, spp, offset)
                        };
                        // A lens sample only for cameras that use one, so that the others'
                        // random sequences stay as they were.
                        let lens = if rays.uses_lens_sample() {
                            (rng.next_f32(), rng.next_f32())
                        } else {
                            (0.5, 0.5)
                        };
                        let ray = rays.ray(x as f32 + u, y as f32 + v, lens);
                        sum += sanitize(radiance(&ray, &mut rng, scratch));
                    }
                    out.push(sum / spp as f32);
                }
            }
            bar.inc(1);
            Some((x0, y0, out, crate::counters::rays_traced() - rays_before))
        })
        .collect();
    bar.finish_and_clear();
    let tiles = tiles?;
    let mut image = Image::new(width, height);
    let mut rays_traced = 0;
    for (x0, y0, pixels, tile_rays) in tiles {
        rays_traced += tile_rays;
        let tile_width = (x0 + TILE).min(width) - x0;
        for (i, p) in pixels.into_iter().enumerate() {
            let x = x0 + i as u32 % tile_width;
            let y = y0 + i as u32 / tile_width;
            image.pixels[(y * width + x) as usize] = p;
        }
    }
    Some((image, rays_traced))
}

/// The passes of the existing integrators (`"whitted"`, `"photon-mapping"`): pass `i` is one
/// whole render of the scene — its samples per pixel, its photon counts — with photon and
/// pixel streams seeded by [`pass_seed`]`(seed, i)`. The mean of `N` passes is the mean of `N`
/// independent renders: the noise falls as `1/√N`, the bias of the fixed-radius k-nearest
/// estimate stays.
pub struct RepeatedRender {
    /// A copy of the scene whose seed is set for each pass (its objects, and so its
    /// acceleration structure, stay as they are).
    scene: Scene,
    seed: u64,
}

impl RepeatedRender {
    /// Passes of `scene`.
    pub fn new(scene: &Scene) -> Self {
        Self {
            scene: scene.clone(),
            seed: scene.settings.seed,
        }
    }
}

impl PassRenderer for RepeatedRender {
    fn render_pass(&mut self, index: u32, context: &PassContext<'_>) -> Option<PassImage> {
        self.scene.settings.seed = pass_seed(self.seed, index);
        let rendered = render_once(&self.scene, context)?;
        Some(PassImage {
            image: rendered.image,
            layers: Vec::new(),
            radius: Some(self.scene.settings.gather_radius),
            stats: rendered.stats,
        })
    }
}

/// The passes of the progressive integrator: pass `i` is its pass `i` at one sample per pixel
/// (a fresh batch of caustic photons at the radius `r_i`, then one path-traced sample per
/// pixel). It asks whether to stop once per image tile, so a signal or a time budget drops a
/// pass in flight.
pub struct ProgressivePasses<'a> {
    progressive: crate::integrator::progressive::Progressive<'a>,
    scene: &'a Scene,
}

impl<'a> ProgressivePasses<'a> {
    /// Passes of `scene` (which prepares the lights' emission and the first radius once).
    pub fn new(scene: &'a Scene) -> Self {
        Self {
            progressive: crate::integrator::progressive::Progressive::new(scene),
            scene,
        }
    }
}

impl PassRenderer for ProgressivePasses<'_> {
    fn render_pass(&mut self, index: u32, context: &PassContext<'_>) -> Option<PassImage> {
        let start = Instant::now();
        let rays_before = crate::counters::rays_traced();
        // A pass of one sample per pixel is short: the passes bar is progress enough (and the
        // camera bars of hundreds of passes would pile up).
        let out = self
            .progressive
            .render_pass(index, 1, &Progress::hidden(), &|| context.should_stop())?;
        let total_ms = millis(start);
        Some(PassImage {
            image: out.image,
            layers: out.layers,
            radius: Some(out.radius),
            stats: RenderStats {
                photons_emitted: out.photons_emitted,
                photons_stored: out.photons_stored,
                width: self.scene.camera.width,
                height: self.scene.camera.height,
                samples_per_pixel: 1,
                threads: rayon::current_num_threads(),
                camera_rays: crate::counters::rays_traced() - rays_before,
                passes: Some(1),
                initial_radius: Some(self.progressive.initial_radius()),
                radius: Some(out.radius),
                times: PhaseTimes {
                    camera_pass_ms: total_ms,
                    total_ms,
                    ..PhaseTimes::default()
                },
                ..RenderStats::default()
            },
        })
    }
}

/// The pass renderer for a scene's integrator: the one place that picks it.
pub fn pass_renderer(scene: &Scene) -> Box<dyn PassRenderer + '_> {
    match scene.settings.integrator {
        Integrator::Whitted | Integrator::PhotonMapping => Box::new(RepeatedRender::new(scene)),
        Integrator::Progressive => Box::new(ProgressivePasses::new(scene)),
    }
}

/// How to run a render: how many passes, within what time or to what error, on how many
/// threads, with what progress display, and how to cancel it. A builder:
/// `RenderOptions::new().passes(64).threads(4).render(&scene)`.
///
/// Which passes run:
/// - [`Self::pass_range`] `a..b`: exactly passes `a` to `b − 1` of a run of
///   [`Self::passes`] (a part of a render split over machines; neither time nor error target);
/// - otherwise passes `0..N` with `N` from [`Self::passes`], else the scene's `passes`, else
///   the integrator's default ([`passes::default_passes`]);
/// - with [`Self::time`] or [`Self::until`] the run goes on until the budget or the target,
///   bounded by [`Self::passes`] only if that was set (the scene's count and the default are
///   no bound then).
#[derive(Clone, Debug, Default)]
pub struct RenderOptions {
    /// Passes of the whole run.
    pub passes: Option<u32>,
    /// Exactly these passes of the run.
    pub pass_range: Option<Range<u32>>,
    /// Time budget.
    pub time: Option<Duration>,
    /// Error target (relative, e.g. 0.02).
    pub until: Option<f64>,
    /// Passes before the error target is trusted (default
    /// [`passes::MIN_PASSES_FOR_ESTIMATE`]).
    pub min_passes: Option<u32>,
    /// Worker threads (default: rayon's pool as it is, one per core).
    pub threads: Option<usize>,
    /// Set it (from any thread) to stop: the pass in flight is finished if it is the first,
    /// dropped otherwise, and the passes done are returned.
    pub cancel: Option<Arc<AtomicBool>>,
    /// Where progress is shown (default: nowhere).
    pub progress: Progress,
}

/// Options that cannot work together, or values out of range: bad input.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum OptionsError {
    /// A count, time or target out of range.
    #[error("{name} must be {rule}, found {found}")]
    Range {
        /// The option.
        name: &'static str,
        /// Its valid range.
        rule: String,
        /// What it was.
        found: String,
    },
    /// A pass range that is empty or ends after the run's passes.
    #[error("the pass range {start}..{end} {problem}")]
    PassRange {
        /// First pass.
        start: u32,
        /// One past the last.
        end: u32,
        /// What is wrong with it.
        problem: String,
    },
    /// Two options that exclude each other.
    #[error("{0} and {1} cannot be used together")]
    Conflict(&'static str, &'static str),
}

/// A finished render of passes.
#[derive(Clone, Debug)]
pub struct PassRender {
    /// The passes, their mean and spread, why they stopped, and their figures.
    pub outcome: RunOutcome,
    /// Passes the run planned: the range's end for a bounded run, the passes done otherwise.
    pub planned: u32,
    /// Whether the scene asked for the variance layer, which comes from the passes' spread
    /// rather than from a pass.
    variance: bool,
}

impl PassRender {
    /// The image: the mean of the passes.
    pub fn image(&self) -> Image {
        self.outcome.accumulator.image()
    }

    /// The render layers the scene asked for (`settings.layers`; the progressive integrator
    /// renders them), in the order of [`LayerKind::ALL`]: the mean of the passes, and
    /// `variance` from their spread. Empty if the scene asked for none.
    pub fn layers(&self) -> Vec<Layer> {
        let mut layers = self.outcome.accumulator.layers();
        if self.variance {
            layers.push(self.outcome.accumulator.variance_layer());
        }
        layers
    }

    /// Passes rendered.
    pub fn passes(&self) -> u32 {
        self.outcome.range.len() as u32
    }

    /// The relative error estimate (from two passes on).
    pub fn error_estimate(&self) -> Option<f64> {
        self.outcome.error_estimate()
    }

    /// Why the run ended.
    pub fn stop(&self) -> StopReason {
        self.outcome.stop
    }
}

impl RenderOptions {
    /// The defaults: the scene's passes, no time budget or error target, rayon's threads, no
    /// progress display.
    pub fn new() -> Self {
        Self::default()
    }

    /// Passes of the whole run (1 to [`passes::MAX_PASSES`]).
    pub fn passes(mut self, passes: u32) -> Self {
        self.passes = Some(passes);
        self
    }

    /// Exactly the passes `range` of the run.
    pub fn pass_range(mut self, range: Range<u32>) -> Self {
        self.pass_range = Some(range);
        self
    }

    /// As many whole passes as fit into `time`.
    pub fn time(mut self, time: Duration) -> Self {
        self.time = Some(time);
        self
    }

    /// Until the relative error estimate is at most `target`.
    pub fn until(mut self, target: f64) -> Self {
        self.until = Some(target);
        self
    }

    /// Passes before `until` trusts the estimate.
    pub fn min_passes(mut self, passes: u32) -> Self {
        self.min_passes = Some(passes);
        self
    }

    /// Worker threads.
    pub fn threads(mut self, threads: usize) -> Self {
        self.threads = Some(threads);
        self
    }

    /// A flag that stops the render when set.
    pub fn cancel(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// Where progress is shown.
    pub fn progress(mut self, progress: Progress) -> Self {
        self.progress = progress;
        self
    }

    /// Checks the options on their own (before a scene is loaded).
    pub fn validate(&self) -> Result<(), OptionsError> {
        let range = |name, rule: &str, found: String| OptionsError::Range {
            name,
            rule: rule.into(),
            found,
        };
        let max = passes::MAX_PASSES;
        if let Some(n) = self.passes
            && !(1..=max).contains(&n)
        {
            return Err(range(
                "passes",
                &format!("between 1 and {max}"),
                n.to_string(),
            ));
        }
        if let Some(t) = self.time
            && t.is_zero()
        {
            return Err(range("time", "greater than 0", format!("{t:?}")));
        }
        if let Some(e) = self.until
            && !(e > 0.0 && e.is_finite())
        {
            return Err(range("until", "a number greater than 0", e.to_string()));
        }
        if self.threads == Some(0) {
            return Err(range("threads", "at least 1", "0".into()));
        }
        if let Some(r) = &self.pass_range {
            if self.time.is_some() {
                return Err(OptionsError::Conflict("pass-range", "time"));
            }
            if self.until.is_some() {
                return Err(OptionsError::Conflict("pass-range", "until"));
            }
            if r.start >= r.end || r.end > max {
                return Err(OptionsError::PassRange {
                    start: r.start,
                    end: r.end,
                    problem: format!("must be A..B with A < B <= {max}"),
                });
            }
        }
        Ok(())
    }

    /// The schedule for `scene`, and the passes the run plans.
    pub fn schedule(&self, scene: &Scene) -> Result<(Schedule, Option<u32>), OptionsError> {
        self.validate()?;
        let scene_passes = scene
            .settings
            .passes
            .unwrap_or_else(|| default_passes(&scene.settings));
        let run_passes = self.passes.unwrap_or(scene_passes);
        let (start, end) = match &self.pass_range {
            Some(r) => {
                if r.end > run_passes {
                    return Err(OptionsError::PassRange {
                        start: r.start,
                        end: r.end,
                        problem: format!(
                            "ends after the run's {run_passes} passes (give the run's pass count with passes)"
                        ),
                    });
                }
                (r.start, Some(r.end))
            }
            None if self.time.is_some() || self.until.is_some() => (0, self.passes),
            None => (0, Some(run_passes)),
        };
        let planned = if self.pass_range.is_some() {
            Some(run_passes)
        } else {
            end
        };
        Ok((
            Schedule {
                start,
                end,
                time: self.time,
                until: self.until,
                min_passes: self.min_passes.unwrap_or(passes::MIN_PASSES_FOR_ESTIMATE),
                cancel: self.cancel.clone(),
            },
            planned,
        ))
    }

    /// Renders `scene`.
    pub fn render(&self, scene: &Scene) -> Result<PassRender, RenderError> {
        self.render_with(scene, |_| {})
    }

    /// Renders `scene`, calling `on_pass` after every pass (for checkpoints, live views,
    /// callbacks) on the thread that runs the render.
    pub fn render_with<F>(&self, scene: &Scene, mut on_pass: F) -> Result<PassRender, RenderError>
    where
        F: FnMut(&PassUpdate<'_>) + Send,
    {
        let (schedule, planned) = self.schedule(scene)?;
        let progress = &self.progress;
        let mut run = move || {
            let mut renderer = pass_renderer(scene);
            passes::run(renderer.as_mut(), &schedule, progress, &mut on_pass)
        };
        let outcome = match self.threads {
            Some(threads) => rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| RenderError::Threads(e.to_string()))?
                .install(run),
            None => run(),
        }?;
        let planned = planned.unwrap_or(outcome.range.end);
        Ok(PassRender {
            outcome,
            planned,
            variance: scene.settings.layers.contains(&LayerKind::Variance),
        })
    }
}

/// Why a render did not run.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// Bad options.
    #[error(transparent)]
    Options(#[from] OptionsError),
    /// The worker threads could not start.
    #[error("starting the worker threads: {0}")]
    Threads(String),
    /// The integrator broke the pass contract.
    #[error(transparent)]
    Run(#[from] passes::RunError),
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene() -> Scene {
        let source = crate::scenes::find("seed-spheres-pbr").unwrap().source;
        let mut scene =
            crate::io::scene::toml::parse(source, std::path::Path::new("seed-spheres-pbr.toml"))
                .unwrap();
        // The scene renders progressively; these tests are about the passes of the others,
        // which repeat a whole render (photon mapping with a global map, as the scene once was).
        scene.settings.integrator = Integrator::PhotonMapping;
        scene.settings.passes = None;
        scene.camera.width = 24;
        scene.camera.height = 18;
        scene.settings.samples_per_pixel = 1;
        scene.settings.photons = 2000;
        scene.settings.global_photons = 1000;
        // A single pass unless a test asks for more (the shipped scene asks for 16).
        scene.settings.passes = None;
        scene
    }

    #[test]
    fn pass_zero_is_the_plain_render_and_later_passes_differ() {
        let scene = scene();
        let plain = render(&scene, &Progress::hidden()).image;
        let out = RenderOptions::new().passes(1).render(&scene).unwrap();
        assert_eq!(out.image(), plain);
        let two = RenderOptions::new()
            .pass_range(1..2)
            .passes(2)
            .render(&scene)
            .unwrap();
        assert_ne!(two.image(), plain);
    }

    #[test]
    fn options_are_checked() {
        let scene = scene();
        let bad = |o: RenderOptions| o.schedule(&scene).unwrap_err().to_string();
        assert!(bad(RenderOptions::new().passes(0)).contains("passes must be between 1"));
        assert!(bad(RenderOptions::new().until(0.0)).contains("until must be"));
        assert!(bad(RenderOptions::new().pass_range(3..3).passes(8)).contains("3..3"));
        assert!(
            bad(RenderOptions::new().pass_range(0..4)).contains("ends after the run's 1 passes")
        );
        assert!(bad(RenderOptions::new().pass_range(0..4).passes(4).until(0.1)).contains("cannot"));
        let (s, planned) = RenderOptions::new().until(0.1).schedule(&scene).unwrap();
        assert_eq!((s.end, planned), (None, None));
        let (s, planned) = RenderOptions::new()
            .pass_range(2..4)
            .passes(8)
            .schedule(&scene)
            .unwrap();
        assert_eq!((s.start, s.end, planned), (2, Some(4), Some(8)));
    }
}
