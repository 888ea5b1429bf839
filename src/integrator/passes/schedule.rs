//! How many passes a run renders and when it stops: the limits, the defaults, the
//! [`Schedule`] and the [`StopReason`].

use serde::Serialize;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Most passes a render may plan (so that a pass index and a count fit every file field).
pub const MAX_PASSES: u32 = 1 << 24;

/// Passes `--until` waits for before it trusts the error estimate. With fewer, the sample
/// variance of heavy-tailed caustic paths is most often an underestimate (the rare bright
/// samples have not yet turned up), and the estimate's own relative spread per pixel is about
/// `sqrt(2 / (N − 1))`: 53 % at 8 passes, against 100 % at 3.
pub const MIN_PASSES_FOR_ESTIMATE: u32 = 8;

/// When a run of passes stops.
#[derive(Clone, Debug)]
pub struct Schedule {
    /// The first pass to render.
    pub start: u32,
    /// One past the last pass to render; `None`: no limit (a time budget or error target, or
    /// a cancellation, ends the run).
    pub end: Option<u32>,
    /// Time budget: passes are started only while they fit.
    pub time: Option<Duration>,
    /// Error target: stop once the relative error estimate is at most this.
    pub until: Option<f64>,
    /// Passes before the error target is trusted.
    pub min_passes: u32,
    /// Set from anywhere (another thread, a signal handler) to stop after the pass in flight,
    /// or during it from the second pass on.
    pub cancel: Option<Arc<AtomicBool>>,
}

impl Schedule {
    /// Exactly the passes `range`.
    pub fn range(range: std::ops::Range<u32>) -> Self {
        Self {
            start: range.start,
            end: Some(range.end),
            time: None,
            until: None,
            min_passes: MIN_PASSES_FOR_ESTIMATE,
            cancel: None,
        }
    }

    pub(super) fn cancelled(&self) -> bool {
        self.cancel
            .as_ref()
            .is_some_and(|c| c.load(Ordering::Relaxed))
    }
}

/// Why a run of passes ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    /// Every pass of the range was rendered.
    Completed,
    /// The next pass would not have fitted into the time budget (or did not, and was dropped).
    Time,
    /// The error estimate reached the target.
    ErrorTarget,
    /// Cancelled (Ctrl-C, a signal, the library's flag).
    Interrupted,
}
