//! The progress bar of a long run, on stderr, driven by the run's simulated time.
//!
//! It appears only when stderr is a terminal, `--quiet` is not given, and the run has taken
//! more than [`SHOW_AFTER`] already: a run that ends sooner prints nothing. It is cleared
//! when the run ends, so it never mixes with the results.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long a run goes on before its bar appears.
pub const SHOW_AFTER: Duration = Duration::from_secs(1);

/// Steps of the bar: tenths of a percent of the simulated time.
const STEPS: u64 = 1000;

/// The progress of one run.
pub struct RunProgress {
    enabled: bool,
    started: Instant,
    t_end: f64,
    bar: Option<ProgressBar>,
}

impl RunProgress {
    /// A progress bar for a run to `t_end` seconds of simulated time.
    pub fn new(t_end: f64, quiet: bool) -> RunProgress {
        let enabled = !quiet && std::io::stderr().is_terminal() && t_end.is_finite() && t_end > 0.0;
        RunProgress { enabled, started: Instant::now(), t_end, bar: None }
    }

    /// The run has reached simulated time `t`.
    pub fn update(&mut self, t: f64) {
        if !self.enabled {
            return;
        }
        if self.bar.is_none() {
            if self.started.elapsed() < SHOW_AFTER {
                return;
            }
            let bar = ProgressBar::with_draw_target(Some(STEPS), ProgressDrawTarget::stderr());
            let template = "simulating {wide_bar} {msg}";
            if let Ok(style) = ProgressStyle::with_template(template) {
                bar.set_style(style.progress_chars("=> "));
            }
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            let fraction = (t / self.t_end).clamp(0.0, 1.0);
            bar.set_position((fraction * STEPS as f64) as u64);
            // The time to go from this run's own rate: the bar started late, so its own
            // estimate would see the first jump as instantaneous.
            let elapsed = self.started.elapsed().as_secs_f64();
            let to_go = if fraction > 0.0 { elapsed * (1.0 - fraction) / fraction } else { 0.0 };
            bar.set_message(format!(
                "{t:.1} of {:.1} s, {elapsed:.0} s elapsed, about {to_go:.0} s to go",
                self.t_end
            ));
        }
    }

    /// The run has ended: clear the bar.
    pub fn finish(self) {
        if let Some(bar) = self.bar {
            bar.finish_and_clear();
        }
    }
}
