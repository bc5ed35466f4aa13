//! Seeded random planning problems following the protocol of the random experiment of OBTEA
//! (Chen, Cai et al., IJCAI 2024), as the authors' experiment script generates them, and the
//! runner that plans, executes and scores them (`experiment`).
//!
//! The protocol, per problem (see `docs/results.md` for where it departs from the script):
//! - `|Pc|` condition predicates, `|O|` objects; one object `o*` is chosen uniformly;
//! - start: each condition predicate holds with probability 0.5 (at `o*` only);
//! - a main path of `depth` action predicates: from the current state `s`, preconditions are a
//!   uniformly sized random subset of `s`; adds a uniformly sized random subset of the predicates
//!   not in the preconditions; deletes a uniformly sized random subset of those not added; cost
//!   uniform in `1..=100`; the state advances; the goal is the last new state of the path;
//! - `|Pa| − depth` further action predicates, generated the same way from fresh random states;
//! - each action predicate gets `1..=|O|−1` random valid objects (main-path ones always include
//!   `o*`) and is grounded once per valid object: predicate `Pi` becomes the atom `Pi(oj)`;
//! - each main-path action gets `0..=MAC` extra copies at `o*` with a new cost in `1..=100`.
//!
//! `|O| = 1` is the propositional special case (every action grounded once, at `o0`).

pub mod experiment;

use fixedbitset::FixedBitSet;
use obtea_scenario::{Condition, Scenario, ScenarioBuilder, State};
use rand::seq::index::sample;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The parameters of one experiment setting.
#[derive(Clone, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct RandomSetting {
    /// |O|.
    pub objects: usize,
    /// |Pc|.
    pub cond_predicates: usize,
    /// |Pa|, main-path action predicates included (the paper's column; the script's `act_pred`
    /// is `|Pa| − depth`).
    pub action_predicates: usize,
    /// MAC: at most this many extra copies of each main-path action.
    pub max_action_copies: usize,
    /// Length of the main path (10 in the paper).
    pub depth: usize,
}

impl RandomSetting {
    pub fn new(
        objects: usize,
        cond_predicates: usize,
        action_predicates: usize,
        max_action_copies: usize,
    ) -> Self {
        RandomSetting {
            objects,
            cond_predicates,
            action_predicates,
            max_action_copies,
            depth: 10,
        }
    }

    /// The ten settings of the paper's table, as `(|O|, |Pc|, |Pa|, MAC)`, depth 10.
    pub fn paper_cases() -> Vec<RandomSetting> {
        [
            (100, 10, 10, 0),
            (100, 10, 50, 0),
            (500, 50, 50, 0),
            (100, 10, 10, 5),
            (100, 30, 10, 5),
            (100, 50, 10, 5),
            (100, 50, 30, 5),
            (100, 50, 50, 5),
            (300, 50, 50, 5),
            (500, 50, 50, 5),
        ]
        .into_iter()
        .map(|(o, c, a, m)| RandomSetting::new(o, c, a, m))
        .collect()
    }

    /// Checks the parameters make sense and that the problem they describe fits the
    /// scenario's grounding caps, counted (checked arithmetic) before anything is generated:
    /// `|Pc|·|O|` atoms, `|Pa|·max(|O|−1, 1) + depth·MAC` ground actions, and
    /// [`MAX_ACTION_PREDICATES`] action predicates (the generator compares states pairwise).
    pub fn validate(&self) -> Result<(), SettingError> {
        if self.objects == 0 {
            return Err(SettingError::NoObjects);
        }
        if self.cond_predicates == 0 {
            return Err(SettingError::NoConditionPredicates);
        }
        if self.depth == 0 {
            return Err(SettingError::NoDepth);
        }
        if self.action_predicates < self.depth {
            return Err(SettingError::DepthOverActionPredicates {
                action_predicates: self.action_predicates,
                depth: self.depth,
            });
        }
        let too_large = |what: &'static str, value: Option<usize>, max: usize| match value {
            Some(v) if v <= max => Ok(()),
            _ => Err(SettingError::TooLarge { what, max }),
        };
        too_large(
            "action predicates |Pa|",
            Some(self.action_predicates),
            MAX_ACTION_PREDICATES,
        )?;
        too_large(
            "atoms |Pc|·|O|",
            self.cond_predicates.checked_mul(self.objects),
            obtea_scenario::DEFAULT_MAX_ATOMS,
        )?;
        let actions = self
            .action_predicates
            .checked_mul(self.objects.saturating_sub(1).max(1))
            .and_then(|n| n.checked_add(self.depth.checked_mul(self.max_action_copies)?));
        too_large(
            "ground actions |Pa|·(|O|−1) + depth·MAC",
            actions,
            obtea_scenario::DEFAULT_MAX_GROUND_ACTIONS,
        )
    }
}

/// Most action predicates a setting may have (the generator compares each new state with the
/// ones reached, so its time grows with the square of `|Pa|`).
pub const MAX_ACTION_PREDICATES: usize = 1 << 16;

