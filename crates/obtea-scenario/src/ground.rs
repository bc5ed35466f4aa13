//! Grounding: every type-correct instance of the predicates (atoms) and of an action schema
//! (ground actions with sorted atom lists), within [`GroundingLimits`]. Shared by the TOML
//! loader (`validate.rs`) and `ScenarioBuilder`; knows nothing about TOML. A builder that holds
//! only the atoms it names (PDDL import) registers them with `held.rs` instead of
//! [`ground_all_atoms`].

use crate::model::*;
use std::collections::HashMap;
use std::time::Instant;

/// Bounds on grounding, so a small file cannot make the loader run away (a few types of a
/// thousand objects and a four-parameter schema are 10^12 ground actions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GroundingLimits {
    /// Most atoms (ground predicate instances). Default [`DEFAULT_MAX_ATOMS`].
    pub max_atoms: usize,
    /// Most ground actions. Default [`DEFAULT_MAX_GROUND_ACTIONS`].
    pub max_ground_actions: usize,
    /// Most bytes the ground actions may take (their atom lists, names and ids). Default
    /// [`DEFAULT_MAX_GROUNDING_BYTES`].
    pub max_bytes: usize,
    /// Stop with [`GroundingLimit::Deadline`] once this instant has passed.
    pub deadline: Option<Instant>,
}

/// Default [`GroundingLimits::max_atoms`]: 2^20.
pub const DEFAULT_MAX_ATOMS: usize = 1 << 20;
/// Default [`GroundingLimits::max_ground_actions`]: 2^20.
pub const DEFAULT_MAX_GROUND_ACTIONS: usize = 1 << 20;
/// Default [`GroundingLimits::max_bytes`]: 2 GiB.
pub const DEFAULT_MAX_GROUNDING_BYTES: usize = 2 << 30;

impl Default for GroundingLimits {
    fn default() -> Self {
        GroundingLimits {
            max_atoms: DEFAULT_MAX_ATOMS,
            max_ground_actions: DEFAULT_MAX_GROUND_ACTIONS,
            max_bytes: DEFAULT_MAX_GROUNDING_BYTES,
            deadline: None,
        }
    }
}

/// Which grounding limit was reached.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum GroundingLimit {
    #[error("grounding makes more than {limit} atoms (the atom limit)")]
    TooManyAtoms { limit: usize },
    #[error("grounding makes more than {limit} ground actions (the ground-action limit)")]
    TooManyActions { limit: usize },
    #[error("the ground actions would take more than {limit} bytes (the grounding memory limit)")]
    TooMuchMemory { limit: usize },
    #[error("grounding did not finish before the deadline")]
    Deadline,
}

/// Counts what grounding has made against the limits.
pub(crate) struct Budget {
    limits: GroundingLimits,
    actions: usize,
    bytes: usize,
}

impl Budget {
    pub(crate) fn new(limits: GroundingLimits) -> Self {
        Budget {
            limits,
            actions: 0,
            bytes: 0,
        }
    }

    fn deadline_passed(&self) -> bool {
        self.limits.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Bytes one ground action naming `atoms` atoms (in all its lists) takes: four bytes an
    /// atom plus the name, ids and vector headers.
    fn action_bytes(atoms: usize) -> usize {
        atoms
            .saturating_mul(std::mem::size_of::<AtomId>())
            .saturating_add(192)
    }

    /// Refuses at once a schema whose `count` ground actions of `atoms_each` atoms each would
    /// pass the limits, before any of them is made.
    fn check_schema(&self, count: usize, atoms_each: usize) -> Result<(), GroundingLimit> {
        if self.actions.saturating_add(count) > self.limits.max_ground_actions {
            return Err(GroundingLimit::TooManyActions {
                limit: self.limits.max_ground_actions,
            });
        }
        let bytes = count.saturating_mul(Self::action_bytes(atoms_each));
        if self.bytes.saturating_add(bytes) > self.limits.max_bytes {
            return Err(GroundingLimit::TooMuchMemory {
                limit: self.limits.max_bytes,
            });
        }
        Ok(())
    }

    /// Accounts for one more ground action naming `atoms` atoms.
    fn add_action(&mut self, atoms: usize) -> Result<(), GroundingLimit> {
        self.actions += 1;
        if self.actions > self.limits.max_ground_actions {
            return Err(GroundingLimit::TooManyActions {
                limit: self.limits.max_ground_actions,
            });
        }
        self.bytes = self.bytes.saturating_add(Self::action_bytes(atoms));
        if self.bytes > self.limits.max_bytes {
            return Err(GroundingLimit::TooMuchMemory {
                limit: self.limits.max_bytes,
            });
        }
        // Reading the clock costs less than building one ground action.
        if self.deadline_passed() {
            return Err(GroundingLimit::Deadline);
        }
        Ok(())
    }
}

/// What a name in an action's literal refers to.
#[derive(Clone, Copy)]
pub(crate) enum Slot {
    Var(usize),
    Object(ObjectId),
    Any,
}

/// A literal of an action schema with its names resolved.
pub(crate) struct CompiledLiteral {
    pub positive: bool,
    pub predicate: PredicateId,
    pub args: Vec<Slot>,
}

/// An action schema with its names resolved, ready to ground.
pub(crate) struct CompiledSchema<'a> {
    pub predicate: &'a str,
    /// Type of each variable, in signature order.
    pub vars: Vec<TypeId>,
    /// The signature's arguments (variables or constant objects; never `Any`).
    pub slots: Vec<Slot>,
    pub pre: Vec<CompiledLiteral>,
    pub add: Vec<CompiledLiteral>,
    pub del: Vec<CompiledLiteral>,
    pub cost: u64,
    /// Index into `Scenario::schemas`.
    pub schema: usize,
}

