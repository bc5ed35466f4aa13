//! The scenario lexicon: every way an instruction can name an object or ask for a goal.
//!
//! Object forms are derived from names (CamelCase and digit split, number words, ordinals,
//! "number N", the bare head word, the name without its modifiers when that is unambiguous) and
//! from the scenario's `[lexicon.objects]` synonyms. Phrases come from `[[lexicon.phrase]]`:
//! a formula template over slots `{x}`, `{y}` (`means`) and the ways to say it (`say`).
//! Building the lexicon validates the table: every problem is a [`LexiconIssue`] with the
//! `file:line:col` of the string at fault, and the faulty entry is left out. (One job, derive
//! and validate the vocabulary; a phrase's `means` becomes a [`Template`] in `template.rs`.)

use crate::template::{build_template, Template, SLOT_PREFIX};
use crate::words::{cardinal_value, key, number_words, split_name, tokenize};
use obtea_scenario::{Location, ObjectId, Scenario, Spelled};
use std::collections::{BTreeSet, HashMap, HashSet};

/// A problem in the `[lexicon]` table.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct LexiconIssue {
    pub location: Location,
    pub message: String,
}

impl std::fmt::Display for LexiconIssue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.location, self.message)
    }
}

pub(crate) const MOTION_PREPOSITIONS: &[&str] = &[
    "to", "over", "toward", "towards", "into", "onto", "at", "by", "near", "next",
];

/// A `[[lexicon.phrase]]` entry once checked.
#[derive(Clone, Debug)]
pub(crate) struct Phrase {
    pub template: Template,
    /// Per slot, the objects that fit it (intersection of the parameter types it fills).
    pub slot_objects: Vec<BTreeSet<ObjectId>>,
    /// Per `say` pattern: its literal word runs after the first (keys), for disambiguation.
    pub trailing: Vec<Vec<String>>,
    /// Per `say` pattern: the words after its last slot, which must be present ("turn {x} on").
    pub particles: Vec<Vec<String>>,
    /// Per `say` pattern: whether a slot follows its cue words (so mentions after the cue are its own).
    pub open_after: Vec<bool>,
    /// Per `say` pattern: the slot written before the cue words ("{x} is on {y}": x), if any.
    pub pre_slot: Vec<Option<usize>>,
    /// Per `say` pattern: whether its words deny ("will not need {x}"), so that alternatives
    /// in its slot are all denied ("won't need the cup or the juice": neither).
    pub denies: Vec<bool>,
    /// Per `say` pattern: whether it is the passive derived from a verb-first one ("{x} wipe
    /// down" from "wipe down {x}"), which only a past participle says ("the chairs wiped
    /// down").
    pub passive: Vec<bool>,
    /// Per `say` pattern: the object its last words name when it was written with them instead
    /// of a slot ("pick up knife"), for the pattern made of its other words, which a mention of
    /// that object completes however it is said ("pick up the kitchen knife").
    pub fixed: Vec<Option<ObjectId>>,
}

/// Words that make a pattern a denial.
const DENYING_WORDS: &[&str] = &["not", "no", "never", "nor", "without"];

/// A cue's reading: `(phrase, pattern, whether the pattern starts with a slot)`.
pub(crate) type CueSense = (usize, usize, bool);

/// Cue words (keys) and whether the pattern starts with a slot.
type PatternCue = (Vec<String>, bool);

/// Per key sequence: the objects it names exactly, those it names by head word, the numbered head.
type FormObjects = (BTreeSet<ObjectId>, BTreeSet<ObjectId>, Option<String>);

/// What a matched word sequence means.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Sense {
    /// Names one of these objects (several: a head word shared by several names).
    Objects {
        ids: Vec<ObjectId>,
        numbered: Option<String>,
    },
    /// The cue words of these phrases (index, pattern index, whether the pattern starts with a slot).
    Cue(Vec<(usize, usize, bool)>),
}

#[derive(Clone, Debug)]
pub(crate) struct Form {
    pub keys: Vec<String>,
    pub sense: Sense,
}

