//! Progress on stderr for work that takes longer than a second.

use std::time::Instant;

/// Prints stage messages on stderr once the work has run for a second (quick runs stay silent);
/// nothing at all when quiet.
pub(crate) struct Progress {
    quiet: bool,
    start: Instant,
    pending: Option<String>,
}

/// After this long, messages are printed.
const DELAY_SECONDS: f64 = 1.0;

impl Progress {
    pub(crate) fn new(quiet: bool) -> Self {
        Self { quiet, start: Instant::now(), pending: None }
    }
    /// One message; the latest held-back message is printed first when the delay has passed.
    pub(crate) fn note(&mut self, message: &str) {
        if self.quiet {
            return;
        }
        let t = self.start.elapsed().as_secs_f64();
        if t < DELAY_SECONDS {
            self.pending = Some(message.to_string());
            return;
        }
        if let Some(p) = self.pending.take() {
            eprintln!("[{t:6.1}s] {p}");
        }
        eprintln!("[{t:6.1}s] {message}");
    }
}
