//! A reader of the WordNet 3.0 database as Debian's `wordnet-base` installs it
//! (`/usr/share/wordnet/{index,data}.{noun,verb,adj}` and the `*.exc` lists of irregular forms;
//! the format is `man 5 wndb`). The files are read once into memory; a synset is parsed from
//! its data line when asked for, so start-up costs one read of each file and no parsing of
//! the 117 000 synsets.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Why the database could not be read.
#[derive(Debug, thiserror::Error)]
pub enum WordNetError {
    #[error("{path}: {source}")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// A part of speech WordNet files separately.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PartOfSpeech {
    Noun,
    Verb,
    Adjective,
}

impl PartOfSpeech {
    const ALL: [PartOfSpeech; 3] = [Self::Noun, Self::Verb, Self::Adjective];

    fn file_suffix(self) -> &'static str {
        match self {
            Self::Noun => "noun",
            Self::Verb => "verb",
            Self::Adjective => "adj",
        }
    }
}

/// What a pointer of a synset says about its target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Relation {
    /// `@`, `@i`: the target is a kind the synset belongs to.
    Hypernym,
    /// `~`, `~i`: the target is a kind of the synset.
    Hyponym,
    /// `!`: the opposite (of one word of the synset).
    Antonym,
    /// `&`: an adjective satellite's head ("filthy" is similar to "dirty").
    Similar,
    /// `^`: a related adjective of another cluster ("cold" also see "cool").
    AlsoSee,
    /// `#p`: the target is a whole the synset is a part of ("breast" of a chicken).
    PartOf,
    /// `+`: a word of another part of speech derived from the same root ("microwave" the verb
    /// and the oven).
    Derivation,
    Other,
}

/// A pointer to another synset of the same or another part of speech.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pointer {
    pub relation: Relation,
    pub target: (PartOfSpeech, u32),
}

/// One synset: its words (lower case, `_` as space) and pointers.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Synset {
    /// The lexicographer file (`noun.food` is 13, `noun.artifact` 6; `man 5 lexnames`).
    pub lexicographer_file: u8,
    pub words: Vec<String>,
    pub pointers: Vec<Pointer>,
    /// The definition and examples after `|`.
    pub gloss: String,
}

struct Part {
    /// The index file (sorted by lemma, `_` between words), searched by bisection.
    index: Vec<u8>,
    data: Vec<u8>,
    /// Irregular form → base forms (`mice` → `mouse`).
    exceptions: HashMap<String, Vec<String>>,
}

/// The database in memory.
pub struct WordNet {
    parts: HashMap<PartOfSpeech, Part>,
}