/// Everything the parser knows about one scenario's words.
#[derive(Clone, Debug, Default)]
pub struct Lexicon {
    /// Forms by their first key, longest first.
    pub(crate) forms: HashMap<String, Vec<Form>>,
    pub(crate) phrases: Vec<Phrase>,
    pub(crate) ignore: HashSet<String>,
    /// Per object, its spoken forms (for clarification options and candidate prompts).
    pub(crate) spoken: Vec<Vec<String>>,
    /// `(head key, number)` → object, for "tables 1 and 3".
    pub(crate) numbered: HashMap<(String, u32), ObjectId>,
    /// Cue senses reachable only by a shortened cue ("head" of "head to {x}"), per shortened
    /// key: a motion preposition must follow in the clause for them.
    pub(crate) shortened: HashMap<Vec<String>, Vec<CueSense>>,
    /// The words a misspelling may be corrected to.
    pub(crate) known_words: crate::spelling::KnownWords,
    /// Per object, its WordNet noun senses ([`crate::compounds`]), worked out on first use.
    pub(crate) object_senses: std::sync::OnceLock<Vec<Vec<u32>>>,
}

/// Word-list variants of a form with a number in it: `table 3`, `table three`, `table number 3`,
/// `table no 3`, `third table`, `3rd table`.
fn number_variants(words: &[String]) -> Vec<Vec<String>> {
    let mut out = vec![words.to_vec()];
    let Some(pos) = words
        .iter()
        .position(|w| w.bytes().all(|b| b.is_ascii_digit()))
    else {
        return out;
    };
    let Some(n) = cardinal_value(&words[pos]) else {
        return out;
    };
    let (cards, ords) = number_words(n);
    let (pre, post) = (&words[..pos], &words[pos + 1..]);
    let with = |mid: &[&str]| -> Vec<String> {
        pre.iter()
            .cloned()
            .chain(mid.iter().map(|s| s.to_string()))
            .chain(post.iter().cloned())
            .collect()
    };
    for c in &cards {
        out.push(with(&[c]));
        out.push(with(&["number", c]));
        out.push(with(&["no", c]));
    }
    if let Some((head, mods)) = pre.split_last() {
        for o in &ords {
            // "the third table", "the bright sixth table", "the sixth bright table".
            let mut v: Vec<String> = mods.to_vec();
            v.push(o.clone());
            v.push(head.clone());
            v.extend(post.iter().cloned());
            out.push(v);
            if !mods.is_empty() {
                let mut v = vec![o.clone()];
                v.extend(pre.iter().cloned());
                v.extend(post.iter().cloned());
                out.push(v);
            }
        }
    }
    out
}

fn words_of(text: &str) -> Vec<String> {
    tokenize(text)
        .into_iter()
        .filter(|t| !t.is_punct())
        .map(|t| t.text)
        .collect()
}

impl Lexicon {
    /// The lexicon of `sc`, and the problems of its `[lexicon]` table.
    pub fn build(sc: &Scenario) -> (Lexicon, Vec<LexiconIssue>) {
        Lexicon::build_with(sc, true)
    }

