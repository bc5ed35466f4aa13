//! Grounding a parsed domain + problem by relaxed reachability: the ground actions that can
//! happen, for the scenario `import` builds.
//!
//! Ground actions are found by a delete-free exploration from the initial state, the way Fast
//! Downward's translator does: a schema is instantiated only by joining its positive
//! preconditions on facts already reached (semi-naive, round by round: every new binding uses
//! at least one fact new in the previous round), so the work is proportional to the reachable
//! ground task, not to the cartesian product of objects. Parameters that occur in no positive
//! precondition range over their type. Negative preconditions on fluent predicates are ignored
//! while exploring (an over-approximation, so nothing reachable is lost).
//!
//! Static predicates (in no action's effects) are evaluated while grounding: their positive
//! preconditions take part in the join (their facts are the initial ones), negative ones are
//! tested against the initial state, and neither remains in the ground action. A negative
//! precondition on a fluent atom that is never reached is always true and is dropped, as is a
//! delete of such an atom; a ground action with `p` and `¬p` among its preconditions is dropped.
//! Equality (`=` and its negation) is decided on the binding.
//!
//! Costs are required only of reachable ground actions: an unreachable one whose cost function
//! has no value in `:init` never exists. With `(:metric minimize (total-cost))` the increase is
//! the cost (0 without one), checked against [`obtea_scenario::MAX_ACTION_COST`]; without a
//! metric every action costs 1 (Fast Downward's convention). [`GroundOptions`] bound the number
//! of ground actions and reached atoms and the time spent; exceeding them is a
//! [`PddlErrorKind::Limit`] error.

use crate::ast::*;
use crate::error::{PddlError, PddlErrorKind as K};
use crate::objects::{ObjId, Objects};
use crate::parse::parse_cost;
use std::collections::{HashMap, HashSet};
use std::time::Instant;

/// Bounds on grounding.
#[derive(Clone, Debug)]
pub struct GroundOptions {
    /// Most ground actions (reachable ones) before stopping with a limit error.
    pub max_ground_actions: usize,
    /// Most reached ground atoms.
    pub max_atoms: usize,
    /// Stop with a limit error after this instant.
    pub deadline: Option<Instant>,
    /// The goal's DNF term cap.
    pub max_dnf_terms: usize,
}

impl Default for GroundOptions {
    fn default() -> Self {
        GroundOptions {
            max_ground_actions: 1_000_000,
            max_atoms: 1_000_000,
            deadline: None,
            max_dnf_terms: obtea_logic::DEFAULT_MAX_DNF_TERMS,
        }
    }
}

/// Counts of what grounding found.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GroundStats {
    /// Atoms reached by the relaxed exploration (the initial ones included).
    pub reached_atoms: usize,
    /// Ground actions kept in the scenario.
    pub ground_actions: usize,
    /// Rounds of the relaxed exploration.
    pub rounds: usize,
}

/// A ground action as obtea's builder takes it: names of atoms, `~` for negated preconditions.
pub(crate) struct GroundSpec {
    pub name: String,
    pub pre: Vec<String>,
    pub add: Vec<String>,
    pub del: Vec<String>,
    pub cost: u64,
}

/// A schema argument after resolution: a parameter index or an object.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Arg {
    Var(usize),
    Obj(ObjId),
}

struct SAtom<'d> {
    pred: u32,
    args: Vec<Arg>,
    src: &'d AtomT,
}

struct Schema<'d> {
    def: &'d ActionDef,
    /// Per parameter: the objects of its type, and membership by object id.
    domains: Vec<Vec<ObjId>>,
    member: Vec<Vec<bool>>,
    /// Positive preconditions: the join.
    join: Vec<SAtom<'d>>,
    /// Per starting atom, the join order.
    orders: Vec<Vec<usize>>,
    neg_static: Vec<SAtom<'d>>,
    neg_fluent: Vec<SAtom<'d>>,
    eqs: Vec<(bool, Arg, Arg)>,
    /// Parameters in no join atom.
    free: Vec<usize>,
    /// The join atoms over fluent predicates: the positive preconditions that stay.
    fluent_join: Vec<usize>,
    add: Vec<SAtom<'d>>,
    del: Vec<SAtom<'d>>,
}

/// Reached facts, numbered in the order they were reached.
#[derive(Default)]
struct Facts {
    atoms: Vec<(u32, Box<[ObjId]>)>,
    ids: HashMap<(u32, Box<[ObjId]>), u32>,
    by_pred: Vec<Vec<u32>>,
    by_arg: HashMap<(u32, u32, ObjId), Vec<u32>>,
}

