//! Progress reporting: bars on a terminal, nothing elsewhere.
//!
//! A render shows one bar for its passes (done out of planned, elapsed time, and the current
//! error estimate once there are two passes) and, beneath it, a bar for the phase of the pass
//! in flight, cleared when the phase ends.

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Where the render phases report how far they are.
#[derive(Clone)]
pub struct Progress {
    bars: Option<MultiProgress>,
}

impl Default for Progress {
    fn default() -> Self {
        Self::hidden()
    }
}

impl std::fmt::Debug for Progress {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.bars.is_some() {
            "Progress(terminal)"
        } else {
            "Progress(hidden)"
        })
    }
}

impl Progress {
    /// No output (for tests, scripts and pipes).
    pub fn hidden() -> Self {
        Self { bars: None }
    }

    /// Bars on standard error.
    pub fn terminal() -> Self {
        Self {
            bars: Some(MultiProgress::with_draw_target(ProgressDrawTarget::stderr())),
        }
    }

    /// Whether anything is shown.
    pub fn is_visible(&self) -> bool {
        self.bars.is_some()
    }

    /// A bar for a phase of `len` steps. Finish it with `finish_and_clear` so that the bars of
    /// one pass do not pile up under those of the next.
    pub fn phase(&self, name: &str, len: u64) -> ProgressBar {
        let Some(bars) = &self.bars else {
            return ProgressBar::hidden();
        };
        let bar = bars.add(ProgressBar::new(len));
        let style = ProgressStyle::with_template(
            "{prefix:>14} [{bar:40.cyan/blue}] {percent:>3}% {elapsed_precise} eta {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
        bar.set_style(style);
        bar.set_prefix(name.to_string());
        bar
    }

    /// The bar of a run of passes: `planned` passes, or an open count (a time budget or an
    /// error target ends the run). Its message is the error estimate.
    pub fn passes(&self, planned: Option<u64>) -> ProgressBar {
        let Some(bars) = &self.bars else {
            return ProgressBar::hidden();
        };
        let (bar, template) = match planned {
            Some(n) => (
                ProgressBar::new(n),
                "{prefix:>14} [{bar:40.green/blue}] {pos}/{len} {elapsed_precise} {msg}",
            ),
            None => (
                ProgressBar::no_length(),
                "{prefix:>14} {spinner} {pos} done {elapsed_precise} {msg}",
            ),
        };
        let bar = bars.add(bar);
        let style = ProgressStyle::with_template(template)
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        bar.set_style(style);
        bar.set_prefix("passes");
        // Redraw on a clock too, so that the elapsed time moves during a long pass.
        bar.enable_steady_tick(std::time::Duration::from_millis(500));
        bar
    }
}
