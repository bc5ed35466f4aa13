//! Command-line options shared by several commands: the search limits and planner options that
//! every planning command flattens (one conversion to [`PlannerConfig`]), and the parser of
//! seconds-valued options, so every duration is checked once, at parse time (exit 2).

use clap::Args;
use obtea_exec::ExecConfig;
use obtea_logic::DnfLimits;
use obtea_planner::{Algorithm, PlannerConfig};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// When the command started: `--timeout` bounds the whole call from here (reading, DNF,
/// analyses, search), not only the search.
static CALL_STARTED: OnceLock<Instant> = OnceLock::new();

/// Records the start of the call; `main` calls it first thing (later calls change nothing).
pub fn mark_call_start() {
    CALL_STARTED.get_or_init(Instant::now);
}

fn call_started() -> Instant {
    *CALL_STARTED.get_or_init(Instant::now)
}

/// How long after `--timeout` the watchdog ends a call that is still running: time for a step
/// that checks the deadline to notice it and report where it stopped.
const WATCHDOG_GRACE: Duration = Duration::from_millis(250);

/// Default of `--max-expanded`: conditions expanded per sub-goal before "limit reached".
pub const DEFAULT_MAX_EXPANDED: usize = 1_000_000;

/// Default simulation step limit (`plan --max-steps`, and the benchmarks' simulations).
pub const DEFAULT_MAX_STEPS: usize = 10_000;

/// Longest duration any option accepts: one year. Far beyond any useful limit, and small
/// enough that adding it to the current instant can never overflow.
pub const MAX_SECONDS: f64 = 365.0 * 24.0 * 3600.0;

/// Parses a duration in seconds: finite, `0 ≤ s ≤` [`MAX_SECONDS`].
pub fn parse_seconds(s: &str) -> Result<Duration, String> {
    let x: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a number of seconds"))?;
    if !(x.is_finite() && (0.0..=MAX_SECONDS).contains(&x)) {
        return Err(format!(
            "{s} seconds: give a number from 0 to {MAX_SECONDS} (one year)"
        ));
    }
    Ok(Duration::from_secs_f64(x))
}

/// Parses a duration in seconds that must be more than zero.
pub fn parse_positive_seconds(s: &str) -> Result<Duration, String> {
    let d = parse_seconds(s)?;
    if d.is_zero() {
        return Err(format!("{s} seconds: must be more than 0"));
    }
    Ok(d)
}

/// The algorithm names accepted by `--planner`.
pub fn parse_algorithm(s: &str) -> Result<Algorithm, String> {
    s.parse()
}

/// Bounds on one planning call.
#[derive(Args, Clone, Debug)]
pub struct LimitArgs {
    /// Stop with "limit reached" after expanding this many conditions for one sub-goal.
    #[arg(long, default_value_t = DEFAULT_MAX_EXPANDED)]
    pub max_expanded: usize,
    /// Stop with "limit reached" after this many seconds (at most one year).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub timeout: Option<Duration>,
    /// Stop with "limit reached" when one sub-goal's search holds more than this many MiB.
    #[arg(long = "max-memory", value_name = "MIB", default_value_t = obtea_planner::DEFAULT_MAX_MEMORY >> 20)]
    pub max_memory_mib: usize,
    /// Refuse goals whose DNF has more terms than this (exit 3; the expansion is also bounded by
    /// --timeout and --max-memory, exit 5).
    #[arg(long, default_value_t = obtea_logic::DEFAULT_MAX_DNF_TERMS)]
    pub max_dnf_terms: usize,
}

impl LimitArgs {
    /// The instant by which the whole call must end (`--timeout` counted from the start).
    pub fn deadline(&self) -> Option<Instant> {
        self.timeout.and_then(|t| call_started().checked_add(t))
    }

    /// Ends the process with exit 5 shortly after the deadline if the call is still running
    /// then. Every step checks the deadline itself and stops with a located message; this
    /// covers the few that cannot (parsing a huge TOML file, freeing a million grounded facts),
    /// so `--timeout` bounds the whole call as documented.
    pub fn arm_timeout_watchdog(&self) {
        let (Some(deadline), Some(timeout)) = (self.deadline(), self.timeout) else {
            return;
        };
        let Some(end) = deadline.checked_add(WATCHDOG_GRACE) else {
            return;
        };
        std::thread::spawn(move || {
            std::thread::sleep(end.saturating_duration_since(Instant::now()));
            crate::output::note(format!(
                "error: the call did not end within --timeout {} s",
                timeout.as_secs_f64()
            ));
            std::process::exit(crate::exit::Code::LimitReached as i32);
        });
    }

    /// What is left of `--timeout` now (zero once it has passed).
    pub fn remaining(&self) -> Option<Duration> {
        self.deadline()
            .map(|d| d.saturating_duration_since(Instant::now()))
    }

