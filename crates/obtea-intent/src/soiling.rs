//! Soiling: "The kitchen table is covered in crumbs.", "There's sticky juice all over the
//! table.", "Somebody spilled a milkshake all over the floor.", "The chairs are all sticky.",
//! "ugh that rag stinks" say that a surface is dirty, not what to do; the goal is the state
//! that undoes it, the lexicon's state word opposite to WordNet's "dirty" ("{x} clean"), of the
//! surface. The thing spilled or lying on it is never the goal's object: the surface is.
//!
//! The surface is a mention of one object the lexicon says that state of, with one of:
//! - a covering participle of the vocabulary (`[discourse] coverings`: "covered", "smeared")
//!   and "in"/"with" after its copula ("is still covered in crumbs");
//! - after its copula, an adjective of dirt: one whose WordNet opposite is that state word
//!   ("greasy", "filthy", [`crate::knowledge`]), or whose WordNet definition is a covering
//!   ("sticky: covered with an adhesive material"); or a noun whose -y adjective is one ("a
//!   sticky mess": messy);
//! - "all over" (or a verb WordNet files with "spill" and a preposition of place) before it,
//!   after a substance: a noun WordNet files as food or a substance ("crumbs", "juice") or an
//!   adjective of dirt ("greasy fingerprints");
//! - right after it, a verb of smelling WordNet defines as smelling bad ("stinks", "reeks"),
//!   with no complement after it ("smells nice" is no complaint).
//!
//! The instruction may name nothing else but the substance; a negation between the surface
//! and its evidence, several surfaces, or a surface without that state word: no reading (the
//! parser's question stands).

use crate::knowledge::{Basis, Reading};
use crate::lexicon::{Lexicon, Sense};
use crate::parser::Parse;
use crate::vocab::{discourse, Discourse, NARRATING_SUBJECTS};
use crate::wordnet::{PartOfSpeech, Relation, Synset, WordNet};
use crate::words::{key, Token};
use obtea_scenario::{ObjectId, Scenario};

/// WordNet's lexicographer files of foods and substances (`noun.food`, `noun.substance`).
const SUBSTANCE_FILES: [u8; 2] = [13, 27];

/// WordNet's lexicographer file of verbs of perception (`verb.perception`).
const PERCEPTION_FILE: u8 = 39;

/// The adjective whose opposite the goal is: a soiled thing is dirty.
const SOILED: &str = "dirty";

/// Words between a surface and its state ("is still all covered", "are so sticky").
const LINKS: &[&str] = &[
    "is",
    "are",
    "was",
    "were",
    "been",
    "has",
    "have",
    "still",
    "all",
    "so",
    "very",
    "really",
    "completely",
    "totally",
    "just",
    "pretty",
    "quite",
    "absolutely",
    "kind",
    "of",
    "a",
    "bit",
    "little",
    "now",
    "again",
];

/// Words that deny what follows them.
const DENIALS: &[&str] = &["not", "no", "never", "hardly", "barely"];

/// Prepositions after a verb of spilling that place the spill ("spilled juice on the table").
const SPILL_PLACES: &[&str] = &["on", "onto", "over", "across", "all"];

/// A mention of the instruction: its first token, its length, the objects it names.
struct Mention {
    at: usize,
    len: usize,
    ids: Vec<ObjectId>,
}

fn mentions(lex: &Lexicon, keys: &[String]) -> Vec<Mention> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < keys.len() {
        let found = lex.longest(&keys[i..]).iter().find_map(|f| match &f.sense {
            Sense::Objects { ids, .. } => Some((f.keys.len(), ids.clone())),
            _ => None,
        });
        match found {
            Some((len, ids)) => {
                out.push(Mention { at: i, len, ids });
                i += len;
            }
            None => i += 1,
        }
    }
    out
}

/// Whether `word` is a noun WordNet files as a food or a substance in one of its first senses.
fn substance(wn: &WordNet, word: &str) -> bool {
    // A function word is none ("a" is also vitamin A).
    crate::vocab::function_at(&[word]).is_none()
        && wn.base_forms(PartOfSpeech::Noun, word).iter().any(|b| {
            wn.senses(PartOfSpeech::Noun, b)
                .into_iter()
                .take(3)
                .filter_map(|s| wn.synset(PartOfSpeech::Noun, s))
                .any(|s| SUBSTANCE_FILES.contains(&s.lexicographer_file))
        })
}

