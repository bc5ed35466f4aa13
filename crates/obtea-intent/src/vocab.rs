//! The scenario-independent words of English instructions: connectives (and, or, either,
//! neither, then, also, but), negation (not, no, avoid, without), withdrawals (no need to), conditionals (if
//! there is no …, if not, otherwise), determiners, pronouns, prepositions, and words that carry
//! no goal (politeness, hedges, auxiliaries). The scenario's words are in the lexicon.
//!
//! The words themselves are data: `data/vocab.toml`, embedded at build time and parsed once
//! per process. This module says what each list means and how the lists are consulted.

use std::collections::BTreeMap;
use std::sync::LazyLock;

use serde::Deserialize;

/// What a scenario-independent word or phrase does in an instruction.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Function {
    /// `and`, `but`, `as well as`: conjunction inside a clause.
    And,
    /// `or`, `alternatively`, `nor`.
    Or,
    /// `then`, `also`, `afterwards`: conjunction between clauses (binds loosest).
    Then,
    /// `if not`, `otherwise`: an alternative to the previous sentence.
    Otherwise,
    Either,
    /// `neither`: negation and the start of a group.
    Neither,
    Not,
    /// `if there is no`: the next mentions are a condition ("if there is no yogurt, coffee is fine").
    IfNo,
    /// `if`: starts a condition only when an [`Unavailable`] phrase follows in its clause
    /// ("if it is sold out", "if the yogurt is not available"); otherwise it carries no goal.
    If,
    /// `sold out`, `not available`, `none left`: what makes an `if` clause a condition of
    /// unavailability. Outside one it carries no goal.
    Unavailable,
    Det,
    Pronoun,
    /// Marks the next mention as a place or container (`to`, `at`, `on`, `in`).
    Prep,
    /// `instead of`, `rather than`: the mentions right after it are not wanted ("water instead
    /// of coffee"); they are dropped, not negated.
    Instead,
    /// `I mean`, `or rather`: the mention right before it is replaced by the one after it
    /// ("tea, I mean coffee").
    Correction,
    /// `out of`: a preposition of source ("take the milk out of the fridge"), and in an `if`
    /// clause an unavailability ("if they are out of yogurt").
    OutOf,
    /// `no need to`, `do not need to`: the request that follows is withdrawn ("no need to close
    /// the curtain"); it is dropped, not negated, up to the end of its clause.
    Unneeded,
    /// Carries no goal.
    Filler,
}

use Function::*;

/// The lists of `[phrases]` in `data/vocab.toml`, in the order [`function_at`] consults them:
/// of two phrases of the same length that both match, the one consulted first wins, so a
/// phrase listed again under a later name could never match (the tests refuse that).
const FUNCTIONS: &[(&str, Function)] = &[
    ("and", And),
    ("or", Or),
    ("then", Then),
    ("otherwise", Otherwise),
    ("either", Either),
    ("neither", Neither),
    ("not", Not),
    ("unneeded", Unneeded),
    ("if_no", IfNo),
    ("if", If),
    ("unavailable", Unavailable),
    ("out_of", OutOf),
    ("instead", Instead),
    ("correction", Correction),
    ("det", Det),
    ("pronoun", Pronoun),
    ("prep", Prep),
    ("filler", Filler),
];

/// The vocabulary file, as built into the crate.
const VOCAB_TOML: &str = include_str!("../data/vocab.toml");

/// `data/vocab.toml` as written.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVocab {
    phrases: BTreeMap<String, Vec<String>>,
    verb_synonyms: BTreeMap<String, String>,
    verbs: RawVerbs,
    #[serde(default)]
    discourse: RawDiscourse,
}

/// `[discourse]`: cues that say how a described state stands with the speaker.
#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawDiscourse {
    #[serde(default)]
    persistence: Vec<String>,
    #[serde(default)]
    no_use: Vec<String>,
    #[serde(default)]
    coverings: Vec<String>,
    #[serde(default)]
    wants: Vec<String>,
    #[serde(default)]
    working_states: Vec<String>,
    #[serde(default)]
    time_clauses: Vec<String>,
    #[serde(default)]
    clause_subjects: Vec<String>,
    #[serde(default)]
    people_subjects: Vec<String>,
    #[serde(default)]
    people_auxiliaries: Vec<String>,
    #[serde(default)]
    leaving: Vec<String>,
    #[serde(default)]
    left_as_is: Vec<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVerbs {
    narrating_subjects: Vec<String>,
    #[serde(default)]
    auxiliaries: Vec<String>,
    irregular_participles: Vec<String>,
    irregular_past: Vec<String>,
}