    /// `build`; without `derive_names` the forms derived from object names (several per object,
    /// the bulk of the work on a scenario of many objects) are left out, which changes no issue:
    /// issues come from the `[lexicon]` table only.
    fn build_with(sc: &Scenario, derive_names: bool) -> (Lexicon, Vec<LexiconIssue>) {
        let mut issues = Vec::new();
        let mut lex = Lexicon {
            spoken: vec![Vec::new(); sc.objects.len()],
            ..Default::default()
        };
        let mut objects: HashMap<Vec<String>, FormObjects> = HashMap::new();
        let mut add_object_form =
            |lex: &mut Lexicon, words: &[String], o: ObjectId, exact: bool| {
                if words.is_empty() {
                    return;
                }
                let numbered = words
                    .iter()
                    .position(|w| w.bytes().all(|b| b.is_ascii_digit()))
                    .filter(|&p| p > 0)
                    .map(|p| key(&words[p - 1]));
                for v in number_variants(words) {
                    let keys: Vec<String> = v.iter().map(|w| key(w)).collect();
                    let e = objects.entry(keys).or_default();
                    if exact {
                        e.0.insert(o);
                    } else {
                        e.1.insert(o);
                    }
                    if e.2.is_none() {
                        e.2 = numbered.clone();
                    }
                }
                if exact {
                    let s = words.join(" ");
                    if !lex.spoken[o as usize].contains(&s) {
                        lex.spoken[o as usize].push(s);
                    }
                }
                if let (Some(h), Some(n)) = (numbered, words.last().and_then(|w| cardinal_value(w)))
                {
                    // `Table3` itself wins "table 3" over `BrightTable3`.
                    if exact && words.len() == 2 {
                        lex.numbered.insert((h, n), o);
                    } else {
                        lex.numbered.entry((h, n)).or_insert(o);
                    }
                }
            };
        if derive_names {
            // Only objects a condition can be about are named (not action-only arguments such as a
            // switch mode `On`, which would shadow the preposition).
            let in_conditions: BTreeSet<ObjectId> = sc
                .predicates
                .iter()
                .flat_map(|p| p.params.iter())
                .flat_map(|&t| sc.types[t as usize].objects.iter().copied())
                .collect();
            let mut names: Vec<(ObjectId, String)> = sc
                .objects
                .iter()
                .enumerate()
                .map(|(i, o)| (i as ObjectId, o.name.clone()))
                .collect();
            names.extend(sc.aliases.iter().map(|(a, o)| (*o, a.clone())));
            names.retain(|(o, _)| in_conditions.contains(o));
            let full: HashSet<Vec<String>> = names.iter().map(|(_, n)| split_name(n)).collect();
            for (o, name) in &names {
                let words = split_name(name);
                add_object_form(&mut lex, &words, *o, true);
                let num = words
                    .iter()
                    .position(|w| w.bytes().all(|b| b.is_ascii_digit()));
                match num {
                    // `BrightTable6` is also "table 6" when no object is called that.
                    Some(p) if p >= 2 => {
                        let short: Vec<String> = words[p - 1..].to_vec();
                        if !full.contains(&short) {
                            add_object_form(&mut lex, &short, *o, false);
                        }
                        add_object_form(&mut lex, &words[p - 1..p], *o, false);
                    }
                    Some(1) => add_object_form(&mut lex, &words[..1], *o, false),
                    // `VacuumCup` is also "the cup" (ambiguous when other names share the head).
                    None if words.len() >= 2 => {
                        add_object_form(&mut lex, &words[words.len() - 1..], *o, false)
                    }
                    _ => {}
                }
            }
        }
        for entry in &sc.lexicon.objects {
            let Some(o) = sc.object_id(&entry.name.text) else {
                issues.push(LexiconIssue {
                    location: entry.name.at.clone(),
                    message: format!(
                        "[lexicon.objects]: unknown object `{}`{}",
                        entry.name.text,
                        obtea_scenario::suggest(
                            &entry.name.text,
                            sc.objects.iter().map(|o| &o.name)
                        )
                    ),
                });
                continue;
            };
            for f in &entry.forms {
                let w = words_of(&f.text);
                if w.is_empty() {
                    issues.push(LexiconIssue {
                        location: f.at.clone(),
                        message: "empty synonym".into(),
                    });
                    continue;
                }
                add_object_form(&mut lex, &w, o, true);
            }
        }
        for (keys, (exact, head, numbered)) in objects {
            let ids: Vec<ObjectId> = if exact.is_empty() {
                head.into_iter().collect()
            } else {
                exact.into_iter().collect()
            };
            lex.push_form(Form {
                keys,
                sense: Sense::Objects { ids, numbered },
            });
        }
        for w in &sc.lexicon.ignore {
            for k in words_of(&w.text) {
                lex.ignore.insert(key(&k));
            }
        }
        lex.add_phrases(sc, &mut issues);
        for v in lex.forms.values_mut() {
            v.sort_by(|a, b| {
                b.keys
                    .len()
                    .cmp(&a.keys.len())
                    .then_with(|| a.keys.cmp(&b.keys))
            });
        }
        lex.known_words = crate::spelling::KnownWords::build(sc, &lex);
        (lex, issues)
    }