impl Facts {
    fn insert(&mut self, pred: u32, args: &[ObjId]) -> bool {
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
    fn contains(&self, pred: u32, args: &[ObjId]) -> bool {
        self.ids.contains_key(&(pred, args.into()))
    }
}

/// The reachable ground actions of a domain + problem (see the module doc).
pub(crate) fn ground(
    d: &Domain,
    pr: &Problem,
    objs: &Objects,
    opt: &GroundOptions,
) -> Result<(Vec<GroundSpec>, GroundStats), PddlError> {
    let pred_ids: HashMap<&str, u32> = d
        .predicates
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_str(), i as u32))
        .collect();
    let mut is_static = vec![true; d.predicates.len()];
    for a in &d.actions {
        for x in a.add.iter().chain(&a.del) {
            if let Some(&p) = pred_ids.get(x.predicate.as_str()) {
                is_static[p as usize] = false;
            }
        }
    }
    let schemas = d
        .actions
        .iter()
        .map(|a| schema(a, d, objs, &pred_ids, &is_static))
        .collect::<Result<Vec<_>, _>>()?;
    let mut facts = Facts {
        by_pred: vec![vec![]; d.predicates.len()],
        ..Default::default()
    };
    for a in &pr.init {
        let args = ground_checked(objs, a, &pr.file)?;
        facts.insert(pred_ids[a.predicate.as_str()], &args);
    }
    let mut explore = Explorer {
        objs,
        file: &d.file,
        opt,
        facts,
        seen: HashSet::new(),
        found: vec![],
        leaves: 0,
    };
    let mut stats = GroundStats::default();
    let (mut lo, mut hi) = (0u32, explore.facts.atoms.len() as u32);
    for (si, s) in schemas.iter().enumerate() {
        if s.join.is_empty() {
            explore.run(si, s, None, lo, hi)?;
        }
    }
    loop {
        stats.rounds += 1;
        for (si, s) in schemas.iter().enumerate() {
            for k in 0..s.join.len() {
                let list = &explore.facts.by_pred[s.join[k].pred as usize];
                if list.last().is_some_and(|&l| l >= lo) {
                    explore.run(si, s, Some(k), lo, hi)?;
                }
            }
        }
        (lo, hi) = (hi, explore.facts.atoms.len() as u32);
        if lo == hi {
            break;
        }
    }
    stats.reached_atoms = explore.facts.atoms.len();
    let specs = specs(pr, objs, &schemas, &explore, &d.file)?;
    stats.ground_actions = specs.len();
    Ok((specs, stats))
}

