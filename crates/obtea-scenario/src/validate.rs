//! Validation of a scenario file: raw TOML → `Scenario`, with names resolved, types checked
//! and the grounding (`ground.rs`) driven schema by schema. Every problem is collected, none
//! stops the others from being found, and each carries its file:line:col; a grounding limit
//! stops the load at once, located at the predicate or action that reached it.

use crate::error::ScenarioError;
use crate::ground::{
    ground_all_atoms, ground_schema, Budget, CompiledSchema, GroundingLimit, GroundingLimits, Slot,
};
use crate::literals::{compile_list, compile_literal, Scope};
use crate::model::*;
use crate::names::{name_error, NameKind};
use crate::pattern::{parse_pattern, Pattern, PatternArg};
use crate::raw::{Name, RawAction, RawScenario};
use crate::source::{Diagnostic, Reporter, SourceFile};
use crate::suggest::suggest;
use crate::MAX_ACTION_COST;
use fixedbitset::FixedBitSet;
use std::collections::HashSet;

pub(crate) fn validate(
    file: &SourceFile,
    limits: &GroundingLimits,
) -> Result<Scenario, ScenarioError> {
    let raw: RawScenario = toml::from_str(file.text()).map_err(|e| {
        let location = file.location(e.span().map_or(0, |s| s.start));
        ScenarioError::Invalid {
            diagnostics: vec![Diagnostic {
                location,
                message: obtea_logic::echo(e.message().trim()),
            }],
        }
    })?;
    let mut b = Builder {
        rep: Reporter {
            file,
            diags: Vec::new(),
        },
        broken_predicates: HashSet::new(),
        broken_vars: Vec::new(),
        limits: *limits,
    };
    let scenario = b
        .scenario(raw)
        .map_err(|(offset, limit)| ScenarioError::Limit {
            location: file.location(offset),
            limit,
        })?;
    if b.rep.diags.is_empty() {
        Ok(scenario)
    } else {
        b.rep.diags.sort_by(|a, b| {
            (a.location.line, a.location.column).cmp(&(b.location.line, b.location.column))
        });
        Err(ScenarioError::Invalid {
            diagnostics: b.rep.diags,
        })
    }
}

struct Builder<'a> {
    rep: Reporter<'a>,
    /// Predicates whose declaration was rejected: literals using them are not reported again.
    broken_predicates: HashSet<String>,
    /// Variables of the current action whose type was rejected (likewise not reported again).
    broken_vars: Vec<String>,
    limits: GroundingLimits,
}

/// A grounding limit reached, and the byte offset of what reached it.
type LimitAt = (usize, GroundingLimit);

impl<'a> Builder<'a> {
    fn scenario(&mut self, raw: RawScenario) -> Result<Scenario, LimitAt> {
        let mut sc = Scenario::empty(
            &raw.scenario.name,
            &raw.scenario.description,
            &raw.scenario.source,
        );
        self.types_and_objects(&raw, &mut sc);
        self.predicates(&raw, &mut sc);
        ground_all_atoms(&mut sc, &self.limits).map_err(|(pid, limit)| {
            let offset = raw
                .predicates
                .keys()
                .find(|k| {
                    sc.predicates
                        .get(pid)
                        .is_some_and(|p| &p.name == k.get_ref())
                })
                .map_or(0, |k| k.span().start);
            (offset, limit)
        })?;
        self.aliases(&raw, &mut sc);
        self.actions(&raw, &mut sc)?;
        sc.finish_index();
        self.initial(&raw, &mut sc);
        if let Some(g) = &raw.goal.default {
            if let Err(e) = sc.parse_goal(g.get_ref()) {
                self.goal_error(g, &e, "default goal");
            }
            sc.default_goal = Some(g.get_ref().clone());
        }
        for ex in &raw.examples {
            if let Err(e) = sc.parse_goal(ex.goal.get_ref()) {
                self.goal_error(&ex.goal, &e, "example goal");
            }
            sc.examples.push(Example {
                instruction: ex.instruction.get_ref().clone(),
                goal: ex.goal.get_ref().clone(),
            });
        }
        Ok(sc)
    }

    fn goal_error(&mut self, g: &Name, e: &crate::goal::GoalError, what: &str) {
        for issue in e.located() {
            let off = self.rep.inner_offset(g, issue.offset);
            self.rep.error(off, format!("{what}: {}", issue.message));
        }
    }

