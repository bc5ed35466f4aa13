//! The limits of one planning call, shared by all its sub-goal searches: one deadline and one
//! memory bound over the whole call (the sub-goal list, every running search, every tree kept),
//! and a stop flag so that once one search hits a limit the others end at their next check
//! instead of running on for an answer that will be discarded.

use crate::types::Limit;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

pub(crate) struct Budget {
    deadline: Option<Instant>,
    max_memory: Option<usize>,
    /// Bytes currently charged by the call (sub-goal list, searches, kept trees).
    used: AtomicUsize,
    /// Set once any search of the call hit a limit.
    stop: AtomicBool,
}

impl Budget {
    pub fn new(deadline: Option<Instant>, max_memory: Option<usize>) -> Self {
        Budget {
            deadline,
            max_memory,
            used: AtomicUsize::new(0),
            stop: AtomicBool::new(false),
        }
    }

    /// Whether the deadline has passed.
    pub fn past_deadline(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Whether another search of the call already hit a limit.
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Ends every other search of the call at its next check.
    pub fn stop(&self) {
        self.stop.store(true, Ordering::Relaxed);
    }

    pub fn charge(&self, bytes: usize) {
        self.used.fetch_add(bytes, Ordering::Relaxed);
    }

    pub fn release(&self, bytes: usize) {
        // Never below zero, even if a caller releases more than it charged.
        let _ = self
            .used
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |u| {
                Some(u.saturating_sub(bytes))
            });
    }

    /// Whether the call as a whole holds more than the memory bound.
    pub fn over_memory(&self) -> bool {
        self.max_memory
            .is_some_and(|m| self.used.load(Ordering::Relaxed) > m)
    }

    /// The limit the call has hit now, if any (time first: it is the one a user set last).
    pub fn exceeded(&self) -> Option<Limit> {
        if self.past_deadline() {
            Some(Limit::Time)
        } else if self.over_memory() {
            Some(Limit::Memory)
        } else {
            None
        }
    }
}

/// What one search has charged to a [`Budget`]; moves the charge up or down to the search's
/// current holding, and gives it all back when dropped.
pub(crate) struct Charge<'a> {
    budget: &'a Budget,
    held: usize,
}

impl<'a> Charge<'a> {
    pub fn new(budget: &'a Budget) -> Self {
        Charge { budget, held: 0 }
    }

    /// Sets this search's holding to `bytes`.
    pub fn set(&mut self, bytes: usize) {
        if bytes > self.held {
            self.budget.charge(bytes - self.held);
        } else {
            self.budget.release(self.held - bytes);
        }
        self.held = bytes;
    }

    /// Sets this search's holding to `bytes`, then says why the search must end now, if it
    /// must: another search stopped the call, or a limit is passed (then the call stops).
    pub fn set_and_check(&mut self, bytes: usize) -> Option<Halt> {
        self.set(bytes);
        if self.budget.stopped() {
            return Some(Halt::Stopped);
        }
        let limit = self.budget.exceeded()?;
        self.budget.stop();
        Some(Halt::Limit(limit))
    }
}

/// Why a search ends before its result: see [`Charge::set_and_check`].
pub(crate) enum Halt {
    /// Another search of the same call hit a limit first.
    Stopped,
    Limit(Limit),
}

impl Drop for Charge<'_> {
    fn drop(&mut self) {
        self.budget.release(self.held);
    }
}