/// One entry of a `[phrases]` list.
#[derive(Debug)]
pub(crate) struct Phrase {
    /// As written: lower-case words separated by one space.
    pub(crate) text: String,
    /// `text` split into its words, which [`function_at`] compares.
    words: Vec<String>,
    pub(crate) function: Function,
    /// The name of its list in the file (what the tests report).
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) list: &'static str,
}

/// The vocabulary, read from `data/vocab.toml`.
#[derive(Debug)]
pub(crate) struct Vocab {
    /// Every phrase, list by list in [`FUNCTIONS`] order, each list in file order.
    pub(crate) phrases: Vec<Phrase>,
    verb_synonyms: Vec<(String, String)>,
    pub(crate) narrating_subjects: Vec<String>,
    /// Auxiliaries of a negated verb after a thing ("the TV doesn't turn on").
    pub(crate) auxiliaries: Vec<String>,
    pub(crate) irregular_participles: Vec<String>,
    pub(crate) irregular_past: Vec<String>,
    /// `[discourse]` lists, each phrase split into its words.
    pub(crate) discourse: Discourse,
}

/// Discourse cues of described states (`[discourse]` in `data/vocab.toml`), each phrase as its
/// words.
#[derive(Debug, Default)]
pub(crate) struct Discourse {
    /// A state that has lasted and should not have: "still", "all night", "since this morning".
    pub(crate) persistence: Vec<Vec<String>>,
    /// Nobody uses the thing: "nobody is", "no one is".
    pub(crate) no_use: Vec<Vec<String>>,
    /// Participles that say a surface is coated with something: "covered", "smeared".
    pub(crate) coverings: Vec<Vec<String>>,
    /// A need said as a want: "dying for", "craving".
    pub(crate) wants: Vec<Vec<String>>,
    /// The states in which a thing does what it is for, first that applies: "on", "open".
    pub(crate) working_states: Vec<Vec<String>>,
    /// Words of time that open a clause when a subject follows: "before", "until", "once".
    pub(crate) time_clauses: Vec<Vec<String>>,
    /// The subjects that make them do so: "you", "we", "it".
    pub(crate) clause_subjects: Vec<Vec<String>>,
    /// Subjects that are people other than the robot: "we", "I".
    pub(crate) people_subjects: Vec<Vec<String>>,
    /// Words between such a subject and its verb: "can", "not", "usually".
    pub(crate) people_auxiliaries: Vec<Vec<String>>,
    /// Verbs of leaving a thing as it is: "leave", "let".
    pub(crate) leaving: Vec<Vec<String>>,
    /// What after their object says so: "alone", "as it is", "for later".
    pub(crate) left_as_is: Vec<Vec<String>>,
}

impl Discourse {
    /// The length in words of the phrase of `list` that `words` starts with (the longest).
    pub(crate) fn at(list: &[Vec<String>], words: &[&str]) -> Option<usize> {
        list.iter()
            .filter(|p| p.len() <= words.len() && p.iter().zip(words).all(|(a, b)| a == b))
            .map(Vec::len)
            .max()
    }
}

/// Why a vocabulary file cannot be read.
#[derive(Debug, thiserror::Error)]
pub(crate) enum VocabError {
    #[error("vocabulary file: {0}")]
    Toml(#[from] toml::de::Error),
    #[error("vocabulary file: [phrases] has a list {0:?}, which is no function")]
    UnknownList(String),
}

impl Vocab {
    /// Reads a vocabulary file's text.
    pub(crate) fn from_toml(text: &str) -> Result<Vocab, VocabError> {
        let mut raw: RawVocab = toml::from_str(text)?;
        if let Some(name) = raw
            .phrases
            .keys()
            .find(|k| !FUNCTIONS.iter().any(|(n, _)| n == k))
        {
            return Err(VocabError::UnknownList(name.clone()));
        }
        let mut phrases = Vec::new();
        for &(list, function) in FUNCTIONS {
            for text in raw.phrases.remove(list).unwrap_or_default() {
                let words = text.split(' ').map(str::to_string).collect();
                phrases.push(Phrase {
                    text,
                    words,
                    function,
                    list,
                });
            }
        }
        Ok(Vocab {
            phrases,
            verb_synonyms: raw.verb_synonyms.into_iter().collect(),
            narrating_subjects: raw.verbs.narrating_subjects,
            auxiliaries: raw.verbs.auxiliaries,
            irregular_participles: raw.verbs.irregular_participles,
            irregular_past: raw.verbs.irregular_past,
            discourse: {
                let split = |l: Vec<String>| -> Vec<Vec<String>> {
                    l.iter()
                        .map(|p| p.split(' ').map(str::to_string).collect())
                        .collect()
                };
                let d = raw.discourse;
                Discourse {
                    persistence: split(d.persistence),
                    no_use: split(d.no_use),
                    coverings: split(d.coverings),
                    wants: split(d.wants),
                    working_states: split(d.working_states),
                    time_clauses: split(d.time_clauses),
                    clause_subjects: split(d.clause_subjects),
                    people_subjects: split(d.people_subjects),
                    people_auxiliaries: split(d.people_auxiliaries),
                    leaving: split(d.leaving),
                    left_as_is: split(d.left_as_is),
                }
            },
        })
    }
}

impl Vocab {
    /// Every phrase and both sides of every verb synonym, as written.
    fn texts(&self) -> impl Iterator<Item = &str> {
        self.phrases.iter().map(|p| p.text.as_str()).chain(
            self.verb_synonyms
                .iter()
                .flat_map(|(a, b)| [a.as_str(), b.as_str()]),
        )
    }
}

/// The built-in vocabulary. The file is part of the crate and the tests read it, so it cannot
/// fail here unless the crate was built broken.
pub(crate) static VOCAB: LazyLock<Vocab> = LazyLock::new(|| {
    Vocab::from_toml(VOCAB_TOML).unwrap_or_else(|e| panic!("data/vocab.toml is built in: {e}"))
});

/// Everyday ways of saying a common action, and the plain phrase scenario lexicons are written
/// with (`[verb_synonyms]`). A phrase is read as its plain form only where the scenario's
/// lexicon does not know it (so a lexicon that gives "swing by" a meaning of its own keeps it).
pub(crate) static VERB_SYNONYMS: LazyLock<Vec<(&'static str, &'static str)>> =
    LazyLock::new(|| {
        VOCAB
            .verb_synonyms
            .iter()
            .map(|(a, b)| (a.as_str(), b.as_str()))
            .collect()
    });

/// Subjects before which a verb in the past narrates ("I dropped my cup").
pub(crate) static NARRATING_SUBJECTS: LazyLock<Vec<&'static str>> = LazyLock::new(|| {
    VOCAB
        .narrating_subjects
        .iter()
        .map(String::as_str)
        .collect()
});

