//! The scenario-independent words of English instructions: connectives (and, or, either,
//! neither, then, also, but), negation (not, no, avoid, without), withdrawals (no need to), conditionals (if
//! there is no …, if not, otherwise), determiners, pronouns, prepositions, and words that carry
//! no goal (politeness, hedges, auxiliaries). The scenario's words are in the lexicon.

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

/// Multi-word entries first matter only for length; lookup takes the longest.
const PHRASES: &[(&str, Function)] = &[
    ("and", And),
    ("but", But_),
    ("as well as", And),
    ("along with", And),
    ("along with it", And),
    ("together with", And),
    ("with it", And),
    ("while", And),
    ("plus", And),
    ("&", And),
    ("or", Or),
    ("nor", Or),
    ("or else", Or),
    ("alternatively", Or),
    ("or alternatively", Or),
    ("or perhaps", Or),
    ("or maybe", Or),
    ("or at least", Or),
    ("at least", Filler),
    ("then", Then),
    ("and then", Then),
    ("afterwards", Then),
    ("afterward", Then),
    ("after that", Then),
    ("also", Then),
    ("and also", Then),
    ("in addition", Then),
    ("additionally", Then),
    ("besides", Then),
    ("next", Then),
    ("finally", Then),
    ("after which", Then),
    ("meanwhile", Then),
    ("as well", Filler),
    ("if not", Otherwise),
    ("otherwise", Otherwise),
    ("failing that", Otherwise),
    ("if not possible", Otherwise),
    ("if that is not possible", Otherwise),
    ("if you can not", Otherwise),
    ("if you cannot", Otherwise),
    ("either", Either),
    ("neither", Neither),
    ("not", Not),
    ("no", Not),
    ("never", Not),
    ("avoid", Not),
    ("without", Not),
    ("no need to", Unneeded),
    ("there is no need to", Unneeded),
    ("do not need to", Unneeded),
    ("does not need to", Unneeded),
    ("need not", Unneeded),
    ("refrain from", Not),
    ("no longer", Not),
    ("none of", Not),
    ("do not forget to", Filler),
    ("do not forget", Filler),
    ("never forget to", Filler),
    ("remember to", Filler),
    ("if there is no", IfNo),
    ("if there are no", IfNo),
    ("if there is not any", IfNo),
    ("if there are not any", IfNo),
    ("if there is none of", IfNo),
    ("if you do not have", IfNo),
    ("if you do not have any", IfNo),
    ("if you can not find", IfNo),
    ("if you cannot find", IfNo),
    ("in case there is no", IfNo),
    ("if you are out of", IfNo),
    ("if we are out of", IfNo),
    ("if there is not", IfNo),
    ("if no", IfNo),
    ("if", If),
    ("unless", If),
    ("in case", If),
    ("sold out", Unavailable),
    ("out of stock", Unavailable),
    ("not in stock", Unavailable),
    ("unavailable", Unavailable),
    ("not available", Unavailable),
    ("no longer available", Unavailable),
    ("none left", Unavailable),
    ("nothing left", Unavailable),
    ("not any left", Unavailable),
    ("no more", Unavailable),
    ("none", Unavailable),
    // Bare "out", not "is out": a scenario phrase with "out" ("put {x} out") must still win,
    // and the lexicon wins ties of length only when both start at the same word.
    ("out", Unavailable),
    ("out of", OutOf),
    ("run out", Unavailable),
    ("runs out", Unavailable),
    ("ran out", Unavailable),
    ("running out", Unavailable),
    ("gone", Unavailable),
    ("all gone", Unavailable),
    ("missing", Unavailable),
    ("not there", Unavailable),
    ("can not be found", Unavailable),
    ("cannot be found", Unavailable),
    ("can not find", Unavailable),
    ("cannot find", Unavailable),
    ("can not get", Unavailable),
    ("cannot get", Unavailable),
    ("do not have", Unavailable),
    ("does not have", Unavailable),
    ("have no", Unavailable),
    ("has no", Unavailable),
    ("instead", Filler),
    ("instead of that", Filler),
    ("instead of", Instead),
    ("rather than", Instead),
    ("in place of", Instead),
    ("i mean", Correction),
    ("i meant", Correction),
    ("or rather", Correction),
    ("sorry", Correction),
    ("in that case", Filler),
    ("in which case", Filler),
    ("a", Det),
    ("an", Det),
    ("the", Det),
    ("some", Det),
    ("any", Det),
    ("my", Det),
    ("your", Det),
    ("our", Det),
    ("their", Det),
    ("his", Det),
    ("her", Det),
    ("this", Det),
    ("that", Det),
    ("these", Det),
    ("those", Det),
    ("another", Det),
    ("more", Det),
    ("each", Det),
    ("every", Det),
    ("all", Det),
    ("both", Det),
    ("it", Pronoun),
    ("them", Pronoun),
    ("they", Pronoun),
    ("one", Pronoun),
    ("to", Prep),
    ("at", Prep),
    ("on", Prep),
    ("onto", Prep),
    ("in", Prep),
    ("into", Prep),
    ("inside", Prep),
    ("by", Prep),
    ("near", Prep),
    ("beside", Prep),
    ("from", Prep),
    ("over", Prep),
    ("under", Prep),
    ("towards", Prep),
    ("toward", Prep),
    ("within", Prep),
    ("next to", Prep),
    ("up to", Prep),
    ("on top of", Prep),
];

