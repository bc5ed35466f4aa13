//! The relaxed (delete-free) exploration: reached facts, indexed by predicate and by argument,
//! and the semi-naive join that instantiates a schema only on facts already reached (see the
//! `ground` module doc).

use crate::error::{PddlError, PddlErrorKind as K};
use crate::objects::{ObjId, Objects};
use crate::schema::{action_name, value, Arg, Schema};
use crate::variants::reach_cond_adds;
use std::collections::{HashMap, HashSet};
use std::time::Instant;

/// Bounds on grounding.
#[derive(Clone, Debug)]
pub struct GroundOptions {
    /// Most ground actions (reachable ones) before stopping with a limit error.
    pub max_ground_actions: usize,
    /// Most atoms the relaxed exploration may reach, and most atoms the scenario may hold (the
    /// reached ones and the goal's; type-correct atoms that are never true are not held).
    pub max_atoms: usize,
    /// Stop with a limit error after this instant.
    pub deadline: Option<Instant>,
    /// The goal's DNF term cap, also the cap on the DNF of any ADL condition of one ground
    /// action (precondition, effect condition, derived atom).
    pub max_dnf_terms: usize,
    /// Most STRIPS ground actions one ADL ground action may compile into (cases of its
    /// disjunctive precondition and conditional effects); an action with more is kept with
    /// its conditional effects and the task is planned at import (`native.rs`). The
    /// ground-action limit bounds their total.
    pub max_variants: usize,
    /// Most candidate bindings the exploration may examine (each costs time even when a
    /// filter such as `(not (= ?x ?y))` rejects it): bounds the work without a deadline.
    pub max_bindings: u64,
    /// Bytes the search at import may take when ground actions are kept with their conditional
    /// effects (`native.rs`).
    pub max_search_bytes: usize,
    /// Whether a task that needs it may be planned at import (`native.rs`). Off when the
    /// caller will plan another goal or from another state: then an action with too many
    /// cases is refused (`Unsupported`) and a goal over the DNF cap is an error, as before.
    pub plan_at_import: bool,
}

impl GroundOptions {
    /// The defaults, usable in constants (`..GroundOptions::DEFAULT`).
    pub const DEFAULT: GroundOptions = GroundOptions {
        max_ground_actions: 1_000_000,
        max_atoms: 1_000_000,
        deadline: None,
        max_dnf_terms: obtea_logic::DEFAULT_MAX_DNF_TERMS,
        max_variants: 4096,
        max_bindings: 100_000_000,
        max_search_bytes: obtea_planner::DEFAULT_MAX_MEMORY,
        plan_at_import: true,
    };
}

impl Default for GroundOptions {
    fn default() -> Self {
        GroundOptions::DEFAULT
    }
}

/// Reached facts, numbered in the order they were reached.
#[derive(Default)]
pub(crate) struct Facts {
    pub atoms: Vec<(u32, Box<[ObjId]>)>,
    pub ids: HashMap<(u32, Box<[ObjId]>), u32>,
    pub by_pred: Vec<Vec<u32>>,
    pub by_arg: HashMap<(u32, u32, ObjId), Vec<u32>>,
}

impl Facts {
    pub fn insert(&mut self, pred: u32, args: &[ObjId]) -> bool {
        let key = (pred, args.into());
        if self.ids.contains_key(&key) {
            return false;
        }
        let id = self.atoms.len() as u32;
        self.ids.insert(key.clone(), id);
        self.atoms.push(key);
        self.by_pred[pred as usize].push(id);
        for (pos, &o) in args.iter().enumerate() {
            self.by_arg
                .entry((pred, pos as u32, o))
                .or_default()
                .push(id);
        }
        true
    }
    pub fn contains(&self, pred: u32, args: &[ObjId]) -> bool {
        self.ids.contains_key(&(pred, args.into()))
    }
}

