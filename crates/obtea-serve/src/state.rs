//! What every request shares: the scenarios (grounded once, with their lexicons), the server's
//! limits, and the planning slots — CPU work runs on the blocking pool, at most `workers` at a
//! time, with a bounded queue in front, so a long plan never stalls the async threads and a
//! flood of requests is answered 503 instead of piling up.

use crate::error::ApiError;
use obtea_intent::Lexicon;
use obtea_scenario::Scenario;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};
use tokio::sync::Semaphore;

/// The server's limits. A request may ask for less of the planner limits, never more.
#[derive(Clone, Debug)]
pub struct ServeConfig {
    /// Plans (and other CPU work: parsing, simulation, export) running at once.
    pub workers: usize,
    /// Requests waiting for a slot beyond the running ones; more are answered 503.
    pub max_queued: usize,
    /// Largest request body, in bytes.
    pub max_body_bytes: usize,
    /// Wall-clock bound of one request's planning, waiting for its slot included (the CLI's
    /// `--timeout`).
    pub timeout: Duration,
    /// Bytes one plan may hold (the CLI's `--max-memory`).
    pub max_memory: usize,
    /// Conditions expanded per sub-goal (the CLI's `--max-expanded`).
    pub max_expanded: usize,
    /// Terms of a goal's DNF (the CLI's `--max-dnf-terms`).
    pub max_dnf_terms: usize,
    /// Ticks one simulation request may run.
    pub max_steps: usize,
    /// Characters of an instruction.
    pub max_instruction_chars: usize,
    /// Time a client has to send a request's headers (from the connection's opening, or the
    /// previous answer on a kept-alive one), and then again its body: past it the connection
    /// is closed (headers) or the request answered 408 (body). A slow client cannot hold a
    /// connection open for longer.
    pub read_timeout: Duration,
}

impl Default for ServeConfig {
    fn default() -> Self {
        ServeConfig {
            workers: std::thread::available_parallelism().map_or(2, |n| n.get()),
            max_queued: 64,
            max_body_bytes: 1 << 20,
            timeout: Duration::from_secs(10),
            max_memory: obtea_planner::DEFAULT_MAX_MEMORY,
            max_expanded: 1_000_000,
            max_dnf_terms: obtea_logic::DEFAULT_MAX_DNF_TERMS,
            max_steps: 10_000,
            max_instruction_chars: 2_000,
            read_timeout: Duration::from_secs(10),
        }
    }
}

/// A scenario the server holds, with what the intent parser needs of it, built once.
pub struct Loaded {
    pub scenario: Scenario,
    pub lexicon: Lexicon,
}

pub struct App {
    pub scenarios: Vec<Arc<Loaded>>,
    pub config: ServeConfig,
    slots: Arc<Semaphore>,
    /// Requests admitted to the slots: running plus waiting.
    admitted: AtomicUsize,
}

/// Gives the admission back when the request ends, however it ends.
struct Admission<'a>(&'a AtomicUsize);

impl Drop for Admission<'_> {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

impl App {
    pub fn new(scenarios: Vec<Scenario>, config: ServeConfig) -> App {
        let config = ServeConfig {
            workers: config.workers.max(1),
            ..config
        };
        App {
            scenarios: scenarios
                .into_iter()
                .map(|scenario| {
                    let lexicon = Lexicon::build(&scenario).0;
                    Arc::new(Loaded { scenario, lexicon })
                })
                .collect(),
            slots: Arc::new(Semaphore::new(config.workers)),
            admitted: AtomicUsize::new(0),
            config,
        }
    }

    /// The scenario called `name`.
    pub fn scenario(&self, name: &str) -> Result<Arc<Loaded>, ApiError> {
        self.scenarios
            .iter()
            .find(|l| l.scenario.name == name)
            .cloned()
            .ok_or_else(|| ApiError::UnknownScenario {
                name: name.into(),
                known: self
                    .scenarios
                    .iter()
                    .map(|l| l.scenario.name.clone())
                    .collect(),
            })
    }

    /// Runs `work` on the blocking pool once a slot is free, waiting at most until `deadline`;
    /// 503 when the queue is full or the wait outlasts the deadline.
    pub async fn run_blocking<T: Send + 'static>(
        &self,
        deadline: Instant,
        work: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
    ) -> Result<T, ApiError> {
        let busy = || ApiError::Busy {
            workers: self.config.workers,
            queued: self.config.max_queued,
        };
        let capacity = self.config.workers + self.config.max_queued;
        if self.admitted.fetch_add(1, Ordering::SeqCst) >= capacity {
            self.admitted.fetch_sub(1, Ordering::SeqCst);
            return Err(busy());
        }
        let _admission = Admission(&self.admitted);
        let wait = deadline.saturating_duration_since(Instant::now());
        let permit = match tokio::time::timeout(wait, self.slots.clone().acquire_owned()).await {
            Ok(Ok(p)) => p,
            _ => return Err(busy()),
        };
        let joined = tokio::task::spawn_blocking(move || {
            let out = work();
            drop(permit);
            out
        })
        .await;
        joined.map_err(|e| ApiError::Internal(format!("a worker stopped: {e}")))?
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn past_the_workers_and_the_queue_a_request_is_refused_at_once() {
        let app = Arc::new(App::new(
            vec![],
            ServeConfig {
                workers: 1,
                max_queued: 1,
                ..ServeConfig::default()
            },
        ));
        let (release, hold) = std::sync::mpsc::channel::<()>();
        let far = Instant::now() + Duration::from_secs(60);
        let running = {
            let app = app.clone();
            tokio::spawn(async move {
                app.run_blocking(far, move || {
                    hold.recv().ok();
                    Ok(1)
                })
                .await
            })
        };
        tokio::time::sleep(Duration::from_millis(200)).await;
        let queued = {
            let app = app.clone();
            tokio::spawn(async move { app.run_blocking(far, || Ok(2)).await })
        };
        tokio::time::sleep(Duration::from_millis(200)).await;
        // One running, one waiting: the third is refused without waiting.
        let t0 = Instant::now();
        let third = app.run_blocking(far, || Ok(3)).await;
        assert!(matches!(third, Err(ApiError::Busy { .. })));
        assert!(t0.elapsed() < Duration::from_secs(5));
        // Once the slot is free, even a request with little time left gets it.
        let soon = Instant::now() + Duration::from_millis(50);
        release.send(()).unwrap();
        assert_eq!(running.await.unwrap().unwrap(), 1);
        assert_eq!(queued.await.unwrap().unwrap(), 2);
        assert_eq!(app.run_blocking(soon, || Ok(4)).await.unwrap(), 4);
    }
}