/// Resolves one action schema.
fn schema<'d>(
    a: &'d ActionDef,
    d: &Domain,
    objs: &Objects,
    pred_ids: &HashMap<&str, u32>,
    is_static: &[bool],
) -> Result<Schema<'d>, PddlError> {
    let vars: HashMap<&str, usize> = a
        .params
        .iter()
        .enumerate()
        .map(|(i, p)| (p.name.as_str(), i))
        .collect();
    let mut domains = Vec::new();
    let mut member = Vec::new();
    for p in &a.params {
        objs.check_type(
            &p.ty,
            &d.file,
            &p.loc,
            &format!("parameter `{}` of `{}`", p.name, a.name),
        )?;
        let dom = objs.domain(&p.ty);
        let mut m = vec![false; objs.names.len()];
        for &o in &dom {
            m[o as usize] = true;
        }
        domains.push(dom);
        member.push(m);
    }
    let arg = |t: &Term| -> Arg {
        match t {
            Term::Var(v) => Arg::Var(vars[v.as_str()]),
            Term::Obj(o) => Arg::Obj(objs.index[o]),
        }
    };
    let satom = |x: &'d AtomT| -> Result<SAtom<'d>, PddlError> {
        objs.check_atom(x, &d.file)?;
        Ok(SAtom {
            pred: pred_ids[x.predicate.as_str()],
            args: x.args.iter().map(arg).collect(),
            src: x,
        })
    };
    let mut s = Schema {
        def: a,
        domains,
        member,
        join: vec![],
        orders: vec![],
        neg_static: vec![],
        neg_fluent: vec![],
        eqs: vec![],
        free: vec![],
        fluent_join: vec![],
        add: a.add.iter().map(satom).collect::<Result<_, _>>()?,
        del: a.del.iter().map(satom).collect::<Result<_, _>>()?,
    };
    for l in &a.pre {
        match l {
            PreLiteral::Atom(true, x) => s.join.push(satom(x)?),
            PreLiteral::Atom(false, x) => {
                let sa = satom(x)?;
                if is_static[sa.pred as usize] {
                    s.neg_static.push(sa)
                } else {
                    s.neg_fluent.push(sa)
                }
            }
            PreLiteral::Eq(pos, x, y, loc) => {
                for t in [x, y] {
                    if let Term::Obj(o) = t {
                        if !objs.index.contains_key(o) {
                            return Err(PddlError::at(
                                K::Invalid,
                                &d.file,
                                loc,
                                format!("unknown object or constant `{o}`"),
                            ));
                        }
                    }
                }
                s.eqs.push((*pos, arg(x), arg(y)))
            }
        }
    }
    let vars_of = |x: &SAtom| -> Vec<usize> {
        x.args
            .iter()
            .filter_map(|a| match a {
                Arg::Var(v) => Some(*v),
                Arg::Obj(_) => None,
            })
            .collect()
    };
    let mut covered = vec![false; a.params.len()];
    for x in &s.join {
        for v in vars_of(x) {
            covered[v] = true;
        }
    }
    s.fluent_join = (0..s.join.len())
        .filter(|&j| !is_static[s.join[j].pred as usize])
        .collect();
    s.free = (0..a.params.len()).filter(|&v| !covered[v]).collect();
    // Join order from each starting atom: next, the atom with the most variables bound.
    for k in 0..s.join.len() {
        let mut bound = vec![false; a.params.len()];
        let mut order = vec![k];
        let mut left: Vec<usize> = (0..s.join.len()).filter(|&j| j != k).collect();
        vars_of(&s.join[k])
            .into_iter()
            .for_each(|v| bound[v] = true);
        while !left.is_empty() {
            let score = |j: usize| {
                let vs = vars_of(&s.join[j]);
                let b = vs.iter().filter(|&&v| bound[v]).count();
                (b, usize::MAX - (vs.len() - b))
            };
            let (pos, &j) = left
                .iter()
                .enumerate()
                .max_by_key(|(_, &j)| score(j))
                .expect("left is not empty");
            left.remove(pos);
            vars_of(&s.join[j])
                .into_iter()
                .for_each(|v| bound[v] = true);
            order.push(j);
        }
        s.orders.push(order);
    }
    Ok(s)
}

/// The object ids of a ground atom's arguments, checked (predicate, arity, objects, types).
fn ground_checked(objs: &Objects, a: &AtomT, file: &str) -> Result<Vec<ObjId>, PddlError> {
    let ids = objs.check_atom(a, file)?;
    let args: Vec<ObjId> = ids
        .into_iter()
        .map(|x| {
            x.ok_or_else(|| {
                PddlError::at(
                    K::Invalid,
                    file,
                    &a.loc,
                    "a variable where an object is needed",
                )
            })
        })
        .collect::<Result<_, _>>()?;
    if let Some(m) = objs.type_error(&a.predicate, &args) {
        return Err(PddlError::at(K::Invalid, file, &a.loc, m));
    }
    Ok(args)
}

struct Explorer<'a> {
    objs: &'a Objects,
    /// The domain file, for locations.
    file: &'a str,
    opt: &'a GroundOptions,
    facts: Facts,
    seen: HashSet<(u32, Box<[ObjId]>)>,
    /// Ground actions found: schema index and arguments.
    found: Vec<(u32, Box<[ObjId]>)>,
    leaves: u64,
}

impl Explorer<'_> {
    /// Every binding of schema `s` whose join uses, for atom `start`, a fact numbered in
    /// `lo..hi` and for the others facts below `hi` (all parameters free when `start` is None);
    /// records new ground actions and reaches their add effects.
    fn run(
        &mut self,
        si: usize,
        s: &Schema,
        start: Option<usize>,
        lo: u32,
        hi: u32,
    ) -> Result<(), PddlError> {
        self.check_deadline(s)?;
        let mut new = Vec::new();
        let mut binding = vec![None; s.domains.len()];
        let order: &[usize] = start.map_or(&[], |k| &s.orders[k]);
        self.join(s, order, 0, &mut binding, lo, hi, &mut new)?;
        for args in new {
            let key = (si as u32, args);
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
            self.seen.insert(key.clone());
            self.found.push(key);
            if self.found.len() > self.opt.max_ground_actions {
                return Err(PddlError::at(
                    K::Limit,
                    self.file,
                    &s.def.loc,
                    format!(
                        "grounding reached the limit of {} ground actions",
                        self.opt.max_ground_actions
                    ),
                ));
            }
            if self.facts.atoms.len() > self.opt.max_atoms {
                return Err(PddlError::at(
                    K::Limit,
                    self.file,
                    &s.def.loc,
                    format!(
                        "grounding reached the limit of {} reachable atoms",
                        self.opt.max_atoms
                    ),
                ));
            }
        }
        Ok(())
    }

    fn check_deadline(&self, s: &Schema) -> Result<(), PddlError> {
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
        if self.leaves % 1024 == 0 {
            self.check_deadline(s)?;
        }
        let args: Box<[ObjId]> = binding.iter().map(|b| b.unwrap_or(0)).collect();
        let eq_ok = s
            .eqs
            .iter()
            .all(|(pos, x, y)| (value(x, &args) == value(y, &args)) == *pos);
        let static_ok = s.neg_static.iter().all(|x| {
            let g: Vec<ObjId> = x.args.iter().map(|a| value(a, &args)).collect();
            !self.facts.contains(x.pred, &g)
        });
        if eq_ok && static_ok {
            out.push(args);
        }
        Ok(())
    }
}