    /// Bounds on the goal's DNF expansion: the term cap, a literal bound derived from
    /// `--max-memory` (about 32 bytes per literal held, transient copies included) and the
    /// call's deadline.
    pub fn dnf_limits(&self) -> DnfLimits {
        DnfLimits {
            max_terms: self.max_dnf_terms,
            max_literals: self.max_memory_mib.saturating_mul(1 << 20) / 32,
            deadline: self.deadline(),
        }
    }

    /// Bounds on grounding a PDDL task: the call's deadline, the DNF term cap of its goal and
    /// `--max-memory` for the search at import of actions kept with conditional effects.
    pub fn ground_options(&self) -> obtea_pddl::GroundOptions {
        obtea_pddl::GroundOptions {
            deadline: self.deadline(),
            max_dnf_terms: self.max_dnf_terms,
            max_search_bytes: self.max_memory_mib.saturating_mul(1 << 20),
            ..Default::default()
        }
    }

    /// The planner configuration: these limits, `algorithm` and `compaction_depth`; the
    /// timeout is what remains of `--timeout` when the planner starts.
    pub fn config(&self, algorithm: Algorithm, compaction_depth: usize) -> PlannerConfig {
        PlannerConfig {
            algorithm,
            compaction_depth,
            max_expanded: Some(self.max_expanded),
            timeout: self.remaining(),
            max_memory: Some(self.max_memory_mib.saturating_mul(1 << 20)),
        }
    }
}

/// The planner options of `obtea plan` (and of subcommands that plan one goal at a time).
#[derive(Args, Clone, Debug)]
pub struct PlannerArgs {
    /// Planner: obtea (optimal), obtea-astar (optimal, h_max-guided: fewer expansions),
    /// obtea-forward (optimal: forward A* with LM-cut, the tree the plan's regression chain)
    /// or bt-expansion (the AAAI 2021 baseline: sound, not optimal) [default: obtea;
    /// obtea-forward on PDDL input]
    #[arg(long, value_parser = parse_algorithm)]
    pub planner: Option<Algorithm>,
    #[command(flatten)]
    pub search: SearchArgs,
}

impl PlannerArgs {
    /// The planner chosen, or the default for the input (`pddl`: a PDDL domain and problem).
    pub fn algorithm(&self, pddl: bool) -> Algorithm {
        self.planner.unwrap_or(if pddl {
            Algorithm::PDDL_DEFAULT
        } else {
            Algorithm::Obtea
        })
    }

    /// Fixes the default for the input, so every later reading sees the one choice.
    pub fn resolve(&mut self, pddl: bool) {
        self.planner = Some(self.algorithm(pddl));
    }

    pub fn config(&self) -> PlannerConfig {
        self.search.config(self.algorithm(false))
    }
}

/// Everything but the choice of planner, for commands that run several planners.
#[derive(Args, Clone, Debug)]
pub struct SearchArgs {
    /// Maximum successive merges when compacting shared conditions (0 = no compaction).
    #[arg(long, default_value_t = obtea_planner::DEFAULT_COMPACTION_DEPTH)]
    pub compaction_depth: usize,
    #[command(flatten)]
    pub limits: LimitArgs,
}

impl SearchArgs {
    pub fn config(&self, algorithm: Algorithm) -> PlannerConfig {
        self.limits.config(algorithm, self.compaction_depth)
    }
}

/// The executor's bounds and planner, shared by `obtea run` and `obtea bench disturb`.
#[derive(Args)]
pub struct ExecArgs {
    /// Consecutive failures of one action retried before replanning.
    #[arg(long, default_value_t = 2)]
    pub retry_bound: u32,
    /// Ticks per run at most (`run`: exit 5 when reached).
    #[arg(long, default_value_t = 10_000)]
    pub max_ticks: u64,
    /// Replans per run at most (`run`: exit 5 when reached).
    #[arg(long, default_value_t = 100)]
    pub max_replans: u32,
    /// Planner for every (re)plan: obtea (uniform cost: its trees are optimal from every state
    /// a condition covers) or obtea-astar (h_max-guided: much faster replans, optimal from the
    /// replanning state, fewer conditions per tree).
    #[arg(long, default_value_t = Algorithm::Obtea, value_parser = |s: &str| s.parse::<Algorithm>())]
    pub planner: Algorithm,
}

impl ExecArgs {
    pub fn config(&self, time_limit: Option<Duration>) -> ExecConfig {
        ExecConfig {
            planner: PlannerConfig {
                algorithm: self.planner,
                ..Default::default()
            },
            retry_bound: self.retry_bound,
            max_ticks: self.max_ticks,
            max_replans: self.max_replans,
            time_limit,
            ..Default::default()
        }
    }
}