/// Cartesian product in odometer order (last position fastest); stops at the first `Err`.
pub(crate) fn for_each_tuple<E>(
    domains: &[&[ObjectId]],
    mut f: impl FnMut(&[ObjectId]) -> Result<(), E>,
) -> Result<(), E> {
    if domains.iter().any(|d| d.is_empty()) {
        return Ok(());
    }
    let mut idx = vec![0usize; domains.len()];
    let mut cur: Vec<ObjectId> = domains.iter().map(|d| d[0]).collect();
    loop {
        f(&cur)?;
        let mut k = domains.len();
        loop {
            if k == 0 {
                return Ok(());
            }
            k -= 1;
            idx[k] += 1;
            if idx[k] < domains[k].len() {
                cur[k] = domains[k][idx[k]];
                break;
            }
            idx[k] = 0;
            cur[k] = domains[k][0];
        }
    }
}

/// `Pred(a,b)`, or `Pred` without arguments.
pub(crate) fn atom_name<'s>(pred: &str, args: impl Iterator<Item = &'s str>) -> String {
    let args: Vec<&str> = args.collect();
    if args.is_empty() {
        pred.to_string()
    } else {
        format!("{pred}({})", args.join(","))
    }
}

/// How many groundings the domains have, saturating.
fn product_size(domains: &[&[ObjectId]]) -> usize {
    domains
        .iter()
        .fold(1usize, |n, d| n.saturating_mul(d.len()))
}

/// Each object's position in each type some predicate takes: the digits of the odometer order
/// atoms are numbered in.
pub(crate) fn type_positions(sc: &Scenario) -> HashMap<(TypeId, ObjectId), u32> {
    let mut position = HashMap::new();
    let mut positioned = vec![false; sc.types.len()];
    for p in &sc.predicates {
        for &t in &p.params {
            if !std::mem::replace(&mut positioned[t as usize], true) {
                for (k, &o) in sc.types[t as usize].objects.iter().enumerate() {
                    position.insert((t, o), k as u32);
                }
            }
        }
    }
    position
}

/// Every type-correct grounding of every predicate, in predicate order then odometer order.
/// On a limit, returns the index of the predicate whose grounding reached it.
pub(crate) fn ground_all_atoms(
    sc: &mut Scenario,
    limits: &GroundingLimits,
) -> Result<(), (usize, GroundingLimit)> {
    sc.index.every_atom = true;
    // Where each object sits in each parameter type, and (below) where each predicate's atoms
    // start: `instantiate` computes atom ids from them.
    sc.index.type_pos = type_positions(sc);
    let mut total = 0usize;
    for pid in 0..sc.predicates.len() {
        sc.index.atom_base.push(sc.atoms.len() as AtomId);
        let domains: Vec<&[ObjectId]> = sc.predicates[pid]
            .params
            .iter()
            .map(|&t| sc.types[t as usize].objects.as_slice())
            .collect();
        // The count is known before any atom is made, so the check costs nothing.
        total = total.saturating_add(product_size(&domains));
        if total > limits.max_atoms {
            return Err((
                pid,
                GroundingLimit::TooManyAtoms {
                    limit: limits.max_atoms,
                },
            ));
        }
        if limits.deadline.is_some_and(|d| Instant::now() >= d) {
            return Err((pid, GroundingLimit::Deadline));
        }
        let mut made = Vec::new();
        let pred_name = &sc.predicates[pid].name;
        for_each_tuple(&domains, |args| {
            let name = atom_name(
                pred_name,
                args.iter().map(|&o| sc.objects[o as usize].name.as_str()),
            );
            made.push((args.to_vec(), name));
            Ok::<_, ()>(())
        })
        .ok();
        for (args, name) in made {
            let id = sc.atoms.len() as AtomId;
            sc.index
                .atoms
                .insert((pid as PredicateId, args.clone()), id);
            sc.atoms.push(AtomInfo {
                predicate: pid as PredicateId,
                args,
                name,
            });
        }
    }
    Ok(())
}