/// The `[discourse]` cues of `data/vocab.toml`.
pub(crate) fn discourse() -> &'static Discourse {
    &VOCAB.discourse
}

/// The function of the longest phrase at the start of `words` (raw lower-case tokens), with
/// its length in words.
pub(crate) fn function_at(words: &[&str]) -> Option<(Function, usize)> {
    let mut best: Option<(Function, usize)> = None;
    for p in &VOCAB.phrases {
        let n = p.words.len();
        if n <= words.len()
            && p.words.iter().zip(words).all(|(a, b)| a == b)
            && best.is_none_or(|(_, m)| n > m)
        {
            best = Some((p.function, n));
        }
    }
    best
}

/// Whether `word` ends in the regular past ending: "wiped", not "need", "feed" or "shed".
fn regular_past(word: &str) -> bool {
    word.ends_with("ed") && !word.ends_with("eed") && !matches!(word, "shed" | "bed" | "red")
}

/// Whether `word` may be a past participle ("wiped", "brought"), which a passive needs. The
/// irregular ones that do not end in -ed are listed (`irregular_participles`).
pub(crate) fn is_participle(word: &str) -> bool {
    regular_past(word) || VOCAB.irregular_participles.iter().any(|w| w == word)
}

/// Whether `word` may be a verb in the simple past ("dropped", "took"); the irregular ones
/// are listed (`irregular_past`).
pub(crate) fn is_past(word: &str) -> bool {
    regular_past(word) || VOCAB.irregular_past.iter().any(|w| w == word)
}