/// Whether a WordNet definition says its thing is covered (starts with a covering participle
/// and "with"/"in"): "covered with an adhesive material".
fn defined_as_covered(gloss: &str) -> bool {
    let words: Vec<&str> = gloss
        .trim_start_matches('(')
        .split(|c: char| !c.is_ascii_alphabetic())
        .filter(|w| !w.is_empty())
        .collect();
    Discourse::at(&discourse().coverings, &words)
        .is_some_and(|n| matches!(words.get(n), Some(&"with" | &"in")))
}

/// What the soiling reading knows: WordNet, the lexicon and the state words that undo dirt.
struct Soil<'a> {
    wn: &'a WordNet,
    lex: &'a Lexicon,
    clean: Vec<String>,
}

impl Soil<'_> {
    /// Whether `adj` is an adjective of dirt: its WordNet opposite is a state word that undoes
    /// dirt, or one of its senses is defined as a covering.
    fn dirt_adjective(&self, adj: &str) -> bool {
        let opposite = crate::knowledge::opposites(self.wn, self.lex, adj)
            .iter()
            .any(|(w, _)| self.clean.contains(w));
        opposite
            || self
                .wn
                .base_forms(PartOfSpeech::Adjective, adj)
                .iter()
                .flat_map(|b| self.wn.senses(PartOfSpeech::Adjective, b))
                .filter_map(|s| self.wn.synset(PartOfSpeech::Adjective, s))
                .any(|s| defined_as_covered(&s.gloss))
    }

    /// Whether `noun` says a dirty state: its -y adjective is one of dirt ("mess": messy).
    fn dirt_noun(&self, noun: &str) -> bool {
        crate::knowledge::adjectives_of(noun).iter().any(|a| {
            !self.wn.senses(PartOfSpeech::Adjective, a).is_empty() && self.dirt_adjective(a)
        })
    }

    /// Whether a sense of `verb` that `keep` accepts, or a kind one step up it is of, is `test`.
    fn verb_sense(
        &self,
        verb: &str,
        keep: impl Fn(&Synset) -> bool,
        test: impl Fn(&Synset) -> bool,
    ) -> bool {
        let wn = self.wn;
        wn.base_forms(PartOfSpeech::Verb, verb)
            .iter()
            .flat_map(|b| wn.senses(PartOfSpeech::Verb, b))
            .filter_map(|s| wn.synset(PartOfSpeech::Verb, s))
            .filter(|s| keep(s))
            .any(|s| {
                let mut up = s
                    .pointers
                    .iter()
                    .filter(|p| p.relation == Relation::Hypernym)
                    .filter_map(|p| wn.synset(PartOfSpeech::Verb, p.target.1));
                test(&s) || up.any(|x| test(&x))
            })
    }

    /// Whether `verb` smells bad: a sense of perception that is, or is a kind of, a sense of
    /// "smell" whose definition says "bad".
    fn smells_bad(&self, verb: &str) -> bool {
        let bad = |g: &str| {
            g.split(|c: char| !c.is_ascii_alphabetic())
                .any(|w| w == "bad" || w == "badly")
        };
        self.verb_sense(
            verb,
            |s| s.lexicographer_file == PERCEPTION_FILE,
            |x| x.words.iter().any(|w| w == "smell") && bad(&x.gloss),
        )
    }

    /// Whether `verb` is, or is a kind of, a verb WordNet files with "spill".
    fn spills(&self, verb: &str) -> bool {
        self.verb_sense(verb, |_| true, |x| x.words.iter().any(|w| w == "spill"))
    }
}

/// The clause around token `i`: from after the last ".", "," or "and"/"but" before it to the next.
fn clause_bounds(raws: &[&str], i: usize) -> (usize, usize) {
    let boundary = |w: &str| matches!(w, "." | "," | ";" | "and" | "but" | "so");
    let start = raws[..i]
        .iter()
        .rposition(|w| boundary(w))
        .map_or(0, |p| p + 1);
    let end = raws[i..]
        .iter()
        .position(|w| boundary(w))
        .map_or(raws.len(), |p| i + p);
    (start, end)
}

