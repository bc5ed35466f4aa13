//! The prompt, built from the scenario alone: [Condition Predicates] with typed parameters,
//! [Objects] grouped by type, [System] rules and [Few-shot Demonstrations]. Only names the
//! scenario defines (and its declared aliases) are offered.

use obtea_logic::{Atom, Formula};
use obtea_scenario::{AtomInfo, Example, Scenario, TypeId};
use std::collections::BTreeSet;

/// How literals are written in prompts, demonstrations and grammars.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Syntax {
    /// `On_Coffee_Table3` (the LLM-OBTEA dataset's form).
    Underscore,
    /// `On(Coffee,Table3)`.
    Call,
}

impl Syntax {
    /// Underscore form unless some predicate or object name contains `_` (then it would be
    /// ambiguous and the call form is used).
    pub fn for_scenario(sc: &Scenario) -> Syntax {
        let clash = sc.predicates.iter().any(|p| p.name.contains('_'))
            || sc.objects.iter().any(|o| o.name.contains('_'))
            || sc.aliases.iter().any(|(a, _)| a.contains('_'));
        if clash {
            Syntax::Call
        } else {
            Syntax::Underscore
        }
    }

    pub fn atom(&self, predicate: &str, args: &[&str]) -> String {
        if args.is_empty() {
            return predicate.to_string();
        }
        match self {
            Syntax::Underscore => format!("{predicate}_{}", args.join("_")),
            Syntax::Call => format!("{predicate}({})", args.join(",")),
        }
    }

    /// `f` printed with atoms in this syntax (canonical operators and parentheses).
    pub fn formula(&self, f: &Formula) -> String {
        let s = *self;
        f.clone()
            .map_atoms(&mut |a: Atom| {
                let args: Vec<&str> = a.args.iter().map(String::as_str).collect();
                Atom {
                    predicate: s.atom(&a.predicate, &args),
                    args: vec![],
                    span: a.span,
                }
            })
            .to_string()
    }
}

/// Types that appear as predicate parameters, in declaration order.
pub(crate) fn condition_types(sc: &Scenario) -> Vec<TypeId> {
    let used: BTreeSet<TypeId> = sc
        .predicates
        .iter()
        .flat_map(|p| p.params.iter().copied())
        .collect();
    used.into_iter().collect()
}

/// For a type whose objects are exactly the union of other, smaller types (the scenario's
/// supertypes, e.g. `Location` = `Item` | `Place`), those types; otherwise `None`.
pub(crate) fn union_parts(sc: &Scenario, t: TypeId) -> Option<Vec<TypeId>> {
    let set: BTreeSet<u32> = sc.types[t as usize].objects.iter().copied().collect();
    let subsets: Vec<(TypeId, BTreeSet<u32>)> = sc
        .types
        .iter()
        .enumerate()
        .filter(|&(i, _)| i as TypeId != t)
        .map(|(i, ty)| {
            (
                i as TypeId,
                ty.objects.iter().copied().collect::<BTreeSet<u32>>(),
            )
        })
        .filter(|(_, s)| !s.is_empty() && s.len() < set.len() && s.is_subset(&set))
        .collect();
    // Keep the maximal ones.
    let maximal: Vec<&(TypeId, BTreeSet<u32>)> = subsets
        .iter()
        .filter(|(i, s)| {
            !subsets
                .iter()
                .any(|(j, o)| j != i && s.is_subset(o) && (s.len() < o.len() || j < i))
        })
        .collect();
    let cover: BTreeSet<u32> = maximal
        .iter()
        .flat_map(|(_, s)| s.iter().copied())
        .collect();
    (maximal.len() >= 2 && cover == set).then(|| maximal.iter().map(|(i, _)| *i).collect())
}

/// The object types listed under [Objects]: every condition type, with unions replaced by their
/// parts. In declaration order.
pub(crate) fn listed_types(sc: &Scenario) -> (Vec<TypeId>, Vec<(TypeId, Vec<TypeId>)>) {
    let mut plain = BTreeSet::new();
    let mut unions = Vec::new();
    for t in condition_types(sc) {
        match union_parts(sc, t) {
            Some(parts) => {
                plain.extend(parts.iter().copied());
                unions.push((t, parts));
            }
            None => {
                plain.insert(t);
            }
        }
    }
    (plain.into_iter().collect(), unions)
}

/// Aliases of object `o` (e.g. `WindowTable6` for `BrightTable6`).
pub(crate) fn aliases_of(sc: &Scenario, o: u32) -> Vec<&str> {
    sc.aliases
        .iter()
        .filter(|(_, id)| *id == o)
        .map(|(a, _)| a.as_str())
        .collect()
}

/// An example goal rewritten in `syntax` (aliases kept as written); the original text when it
/// does not parse.
pub fn example_goal(goal: &str, syntax: Syntax) -> String {
    match obtea_logic::parse_formula(goal) {
        Ok(f) => syntax.formula(&f),
        Err(_) => goal.trim().to_string(),
    }
}

/// Lower-cased, whitespace-collapsed text, for matching an example to an evaluated item.
pub fn normalize_instruction(s: &str) -> String {
    s.split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
        .to_lowercase()
}