/// Every single word of this vocabulary (what a misspelling may be corrected to).
pub(crate) fn known_words() -> impl Iterator<Item = &'static str> {
    let v: &'static Vocab = &VOCAB;
    v.texts()
        .chain(v.narrating_subjects.iter().map(String::as_str))
        .flat_map(|p| p.split(' '))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    /// What is wrong with a vocabulary: a phrase twice in one list, a phrase another list
    /// consulted first already holds (it can never match: [`function_at`] keeps the first of
    /// equal length), a word list with a word twice, an irregular form the regular rule
    /// already accepts, and text that cannot meet a token (upper case, stray spaces).
    fn problems(v: &Vocab) -> Vec<String> {
        let mut out = Vec::new();
        let mut first: HashMap<&str, &str> = HashMap::new();
        for p in &v.phrases {
            match first.get(p.text.as_str()) {
                Some(&l) if l == p.list => out.push(format!("{:?} twice in [{}]", p.text, l)),
                Some(&l) => out.push(format!(
                    "{:?} in [{}] never matches: [{}] holds it and is consulted first",
                    p.text, p.list, l
                )),
                None => {
                    first.insert(&p.text, p.list);
                }
            }
        }
        let lists = [
            ("narrating_subjects", &v.narrating_subjects),
            ("auxiliaries", &v.auxiliaries),
            ("irregular_participles", &v.irregular_participles),
            ("irregular_past", &v.irregular_past),
        ];
        for (name, list) in lists {
            let mut seen = HashMap::new();
            for w in list {
                if seen.insert(w.as_str(), ()).is_some() {
                    out.push(format!("{w:?} twice in {name}"));
                }
                if !matches!(name, "narrating_subjects" | "auxiliaries") && regular_past(w) {
                    out.push(format!(
                        "{w:?} in {name} is regular: the -ed rule takes it first"
                    ));
                }
            }
        }
        let d = &v.discourse;
        let discourse = [
            ("persistence", &d.persistence),
            ("no_use", &d.no_use),
            ("coverings", &d.coverings),
            ("wants", &d.wants),
            ("working_states", &d.working_states),
            ("time_clauses", &d.time_clauses),
            ("clause_subjects", &d.clause_subjects),
            ("people_subjects", &d.people_subjects),
            ("people_auxiliaries", &d.people_auxiliaries),
            ("leaving", &d.leaving),
            ("left_as_is", &d.left_as_is),
        ];
        for (name, list) in discourse {
            for (i, p) in list.iter().enumerate() {
                if list[..i].contains(p) {
                    out.push(format!("{:?} twice in {name}", p.join(" ")));
                }
                if p.iter().any(|w| w.is_empty() || *w != w.to_lowercase()) {
                    out.push(format!(
                        "{:?} is not lower-case words separated by one space",
                        p.join(" ")
                    ));
                }
            }
        }
        let texts = v
            .texts()
            .chain(lists.iter().flat_map(|(_, l)| l.iter().map(String::as_str)));
        for t in texts {
            if t.is_empty() || t.split(' ').any(str::is_empty) || t != t.to_lowercase() {
                out.push(format!(
                    "{t:?} is not lower-case words separated by one space"
                ));
            }
        }
        out
    }

    #[test]
    fn the_built_in_vocabulary_has_no_duplicate_or_shadowed_entry() {
        let v = Vocab::from_toml(VOCAB_TOML).expect("data/vocab.toml reads");
        assert_eq!(problems(&v), Vec::<String>::new());
        assert!(v.phrases.len() > 300, "{} phrases", v.phrases.len());
    }

    #[test]
    fn duplicates_and_shadowed_entries_are_found() {
        let v = Vocab::from_toml(
            r#"
            [phrases]
            and = ["and", "plus", "and"]
            filler = ["please", "plus", "Kindly", "thank  you"]
            [verb_synonyms]
            "flick" = "switch"
            [verbs]
            narrating_subjects = ["i", "i"]
            irregular_participles = ["made", "wiped"]
            irregular_past = []
            "#,
        )
        .expect("reads");
        assert_eq!(
            problems(&v),
            [
                r#""and" twice in [and]"#,
                r#""plus" in [filler] never matches: [and] holds it and is consulted first"#,
                r#""i" twice in narrating_subjects"#,
                r#""wiped" in irregular_participles is regular: the -ed rule takes it first"#,
                r#""Kindly" is not lower-case words separated by one space"#,
                r#""thank  you" is not lower-case words separated by one space"#,
            ]
        );
    }

    #[test]
    fn a_list_that_is_no_function_or_a_verb_synonym_given_twice_is_refused() {
        let verbs =
            "[verbs]\nnarrating_subjects = []\nirregular_participles = []\nirregular_past = []\n";
        let unknown = format!("[phrases]\nconj = [\"and\"]\n[verb_synonyms]\n{verbs}");
        assert!(matches!(
            Vocab::from_toml(&unknown),
            Err(VocabError::UnknownList(n)) if n == "conj"
        ));
        let twice =
            format!("[phrases]\n[verb_synonyms]\nflick = \"switch\"\nflick = \"turn\"\n{verbs}");
        assert!(matches!(Vocab::from_toml(&twice), Err(VocabError::Toml(_))));
    }

    #[test]
    fn lookup_takes_the_longest_phrase() {
        assert_eq!(function_at(&["or"]), Some((Or, 1)));
        assert_eq!(function_at(&["or", "rather", "tea"]), Some((Correction, 2)));
        assert_eq!(function_at(&["if", "there", "is", "no"]), Some((IfNo, 4)));
        assert_eq!(function_at(&["out", "of"]), Some((OutOf, 2)));
        assert_eq!(function_at(&["the"]), Some((Det, 1)));
        assert_eq!(function_at(&["please"]), Some((Filler, 1)));
        assert_eq!(function_at(&["coffee"]), None);
        assert!(is_participle("brought") && is_participle("wiped") && !is_participle("need"));
        assert!(is_past("took") && !is_past("take"));
        assert!(VERB_SYNONYMS.contains(&("swing by", "go to")));
        assert!(known_words().any(|w| w == "alternatively"));
    }
}
