//! The grounded scenario: what planners, checkers and exporters read.

use fixedbitset::FixedBitSet;
use std::collections::HashMap;

pub type ObjectId = u32;
pub type TypeId = u32;
pub type PredicateId = u32;
pub use crate::sparse::{AtomId, AtomSet, SparseCondition};
pub type ActionId = u32;

/// A literal over a ground atom.
pub type Literal = obtea_logic::Literal<AtomId>;

#[derive(Clone, Debug, serde::Serialize)]
pub struct ObjectType {
    pub name: String,
    /// Objects of this type (including those of the types it unions), in declaration order.
    pub objects: Vec<ObjectId>,
}

#[derive(Clone, Debug, serde::Serialize)]
pub struct Object {
    pub name: String,
    /// Every type the object belongs to: an object may have several.
    pub types: Vec<TypeId>,
}

/// A condition predicate with typed parameters (`On(Item, Place)`).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Predicate {
    pub name: String,
    pub params: Vec<TypeId>,
}

/// One ground atom, e.g. `On(Coffee,Table3)`.
#[derive(Clone, Debug, serde::Serialize)]
pub struct AtomInfo {
    pub predicate: PredicateId,
    pub args: Vec<ObjectId>,
    pub name: String,
}

/// A conjunction of literals as two bitsets over atoms: what must be true and what must be false.
#[derive(
    Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct Condition {
    pub pos: FixedBitSet,
    pub neg: FixedBitSet,
}

impl Condition {
    pub fn empty(n_atoms: usize) -> Self {
        Condition {
            pos: FixedBitSet::with_capacity(n_atoms),
            neg: FixedBitSet::with_capacity(n_atoms),
        }
    }

    pub fn from_literals(n_atoms: usize, literals: &[Literal]) -> Self {
        let mut c = Condition::empty(n_atoms);
        for l in literals {
            if l.positive {
                c.pos.insert(l.atom as usize);
            } else {
                c.neg.insert(l.atom as usize);
            }
        }
        c
    }

    /// Literals sorted by atom, positive before negative for the same atom.
    pub fn literals(&self) -> Vec<Literal> {
        let mut v: Vec<Literal> = self
            .pos
            .ones()
            .map(|a| Literal {
                atom: a as AtomId,
                positive: true,
            })
            .chain(self.neg.ones().map(|a| Literal {
                atom: a as AtomId,
                positive: false,
            }))
            .collect();
        v.sort_by_key(|l| (l.atom, !l.positive));
        v
    }

    pub fn len(&self) -> usize {
        self.pos.count_ones(..) + self.neg.count_ones(..)
    }

    pub fn is_empty(&self) -> bool {
        self.pos.is_clear() && self.neg.is_clear()
    }

    /// p and ~p both required.
    pub fn is_contradictory(&self) -> bool {
        !self.pos.is_disjoint(&self.neg)
    }

    pub fn holds_in(&self, state: &State) -> bool {
        self.pos.is_subset(&state.0) && self.neg.is_disjoint(&state.0)
    }

    pub fn is_subset(&self, other: &Condition) -> bool {
        self.pos.is_subset(&other.pos) && self.neg.is_subset(&other.neg)
    }
}

impl SparseCondition {
    pub fn holds_in(&self, state: &State) -> bool {
        self.holds_in_bits(&state.0)
    }
}

/// A conjunction that can list its literals, for display (`Scenario::condition_text`).
pub trait Conjunction {
    /// Literals sorted by atom, positive before negative for the same atom.
    fn literals(&self) -> Vec<Literal>;
}

impl Conjunction for Condition {
    fn literals(&self) -> Vec<Literal> {
        Condition::literals(self)
    }
}

impl Conjunction for SparseCondition {
    fn literals(&self) -> Vec<Literal> {
        SparseCondition::literals(self)
    }
}

/// A complete state under the closed-world assumption: the set of true atoms.
#[derive(Clone, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct State(pub FixedBitSet);

impl State {
    pub fn contains(&self, atom: AtomId) -> bool {
        self.0.contains(atom as usize)
    }
    pub fn atoms(&self) -> impl Iterator<Item = AtomId> + '_ {
        self.0.ones().map(|a| a as AtomId)
    }
    pub fn literal_holds(&self, l: Literal) -> bool {
        self.contains(l.atom) == l.positive
    }
}

