//! Replanning latency on VirtualHome (300 BTPG goals) and the café (210): the states are the
//! ones where the executor really had to replan in seeded disturbed runs (obtea-exec's
//! `DisturbedWorld`, event rate 0.2 per action, failure rate 0.1, 20 seeds per goal: the
//! disturbance benchmark's setting); each replan builds a fresh planning
//! context for the observed state and plans, as `Executor` does on a cache miss. Criterion
//! reports the time per replan (throughput: one element per replan); the pre-pass prints the
//! mean and p99 of single replans on stderr for obtea and obtea-astar (target: p99 ≤ 5 ms on
//! VirtualHome).
//! `cargo bench -p obtea-benches --bench replan`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use obtea_benches::scenario;
use obtea_exec::{
    ContextCache, DisturbConfig, DisturbedWorld, Event, ExecConfig, Executor, LiveWorld,
};
use obtea_planner::{plan_with_context, Algorithm, PlannerConfig};
use obtea_scenario::{datasets, ActionId, Condition, Goal, Scenario, State};
use std::time::{Duration, Instant};

/// A disturbed world that remembers the last state it showed the executor.
struct Recording<'s> {
    inner: DisturbedWorld<'s>,
    last: Option<State>,
}

impl LiveWorld for Recording<'_> {
    type Error = std::convert::Infallible;
    fn observe(&mut self) -> Result<State, Self::Error> {
        let s = self.inner.observe()?;
        self.last = Some(s.clone());
        Ok(s)
    }
    fn act(&mut self, a: ActionId) -> Result<obtea_bt::Status, Self::Error> {
        self.inner.act(a)
    }
}

fn goals(sc: &Scenario, prefix: &str) -> Vec<Goal> {
    datasets::btpg_goals(&datasets::default_dir(), prefix)
        .unwrap_or_else(|e| panic!("{e}"))
        .iter()
        .map(|(_, g)| sc.parse_goal(&g.goal).unwrap())
        .collect()
}

/// (sub-goals, observed state) of every failure-caused replan in disturbed runs of every goal.
fn replan_states(sc: &Scenario, goals: &[Goal], seeds: u64) -> Vec<(Vec<Condition>, State)> {
    let cfg = DisturbConfig {
        event_rate: 0.2,
        failure_rate: 0.1,
        max_disturbances: 20,
    };
    let mut out = Vec::new();
    for (i, g) in goals.iter().enumerate() {
        for seed in 0..seeds {
            let mut w = Recording {
                inner: DisturbedWorld::new(
                    sc,
                    sc.initial_state.clone(),
                    cfg,
                    seed * 7919 + i as u64,
                ),
                last: None,
            };
            let mut ex = Executor::new(sc, g, ExecConfig::default());
            // Step by hand so the state seen at each tree failure can be taken.
            loop {
                let mut failed = false;
                let done = ex
                    .step(&mut w, &mut |e: &Event| {
                        failed |= matches!(e, Event::TreeFailed { .. });
                    })
                    .unwrap()
                    .is_some();
                if let (true, Some(s)) = (failed, &w.last) {
                    out.push((g.subgoals(sc.n_atoms()), s.clone()));
                }
                if done {
                    break;
                }
            }
        }
    }
    out
}

fn replan(sc: &Scenario, subgoals: &[Condition], state: &State, cfg: &PlannerConfig) {
    let ctx = ContextCache::new(0).get(sc, state);
    // An unreachable goal is a valid replan answer too; it costs the same analysis.
    let _ = std::hint::black_box(plan_with_context(sc, &ctx, subgoals, cfg));
}

fn family(c: &mut Criterion, file: &str, prefix: &str) {
    let sc = scenario(file);
    let goals = goals(&sc, prefix);
    let cases = replan_states(&sc, &goals, 20);
    let cfg = PlannerConfig::default();
    // Single replans, each timed (best of 3 per state, against noise from other processes),
    // for the planner the executor uses (obtea) and for the A* variant.
    for algorithm in [Algorithm::Obtea, Algorithm::ObteaAstar] {
        let acfg = PlannerConfig {
            algorithm,
            ..Default::default()
        };
        let mut single: Vec<Duration> = cases
            .iter()
            .map(|(g, s)| {
                (0..3)
                    .map(|_| {
                        let t0 = Instant::now();
                        replan(&sc, g, s, &acfg);
                        t0.elapsed()
                    })
                    .min()
                    .unwrap_or_default()
            })
            .collect();
        single.sort();
        let p99 = single[(single.len() * 99).div_ceil(100).max(1) - 1];
        let mean = single.iter().sum::<Duration>() / single.len().max(1) as u32;
        eprintln!(
            "{prefix} {algorithm}: {} replan states; single replan mean {:.3} ms, p99 {:.3} ms, max {:.3} ms",
            cases.len(),
            mean.as_secs_f64() * 1e3,
            p99.as_secs_f64() * 1e3,
            single.last().map_or(0.0, |d| d.as_secs_f64() * 1e3)
        );
    }
    let mut group = c.benchmark_group(format!("replan_{prefix}"));
    group.throughput(Throughput::Elements(cases.len() as u64));
    group.bench_function("disturbed_states", |b| {
        b.iter(|| {
            for (g, s) in &cases {
                replan(&sc, g, s, &cfg);
            }
        })
    });
    group.finish();
}

fn bench(c: &mut Criterion) {
    family(c, "virtualhome.toml", "VH");
    family(c, "cafe.toml", "RW");
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