    fn types_and_objects(&mut self, raw: &RawScenario, sc: &mut Scenario) {
        // Plain types list objects; an object listed under several types has them all.
        for (tname, members) in &raw.types {
            if sc.index.types.contains_key(tname.get_ref()) {
                self.rep.error(
                    tname.span().start,
                    format!("type `{}` is declared twice", tname.get_ref()),
                );
                continue;
            }
            if let Some(m) = name_error(NameKind::Type, tname.get_ref()) {
                self.rep.error(tname.span().start, m);
            }
            let tid = sc.types.len() as TypeId;
            sc.index.types.insert(tname.get_ref().clone(), tid);
            let mut objs = Vec::new();
            for m in members.get_ref() {
                let name = m.get_ref();
                if let Some(m_err) = name_error(NameKind::Object, name) {
                    self.rep.error(m.span().start, m_err);
                    continue;
                }
                let oid = match sc.index.objects.get(name) {
                    Some(&o) => o,
                    None => {
                        let o = sc.objects.len() as ObjectId;
                        sc.objects.push(Object {
                            name: name.clone(),
                            types: vec![],
                        });
                        sc.index.objects.insert(name.clone(), o);
                        o
                    }
                };
                // The object's own type list (a few entries) tells a repeat in constant time,
                // where searching `objs` would make a type of n objects cost n².
                if sc.objects[oid as usize].types.contains(&tid) {
                    self.rep.error(
                        m.span().start,
                        format!(
                            "object `{name}` is listed twice in type `{}`",
                            tname.get_ref()
                        ),
                    );
                    continue;
                }
                objs.push(oid);
                sc.objects[oid as usize].types.push(tid);
            }
            sc.types.push(ObjectType {
                name: tname.get_ref().clone(),
                objects: objs,
            });
        }
        // Supertypes are unions of earlier-declared types or supertypes, so no cycles can form.
        for (tname, members) in &raw.supertypes {
            if let Some(m) = name_error(NameKind::Type, tname.get_ref()) {
                self.rep.error(tname.span().start, m);
            }
            if sc.index.types.contains_key(tname.get_ref()) {
                self.rep.error(
                    tname.span().start,
                    format!("type `{}` is declared twice", tname.get_ref()),
                );
                continue;
            }
            let tid = sc.types.len() as TypeId;
            let mut objs: Vec<ObjectId> = Vec::new();
            for m in members.get_ref() {
                match sc.index.types.get(m.get_ref()) {
                    Some(&t) => {
                        for &o in &sc.types[t as usize].objects {
                            // As above: the object's types, not `objs`, tell a repeat.
                            let types = &mut sc.objects[o as usize].types;
                            if !types.contains(&tid) {
                                types.push(tid);
                                objs.push(o);
                            }
                        }
                    }
                    None => {
                        let hint = suggest(m.get_ref(), sc.index.types.keys());
                        self.rep.error(
                            m.span().start,
                            format!(
                                "unknown type `{}` in supertype `{}`{hint}",
                                m.get_ref(),
                                tname.get_ref()
                            ),
                        );
                    }
                }
            }
            sc.index.types.insert(tname.get_ref().clone(), tid);
            sc.types.push(ObjectType {
                name: tname.get_ref().clone(),
                objects: objs,
            });
        }
        for (tname, _) in raw.types.iter().chain(raw.supertypes.iter()) {
            if sc.index.objects.contains_key(tname.get_ref()) {
                self.rep.error(
                    tname.span().start,
                    format!("`{}` is both a type and an object", tname.get_ref()),
                );
            }
        }
    }

    fn predicates(&mut self, raw: &RawScenario, sc: &mut Scenario) {
        for (pname, params) in &raw.predicates {
            if let Some(m) = name_error(NameKind::Predicate, pname.get_ref()) {
                self.rep.error(pname.span().start, m);
            }
            let mut tys = Vec::new();
            for p in params.get_ref() {
                match sc.index.types.get(p.get_ref()) {
                    Some(&t) => tys.push(t),
                    None => {
                        let hint = suggest(p.get_ref(), sc.index.types.keys());
                        self.rep.error(
                            p.span().start,
                            format!(
                                "unknown type `{}` in predicate `{}`{hint}",
                                p.get_ref(),
                                pname.get_ref()
                            ),
                        );
                    }
                }
            }
            if tys.len() != params.get_ref().len() {
                self.broken_predicates.insert(pname.get_ref().clone());
                continue;
            }
            sc.index
                .predicates
                .insert(pname.get_ref().clone(), sc.predicates.len() as PredicateId);
            sc.predicates.push(Predicate {
                name: pname.get_ref().clone(),
                params: tys,
            });
        }
    }