/// A ground action: `s' = (s \ del) ∪ add` when `pre` holds in `s`. Preconditions and effects
/// are sorted atom lists (`sparse.rs`): memory is the size of the ground task, not actions × atoms.
/// Invariant: `add` and `del` are disjoint (grounding removes added atoms from deletions).
#[derive(Clone, Debug, serde::Serialize)]
pub struct GroundAction {
    pub name: String,
    /// Index into `Scenario::schemas`.
    pub schema: usize,
    pub args: Vec<ObjectId>,
    pub pre: SparseCondition,
    pub add: AtomSet,
    pub del: AtomSet,
    pub cost: u64,
}

impl GroundAction {
    pub fn applicable(&self, state: &State) -> bool {
        self.pre.holds_in(state)
    }
    pub fn apply(&self, state: &mut State) {
        self.del.remove_from(&mut state.0);
        self.add.insert_into(&mut state.0);
    }

    /// The action makes some literal of `c` true (adds a required atom or deletes a forbidden one).
    pub fn achieves_some(&self, c: &Condition) -> bool {
        self.add.intersects_bits(&c.pos) || self.del.intersects_bits(&c.neg)
    }

    /// The action makes some literal of `c` false (deletes a required atom or adds a forbidden one).
    pub fn clobbers(&self, c: &Condition) -> bool {
        self.del.intersects_bits(&c.pos) || self.add.intersects_bits(&c.neg)
    }
}

/// An action schema as declared (kept for prompts, PDDL export and display).
#[derive(Clone, Debug, serde::Serialize)]
pub struct ActionSchema {
    /// The action predicate (`PickUp`).
    pub predicate: String,
    /// The declared signature text (`PickUp(x: Item)`).
    pub signature: String,
    pub cost: u64,
}

/// An instruction → goal example, for few-shot prompts.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Example {
    pub instruction: String,
    pub goal: String,
}

/// A validated, grounded scenario. Atom and action ids index `atoms` and `actions`.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Scenario {
    pub name: String,
    pub description: String,
    /// Where the model comes from (citation).
    pub source: String,
    pub types: Vec<ObjectType>,
    pub objects: Vec<Object>,
    pub predicates: Vec<Predicate>,
    pub schemas: Vec<ActionSchema>,
    /// The atoms the scenario holds, indexed by atom id. A TOML scenario or a default builder
    /// holds every type-correct atom; a builder with [`crate::ScenarioBuilder::hold_named_atoms`]
    /// (PDDL import) holds only the atoms named by its actions, initial state and goal, and a
    /// type-correct atom it does not hold is never true ([`Scenario::holds_every_atom`]).
    pub atoms: Vec<AtomInfo>,
    /// Ground actions. Built by the loaders, which index them (`adders`, `deleters`): a scenario
    /// with other actions is made through `ScenarioBuilder`, not by editing this list.
    pub actions: Vec<GroundAction>,
    pub initial_state: State,
    pub default_goal: Option<String>,
    /// Set when the scenario holds only the steps of one plan, for this goal (the default
    /// goal's text) from `initial_state` (a PDDL task planned at import, obtea-pddl's
    /// `native.rs`): any other goal or start state would look unreachable, so callers refuse
    /// them.
    pub planned_only_for: Option<String>,
    /// Alternative object names (e.g. the dataset's `WindowTable6` for `BrightTable6`).
    pub aliases: Vec<(String, ObjectId)>,
    pub examples: Vec<Example>,
    /// The `[lexicon]` table as written, with locations (interpreted by obtea-intent).
    pub lexicon: crate::lexicon::LexiconEntries,
    #[serde(skip)]
    pub(crate) index: Index,
}

#[derive(Clone, Debug, Default)]
pub(crate) struct Index {
    pub objects: HashMap<String, ObjectId>,
    pub types: HashMap<String, TypeId>,
    pub predicates: HashMap<String, PredicateId>,
    pub atoms: HashMap<(PredicateId, Vec<ObjectId>), AtomId>,
    /// Every type-correct atom has an id (set by `ground.rs::ground_all_atoms`); otherwise only
    /// the held ones do (`held.rs`).
    pub every_atom: bool,
    /// Per predicate, the id of its first atom (its atoms follow in odometer order over its
    /// parameter types); set by `ground.rs::ground_all_atoms`.
    pub atom_base: Vec<AtomId>,
    /// An object's position in a type's object list, for the types predicates take.
    pub type_pos: HashMap<(TypeId, ObjectId), u32>,
    pub actions: HashMap<String, ActionId>,
    /// Per atom, the actions that add it and those that delete it (built once by `finish_index`).
    pub adders: Vec<Vec<ActionId>>,
    pub deleters: Vec<Vec<ActionId>>,
}