/// Why a [`RandomSetting`] is refused.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SettingError {
    #[error("need at least one object")]
    NoObjects,
    #[error("need at least one condition predicate")]
    NoConditionPredicates,
    #[error("the main path needs depth ≥ 1")]
    NoDepth,
    #[error("|Pa| = {action_predicates} counts the {depth} main-path action predicates, so it must be ≥ the depth")]
    DepthOverActionPredicates {
        action_predicates: usize,
        depth: usize,
    },
    #[error("the problem would have more than {max} {what}")]
    TooLarge { what: &'static str, max: usize },
}

impl std::fmt::Display for RandomSetting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "({},{},{},{})",
            self.objects, self.cond_predicates, self.action_predicates, self.max_action_copies
        )?;
        if self.depth != 10 {
            write!(f, " d={}", self.depth)?;
        }
        Ok(())
    }
}

/// One generated problem: a grounded scenario, a conjunctive goal and a start state.
#[derive(Clone, Debug)]
pub struct RandomProblem {
    pub scenario: Scenario,
    pub goal: Condition,
    pub start: State,
    /// Distinct ground literals in the actions' preconditions and effects (the script's
    /// `literals_obj` count).
    pub literals: usize,
    /// The script's state count: every time the generator reaches a state it had not seen, it
    /// adds the number of valid objects of the action that produced it (see module docs).
    pub reached_states: usize,
    /// Distinct ungrounded states the generator visited.
    pub distinct_states: usize,
    /// Ground actions (= `scenario.actions.len()`).
    pub actions: usize,
    /// Action predicates (main path + random).
    pub action_predicates: usize,
    /// The chosen object `o*`.
    pub object: usize,
    /// The seed this problem was generated from.
    pub seed: u64,
}

/// An ungrounded action: sets of condition-predicate indices.
#[derive(Clone, Debug)]
struct ProtoAction {
    pre: Vec<usize>,
    add: Vec<usize>,
    del: Vec<usize>,
    cost: u64,
    objects: Vec<usize>,
}

fn random_state(rng: &mut ChaCha8Rng, n: usize) -> FixedBitSet {
    let mut s = FixedBitSet::with_capacity(n);
    for i in 0..n {
        if rng.gen_bool(0.5) {
            s.insert(i);
        }
    }
    s
}

/// A uniformly sized (`0..=len`) uniformly random subset of `from`, sorted.
fn random_subset(rng: &mut ChaCha8Rng, from: &[usize]) -> Vec<usize> {
    let k = rng.gen_range(0..=from.len());
    let mut v: Vec<usize> = sample(rng, from.len(), k)
        .into_iter()
        .map(|i| from[i])
        .collect();
    v.sort_unstable();
    v
}

fn proto_from_state(
    rng: &mut ChaCha8Rng,
    state: &FixedBitSet,
    setting: &RandomSetting,
    forced_object: Option<usize>,
) -> ProtoAction {
    let n = setting.cond_predicates;
    let in_state: Vec<usize> = state.ones().collect();
    let pre = random_subset(rng, &in_state);
    let not_pre: Vec<usize> = (0..n).filter(|i| pre.binary_search(i).is_err()).collect();
    let add = random_subset(rng, &not_pre);
    let not_add: Vec<usize> = (0..n).filter(|i| add.binary_search(i).is_err()).collect();
    let del = random_subset(rng, &not_add);
    let cost = rng.gen_range(1..=100);
    let objects = if setting.objects <= 1 {
        vec![0]
    } else {
        let k = rng.gen_range(1..=setting.objects - 1);
        let mut v: Vec<usize> = sample(rng, setting.objects, k).into_vec();
        if let Some(o) = forced_object {
            if !v.contains(&o) {
                v.push(o);
            }
        }
        v.sort_unstable();
        v
    };
    ProtoAction {
        pre,
        add,
        del,
        cost,
        objects,
    }
}

fn transition(state: &FixedBitSet, a: &ProtoAction) -> FixedBitSet {
    let mut s = state.clone();
    for &p in &a.add {
        s.insert(p);
    }
    for &p in &a.del {
        s.set(p, false);
    }
    s
}

