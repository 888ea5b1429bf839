//! Rendering, end to end: a whole render of a scene by its integrator ([`render`]), and a
//! render of many passes as [`RenderOptions`] schedule them. The integrators, and the pass
//! machinery they share, are [`crate::integrator`]'s; this module only chooses and drives.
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

use crate::film::{Image, Layer, LayerKind};
use crate::integrator::passes::{self, PassUpdate, RunOutcome, Schedule, StopReason};
pub use crate::integrator::passes::{PhaseTimes, RenderStats};
use crate::integrator::{Prepared, default_passes};
use crate::progress::Progress;
use crate::scene::Scene;
use std::ops::Range;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// A finished render.
pub struct Rendered {
    /// The linear image.
    pub image: Image,
    /// Counts and timings.
    pub stats: RenderStats,
}

/// Renders `scene` on the current rayon thread pool: for `"progressive"` all of the scene's
/// passes (their mean); for the others one pass — pass 0, with the scene's own seed — which is
/// a whole render ([`crate::integrator::render`]). [`RenderOptions`] renders any number of
/// passes of any integrator.
pub fn render(scene: &Scene, progress: &Progress) -> Rendered {
    let pass = crate::integrator::render(scene, progress);
    Rendered {
        image: pass.image,
        stats: pass.stats,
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
///   the integrator's default ([`crate::integrator::default_passes`]);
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

    /// The part of the error estimate that is the merging radius's bias, where the
    /// integrator measures it (`vcm`).
    pub fn bias_estimate(&self) -> Option<f64> {
        self.outcome.accumulator.relative_bias(None)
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
            let mut integrator = Prepared::new(scene);
            passes::run(&mut integrator, &schedule, progress, &mut on_pass)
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
    use crate::scene::Integrator;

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