/// Calls `f` on every atom a compiled literal stands for under `binding` (`*` expands over the
/// predicate's parameter type). A predicate's atoms are numbered from its base in odometer order
/// over its parameter types (`ground_all_atoms`), so an atom's id is arithmetic on its
/// arguments' positions in those types: no lookup or allocation per atom, which matters for a
/// `*` that names every grounding of a large predicate.
fn instantiate(
    sc: &Scenario,
    l: &CompiledLiteral,
    binding: &[ObjectId],
    f: &mut impl FnMut(AtomId),
) {
    let pred = &sc.predicates[l.predicate as usize];
    let mut base = sc.index.atom_base[l.predicate as usize] as usize;
    let mut stride = 1usize;
    // (stride, length) of each `*` position.
    let mut any: Vec<(usize, usize)> = Vec::new();
    for (i, slot) in l.args.iter().enumerate().rev() {
        let ty = pred.params[i];
        let object = match *slot {
            Slot::Var(v) => Some(binding[v]),
            Slot::Object(o) => Some(o),
            Slot::Any => None,
        };
        let len = sc.types[ty as usize].objects.len();
        match object {
            Some(o) => match sc.index.type_pos.get(&(ty, o)) {
                Some(&k) => base += k as usize * stride,
                // Not of the parameter's type: no such atom (the schema was checked, so this
                // does not happen on a valid scenario).
                None => return,
            },
            None => any.push((stride, len)),
        }
        stride = stride.saturating_mul(len);
    }
    expand(base, &any, f);
}

/// `f(base + Σ kᵢ·strideᵢ)` for every `kᵢ < lengthᵢ` of `dims`.
fn expand(base: usize, dims: &[(usize, usize)], f: &mut impl FnMut(AtomId)) {
    match dims.split_first() {
        None => f(base as AtomId),
        Some((&(stride, len), rest)) => {
            for k in 0..len {
                expand(base + k * stride, rest, f);
            }
        }
    }
}

/// How many atoms a literal of `schema` stands for in each grounding (`*` expands over its
/// parameter's type; every type-correct tuple is an atom).
fn literal_width(sc: &Scenario, l: &CompiledLiteral) -> usize {
    let pred = &sc.predicates[l.predicate as usize];
    l.args
        .iter()
        .enumerate()
        .filter(|(_, s)| matches!(s, Slot::Any))
        .fold(1usize, |n, (i, _)| {
            n.saturating_mul(sc.types[pred.params[i] as usize].objects.len())
        })
}

/// Every ground action of `schema`, in odometer order of its variables. What an action adds
/// it does not delete ("delete every other grounding").
pub(crate) fn ground_schema(
    sc: &Scenario,
    schema: &CompiledSchema,
    budget: &mut Budget,
) -> Result<Vec<GroundAction>, GroundingLimit> {
    let domains: Vec<&[ObjectId]> = schema
        .vars
        .iter()
        .map(|&t| sc.types[t as usize].objects.as_slice())
        .collect();
    // The size of the schema's grounding is known before any of it is made: a schema whose
    // `*` deletions name every atom of a large predicate is refused here, without allocating.
    let atoms_each = schema
        .pre
        .iter()
        .chain(&schema.add)
        .chain(&schema.del)
        .fold(0usize, |n, l| n.saturating_add(literal_width(sc, l)));
    let count = product_size(&domains);
    budget.check_schema(count, atoms_each)?;
    let mut grounded = Vec::with_capacity(count);
    let (mut pos, mut neg, mut add, mut del) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for_each_tuple(&domains, |binding| {
        let args: Vec<ObjectId> = schema
            .slots
            .iter()
            .filter_map(|s| match *s {
                Slot::Var(i) => Some(binding[i]),
                Slot::Object(o) => Some(o),
                Slot::Any => None,
            })
            .collect();
        for v in [&mut pos, &mut neg, &mut add, &mut del] {
            v.clear();
        }
        for l in &schema.pre {
            let v = if l.positive { &mut pos } else { &mut neg };
            instantiate(sc, l, binding, &mut |a| v.push(a));
        }
        for l in &schema.add {
            instantiate(sc, l, binding, &mut |a| add.push(a));
        }
        for l in &schema.del {
            instantiate(sc, l, binding, &mut |a| del.push(a));
        }
        let add = AtomSet::from_atoms(add.iter().copied());
        let del = AtomSet::from_atoms(del.iter().copied().filter(|&a| !add.contains(a)));
        let pre = SparseCondition {
            pos: AtomSet::from_atoms(pos.iter().copied()),
            neg: AtomSet::from_atoms(neg.iter().copied()),
        };
        budget.add_action(pre.len() + add.len() + del.len())?;
        let name = atom_name(
            schema.predicate,
            args.iter().map(|&o| sc.objects[o as usize].name.as_str()),
        );
        grounded.push(GroundAction {
            name,
            schema: schema.schema,
            args,
            pre,
            add,
            del,
            cost: schema.cost,
        });
        Ok(())
    })?;
    Ok(grounded)
}

/// Accounts for a ground action made elsewhere (`ScenarioBuilder` receives them ground),
/// naming `atoms` atoms in all.
pub(crate) fn count_given_action(budget: &mut Budget, atoms: usize) -> Result<(), GroundingLimit> {
    budget.add_action(atoms)
}