impl Scenario {
    /// A scenario with nothing in it yet, for the loaders to fill.
    pub(crate) fn empty(name: &str, description: &str, source: &str) -> Scenario {
        Scenario {
            name: name.to_string(),
            description: description.to_string(),
            source: source.to_string(),
            types: vec![],
            objects: vec![],
            predicates: vec![],
            schemas: vec![],
            atoms: vec![],
            actions: vec![],
            initial_state: State(FixedBitSet::new()),
            default_goal: None,
            planned_only_for: None,
            aliases: vec![],
            examples: vec![],
            lexicon: Default::default(),
            index: Index::default(),
        }
    }

    pub fn n_atoms(&self) -> usize {
        self.atoms.len()
    }

    /// Builds the per-atom achiever lists; the loaders call it once the actions are final.
    pub(crate) fn finish_index(&mut self) {
        let n = self.n_atoms();
        let mut adders = vec![Vec::new(); n];
        let mut deleters = vec![Vec::new(); n];
        for (i, a) in self.actions.iter().enumerate() {
            for p in a.add.ones() {
                adders[p].push(i as ActionId);
            }
            for p in a.del.ones() {
                deleters[p].push(i as ActionId);
            }
        }
        self.index.adders = adders;
        self.index.deleters = deleters;
    }

    /// The scenario with the `excluded` actions made inert (no effects, so no search uses
    /// them) and every id unchanged: a tree planned on it runs on `self`. The executor plans
    /// without an action that kept failing this way.
    pub fn without_actions(&self, excluded: &[ActionId]) -> Scenario {
        let mut sc = self.clone();
        for &a in excluded {
            if let Some(act) = sc.actions.get_mut(a as usize) {
                act.add = crate::sparse::AtomSet::new();
                act.del = crate::sparse::AtomSet::new();
            }
        }
        sc.finish_index();
        sc
    }

    /// The ground actions that add `atom`.
    pub fn adders(&self, atom: AtomId) -> &[ActionId] {
        &self.index.adders[atom as usize]
    }

    /// The ground actions that delete `atom`.
    pub fn deleters(&self, atom: AtomId) -> &[ActionId] {
        &self.index.deleters[atom as usize]
    }

    pub fn object_id(&self, name: &str) -> Option<ObjectId> {
        self.index.objects.get(name).copied().or_else(|| {
            self.aliases
                .iter()
                .find(|(a, _)| a == name)
                .map(|&(_, id)| id)
        })
    }

    pub fn type_id(&self, name: &str) -> Option<TypeId> {
        self.index.types.get(name).copied()
    }

    pub fn predicate_id(&self, name: &str) -> Option<PredicateId> {
        self.index.predicates.get(name).copied()
    }

    /// The id of a held atom; `None` for an atom the scenario does not hold (see
    /// [`Scenario::is_never_true`] for the type-correct ones).
    pub fn atom_id(&self, predicate: PredicateId, args: &[ObjectId]) -> Option<AtomId> {
        self.index.atoms.get(&(predicate, args.to_vec())).copied()
    }

    /// True when every type-correct atom is held (TOML scenarios, builders without
    /// [`crate::ScenarioBuilder::hold_named_atoms`]); false when only the atoms that matter are.
    pub fn holds_every_atom(&self) -> bool {
        self.index.every_atom
    }

    /// Whether `predicate(args)` names an atom of the right arity and argument types, held or not.
    pub fn is_type_correct(&self, predicate: PredicateId, args: &[ObjectId]) -> bool {
        self.predicates.get(predicate as usize).is_some_and(|p| {
            p.params.len() == args.len()
                && p.params.iter().zip(args).all(|(&t, &o)| {
                    self.objects
                        .get(o as usize)
                        .is_some_and(|obj| obj.types.contains(&t))
                })
        })
    }

    /// A type-correct atom the scenario does not hold: it is in no initial state and no action
    /// adds it, so it is false in every state the scenario can reach.
    pub fn is_never_true(&self, predicate: PredicateId, args: &[ObjectId]) -> bool {
        !self.holds_every_atom()
            && self.atom_id(predicate, args).is_none()
            && self.is_type_correct(predicate, args)
    }