    /// The `[[lexicon.phrase]]` entries: each checked into a phrase, its patterns' cue words
    /// filed as cue forms (with the shortened cues of patterns ending in a motion preposition).
    fn add_phrases(&mut self, sc: &Scenario, issues: &mut Vec<LexiconIssue>) {
        let mut cues: HashMap<Vec<String>, Vec<(usize, usize, bool)>> = HashMap::new();
        for p in &sc.lexicon.phrases {
            match phrase(sc, &p.means, &p.say) {
                Ok((mut ph, mut pattern_cues)) => {
                    let idx = self.phrases.len();
                    self.fixed_object_patterns(&mut ph, &mut pattern_cues);
                    self.phrases.push(ph);
                    for (pi, (keys, slot_first)) in pattern_cues.into_iter().enumerate() {
                        cues.entry(keys).or_default().push((idx, pi, slot_first));
                    }
                }
                Err(mut e) => issues.append(&mut e),
            }
        }
        // "head to {x}" also matches "head over to the …": a cue's trailing motion preposition
        // may be separated from the verb.
        let shortened: Vec<(Vec<String>, Vec<CueSense>)> = cues
            .iter()
            .filter(|(k, _)| {
                k.len() > 1
                    && k[1..]
                        .iter()
                        .all(|w| MOTION_PREPOSITIONS.contains(&w.as_str()))
            })
            .map(|(k, v)| (k[..1].to_vec(), v.clone()))
            .collect();
        for (k, v) in shortened {
            let e = cues.entry(k.clone()).or_default();
            for x in v {
                if !e.contains(&x) {
                    e.push(x);
                    self.shortened.entry(k.clone()).or_default().push(x);
                }
            }
        }
        for (keys, v) in cues {
            self.push_form(Form {
                keys,
                sense: Sense::Cue(v),
            });
        }
    }

    /// For each pattern of a phrase without slots whose last words are an object's name
    /// ("pick up knife", "grab rag"), a pattern of its other words ("pick up") that names that
    /// object in [`Phrase::fixed`]: the mention after it may have a determiner or be another of
    /// the object's names ("pick up the knife", "grab a cloth"), and stays a mention a later
    /// pronoun refers to.
    fn fixed_object_patterns(&self, ph: &mut Phrase, cues: &mut Vec<PatternCue>) {
        if !ph.slot_objects.is_empty() {
            return;
        }
        let object_of = |keys: &[String]| -> Option<ObjectId> {
            self.forms
                .get(&keys[0])?
                .iter()
                .find_map(|f| match &f.sense {
                    Sense::Objects { ids, .. } if f.keys == keys && ids.len() == 1 => Some(ids[0]),
                    _ => None,
                })
        };
        for pi in 0..cues.len() {
            let (keys, slot_first) = cues[pi].clone();
            if slot_first || ph.passive[pi] {
                continue;
            }
            let Some((j, o)) = (1..keys.len()).find_map(|j| object_of(&keys[j..]).map(|o| (j, o)))
            else {
                continue;
            };
            let cue = (keys[..j].to_vec(), false);
            if cues.contains(&cue) {
                continue;
            }
            cues.push(cue);
            ph.trailing.push(Vec::new());
            ph.particles.push(Vec::new());
            ph.open_after.push(true);
            ph.pre_slot.push(None);
            ph.denies.push(ph.denies[pi]);
            ph.passive.push(false);
            ph.fixed.push(Some(o));
        }
    }

    fn push_form(&mut self, f: Form) {
        self.forms.entry(f.keys[0].clone()).or_default().push(f);
    }

    /// The longest forms matching `keys` from the start (a cue and an object may share words:
    /// both are returned when equally long).
    pub(crate) fn longest(&self, keys: &[String]) -> Vec<&Form> {
        let Some(first) = keys.first() else {
            return vec![];
        };
        let Some(cands) = self.forms.get(first) else {
            return vec![];
        };
        // A determiner inside a form stands for any determiner ("empty your hands": "empty
        // both hands"); a form's first word is never one.
        // Not a number: it names which one ("table three").
        let det = |w: &str| {
            matches!(
                crate::vocab::function_at(&[w]),
                Some((crate::vocab::Function::Det, 1))
            ) && cardinal_value(w).is_none()
        };
        let same = |a: &String, b: &String| a == b || (det(a) && det(b));
        let mut best: Vec<&Form> = Vec::new();
        for f in cands {
            if f.keys.len() <= keys.len() && f.keys.iter().zip(keys).all(|(a, b)| same(a, b)) {
                if best.first().is_some_and(|b| b.keys.len() > f.keys.len()) {
                    break;
                }
                best.push(f);
            }
        }
        best
    }

    /// How object `o` is said (its first derived form).
    pub fn spoken(&self, o: ObjectId) -> &[String] {
        &self.spoken[o as usize]
    }

    /// Whether one spoken form of `o` has every word of `keys` (matching keys): "hall" is in
    /// "hall light".
    pub(crate) fn spoken_has(&self, o: ObjectId, keys: &[String]) -> bool {
        self.spoken[o as usize].iter().any(|form| {
            let form: Vec<String> = form.split_whitespace().map(key).collect();
            keys.iter().all(|k| form.contains(k))
        })
    }
}