fn read(path: &Path) -> Result<Vec<u8>, WordNetError> {
    std::fs::read(path).map_err(|source| WordNetError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// The synset offsets of the index line of `lemma` (`_` between words) in the sorted index
/// file, most frequent sense first.
fn index_lookup(index: &[u8], lemma: &str) -> Option<Vec<u32>> {
    index_entry(index, lemma).map(|(offsets, _)| offsets)
}

/// A lemma's index line: its synset offsets, commonest sense first, and how many of those
/// senses are tagged in WordNet's semantic concordance (`tagsense_cnt`, `man 5 wndb`: the
/// senses with a frequency; the others were never seen in the tagged texts).
fn index_entry(index: &[u8], lemma: &str) -> Option<(Vec<u32>, usize)> {
    let want = lemma.replace(' ', "_");
    let line_at = |mid: usize| {
        let start = index[..mid]
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |p| p + 1);
        let end = index[start..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(index.len(), |p| start + p);
        (start, end)
    };
    // The licence header lines start with spaces and sort first: skip them.
    let mut lo = 0;
    while index.get(lo) == Some(&b' ') {
        lo += index[lo..].iter().position(|&b| b == b'\n')? + 1;
    }
    let mut hi = index.len();
    while lo < hi {
        let (start, end) = line_at(lo + (hi - lo) / 2);
        let line = std::str::from_utf8(&index[start..end]).ok()?;
        let word = line.split(' ').next()?;
        match word.cmp(want.as_str()) {
            std::cmp::Ordering::Equal => {
                let f: Vec<&str> = line.split_whitespace().collect();
                let pointer_count: usize = f.get(3)?.parse().ok()?;
                let tagged: usize = f.get(5 + pointer_count)?.parse().ok()?;
                let offsets = f
                    .iter()
                    .skip(6 + pointer_count)
                    .filter_map(|o| o.parse().ok())
                    .collect();
                return Some((offsets, tagged));
            }
            std::cmp::Ordering::Less => lo = end + 1,
            std::cmp::Ordering::Greater => hi = start,
        }
    }
    None
}

fn parse_exceptions(text: &str) -> HashMap<String, Vec<String>> {
    text.lines()
        .filter_map(|l| {
            let mut f = l.split_whitespace();
            let form = f.next()?.replace('_', " ");
            Some((form, f.map(|b| b.replace('_', " ")).collect()))
        })
        .collect()
}

fn part_of(symbol: &str) -> Option<PartOfSpeech> {
    match symbol {
        "n" => Some(PartOfSpeech::Noun),
        "v" => Some(PartOfSpeech::Verb),
        "a" | "s" => Some(PartOfSpeech::Adjective),
        _ => None,
    }
}

/// Regular inflections WordNet's `morphy` undoes, per part of speech (suffix, replacement).
fn detachments(pos: PartOfSpeech) -> &'static [(&'static str, &'static str)] {
    match pos {
        PartOfSpeech::Noun => &[
            ("s", ""),
            ("ses", "s"),
            ("xes", "x"),
            ("zes", "z"),
            ("ches", "ch"),
            ("shes", "sh"),
            ("men", "man"),
            ("ies", "y"),
        ],
        PartOfSpeech::Verb => &[
            ("s", ""),
            ("ies", "y"),
            ("es", "e"),
            ("es", ""),
            ("ed", "e"),
            ("ed", ""),
            ("ing", "e"),
            ("ing", ""),
        ],
        PartOfSpeech::Adjective => &[("er", ""), ("est", ""), ("er", "e"), ("est", "e")],
    }
}

impl WordNet {
    /// The database in `dir` (Debian: `/usr/share/wordnet`).
    pub fn load(dir: &Path) -> Result<WordNet, WordNetError> {
        let mut parts = HashMap::new();
        for pos in PartOfSpeech::ALL {
            let s = pos.file_suffix();
            let index = read(&dir.join(format!("index.{s}")))?;
            let exceptions = read(&dir.join(format!("{s}.exc"))).unwrap_or_default();
            parts.insert(
                pos,
                Part {
                    index,
                    data: read(&dir.join(format!("data.{s}")))?,
                    exceptions: parse_exceptions(&String::from_utf8_lossy(&exceptions)),
                },
            );
        }
        Ok(WordNet { parts })
    }

    /// The synsets of `lemma` (a base form, `_` or space between words), most frequent first.
    pub fn senses(&self, pos: PartOfSpeech, lemma: &str) -> Vec<u32> {
        index_lookup(&self.parts[&pos].index, lemma).unwrap_or_default()
    }

    /// [`WordNet::senses`] of `lemma`, with how many of them (the first ones) WordNet's tagged
    /// texts saw (none and 0 when it is no lemma).
    pub fn senses_tagged(&self, pos: PartOfSpeech, lemma: &str) -> (Vec<u32>, usize) {
        index_entry(&self.parts[&pos].index, lemma).unwrap_or_default()
    }

    /// The base forms of `word` that are lemmas of `pos` (the word itself first when it is one).
    pub fn base_forms(&self, pos: PartOfSpeech, word: &str) -> Vec<String> {
        let part = &self.parts[&pos];
        let mut out: Vec<String> = Vec::new();
        let mut push = |w: String| {
            if !out.contains(&w) && index_lookup(&part.index, &w).is_some() {
                out.push(w);
            }
        };
        push(word.to_string());
        for b in part.exceptions.get(word).into_iter().flatten() {
            push(b.clone());
        }
        for (suffix, with) in detachments(pos) {
            if let Some(stem) = word.strip_suffix(suffix).filter(|s| !s.is_empty()) {
                push(format!("{stem}{with}"));
            }
        }
        out
    }

    /// Whether `word` is a lemma (or an inflection of one) of any part of speech.
    pub fn knows(&self, word: &str) -> bool {
        PartOfSpeech::ALL
            .iter()
            .any(|&p| !self.base_forms(p, word).is_empty())
    }

    /// The synset at `offset` of the `pos` data file.
    pub fn synset(&self, pos: PartOfSpeech, offset: u32) -> Option<Synset> {
        let data = &self.parts[&pos].data;
        let start = offset as usize;
        let end = start + data.get(start..)?.iter().position(|&b| b == b'\n')?;
        let line = std::str::from_utf8(&data[start..end]).ok()?;
        let head = line.split(" | ").next()?;
        let f: Vec<&str> = head.split_whitespace().collect();
        let lexicographer_file = f.get(1)?.parse().ok()?;
        let word_count = usize::from_str_radix(f.get(3)?, 16).ok()?;
        let words = (0..word_count)
            .filter_map(|i| f.get(4 + 2 * i))
            // Adjectives may carry a syntactic marker: "galore(ip)".
            .map(|w| {
                w.split('(')
                    .next()
                    .unwrap_or(w)
                    .replace('_', " ")
                    .to_lowercase()
            })
            .collect();
        let at = 4 + 2 * word_count;
        let pointer_count: usize = f.get(at)?.parse().ok()?;
        let pointers = (0..pointer_count)
            .filter_map(|i| {
                let p = f.get(at + 1 + 4 * i..at + 5 + 4 * i)?;
                let relation = match p[0] {
                    "@" | "@i" => Relation::Hypernym,
                    "~" | "~i" => Relation::Hyponym,
                    "!" => Relation::Antonym,
                    "&" => Relation::Similar,
                    "^" => Relation::AlsoSee,
                    "+" => Relation::Derivation,
                    "#p" => Relation::PartOf,
                    _ => Relation::Other,
                };
                Some(Pointer {
                    relation,
                    target: (part_of(p[2])?, p[1].parse().ok()?),
                })
            })
            .collect();
        let gloss = line
            .split_once(" | ")
            .map_or("", |g| g.1)
            .trim()
            .to_string();
        Some(Synset {
            lexicographer_file,
            words,
            pointers,
            gloss,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-synset database in the real format: latte is a kind of coffee.
    fn tiny() -> WordNet {
        // One folder per call: the tests of this module run on parallel threads, and one
        // writing the files while another reads them made the reader fail now and then.
        static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!("obtea-wn-{}-{n}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let coffee = "00000000 13 n 02 coffee 0 java 0 000 | a beverage\n";
        let latte = format!(
            "{:08} 13 n 01 latte 0 001 @ 00000000 n 0000 | espresso with milk\n",
            coffee.len()
        );
        std::fs::write(dir.join("data.noun"), format!("{coffee}{latte}")).unwrap();
        std::fs::write(
            dir.join("index.noun"),
            format!(
                "coffee n 1 0 1 0 00000000\nlatte n 1 1 @ 1 0 {:08}\n",
                coffee.len()
            ),
        )
        .unwrap();
        std::fs::write(dir.join("noun.exc"), "lattes latte\n").unwrap();
        for s in ["verb", "adj"] {
            std::fs::write(dir.join(format!("index.{s}")), "").unwrap();
            std::fs::write(dir.join(format!("data.{s}")), "").unwrap();
        }
        WordNet::load(&dir).unwrap()
    }

    #[test]
    fn a_synset_gives_its_words_and_its_hypernym() {
        let wn = tiny();
        let latte = wn.senses(PartOfSpeech::Noun, "latte")[0];
        let s = wn.synset(PartOfSpeech::Noun, latte).unwrap();
        assert_eq!(s.words, ["latte"]);
        assert_eq!(s.lexicographer_file, 13);
        assert_eq!(s.pointers[0].relation, Relation::Hypernym);
        let coffee = wn
            .synset(PartOfSpeech::Noun, s.pointers[0].target.1)
            .unwrap();
        assert_eq!(coffee.words, ["coffee", "java"]);
    }

    #[test]
    fn inflections_lead_to_their_lemma() {
        let wn = tiny();
        assert_eq!(wn.base_forms(PartOfSpeech::Noun, "coffees"), ["coffee"]);
        assert_eq!(wn.base_forms(PartOfSpeech::Noun, "lattes"), ["latte"]);
        assert!(wn.knows("latte"));
        assert!(!wn.knows("cofee"));
    }

    #[test]
    fn a_missing_directory_is_an_error_naming_the_file() {
        let e = WordNet::load(Path::new("/nonexistent/wordnet"))
            .err()
            .unwrap();
        assert!(e.to_string().contains("index.noun"), "{e}");
    }
}