/// The first `k` examples of `pool` whose instruction differs from `exclude` (the item being
/// evaluated), so an item is never its own demonstration.
pub fn select_examples(pool: &[Example], k: usize, exclude: Option<&str>) -> Vec<Example> {
    let ex = exclude.map(normalize_instruction);
    pool.iter()
        .filter(|e| ex.as_deref() != Some(normalize_instruction(&e.instruction).as_str()))
        .take(k)
        .cloned()
        .collect()
}

/// The system message.
pub fn system_prompt(sc: &Scenario, examples: &[Example], syntax: Syntax) -> String {
    let tname = |t: TypeId| sc.types[t as usize].name.as_str();
    let mut s = String::new();
    s.push_str(&format!(
        "You translate a customer's instruction to a robot into a goal formula for the robot's planner.{}\n\n",
        if sc.description.is_empty() { String::new() } else { format!(" Setting: {}", sc.description) }
    ));

    s.push_str("[Condition Predicates]\n");
    for p in &sc.predicates {
        let params: Vec<&str> = p.params.iter().map(|&t| tname(t)).collect();
        let placeholders: Vec<String> = params.iter().map(|t| format!("<{t}>")).collect();
        let ph: Vec<&str> = placeholders.iter().map(String::as_str).collect();
        s.push_str(&format!(
            "{}({})  written  {}\n",
            p.name,
            params.join(", "),
            syntax.atom(&p.name, &ph)
        ));
    }

    s.push_str("\n[Objects]\n");
    let (plain, unions) = listed_types(sc);
    for t in plain {
        let names: Vec<String> = sc.types[t as usize]
            .objects
            .iter()
            .map(|&o| {
                let a = aliases_of(sc, o);
                let n = &sc.objects[o as usize].name;
                if a.is_empty() {
                    n.clone()
                } else {
                    format!("{n} (also called {})", a.join(", "))
                }
            })
            .collect();
        s.push_str(&format!("<{}>: {}\n", tname(t), names.join(", ")));
    }
    for (t, parts) in unions {
        let ps: Vec<String> = parts.iter().map(|&p| format!("<{}>", tname(p))).collect();
        s.push_str(&format!("<{}>: any {}\n", tname(t), ps.join(" or ")));
    }

    let ex_atom = example_atom(sc, syntax);
    s.push_str("\n[System]\n");
    s.push_str(&format!(
        "1. A literal is a predicate applied to objects of the types shown, written like {ex_atom}.\n\
         2. Use only the predicates and objects listed above; never invent a name.\n\
         3. Combine literals with & (and), | (or), ~ (not) and parentheses.\n\
         4. Answer with exactly one goal formula on one line: no explanation, no prose, no code block.\n"
    ));

    if !examples.is_empty() {
        s.push_str("\n[Few-shot Demonstrations]\n");
        for e in examples {
            s.push_str(&format!(
                "Instruction: {}\nGoal: {}\n\n",
                e.instruction.trim(),
                example_goal(&e.goal, syntax)
            ));
        }
        s.truncate(s.trim_end().len());
        s.push('\n');
    }
    s
}

/// A [Candidates] section for the system message: the literals an instruction's mentions
/// make plausible, which the answer should be built from.
pub fn candidates_block(sc: &Scenario, atoms: &[obtea_scenario::AtomId], syntax: Syntax) -> String {
    let names: Vec<String> = atoms
        .iter()
        .map(|&a| atom_text(sc, &sc.atoms[a as usize], syntax))
        .collect();
    format!(
        "\n[Candidates]\nThe objects this instruction mentions make these literals plausible; build the goal from them \
         (with &, |, ~): {}\n",
        names.join(", ")
    )
}

/// The user message for an instruction.
pub fn user_prompt(instruction: &str) -> String {
    format!("Instruction: {}\nGoal:", instruction.trim())
}

/// A literal to show the syntax with: the first grounded atom with arguments.
fn example_atom(sc: &Scenario, syntax: Syntax) -> String {
    sc.atoms
        .iter()
        .rev()
        .max_by_key(|a| a.args.len())
        .map(|a| atom_text(sc, a, syntax))
        .unwrap_or_else(|| "Pred_Arg".into())
}

/// A grounded atom written in `syntax`.
fn atom_text(sc: &Scenario, atom: &AtomInfo, syntax: Syntax) -> String {
    let args: Vec<&str> = atom
        .args
        .iter()
        .map(|&o| sc.objects[o as usize].name.as_str())
        .collect();
    syntax.atom(&sc.predicates[atom.predicate as usize].name, &args)
}

/// Reads demonstrations in the dataset format (`Instruction: …` / `Goal: …` blocks).
pub fn parse_examples(text: &str) -> Result<Vec<Example>, String> {
    let pairs =
        obtea_scenario::datasets::parse_instruction_pairs(text).map_err(|e| e.to_string())?;
    Ok(pairs
        .into_iter()
        .map(|p| Example {
            instruction: p.instruction,
            goal: p.goal,
        })
        .collect())
}