/// A phrase's template, its slot names in order of first use, and per slot the objects that fit.
type MeansTemplate = (Template, Vec<String>, Vec<BTreeSet<ObjectId>>);

/// A phrase's `means` as a template over its slots: `{x}` becomes a placeholder name while the
/// formula parser reads it; returns the template, the slot names in order of first use, and per
/// slot the objects that fit it.
fn means_template(sc: &Scenario, means: &Spelled) -> Result<MeansTemplate, Vec<LexiconIssue>> {
    let err = |at: &Location, m: String| {
        vec![LexiconIssue {
            location: at.clone(),
            message: m,
        }]
    };
    // `{x}` → `ZzSlotx`, a placeholder name no real object is expected to have.
    let mut text = String::new();
    let mut slots: Vec<String> = Vec::new();
    let mut rest = means.text.as_str();
    while let Some(p) = rest.find('{') {
        text.push_str(&rest[..p]);
        let Some(q) = rest[p..].find('}') else {
            return Err(err(&means.at, "unclosed `{` in `means`".into()));
        };
        let name = rest[p + 1..p + q].trim().to_string();
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_alphanumeric()) {
            return Err(err(
                &means.at,
                format!("bad slot name `{{{name}}}` in `means`"),
            ));
        }
        if !slots.contains(&name) {
            slots.push(name.clone());
        }
        text.push_str(SLOT_PREFIX);
        text.push_str(&name);
        rest = &rest[p + q + 1..];
    }
    text.push_str(rest);
    let f = obtea_logic::parse_formula(&text).map_err(|e| {
        err(
            &means.at,
            format!(
                "`means` does not parse: expected {}, found {} at column {}",
                e.expected, e.found, e.column
            ),
        )
    })?;
    let mut slot_objects: Vec<Option<BTreeSet<ObjectId>>> = vec![None; slots.len()];
    let template = build_template(sc, &f, &slots, &mut slot_objects)
        .map_err(|e| err(&means.at, e.to_string()))?;
    let slot_objects: Vec<BTreeSet<ObjectId>> = slot_objects
        .into_iter()
        .map(Option::unwrap_or_default)
        .collect();
    Ok((template, slots, slot_objects))
}

/// One `means` template and its `say` patterns → a phrase and the cue keys of each pattern.
fn phrase(
    sc: &Scenario,
    means: &Spelled,
    say: &[Spelled],
) -> Result<(Phrase, Vec<PatternCue>), Vec<LexiconIssue>> {
    let err = |at: &Location, m: String| {
        vec![LexiconIssue {
            location: at.clone(),
            message: m,
        }]
    };
    let (template, slots, slot_objects) = means_template(sc, means)?;
    let mut cues = Vec::new();
    let mut trailing = Vec::new();
    let mut particles = Vec::new();
    let mut open_after = Vec::new();
    let mut pre_slot = Vec::new();
    let mut denies = Vec::new();
    let mut passive = Vec::new();
    let mut issues = Vec::new();
    // Verb-first patterns with one slot and at most a particle after it, for their passives.
    let mut actives: Vec<(Vec<String>, usize)> = Vec::new();
    for s in say {
        let mut slot_count = 0usize;
        let mut written_slot: Option<usize> = None;
        let mut runs: Vec<Vec<String>> = vec![Vec::new()];
        let mut slot_first = None;
        let mut first_slot: Option<usize> = None;
        let mut rest = s.text.as_str();
        let mut bad = false;
        loop {
            let (lit, next) = match rest.find('{') {
                Some(p) => (&rest[..p], Some(p)),
                None => (rest, None),
            };
            let w = words_of(lit);
            if slot_first.is_none() && !w.is_empty() {
                slot_first = Some(false);
            }
            runs.last_mut().unwrap().extend(w.iter().map(|x| key(x)));
            let Some(p) = next else { break };
            let Some(q) = rest[p..].find('}') else {
                issues.extend(err(&s.at, "unclosed `{` in a pattern".into()));
                bad = true;
                break;
            };
            let name = rest[p + 1..p + q].trim();
            if !slots.iter().any(|x| x == name) {
                issues.extend(err(
                    &s.at,
                    format!(
                        "pattern uses slot `{{{name}}}`, which `means` (`{}`) does not have",
                        means.text
                    ),
                ));
                bad = true;
            }
            if slot_first.is_none() {
                first_slot = slots.iter().position(|x| x == name);
            }
            slot_count += 1;
            written_slot = slots.iter().position(|x| x == name);
            slot_first.get_or_insert(true);
            runs.push(Vec::new());
            rest = &rest[p + q + 1..];
        }
        let ends_with_words = !s.text.trim_end().ends_with('}');
        runs.retain(|r| !r.is_empty());
        let particle = if ends_with_words && runs.len() > 1 {
            runs.last().cloned().unwrap_or_default()
        } else {
            vec![]
        };
        if bad {
            continue;
        }
        if runs.is_empty() {
            issues.extend(err(
                &s.at,
                "a pattern needs at least one word besides its slots".into(),
            ));
            continue;
        }
        denies.push(
            runs.iter()
                .flatten()
                .any(|w| DENYING_WORDS.contains(&w.as_str())),
        );
        let first = runs.remove(0);
        let first_at = s.text.find(|c: char| c.is_alphanumeric()).unwrap_or(0);
        open_after.push(s.text[first_at..].contains('{'));
        particles.push(particle);
        pre_slot.push(if slot_first == Some(true) {
            first_slot
        } else {
            None
        });
        let after: Vec<String> = runs.into_iter().flatten().collect();
        let denial = *denies.last().unwrap_or(&false);
        if let (Some(false), 1, false, Some(slot)) = (slot_first, slot_count, denial, written_slot)
        {
            if after.is_empty() || (ends_with_words && after.len() == 1) {
                actives.push(([first.clone(), after.clone()].concat(), slot));
            }
        }
        cues.push((first, slot_first == Some(true)));
        trailing.push(after);
        passive.push(false);
    }
    if !issues.is_empty() {
        return Err(issues);
    }
    for (keys, slot) in actives {
        let cue = (keys, true);
        if cues.contains(&cue) {
            continue;
        }
        cues.push(cue);
        trailing.push(Vec::new());
        particles.push(Vec::new());
        open_after.push(false);
        pre_slot.push(Some(slot));
        denies.push(false);
        passive.push(true);
    }
    let fixed = vec![None; cues.len()];
    Ok((
        Phrase {
            template,
            slot_objects,
            trailing,
            particles,
            open_after,
            pre_slot,
            denies,
            passive,
            fixed,
        },
        cues,
    ))
}

