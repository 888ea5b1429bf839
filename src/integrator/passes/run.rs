//! The driver: renders passes by a [`Schedule`], accumulating them and applying its stopping
//! rules in the order the module documentation of [`super`] gives.

use super::{
    AccumulateError, Accumulator, MAX_PASSES, PassContext, PassImage, PassRenderer, RenderStats,
    Schedule, StopReason,
};
use crate::progress::Progress;
use std::time::{Duration, Instant};
/// What [`run`] tells its observer after each pass.
pub struct PassUpdate<'a> {
    /// Everything accumulated so far.
    pub accumulator: &'a Accumulator,
    /// The passes accumulated so far: `start .. start + accumulator.passes()`.
    pub range: std::ops::Range<u32>,
    /// The pass just finished.
    pub pass: &'a PassImage,
    /// Its wall-clock time in milliseconds.
    pub pass_ms: f64,
    /// Time since the run started.
    pub elapsed: Duration,
    /// The relative error estimate now (from two passes on).
    pub error_estimate: Option<f64>,
}

/// A finished run of passes.
#[derive(Clone, Debug)]
pub struct RunOutcome {
    /// The accumulated passes.
    pub accumulator: Accumulator,
    /// The passes rendered: `start .. start + accumulator.passes()`.
    pub range: std::ops::Range<u32>,
    /// Why the run ended.
    pub stop: StopReason,
    /// The radius the last pass reported.
    pub radius: Option<f32>,
    /// Counts and phase times summed over the passes.
    pub stats: RenderStats,
    /// Wall-clock time of each pass, in milliseconds.
    pub pass_ms: Vec<f64>,
    /// Wall-clock time of the whole run, in milliseconds.
    pub total_ms: f64,
}

impl RunOutcome {
    /// The relative error estimate over all pixels.
    pub fn error_estimate(&self) -> Option<f64> {
        self.accumulator.relative_error(None)
    }
}

/// Why a run produced nothing.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The renderer dropped its first pass although it was not asked to stop.
    #[error("the integrator returned no image for pass {0}")]
    NoFirstPass(u32),
    /// A pass did not fit the others.
    #[error("pass {index}: {source}")]
    Pass {
        /// The pass.
        index: u32,
        /// What did not fit.
        source: AccumulateError,
    },
}

/// Renders passes by `schedule`, calling `on_pass` after each one. See the module
/// documentation for the order of the stopping rules.
pub fn run(
    renderer: &mut dyn PassRenderer,
    schedule: &Schedule,
    progress: &Progress,
    on_pass: &mut dyn FnMut(&PassUpdate<'_>),
) -> Result<RunOutcome, RunError> {
    let start = Instant::now();
    let deadline = schedule.time.map(|t| start + t);
    let planned = schedule
        .end
        .map(|e| u64::from(e.saturating_sub(schedule.start)));
    let bar = progress.passes(planned);
    let mut accumulator: Option<Accumulator> = None;
    let mut stats = RenderStats::default();
    let mut pass_ms = Vec::new();
    let mut radius = None;
    let mut index = schedule.start;
    let stop = loop {
        if schedule.end.is_some_and(|end| index >= end) || index >= MAX_PASSES {
            break StopReason::Completed;
        }
        let done = pass_ms.len();
        if done > 0 {
            if schedule.cancelled() {
                break StopReason::Interrupted;
            }
            if let Some(budget) = schedule.time {
                let mean = pass_ms.iter().sum::<f64>() / done as f64;
                if start.elapsed().as_secs_f64() * 1e3 + mean > budget.as_secs_f64() * 1e3 {
                    break StopReason::Time;
                }
            }
        }
        let context = PassContext {
            progress,
            cancel: schedule.cancel.as_deref(),
            deadline,
            droppable: done > 0,
        };
        let pass_start = Instant::now();
        let Some(pass) = renderer.render_pass(index, &context) else {
            if done == 0 {
                return Err(RunError::NoFirstPass(index));
            }
            break if schedule.cancelled() {
                StopReason::Interrupted
            } else {
                StopReason::Time
            };
        };
        let ms = pass_start.elapsed().as_secs_f64() * 1e3;
        let acc = accumulator.get_or_insert_with(|| Accumulator::like(&pass));
        acc.add(index, &pass)
            .map_err(|source| RunError::Pass { index, source })?;
        pass_ms.push(ms);
        stats.add(&pass.stats);
        radius = pass.radius;
        let error_estimate = acc.relative_error(None);
        bar.inc(1);
        if let Some(e) = error_estimate {
            bar.set_message(format!("error {:.2} %", 100.0 * e));
        }
        on_pass(&PassUpdate {
            accumulator: acc,
            range: schedule.start..index + 1,
            pass: &pass,
            pass_ms: ms,
            elapsed: start.elapsed(),
            error_estimate,
        });
        index += 1;
        if let (Some(target), Some(e)) = (schedule.until, error_estimate)
            && acc.passes() >= u64::from(schedule.min_passes.max(2))
            && e <= target
        {
            break StopReason::ErrorTarget;
        }
    };
    bar.finish();
    let accumulator = accumulator.ok_or(RunError::NoFirstPass(schedule.start))?;
    let total_ms = start.elapsed().as_secs_f64() * 1e3;
    stats.times.total_ms = total_ms;
    Ok(RunOutcome {
        range: schedule.start..schedule.start + accumulator.passes() as u32,
        accumulator,
        stop,
        radius,
        stats,
        pass_ms,
        total_ms,
    })
}