pub(crate) struct Explorer<'a> {
    pub objs: &'a Objects,
    pub pred_ids: &'a HashMap<&'a str, u32>,
    /// The domain file, for locations.
    pub file: &'a str,
    pub opt: &'a GroundOptions,
    pub facts: Facts,
    /// Ground actions found, by domain action ([`Schema::action`]) and arguments.
    pub seen: HashSet<(u32, Box<[ObjId]>)>,
    /// Ground actions found: schema index and arguments.
    pub found: Vec<(u32, Box<[ObjId]>)>,
    /// Candidate bindings examined so far (see [`GroundOptions::max_bindings`]).
    pub leaves: u64,
    /// The domain action of the schema `run` is exploring, so a leaf can skip bindings
    /// already found.
    pub current: u32,
    /// Join candidates examined, for checking the deadline every so often.
    pub work: u64,
}

impl Explorer<'_> {
    /// Every binding of schema `s` whose join uses, for atom `start`, a fact numbered in
    /// `lo..hi` and for the others facts below `hi` (all parameters free when `start` is None);
    /// records new ground actions and reaches their add effects.
    pub fn run(
        &mut self,
        si: usize,
        s: &Schema,
        start: Option<usize>,
        lo: u32,
        hi: u32,
    ) -> Result<(), PddlError> {
        self.check_deadline(s)?;
        if start.is_none() {
            self.check_free_product(s)?;
        }
        self.current = s.action;
        let mut new = Vec::new();
        let mut binding = vec![None; s.domains.len()];
        let order: &[usize] = start.map_or(&[], |k| &s.orders[k]);
        self.join(s, order, 0, &mut binding, lo, hi, &mut new)?;
        for (n, args) in new.into_iter().enumerate() {
            // Reaching a million add effects takes seconds: the deadline covers it.
            if n & 1023 == 1023 {
                self.check_deadline(s)?;
            }
            // Found once per domain action, whichever of its schemas found it.
            let key = (s.action, args);
            if self.seen.contains(&key) {
                continue;
            }
            for x in &s.add {
                let g: Vec<ObjId> = x.args.iter().map(|a| value(a, &key.1)).collect();
                if let Some(m) = self.objs.type_error(&x.src.predicate, &g) {
                    let name = action_name(self.objs, s.def, &key.1);
                    return Err(PddlError::at(
                        K::Invalid,
                        self.file,
                        &x.src.loc,
                        format!("{m} (in `{name}`)"),
                    ));
                }
                self.facts.insert(x.pred, &g);
            }
            reach_cond_adds(
                &s.cond_adds,
                &s.def.params,
                &key.1,
                self.objs,
                self.pred_ids,
                &mut self.facts,
                self.file,
            )?;
            self.check_atoms(s)?;
            self.found.push((si as u32, key.1.clone()));
            self.seen.insert(key);
            if self.found.len() > self.opt.max_ground_actions {
                return Err(self.ground_actions_limit(s));
            }
        }
        Ok(())
    }

    /// Refuses more reached atoms than [`GroundOptions::max_atoms`], at the schema that made them.
    pub fn check_atoms(&self, s: &Schema) -> Result<(), PddlError> {
        if self.facts.atoms.len() <= self.opt.max_atoms {
            return Ok(());
        }
        Err(PddlError::at(
            K::Limit,
            self.file,
            &s.def.loc,
            format!(
                "grounding reached more than {} atoms (the atom limit)",
                self.opt.max_atoms
            ),
        ))
    }

    /// With no join atom every parameter ranges over its type: the bindings are the product
    /// of the type sizes, counted (checked) before any is built, so a schema with 20
    /// parameters over 3 objects is refused at once instead of filling memory.
    fn check_free_product(&self, s: &Schema) -> Result<(), PddlError> {
        let product = s
            .free
            .iter()
            .try_fold(1u64, |n, &v| n.checked_mul(s.domains[v].len() as u64));
        let left = self.opt.max_bindings.saturating_sub(self.leaves);
        match product {
            Some(n) if n <= left => Ok(()),
            _ => Err(self.bindings_limit(s)),
        }
    }

    fn bindings_limit(&self, s: &Schema) -> PddlError {
        PddlError::at(
            K::Limit,
            self.file,
            &s.def.loc,
            format!(
                "grounding `{}` needs more than {} candidate bindings (the binding limit)",
                s.def.name, self.opt.max_bindings
            ),
        )
    }

    fn ground_actions_limit(&self, s: &Schema) -> PddlError {
        PddlError::at(
            K::Limit,
            self.file,
            &s.def.loc,
            format!(
                "grounding reached the limit of {} ground actions",
                self.opt.max_ground_actions
            ),
        )
    }

    pub(crate) fn check_deadline(&self, s: &Schema) -> Result<(), PddlError> {
        match self.opt.deadline {
            Some(t) if Instant::now() >= t => Err(PddlError::at(
                K::Limit,
                self.file,
                &s.def.loc,
                "grounding reached its deadline",
            )),
            _ => Ok(()),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn join(
        &mut self,
        s: &Schema,
        order: &[usize],
        step: usize,
        binding: &mut Vec<Option<ObjId>>,
        lo: u32,
        hi: u32,
        out: &mut Vec<Box<[ObjId]>>,
    ) -> Result<(), PddlError> {
        let Some(&j) = order.get(step) else {
            return self.leaf(s, 0, binding, out);
        };
        let atom = &s.join[j];
        let known = |a: &Arg, b: &[Option<ObjId>]| match a {
            Arg::Obj(o) => Some(*o),
            Arg::Var(v) => b[*v],
        };
        let mut list: &[u32] = &self.facts.by_pred[atom.pred as usize];
        for (pos, a) in atom.args.iter().enumerate() {
            if let Some(o) = known(a, binding) {
                let l = self
                    .facts
                    .by_arg
                    .get(&(atom.pred, pos as u32, o))
                    .map_or(&[][..], |v| v.as_slice());
                if l.len() < list.len() {
                    list = l;
                }
            }
        }
        let from = if step == 0 {
            list.partition_point(|&x| x < lo)
        } else {
            0
        };
        let to = list.partition_point(|&x| x < hi);
        let cands: Vec<u32> = list[from..to].to_vec();
        let mut newly = Vec::with_capacity(atom.args.len());
        for id in cands {
            self.work += 1;
            if self.work & 1023 == 0 {
                self.check_deadline(s)?;
            }
            newly.clear();
            let fact = self.facts.atoms[id as usize].1.clone();
            let mut ok = true;
            for (a, &o) in atom.args.iter().zip(fact.iter()) {
                match *a {
                    Arg::Obj(c) => ok = c == o,
                    Arg::Var(v) => match binding[v] {
                        Some(b) => ok = b == o,
                        None if s.member[v][o as usize] => {
                            binding[v] = Some(o);
                            newly.push(v);
                        }
                        None => ok = false,
                    },
                }
                if !ok {
                    break;
                }
            }
            if ok {
                self.join(s, order, step + 1, binding, lo, hi, out)?;
            }
            for &v in &newly {
                binding[v] = None;
            }
        }
        Ok(())
    }

    /// Binds the free parameters over their types, then applies the checks the join cannot.
    fn leaf(
        &mut self,
        s: &Schema,
        k: usize,
        binding: &mut Vec<Option<ObjId>>,
        out: &mut Vec<Box<[ObjId]>>,
    ) -> Result<(), PddlError> {
        if let Some(&v) = s.free.get(k) {
            for i in 0..s.domains[v].len() {
                binding[v] = Some(s.domains[v][i]);
                self.leaf(s, k + 1, binding, out)?;
            }
            binding[v] = None;
            return Ok(());
        }
        self.leaves += 1;
        if self.leaves > self.opt.max_bindings {
            return Err(self.bindings_limit(s));
        }
        if self.leaves & 1023 == 0 {
            self.check_deadline(s)?;
        }
        let args: Box<[ObjId]> = binding.iter().map(|b| b.unwrap_or(0)).collect();
        if self.seen.contains(&(self.current, args.clone())) {
            return Ok(());
        }
        let eq_ok = s
            .eqs
            .iter()
            .all(|(pos, x, y)| (value(x, &args) == value(y, &args)) == *pos);
        let static_ok = s.neg_static.iter().all(|x| {
            let g: Vec<ObjId> = x.args.iter().map(|a| value(a, &args)).collect();
            !self.facts.contains(x.pred, &g)
        });
        if eq_ok && static_ok {
            // The cap holds before the allocation: `out` never outgrows it (each entry is new).
            if self.found.len() + out.len() >= self.opt.max_ground_actions {
                return Err(self.ground_actions_limit(s));
            }
            out.push(args);
        }
        Ok(())
    }
}