/// Everyday ways of saying a common action, and the plain phrase scenario lexicons are written
/// with. A phrase is read as its plain form only where the scenario's lexicon does not know it
/// (so a lexicon that gives "swing by" a meaning of its own keeps it).
pub(crate) const VERB_SYNONYMS: &[(&str, &str)] = &[
    // Going somewhere.
    ("swing by", "go to"),
    ("stop by", "go to"),
    ("drop by", "go to"),
    ("pop by", "go to"),
    ("pop over to", "go to"),
    ("nip over to", "go to"),
    ("nip to", "go to"),
    ("hop over to", "go to"),
    ("run over to", "go to"),
    ("get over to", "go to"),
    ("get yourself to", "go to"),
    ("get yourself over to", "go to"),
    ("make your way to", "go to"),
    ("make your way over to", "go to"),
    ("navigate to", "go to"),
    ("travel to", "go to"),
    ("drive to", "go to"),
    ("roll over to", "go to"),
    ("wander over to", "go to"),
    // Switching.
    ("flick on", "switch on"),
    ("flip on", "switch on"),
    ("flick off", "switch off"),
    ("flip off", "switch off"),
    ("knock off", "switch off"),
    ("fire up", "turn on"),
    ("power up", "turn on"),
    ("boot up", "turn on"),
    ("crank up", "turn up"),
    ("crank down", "turn down"),
    ("dial up", "turn up"),
    ("dial down", "turn down"),
    ("bump up", "turn up"),
    ("flick", "switch"),
    ("flip", "switch"),
    ("crank", "turn"),
    ("dial", "turn"),
];

/// `but` joins like `and`.
#[allow(non_upper_case_globals)]
const But_: Function = And;

/// Words with no goal of their own (politeness, auxiliaries, hedges, generic nouns).
const FILLERS: &[&str] = &[
    "please",
    "pls",
    "plz",
    "could",
    "would",
    "can",
    "cannot",
    "will",
    "shall",
    "should",
    "might",
    "may",
    "must",
    "you",
    "i",
    "me",
    "we",
    "us",
    "he",
    "she",
    "him",
    "kindly",
    "mind",
    "appreciate",
    "thanks",
    "thank",
    "hey",
    "oh",
    "okay",
    "ok",
    "so",
    "well",
    "just",
    "really",
    "quite",
    "very",
    "too",
    "now",
    "right",
    "soon",
    "here",
    "there",
    "is",
    "are",
    "am",
    "be",
    "been",
    "being",
    "was",
    "were",
    "do",
    "does",
    "did",
    "doing",
    "done",
    "have",
    "has",
    "had",
    "of",
    "for",
    "with",
    "about",
    "whether",
    "when",
    "once",
    "as",
    "sure",
    "make sure",
    "ensure",
    "check",
    "verify",
    "confirm",
    "see",
    "let",
    "go ahead",
    "try",
    "able",
    "possible",
    "thing",
    "things",
    "something",
    "anything",
    "everything",
    "bit",
    "little",
    "lot",
    "notch",
    "chance",
    "any chance",
    "trouble",
    "too much trouble",
    "tad",
    "touch",
    "sec",
    "secs",
    "jiffy",
    "good",
    "nice",
    "great",
    "thorough",
    "quick",
    "quickly",
    "moment",
    "time",
    "while",
    "way",
    "again",
    "already",
    "still",
    "yet",
    "enough",
    "much",
    "many",
    "other",
    "such",
    "what",
    "which",
    "who",
    "how",
    "why",
    "where",
    "place",
    "area",
    "spot",
    "room",
    "inside",
    "around",
    "all",
    "up",
    "down",
    "out",
    "off",
    "away",
    "back",
    "over",
    "alright",
    "perhaps",
    "maybe",
    "probably",
    "anymore",
    "today",
    "tonight",
    "later",
    "first",
    "like to",
    "would like to",
    "want to",
    "need to",
    "going to",
    "gonna",
    "wanna",
    "since",
    "because",
    "it is",
    "that is",
    "everyone",
    "someone",
    "somebody",
    "anyone",
    "here",
    "yourself",
    "myself",
    "currently",
    "immediately",
    "asap",
    "again",
    "by the way",
    "when you have a moment",
    "when you have a chance",
    "when you get a chance",
    "when you get the chance",
    "if you get a chance",
    "when you can",
    "at your convenience",
    "possibly",
    "minute",
    "minutes",
    "seconds",
    "hour",
    "hours",
    "day",
    "days",
    "all day",
    "all night",
    "all morning",
    "night",
    "morning",
    "afternoon",
    "evening",
    "week",
    "yesterday",
    "tomorrow",
    "for now",
    "look",
    "looks",
    "seems",
    "seem",
    "in here",
    "kind",
    "kinds",
    "sort",
    "very",
    "really",
    "actually",
    "definitely",
    "also",
    "the",
    "only",
    "even",
    "especially",
    "too",
    "lovely",
    "nicely",
    "properly",
    "fine",
    "alright",
    "acceptable",
];

