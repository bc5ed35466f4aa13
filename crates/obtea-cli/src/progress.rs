//! One progress bar for the long-running commands (benchmarks, LLM evaluation), on stderr.
//! On a terminal it redraws in place (at most every 100 ms); otherwise (CI logs, pipes) it
//! prints a line at most every 5 s and at the end, so long runs still show they are alive.

use std::io::{IsTerminal, Write};
use std::time::{Duration, Instant};

pub struct Progress {
    label: String,
    total: usize,
    done: usize,
    quiet: bool,
    tty: bool,
    t0: Instant,
    last: Option<Instant>,
}

impl Progress {
    pub fn new(label: impl Into<String>, total: usize, quiet: bool) -> Self {
        Progress {
            label: label.into(),
            total,
            done: 0,
            quiet,
            tty: std::io::stderr().is_terminal(),
            t0: Instant::now(),
            last: None,
        }
    }

    /// Sets the number of finished items.
    pub fn update(&mut self, done: usize) {
        self.done = done;
        self.draw("");
    }

    /// One more item finished; `note` is shown after the counter.
    pub fn tick(&mut self, note: &str) {
        self.done += 1;
        self.draw(note);
    }

    fn draw(&mut self, note: &str) {
        if self.quiet {
            return;
        }
        let finished = self.done >= self.total;
        let every = if self.tty {
            Duration::from_millis(100)
        } else {
            Duration::from_secs(5)
        };
        if !finished && self.last.is_some_and(|t| t.elapsed() < every) {
            return;
        }
        self.last = Some(Instant::now());
        let width = 30;
        let filled = (self.done * width)
            .checked_div(self.total)
            .unwrap_or(width)
            .min(width);
        let line = format!(
            "{} [{}{}] {}/{} {:.0} s {note}",
            self.label,
            "#".repeat(filled),
            " ".repeat(width - filled),
            self.done,
            self.total,
            self.t0.elapsed().as_secs_f64()
        );
        let mut err = std::io::stderr();
        if self.tty {
            let _ = write!(err, "\r{line}\x1b[K");
        } else {
            let _ = writeln!(err, "{line}");
        }
        let _ = err.flush();
    }

    /// Clears the bar on a terminal.
    pub fn finish(&mut self) {
        if self.tty && !self.quiet {
            let _ = write!(std::io::stderr(), "\r\x1b[K");
            let _ = std::io::stderr().flush();
        }
    }
}