/// The evidence that the surface mentioned at `m` is soiled, with the word that says so and
/// the span of tokens of the substance, if one is named.
fn evidence(soil: &Soil, raws: &[&str], m: &Mention) -> Option<(usize, std::ops::Range<usize>)> {
    let after = m.at + m.len;
    let (start, end) = clause_bounds(raws, m.at);
    let end = end.max(after);
    // After the surface: its copula and state.
    let mut j = after;
    while j < end && LINKS.contains(&raws[j]) {
        j += 1;
    }
    let copula = raws[after..j]
        .iter()
        .any(|w| matches!(*w, "is" | "are" | "was" | "were" | "been"));
    let denied = |from: usize, to: usize| raws[from..to].iter().any(|w| DENIALS.contains(w));
    if j < raws.len() && !denied(after, j) {
        let w = raws[j];
        if copula {
            let covering = Discourse::at(&discourse().coverings, &raws[j..]);
            if let Some(n) = covering {
                // "covered in crumbs", not "covered with a blanket".
                let stuff = j + n + 1..end.max(j + n + 1);
                let substance_said = raws[stuff.clone()]
                    .iter()
                    .any(|w| substance(soil.wn, w) || soil.dirt_adjective(w));
                if matches!(raws.get(j + n), Some(&"in" | &"with")) && substance_said {
                    return Some((j, stuff));
                }
            }
            // "sticky", "greasy"; "a sticky mess" (the noun's adjective: messy).
            if covering.is_none() && (soil.dirt_adjective(w) || soil.dirt_noun(w)) {
                return Some((j, j..j));
            }
        } else if soil.smells_bad(w) && j + 1 >= end {
            return Some((j, j..j));
        }
    }
    // Before the surface: "X all over", "spilled X on".
    let before = &raws[start..m.at];
    let mut b = before.len();
    while b > 0
        && matches!(
            before[b - 1],
            "the" | "a" | "an" | "my" | "our" | "this" | "that"
        )
    {
        b -= 1;
    }
    let over = b >= 2 && before[b - 2] == "all" && before[b - 1] == "over";
    let spill_at = before.iter().position(|w| soil.spills(w));
    let placed =
        spill_at.is_some_and(|s| before[s + 1..b].iter().any(|w| SPILL_PLACES.contains(w)));
    if over || placed {
        let to = start + if over { b - 2 } else { b };
        let from = start + spill_at.map_or(0, |s| s + 1);
        let said = &raws[from..to];
        let stuff = said
            .iter()
            .any(|w| substance(soil.wn, w) || soil.dirt_adjective(w));
        if stuff && !denied(start, m.at) {
            return Some((start + b - 1, from..to));
        }
    }
    None
}