fn value(a: &Arg, args: &[ObjId]) -> ObjId {
    match *a {
        Arg::Var(v) => args[v],
        Arg::Obj(o) => o,
    }
}

fn action_name(objs: &Objects, def: &ActionDef, args: &[ObjId]) -> String {
    let names: Vec<&str> = args
        .iter()
        .map(|&o| objs.names[o as usize].as_str())
        .collect();
    ground_name(&def.name, &names)
}

/// The ground actions found as builder input: static and never-true literals dropped (see the
/// module doc), costs resolved.
fn specs(
    pr: &Problem,
    objs: &Objects,
    schemas: &[Schema],
    ex: &Explorer,
    file: &str,
) -> Result<Vec<GroundSpec>, PddlError> {
    let ground = |x: &SAtom, args: &[ObjId]| -> Vec<ObjId> {
        x.args.iter().map(|a| value(a, args)).collect()
    };
    let name_of = |x: &SAtom, g: &[ObjId]| -> String {
        let names: Vec<&str> = g.iter().map(|&o| objs.names[o as usize].as_str()).collect();
        ground_name(&x.src.predicate, &names)
    };
    let mut out = Vec::with_capacity(ex.found.len());
    'actions: for (si, args) in &ex.found {
        let s = &schemas[*si as usize];
        let mut pre = Vec::new();
        let mut pos = HashSet::new();
        for &j in &s.fluent_join {
            let g = ground(&s.join[j], args);
            pre.push(name_of(&s.join[j], &g));
            pos.insert((s.join[j].pred, g));
        }
        for x in &s.neg_fluent {
            let g = ground(x, args);
            let key = (x.pred, g);
            if pos.contains(&key) {
                continue 'actions;
            }
            let g = key.1;
            if ex.facts.contains(x.pred, &g) {
                pre.push(format!("~{}", name_of(x, &g)));
            }
        }
        let add: Vec<String> = s.add.iter().map(|x| name_of(x, &ground(x, args))).collect();
        let del: Vec<String> = s
            .del
            .iter()
            .map(|x| (x, ground(x, args)))
            .filter(|(x, g)| ex.facts.contains(x.pred, g))
            .map(|(x, g)| name_of(x, &g))
            .collect();
        let name = action_name(objs, s.def, args);
        let cost = match &s.def.cost {
            _ if !pr.metric => 1,
            None => 0,
            Some((CostExpr::Const(c), _)) => *c,
            Some((CostExpr::Fn(f, fargs), loc)) => {
                let key_args: Vec<String> = fargs
                    .iter()
                    .map(|t| match t {
                        Term::Obj(o) => o.clone(),
                        Term::Var(v) => {
                            let i = s.def.params.iter().position(|p| &p.name == v).unwrap_or(0);
                            objs.names[args[i] as usize].clone()
                        }
                    })
                    .collect();
                let key = (f.clone(), key_args);
                let Some(v) = pr.values.get(&key) else {
                    return Err(PddlError::at(
                        K::Invalid,
                        file,
                        loc,
                        format!(
                            "no value for `{}` in :init (needed by the reachable action `{name}`)",
                            ground_name(f, &key.1)
                        ),
                    ));
                };
                parse_cost(&v.text).ok_or_else(|| {
                    PddlError::at(
                        K::Invalid,
                        &pr.file,
                        &v.loc,
                        format!(
                            "`{}` is not a cost (a non-negative integer at most {}), needed by `{name}`",
                            v.text,
                            obtea_scenario::MAX_ACTION_COST
                        ),
                    )
                })?
            }
        };
        out.push(GroundSpec {
            name,
            pre,
            add,
            del,
            cost,
        });
    }
    Ok(out)
}
