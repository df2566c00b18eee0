//! Step lines on stderr for the slow steps of `analyze`, only when stderr is a terminal:
//! one line, rewritten in place (`egregium: analyze: curvature …`), for each step that has
//! run for over a second, cleared at the end. Piped or redirected stderr gets nothing, so
//! logs and tests see only warnings and errors.

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

/// How long a step runs before it is shown.
const SHOW_AFTER: Duration = Duration::from_secs(1);

/// The running step, shown once it is slow.
pub struct Progress {
    /// Whether to draw at all (stderr is a terminal).
    enabled: bool,
    /// The step running and when it started.
    current: Option<(String, Instant)>,
    /// Whether a line is on the terminal and must be cleared.
    drawn: bool,
}

impl Progress {
    /// A progress line on stderr if stderr is a terminal, else a silent one.
    pub fn new() -> Self {
        Self {
            enabled: std::io::stderr().is_terminal(),
            current: None,
            drawn: false,
        }
    }

    /// Ends the running step and starts `name`. The finished step is shown (with its time)
    /// if it took over a second; the new one is shown when it too is slow, at the next call.
    pub fn step(&mut self, name: &str) {
        self.finish_current();
        self.current = Some((name.to_owned(), Instant::now()));
    }

    /// Ends the last step and clears the line.
    pub fn done(&mut self) {
        self.finish_current();
        if self.drawn {
            let _ = write!(std::io::stderr(), "\r\x1b[2K");
            self.drawn = false;
        }
    }

    fn finish_current(&mut self) {
        let Some((name, start)) = self.current.take() else {
            return;
        };
        let took = start.elapsed();
        if self.enabled && took >= SHOW_AFTER {
            let _ = write!(
                std::io::stderr(),
                "\r\x1b[2Kegregium: analyze: {name} took {:.1} s",
                took.as_secs_f64()
            );
            self.drawn = true;
        }
    }
}