/// The seed of problem `index` of a batch started from `seed` (SplitMix64 of both).
pub fn problem_seed(seed: u64, index: usize) -> u64 {
    let mut z = seed
        ^ (index as u64)
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Generates one problem; the same `(setting, seed)` always gives the same problem.
///
/// Panics if `setting.validate()` fails.
pub fn generate(setting: &RandomSetting, seed: u64) -> RandomProblem {
    if let Err(e) = setting.validate() {
        panic!("invalid random setting {setting}: {e}");
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = setting.cond_predicates;
    let start = random_state(&mut rng, n);
    let object = if setting.objects <= 1 {
        0
    } else {
        rng.gen_range(0..setting.objects)
    };
    let mut states: Vec<FixedBitSet> = vec![start.clone()];
    let mut reached_states = 0usize;
    let mut protos: Vec<ProtoAction> = Vec::with_capacity(setting.action_predicates);
    // Main path.
    let mut state = start.clone();
    for _ in 0..setting.depth {
        let a = proto_from_state(&mut rng, &state, setting, Some(object));
        state = transition(&state, &a);
        if !states.contains(&state) {
            states.push(state.clone());
            reached_states += a.objects.len();
        }
        protos.push(a);
    }
    let goal_state = states.last().expect("start is in").clone();
    // Remaining action predicates, from fresh random states.
    for _ in setting.depth..setting.action_predicates {
        let s = random_state(&mut rng, n);
        let a = proto_from_state(&mut rng, &s, setting, None);
        if !states.contains(&s) {
            states.push(s.clone());
            reached_states += a.objects.len();
        }
        let s2 = transition(&s, &a);
        if !states.contains(&s2) {
            states.push(s2);
            reached_states += a.objects.len();
        }
        protos.push(a);
    }
    // Copies of the main-path actions at o*.
    let mut copies: Vec<(usize, u64)> = Vec::new();
    if setting.max_action_copies > 0 {
        for k in 0..setting.depth {
            let times = rng.gen_range(0..=setting.max_action_copies);
            for _ in 0..times {
                copies.push((k, rng.gen_range(1..=100)));
            }
        }
    }

    // Grounding.
    let obj_names: Vec<String> = (0..setting.objects.max(1))
        .map(|j| format!("o{j}"))
        .collect();
    let pred_names: Vec<String> = (0..n).map(|i| format!("P{i}")).collect();
    let n_obj = obj_names.len();
    // Every atom name once (the builder takes names); `atom(p, o)` is `P<p>(o<o>)`.
    let atom_names: Vec<String> = (0..n)
        .flat_map(|p| obj_names.iter().map(move |o| (p, o)))
        .map(|(p, o)| format!("P{p}({o})"))
        .collect();
    let atom = |p: usize, o: usize| -> &str { &atom_names[p * n_obj + o] };
    let mut b = ScenarioBuilder::new(&format!("random{setting}#{seed:016x}"));
    b.description(&format!(
        "random problem, setting (|O|,|Pc|,|Pa|,MAC) = {setting}, seed {seed}"
    ));
    let obj_refs: Vec<&str> = obj_names.iter().map(String::as_str).collect();
    b.add_type("Obj", &obj_refs);
    for p in &pred_names {
        b.add_predicate(p, &["Obj"]);
    }
    let mut touched: Vec<FixedBitSet> = vec![FixedBitSet::with_capacity(n); setting.objects.max(1)];
    let mut n_actions = 0usize;
    let mut add_ground =
        |b: &mut ScenarioBuilder, name: &str, a: &ProtoAction, o: usize, cost: u64| {
            let pre: Vec<&str> = a.pre.iter().map(|&p| atom(p, o)).collect();
            let add: Vec<&str> = a.add.iter().map(|&p| atom(p, o)).collect();
            let del: Vec<&str> = a.del.iter().map(|&p| atom(p, o)).collect();
            b.add_action(&format!("{name}({})", obj_names[o]), &pre, &add, &del, cost);
            n_actions += 1;
        };
    for (k, a) in protos.iter().enumerate() {
        let name = format!("A{}", k + 1);
        for &o in &a.objects {
            add_ground(&mut b, &name, a, o, a.cost);
            for &p in a.pre.iter().chain(&a.add).chain(&a.del) {
                touched[o].insert(p);
            }
        }
    }
    for (c, &(k, cost)) in copies.iter().enumerate() {
        add_ground(
            &mut b,
            &format!("A{}c{}", k + 1, c + 1),
            &protos[k],
            object,
            cost,
        );
    }
    let start_atoms: Vec<&str> = start.ones().map(|p| atom(p, object)).collect();
    b.initial(&start_atoms);
    let scenario = b
        .finish()
        .unwrap_or_else(|e| panic!("generated scenario is invalid: {e}"));
    let goal_atoms: Vec<usize> = goal_state
        .ones()
        .map(|p| scenario.atom_by_name(atom(p, object)).expect("grounded") as usize)
        .collect();
    let mut goal = Condition::empty(scenario.n_atoms());
    for a in goal_atoms {
        goal.pos.insert(a);
    }
    let start_state = scenario.initial_state.clone();
    RandomProblem {
        literals: touched.iter().map(|t| t.count_ones(..)).sum(),
        reached_states,
        distinct_states: states.len(),
        actions: n_actions,
        action_predicates: protos.len(),
        object,
        seed,
        goal,
        start: start_state,
        scenario,
    }
}

/// `count` problems; problem `i` is `generate(setting, problem_seed(seed, i))`.
pub fn generate_many(setting: &RandomSetting, count: usize, seed: u64) -> Vec<RandomProblem> {
    (0..count)
        .map(|i| generate(setting, problem_seed(seed, i)))
        .collect()
}