/// The function of the longest phrase at the start of `words` (raw lower-case tokens), with
/// its length in words.
pub(crate) fn function_at(words: &[&str]) -> Option<(Function, usize)> {
    let mut best: Option<(Function, usize)> = None;
    let mut consider = |phrase: &str, f: Function| {
        let n = phrase.split(' ').count();
        if n <= words.len()
            && phrase.split(' ').zip(words).all(|(a, b)| a == *b)
            && best.is_none_or(|(_, m)| n > m)
        {
            best = Some((f, n));
        }
    };
    for &(p, f) in PHRASES {
        consider(p, f);
    }
    for &p in FILLERS {
        consider(p, Filler);
    }
    best
}

/// Past participles that do not end in -ed (those spelled like their verb, "shut", "put",
/// are left out: "shut the fridge" is no passive).
const IRREGULAR_PARTICIPLES: &[&str] = &[
    "brought", "made", "kept", "left", "swept", "held", "lit", "drawn", "thrown", "taken", "given",
    "gotten", "got", "done", "hung", "frozen", "hidden", "sent", "bought", "caught", "dealt",
    "fed", "built", "laid", "shaken", "broken", "chosen", "spun", "wound", "stuck",
];

/// Simple past forms that do not end in -ed (those spelled like their verb, "put", "shut",
/// are left out: "can we put …" asks).
const IRREGULAR_PAST: &[&str] = &[
    "brought", "made", "kept", "left", "swept", "held", "lit", "drew", "threw", "took", "gave",
    "got", "did", "hung", "froze", "hid", "sent", "bought", "caught", "fed", "built", "laid",
    "shook", "broke", "chose", "spun", "stuck", "ran", "spilt",
];

/// Whether `word` ends in the regular past ending: "wiped", not "need", "feed" or "shed".
fn regular_past(word: &str) -> bool {
    word.ends_with("ed") && !word.ends_with("eed") && !matches!(word, "shed" | "bed" | "red")
}

/// Whether `word` may be a past participle ("wiped", "brought"), which a passive needs.
pub(crate) fn is_participle(word: &str) -> bool {
    regular_past(word) || IRREGULAR_PARTICIPLES.contains(&word)
}

/// Whether `word` may be a verb in the simple past ("dropped", "took").
pub(crate) fn is_past(word: &str) -> bool {
    regular_past(word) || IRREGULAR_PAST.contains(&word)
}

/// Subjects before which a verb in the past narrates ("I dropped my cup").
pub(crate) const NARRATING_SUBJECTS: &[&str] =
    &["i", "we", "he", "she", "they", "someone", "somebody"];

/// Every single word of this vocabulary (what a misspelling may be corrected to).
pub(crate) fn known_words() -> impl Iterator<Item = &'static str> {
    PHRASES
        .iter()
        .map(|&(p, _)| p)
        .chain(FILLERS.iter().copied())
        .chain(VERB_SYNONYMS.iter().flat_map(|&(a, b)| [a, b]))
        .chain(NARRATING_SUBJECTS.iter().copied())
        .flat_map(|p| p.split(' '))
}