/// The problems of a scenario's `[lexicon]` table (for `obtea check`).
pub fn check_lexicon(sc: &Scenario) -> Vec<LexiconIssue> {
    Lexicon::build_with(sc, false).1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_said_many_ways() {
        let v: Vec<String> = number_variants(&["table".into(), "3".into()])
            .into_iter()
            .map(|w| w.join(" "))
            .collect();
        for s in [
            "table 3",
            "table three",
            "table number 3",
            "third table",
            "3rd table",
            "table no 3",
        ] {
            assert!(v.contains(&s.to_string()), "{s} missing from {v:?}");
        }
    }

    /// A determiner inside a phrase stands for any other ("empty your hands": "empty both
    /// hands"), never a number ("table three" stays the third table).
    #[test]
    fn a_determiner_in_a_phrase_is_any_determiner() {
        let p = crate::test_support::parser("robothow_small");
        let goal = |t: &str| crate::test_support::goal(&p, t);
        let both = Some("IsLeftHandEmpty(self) & IsRightHandEmpty(self)".to_string());
        assert_eq!(goal("Empty your hands."), both);
        assert_eq!(goal("Empty both hands, please."), both);
    }

    /// A pattern written with an object's name instead of a slot ("take knife") is also said
    /// with a determiner, or with another name of the object, and the mention stays one.
    #[test]
    fn a_pattern_with_an_object_name_takes_any_mention_of_it() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenarios/robothow_small.toml"
        );
        let sc = Scenario::from_file(path).expect("scenario");
        let (lex, _) = Lexicon::build(&sc);
        let goal = |t: &str| crate::parser::parse(&sc, &lex, t).goal_text;
        for t in ["Take the kitchen knife.", "Hold your knife."] {
            assert_eq!(goal(t).as_deref(), Some("IsHoldingKnife(self)"), "{t}");
        }
        assert_eq!(
            goal("Hold the cleaning cloth, then rinse it.").as_deref(),
            Some("IsHoldingCleaningTool(self) & IsClean(rag)")
        );
        // Another object keeps the pattern with a slot.
        assert_eq!(
            goal("Take the plate.").as_deref(),
            Some("IsLeftHolding(self,plate) | IsRightHolding(self,plate)")
        );
    }
}