    fn aliases(&mut self, raw: &RawScenario, sc: &mut Scenario) {
        for (alias, target) in &raw.aliases {
            if sc.index.objects.contains_key(alias.get_ref()) {
                self.rep.error(
                    alias.span().start,
                    format!("alias `{}` is already an object name", alias.get_ref()),
                );
                continue;
            }
            match sc.index.objects.get(target.get_ref()) {
                Some(&o) => sc.aliases.push((alias.get_ref().clone(), o)),
                None => {
                    let hint = suggest(target.get_ref(), sc.index.objects.keys());
                    self.rep.error(
                        target.span().start,
                        format!(
                            "alias `{}` names unknown object `{}`{hint}",
                            alias.get_ref(),
                            target.get_ref()
                        ),
                    );
                }
            }
        }
    }

    fn actions(&mut self, raw: &RawScenario, sc: &mut Scenario) -> Result<(), LimitAt> {
        let mut budget = Budget::new(self.limits);
        for ra in &raw.actions {
            self.broken_vars.clear();
            let sig_text = ra.signature.get_ref();
            let sig = match parse_pattern(sig_text) {
                Ok(p) if p.positive => p,
                Ok(_) => {
                    self.rep.error(
                        ra.signature.span().start,
                        "an action signature cannot be negated",
                    );
                    continue;
                }
                Err((off, msg)) => {
                    let o = self.rep.inner_offset(&ra.signature, off);
                    self.rep.error(o, format!("action signature: {msg}"));
                    continue;
                }
            };
            if sig.predicate.contains('_') {
                let o = self.rep.inner_offset(&ra.signature, sig.predicate_offset);
                self.rep.error(o, format!("action name `{}` may not contain `_` (the dataset form `PickUp_Coffee` splits on it)", sig.predicate));
            }
            let cost = *ra.cost.get_ref();
            // Signature slots: typed variables or constant objects.
            let mut vars: Vec<(String, TypeId)> = Vec::new();
            let mut slots: Vec<Slot> = Vec::new();
            let mut ok = true;
            if cost < 0 {
                // Not `continue`: the rest of the action is still checked.
                self.rep.error(
                    ra.cost.span().start,
                    format!("cost must be a non-negative integer, found {cost}"),
                );
                ok = false;
            } else if cost as u64 > MAX_ACTION_COST {
                self.rep.error(
                    ra.cost.span().start,
                    format!("cost {cost} is larger than the maximum action cost {MAX_ACTION_COST} (2^40), which keeps every plan's cost sum exact"),
                );
                ok = false;
            }
            ok &= self.signature_slots(ra, &sig, sc, &mut vars, &mut slots);
            let scope = Scope {
                sc,
                vars: &vars,
                broken_predicates: &self.broken_predicates,
                broken_vars: &self.broken_vars,
            };
            let pre = compile_list(&mut self.rep, &scope, &ra.pre, "precondition", false);
            let add = compile_list(&mut self.rep, &scope, &ra.add, "add effect", false);
            let del = compile_list(&mut self.rep, &scope, &ra.del, "delete effect", true);
            let (Some(pre), Some(add), Some(del)) = (pre, add, del) else {
                continue;
            };
            if !ok {
                continue;
            }
            let schema = sc.schemas.len();
            sc.schemas.push(ActionSchema {
                predicate: sig.predicate.clone(),
                signature: sig_text.clone(),
                cost: cost as u64,
            });
            let compiled = CompiledSchema {
                predicate: &sig.predicate,
                vars: vars.iter().map(|&(_, t)| t).collect(),
                slots,
                pre,
                add,
                del,
                cost: cost as u64,
                schema,
            };
            let grounded = ground_schema(sc, &compiled, &mut budget)
                .map_err(|limit| (ra.signature.span().start, limit))?;
            let contradictions: Vec<String> = grounded
                .iter()
                .filter(|g| g.pre.is_contradictory())
                .map(|g| g.name.clone())
                .collect();
            for c in contradictions {
                self.rep.error(
                    ra.signature.span().start,
                    format!("ground action `{c}` has contradictory preconditions (p and ~p)"),
                );
            }
            for g in grounded {
                if sc.index.actions.contains_key(&g.name) {
                    self.rep.error(
                        ra.signature.span().start,
                        format!("ground action `{}` is defined twice", g.name),
                    );
                    continue;
                }
                sc.index
                    .actions
                    .insert(g.name.clone(), sc.actions.len() as ActionId);
                sc.actions.push(g);
            }
        }
        self.broken_vars.clear();
        Ok(())
    }

