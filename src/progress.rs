//! Progress reporting: bars on a terminal, nothing elsewhere.

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Where the render phases report how far they are.
pub struct Progress {
    bars: Option<MultiProgress>,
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

    /// A bar for a phase of `len` steps.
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
}
