//! Progress of long runs on stderr, as a user of a command-line planner
//! expects it: a bar with the elapsed time and the current state (gap,
//! energy, job) on a terminal (`indicatif`), one line a second when stderr
//! is not a terminal (a log file, CI), and nothing when quiet.
//!
//! ```
//! use mixcone_grasp::report::progress::Progress;
//! let mut p = Progress::new(true, Some(10), "steps");
//! for k in 0..10 {
//!     p.update(k + 1, || format!("step {k}"));
//! }
//! p.finish();
//! ```

use std::io::{IsTerminal, Write as _};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Where progress goes.
enum Shown {
    Quiet,
    Bar(ProgressBar),
    /// A line at most every second.
    Lines {
        last: Option<Instant>,
    },
}

/// One run's progress (module doc).
pub struct Progress {
    shown: Shown,
}

impl Progress {
    /// Progress towards `length` units (`None`: open-ended, a spinner),
    /// silent when `quiet`.
    pub fn new(quiet: bool, length: Option<u64>, unit: &str) -> Progress {
        let shown = if quiet {
            Shown::Quiet
        } else if std::io::stderr().is_terminal() {
            Shown::Bar(bar(length, unit))
        } else {
            Shown::Lines { last: None }
        };
        Progress { shown }
    }

    /// Moves to `position` with the message `message()` (built only when it
    /// can be shown; the bar redraws at most 20 times a second).
    pub fn update(&mut self, position: u64, message: impl FnOnce() -> String) {
        match &mut self.shown {
            Shown::Quiet => {}
            Shown::Bar(b) => {
                b.set_position(position);
                b.set_message(message());
            }
            Shown::Lines { last } => {
                if last.is_none_or(|t| t.elapsed() >= Duration::from_secs(1)) {
                    *last = Some(Instant::now());
                    let mut err = std::io::stderr();
                    let _ = writeln!(err, "{}", message());
                    let _ = err.flush();
                }
            }
        }
    }

    /// Prints a line above the bar (or as a line), whatever the rate.
    pub fn println(&self, line: &str) {
        match &self.shown {
            Shown::Quiet => {}
            Shown::Bar(b) => b.println(line),
            Shown::Lines { .. } => eprintln!("{line}"),
        }
    }

    /// Clears the bar (lines stay as printed).
    pub fn finish(self) {
        if let Shown::Bar(b) = self.shown {
            b.finish_and_clear();
        }
    }
}

fn bar(length: Option<u64>, unit: &str) -> ProgressBar {
    let b = ProgressBar::with_draw_target(length, ProgressDrawTarget::stderr());
    let template = match length {
        Some(_) => {
            format!("{{spinner}} [{{elapsed_precise}}] {{bar:30}} {{pos}}/{{len}} {unit} | {{msg}}")
        }
        None => format!("{{spinner}} [{{elapsed_precise}}] {{pos}} {unit} | {{msg}}"),
    };
    if let Ok(style) = ProgressStyle::with_template(&template) {
        b.set_style(style.progress_chars("=> "));
    }
    b.enable_steady_tick(Duration::from_millis(200));
    b
}