    /// The signature's slots: typed variables (into `vars`) or constant objects. Reports every
    /// problem; false when one makes the action unusable.
    fn signature_slots(
        &mut self,
        ra: &RawAction,
        sig: &Pattern,
        sc: &Scenario,
        vars: &mut Vec<(String, TypeId)>,
        slots: &mut Vec<Slot>,
    ) -> bool {
        let mut ok = true;
        for arg in &sig.args {
            match arg {
                PatternArg::Typed {
                    name,
                    ty,
                    offset,
                    ty_offset,
                } => {
                    if sc.index.objects.contains_key(name) {
                        let o = self.rep.inner_offset(&ra.signature, *offset);
                        self.rep.error(
                            o,
                            format!("variable `{name}` has the name of an object; rename it"),
                        );
                        ok = false;
                    }
                    if vars.iter().any(|(v, _)| v == name) {
                        let o = self.rep.inner_offset(&ra.signature, *offset);
                        self.rep
                            .error(o, format!("variable `{name}` is declared twice"));
                        ok = false;
                    }
                    match sc.index.types.get(ty) {
                        Some(&t) => {
                            slots.push(Slot::Var(vars.len()));
                            vars.push((name.clone(), t));
                        }
                        None => {
                            let hint = suggest(ty, sc.index.types.keys());
                            let o = self.rep.inner_offset(&ra.signature, *ty_offset);
                            self.rep.error(o, format!("unknown type `{ty}`{hint}"));
                            self.broken_vars.push(name.clone());
                            ok = false;
                        }
                    }
                }
                PatternArg::Name { name, offset } => match sc.index.objects.get(name) {
                    Some(&o) => slots.push(Slot::Object(o)),
                    None => {
                        let hint = suggest(name, sc.index.objects.keys());
                        let o = self.rep.inner_offset(&ra.signature, *offset);
                        self.rep.error(o, format!("unknown object `{name}` in the signature (write `{name}: Type` for a parameter){hint}"));
                        ok = false;
                    }
                },
                PatternArg::Any { offset } => {
                    let o = self.rep.inner_offset(&ra.signature, *offset);
                    self.rep.error(o, "`*` is not allowed in a signature");
                    ok = false;
                }
            }
        }
        ok
    }

    fn initial(&mut self, raw: &RawScenario, sc: &mut Scenario) {
        let mut s = FixedBitSet::with_capacity(sc.atoms.len());
        let mut seen = HashSet::new();
        for a in &raw.initial.state {
            let p = match parse_pattern(a.get_ref()) {
                Ok(p) if p.positive => p,
                Ok(_) => {
                    self.rep.error(a.span().start, "initial state: list the true atoms only (closed world: unlisted atoms are false)");
                    continue;
                }
                Err((off, msg)) => {
                    let o = self.rep.inner_offset(a, off);
                    self.rep.error(o, format!("initial state: {msg}"));
                    continue;
                }
            };
            let scope = Scope {
                sc,
                vars: &[],
                broken_predicates: &self.broken_predicates,
                broken_vars: &self.broken_vars,
            };
            if let Some(l) = compile_literal(&mut self.rep, &scope, a, &p, "initial state", false) {
                // Without variables every argument is an object, and a type-correct literal
                // is an atom; anything else was reported by `compile_literal`.
                let ids: Option<Vec<ObjectId>> = l
                    .args
                    .iter()
                    .map(|s| match s {
                        Slot::Object(o) => Some(*o),
                        _ => None,
                    })
                    .collect();
                let Some(&atom) = ids.and_then(|ids| sc.index.atoms.get(&(l.predicate, ids)))
                else {
                    continue;
                };
                if !seen.insert(atom) {
                    self.rep.error(
                        a.span().start,
                        format!(
                            "initial state: `{}` is listed twice",
                            sc.atoms[atom as usize].name
                        ),
                    );
                }
                s.insert(atom as usize);
            }
        }
        sc.initial_state = State(s);
    }
}