/// The goal that undoes a soiling the instruction says of one surface, with its reading.
pub(crate) fn soiled_goal(
    sc: &Scenario,
    lex: &Lexicon,
    wn: &WordNet,
    tokens: &[Token],
) -> Option<Parse> {
    let clean: Vec<String> = crate::knowledge::opposites(wn, lex, SOILED)
        .into_iter()
        .map(|(w, _)| w)
        .collect();
    if clean.is_empty() {
        return None;
    }
    let soil = Soil { wn, lex, clean };
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let raws: Vec<&str> = tokens.iter().map(|t| t.text.as_str()).collect();
    let all = mentions(lex, &keys);
    let state = |o: ObjectId| {
        soil.clean.iter().find_map(|w| {
            crate::states::state_phrases(lex, &[key(w)], &[o])
                .first()
                .and_then(|&p| crate::resolve::instantiate(sc, &lex.phrases[p].template, &[o]))
        })
    };
    let mut found: Vec<(
        usize,
        ObjectId,
        crate::formula::F,
        usize,
        std::ops::Range<usize>,
    )> = Vec::new();
    for (i, m) in all.iter().enumerate() {
        let Some((word, stuff)) = evidence(&soil, &raws, m) else {
            continue;
        };
        let [o] = m.ids[..] else { return None };
        let f = state(o)?;
        found.push((i, o, f, word, stuff));
    }
    let [(i, o, f, word, stuff)] = found.as_slice() else {
        return None;
    };
    // Nothing else named but the substance: a request beside it is the parser's to read.
    let within = |m: &Mention| stuff.start <= m.at && m.at + m.len <= stuff.end.max(stuff.start);
    // "Somebody knocked a soda over and …": what a person did narrates, it asks nothing.
    let narrated = |m: &Mention| {
        let (start, _) = clause_bounds(&raws, m.at);
        let words = &raws[start..m.at];
        words.len() >= 2
            && NARRATING_SUBJECTS.contains(&words[0])
            && crate::vocab::is_past(words[1])
    };
    if all
        .iter()
        .enumerate()
        .any(|(k, m)| k != *i && !within(m) && !narrated(m) && m.ids != [*o])
    {
        return None;
    }
    let goal_text = f.text(sc);
    let goal = sc.parse_goal(&goal_text).ok()?;
    let mut p = Parse::of_goal(goal_text, goal);
    // "all over" is said as one.
    let from = if *word > 0 && raws[*word - 1] == "all" && raws[*word] == "over" {
        *word - 1
    } else {
        *word
    };
    p.readings.push(Reading {
        said: raws[from..=*word].join(" "),
        read_as: soil.clean[0].clone(),
        basis: Basis::Opposite,
        why: format!(
            "a soiling of the {}: the goal undoes it ({} is the opposite of {SOILED}, WordNet)",
            lex.spoken(*o)[0],
            soil.clean[0]
        ),
        span: tokens[from].span.start..tokens[*word].span.end,
    });
    Some(p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::words::tokenize;

    fn goal(scenario: &str, text: &str) -> Option<String> {
        let p = crate::test_support::parser(scenario);
        let wn = crate::knowledge::resources().wordnet.as_ref()?;
        soiled_goal(p.scenario, &p.lexicon, wn, &tokenize(text)).and_then(|p| p.goal_text)
    }

    #[test]
    fn a_soiled_surface_is_cleaned() {
        if !crate::test_support::wordnet() {
            return;
        }
        let home = "robothow_small";
        assert_eq!(
            goal(home, "The kitchen table is covered in crumbs.").as_deref(),
            Some("IsClean(kitchentable)")
        );
        assert_eq!(
            goal(home, "There's sticky juice all over the kitchen table.").as_deref(),
            Some("IsClean(kitchentable)")
        );
        assert_eq!(
            goal(home, "ugh that rag stinks").as_deref(),
            Some("IsClean(rag)")
        );
        // The thing spilled is no goal's object: the surface is.
        assert_eq!(
            goal("cafe", "Somebody spilled a milkshake all over the floor.").as_deref(),
            Some("IsClean(Floor)")
        );
        // The thing spilled is named by the scenario; table 2 is no cleanable surface there.
        assert_eq!(
            goal("cafe", "Someone spilled coffee on table 1.").as_deref(),
            Some("IsClean(Table1)")
        );
        assert_eq!(goal("cafe", "Someone spilled coffee on table 2."), None);
        assert_eq!(
            goal("cafe", "The chairs are all sticky.").as_deref(),
            Some("IsClean(Chairs)")
        );
    }

    #[test]
    fn anything_else_is_left_to_the_parser() {
        if !crate::test_support::wordnet() {
            return;
        }
        // Denied; a complement that says which smell; books are no substance; a request beside.
        assert_eq!(
            goal("robothow_small", "The kitchen table is not sticky."),
            None
        );
        assert_eq!(goal("robothow_small", "The rag smells nice."), None);
        assert_eq!(
            goal(
                "robothow_small",
                "There are books all over the kitchen table."
            ),
            None
        );
        assert_eq!(
            goal("robothow_small", "The bed is covered with a blanket."),
            None
        );
        assert_eq!(
            goal("cafe", "Table 2 is sticky, and bring a coffee to table 3."),
            None
        );
    }
}
