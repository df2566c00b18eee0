//! Step line on stderr for the slow steps of a command (`analyze`, `curvature`, `geodesic`,
//! `spectrum`), only when stderr is a terminal: once a step has run for over a second, one
//! line, rewritten in place five times a second by a ticker thread (`egregium: analyze:
//! curvature … 2.4 s`), cleared at the end. Piped or redirected stderr gets nothing, so
//! logs and tests see only warnings and errors.

use std::io::{IsTerminal, Write};
use std::sync::{Arc, Condvar, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long a step runs before it is shown.
const SHOW_AFTER: Duration = Duration::from_secs(1);
/// How often the line is redrawn.
const TICK: Duration = Duration::from_millis(200);

/// What the ticker reads.
#[derive(Default)]
struct State {
    /// The running step and when it started.
    current: Option<(String, Instant)>,
    /// Whether a line is on the terminal.
    drawn: bool,
    /// Set at the end: the ticker clears the line and stops.
    finished: bool,
}

/// The steps of one run.
pub struct Progress {
    /// Shared with the ticker; `None` when stderr is not a terminal.
    shared: Option<Arc<(Mutex<State>, Condvar)>>,
    ticker: Option<JoinHandle<()>>,
}

impl Progress {
    /// A step line for `command` on stderr if stderr is a terminal, else a silent one.
    pub fn new(command: &'static str) -> Self {
        if !std::io::stderr().is_terminal() {
            return Self {
                shared: None,
                ticker: None,
            };
        }
        let shared = Arc::new((Mutex::new(State::default()), Condvar::new()));
        let for_ticker = Arc::clone(&shared);
        let ticker = std::thread::spawn(move || tick(command, &for_ticker));
        Self {
            shared: Some(shared),
            ticker: Some(ticker),
        }
    }

    /// Starts the step `name` (ending the one before).
    pub fn step(&mut self, name: &str) {
        if let Some(shared) = &self.shared {
            let mut s = shared.0.lock().unwrap_or_else(PoisonError::into_inner);
            s.current = Some((name.to_owned(), Instant::now()));
        }
    }

    /// Writes one line on stderr (a note), clearing the step line first so they do not mix.
    pub fn note(&self, line: &str) {
        let guard = self
            .shared
            .as_ref()
            .map(|sh| sh.0.lock().unwrap_or_else(PoisonError::into_inner));
        let mut err = std::io::stderr().lock();
        if let Some(mut s) = guard
            && s.drawn
        {
            let _ = write!(err, "\r\x1b[2K");
            s.drawn = false;
        }
        let _ = writeln!(err, "{line}");
    }

    /// Ends the last step, clears the line and stops the ticker.
    pub fn done(&mut self) {
        if let Some(shared) = &self.shared {
            shared
                .0
                .lock()
                .unwrap_or_else(PoisonError::into_inner)
                .finished = true;
            shared.1.notify_all();
        }
        if let Some(t) = self.ticker.take() {
            let _ = t.join();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.done();
    }
}

/// The ticker: redraws the line while the running step is slow, clears it at the end.
fn tick(command: &str, shared: &(Mutex<State>, Condvar)) {
    let mut s = shared.0.lock().unwrap_or_else(PoisonError::into_inner);
    loop {
        let line = match &s.current {
            Some((name, start)) if start.elapsed() >= SHOW_AFTER => Some(format!(
                "egregium: {command}: {name} … {:.1} s",
                start.elapsed().as_secs_f64()
            )),
            _ => None,
        };
        let mut err = std::io::stderr().lock();
        if s.finished {
            if s.drawn {
                let _ = write!(err, "\r\x1b[2K");
            }
            return;
        }
        match line {
            Some(l) => {
                let _ = write!(err, "\r\x1b[2K{l}");
                s.drawn = true;
            }
            None if s.drawn => {
                let _ = write!(err, "\r\x1b[2K");
                s.drawn = false;
            }
            None => {}
        }
        drop(err);
        s = shared
            .1
            .wait_timeout(s, TICK)
            .unwrap_or_else(PoisonError::into_inner)
            .0;
    }
}