    /// The predicate and objects of a canonical atom name, `On(Coffee,Table3)` (aliases
    /// resolved), whether or not the atom is held or type-correct.
    pub fn parse_atom_name(&self, name: &str) -> Option<(PredicateId, Vec<ObjectId>)> {
        let (pred, rest) = name.split_once('(').unwrap_or((name, ")"));
        let args = rest.strip_suffix(')')?;
        let p = self.predicate_id(pred.trim())?;
        let ids: Option<Vec<ObjectId>> = if args.trim().is_empty() {
            Some(vec![])
        } else {
            args.split(',').map(|a| self.object_id(a.trim())).collect()
        };
        Some((p, ids?))
    }

    /// Looks a held atom up by its canonical name, `On(Coffee,Table3)`.
    pub fn atom_by_name(&self, name: &str) -> Option<AtomId> {
        let (p, ids) = self.parse_atom_name(name)?;
        self.atom_id(p, &ids)
    }

    pub fn action_by_name(&self, name: &str) -> Option<ActionId> {
        self.index.actions.get(name).copied()
    }

    /// Looks up a ground action written either `PickUp(Coffee)` or in the dataset form `PickUp_Coffee`.
    pub fn action_by_any_name(&self, name: &str) -> Option<ActionId> {
        let name = name.trim();
        if let Some(id) = self.action_by_name(name) {
            return Some(id);
        }
        let mut parts = name.split('_');
        let pred = parts.next()?;
        let args: Vec<&str> = parts.collect();
        let canonical = if args.is_empty() {
            pred.to_string()
        } else {
            format!("{pred}({})", args.join(","))
        };
        self.action_by_name(&canonical)
    }

    pub fn atom_name(&self, atom: AtomId) -> &str {
        &self.atoms[atom as usize].name
    }

    pub fn literal_name(&self, l: Literal) -> String {
        if l.positive {
            self.atom_name(l.atom).to_string()
        } else {
            format!("~{}", self.atom_name(l.atom))
        }
    }

    /// The names of `atoms`, in id order.
    pub fn atom_names(&self, atoms: &AtomSet) -> Vec<String> {
        atoms
            .iter()
            .map(|a| self.atom_name(a).to_string())
            .collect()
    }

    /// The literals of `c` by name (`~` for negated ones), in atom order.
    pub fn literal_names(&self, c: &impl Conjunction) -> Vec<String> {
        c.literals()
            .into_iter()
            .map(|l| self.literal_name(l))
            .collect()
    }

    /// `A & ~B`, or `True` for the empty condition.
    pub fn condition_text(&self, c: &impl Conjunction) -> String {
        let lits = c.literals();
        if lits.is_empty() {
            return "True".into();
        }
        lits.iter()
            .map(|&l| self.literal_name(l))
            .collect::<Vec<_>>()
            .join(" & ")
    }

    /// The state in which exactly the named atoms hold.
    pub fn state_from_names<'a>(
        &self,
        names: impl IntoIterator<Item = &'a str>,
    ) -> Result<State, AtomNameError> {
        let mut s = FixedBitSet::with_capacity(self.n_atoms());
        for n in names {
            let a = self
                .atom_by_name(n)
                .ok_or_else(|| match self.parse_atom_name(n) {
                    Some((p, args)) if self.is_never_true(p, &args) => {
                        AtomNameError::NeverTrue(n.to_string())
                    }
                    _ => AtomNameError::Unknown(n.to_string()),
                })?;
            s.insert(a as usize);
        }
        Ok(State(s))
    }

    pub fn state_names(&self, s: &State) -> Vec<String> {
        s.atoms().map(|a| self.atom_name(a).to_string()).collect()
    }

    /// Total cost of a sequence of actions, or the first action that is not applicable.
    pub fn execute_plan(&self, state: &mut State, plan: &[ActionId]) -> Result<u64, ActionId> {
        let mut cost = 0;
        for &a in plan {
            let act = &self.actions[a as usize];
            if !act.applicable(state) {
                return Err(a);
            }
            act.apply(state);
            cost += act.cost;
        }
        Ok(cost)
    }
}

/// An atom name that does not name an atom the scenario holds.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum AtomNameError {
    #[error("unknown atom `{}`", crate::echo(.0))]
    Unknown(String),
    #[error("atom `{}` can never be true here (it is not in the initial state and no action adds it)", crate::echo(.0))]
    NeverTrue(String),
}
