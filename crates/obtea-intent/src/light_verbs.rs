//! Light verbs and plain verbs: "give the table a wipe" is "wipe the table"; an everyday
//! phrasal verb the lexicon lacks is read as its plain one.

use crate::items::{mention_group_end, It, Item};
use crate::lexicon::{CueSense, Lexicon};
use crate::vocab::{Function, VERB_SYNONYMS};
use crate::words::{key, Token};

/// Verbs that lend their object to an action noun after them: "give the floor a mop", "the
/// chairs need a good wipe".
const LIGHT_VERBS_BEFORE: &[&str] = &["give", "gives", "giving", "get", "gets", "getting"];
const LIGHT_VERBS_AFTER: &[&str] = &[
    "get", "gets", "need", "needs", "needed", "use", "deserve", "deserves", "want", "wants",
];

/// The senses of a cue that read as "VERB {x}": its words, then one slot, nothing after.
fn verb_object_senses(lex: &Lexicon, senses: &[CueSense]) -> Vec<CueSense> {
    senses
        .iter()
        .copied()
        .filter(|&(p, q, slot_first)| {
            let ph = &lex.phrases[p];
            !slot_first
                && ph.slot_objects.len() == 1
                && ph.open_after[q]
                && ph.particles[q].is_empty()
                && ph.trailing[q].is_empty()
        })
        .collect()
}

/// `tokens` with each everyday phrasal verb the lexicon does not know replaced by its plain
/// form ([`VERB_SYNONYMS`]); the plain words keep the span of what was said.
pub(crate) fn plain_verbs(lex: &Lexicon, tokens: &[Token]) -> Vec<Token> {
    let keys: Vec<String> = tokens.iter().map(|t| key(&t.text)).collect();
    let mut out = Vec::with_capacity(tokens.len());
    let mut i = 0;
    while i < tokens.len() {
        // The longest synonym said here, if the lexicon knows no phrase as long.
        let said = VERB_SYNONYMS
            .iter()
            .map(|&(from, plain)| (from.split(' ').count(), from, plain))
            .filter(|&(n, from, _)| {
                i + n <= tokens.len() && from.split(' ').zip(&tokens[i..]).all(|(w, t)| w == t.text)
            })
            .max_by_key(|&(n, _, _)| n)
            .filter(|&(n, _, _)| lex.longest(&keys[i..]).first().map_or(0, |f| f.keys.len()) < n);
        let shifted = said
            .is_none()
            .then(|| shifted_particle(lex, tokens, &keys, i))
            .flatten();
        if let Some((p, plain)) = shifted {
            // "bump the temperature up": the verb and its particle, each replaced where said.
            let (verb, particle) = plain.split_once(' ').unwrap_or((plain, ""));
            out.push(Token {
                text: verb.to_string(),
                span: tokens[i].span.clone(),
            });
            out.extend(tokens[i + 1..p].iter().cloned());
            out.push(Token {
                text: particle.to_string(),
                span: tokens[p].span.clone(),
            });
            i = p + 1;
            continue;
        }
        match said {
            Some((n, _, plain)) => {
                let span = tokens[i].span.start..tokens[i + n - 1].span.end;
                out.extend(plain.split(' ').map(|w| Token {
                    text: w.to_string(),
                    span: span.clone(),
                }));
                i += n;
            }
            None => {
                out.push(tokens[i].clone());
                i += 1;
            }
        }
    }
    out
}

/// How many words may stand between a phrasal verb and its particle said after the object.
const MAX_SHIFTED_OBJECT: usize = 4;

/// "bump the temperature up", "flick the hall light off": a two-word synonym of
/// [`VERB_SYNONYMS`] said with its object between its verb and its particle (English moves
/// the particle after the object), the particle ending its clause or followed by a word of no
/// content ("up a notch"). Returns the particle's index and the plain form. Not when the
/// particle starts a place ("knock the cup off the table") or the lexicon knows the verb.
fn shifted_particle(
    lex: &Lexicon,
    tokens: &[Token],
    keys: &[String],
    i: usize,
) -> Option<(usize, &'static str)> {
    if !lex.longest(&keys[i..=i]).is_empty() {
        return None;
    }
    let boundary = |t: &Token| matches!(t.text.as_str(), "." | "," | "and" | "then" | "or");
    VERB_SYNONYMS.iter().find_map(|&(from, plain)| {
        let (verb, particle) = from.split_once(' ')?;
        if verb != tokens[i].text || particle.contains(' ') || !plain.contains(' ') {
            return None;
        }
        let p = (i + 2..tokens.len().min(i + 2 + MAX_SHIFTED_OBJECT))
            .take_while(|&p| !boundary(&tokens[p - 1]))
            .find(|&p| tokens[p].text == particle)?;
        let next = tokens.get(p + 1).map(|t| t.text.as_str());
        let no_content = |w: &str| {
            crate::vocab::function_at(&[w]) == Some((Function::Filler, 1))
                || (w == "a"
                    && tokens.get(p + 2).is_some_and(|t| {
                        crate::vocab::function_at(&[t.text.as_str()]) == Some((Function::Filler, 1))
                    }))
        };
        let ends = next.is_none_or(|w| matches!(w, "." | ",") || no_content(w));
        ends.then_some((p, plain))
    })
}

/// A light-verb construction says an action as a noun after `a`/`an` (adjectives between) and
/// its object elsewhere: "give the floor a (good) mop", "the chairs need a wipe". The action
/// noun is moved to where a verb would stand, before the object, keeping only its verb-object
/// senses; the light verb, the article and the adjectives carry nothing. A noun after `a` that
/// is an object ("get table 3 a coffee") is no cue, so datives are untouched.
pub(crate) fn light_verbs(lex: &Lexicon, items: &mut Vec<Item>) {
    let is_article =
        |x: &Item| matches!(x.it, It::Func(Function::Det)) && matches!(x.text.as_str(), "a" | "an");
    let mut k = 0;
    while k < items.len() {
        // The object group, and where a light verb stands: before it (`give`) or after it.
        let (group, verb) = if LIGHT_VERBS_BEFORE.contains(&items[k].text.as_str()) {
            (k + 1, Some(k))
        } else if matches!(
            items[k].it,
            It::Mention { .. } | It::Func(Function::Det | Function::Pronoun)
        ) && (k == 0
            || !matches!(
                items[k - 1].it,
                It::Mention { .. } | It::Func(Function::Det)
            ))
        {
            (k, None)
        } else {
            k += 1;
            continue;
        };
        // "give it a wipe": a pronoun stands for the object group.
        let mut end = match items.get(group).map(|x| &x.it) {
            Some(It::Func(Function::Pronoun)) => group + 1,
            _ => mention_group_end(items, group),
        };
        if end == group {
            k += 1;
            continue;
        }
        if verb.is_none() {
            // Auxiliaries between ("could use", "really needs").
            while items
                .get(end)
                .is_some_and(|x| matches!(x.it, It::Func(Function::Filler) | It::Ignored))
            {
                end += 1;
            }
            if !items
                .get(end)
                .is_some_and(|x| LIGHT_VERBS_AFTER.contains(&x.text.as_str()))
            {
                k += 1;
                continue;
            }
            end += 1;
        }
        let Some(article) = items.get(end).filter(|x| is_article(x)).map(|_| end) else {
            k += 1;
            continue;
        };
        let mut c = article + 1;
        while items.get(c).is_some_and(|x| {
            matches!(
                x.it,
                It::Unknown { .. } | It::Ignored | It::Func(Function::Filler)
            )
        }) {
            c += 1;
        }
        let senses = match items.get(c).map(|x| &x.it) {
            Some(It::Cue(s)) => verb_object_senses(lex, s),
            _ => Vec::new(),
        };
        if senses.is_empty() {
            k += 1;
            continue;
        }
        let mut cue = items.remove(c);
        cue.it = It::Cue(senses);
        for x in &mut items[article..c] {
            x.it = It::Ignored;
        }
        // The light verb: before the group, or the word after it.
        items[verb.unwrap_or(end - 1)].it = It::Ignored;
        items.insert(group, cue);
        k = c + 1;
    }
}

/// Verbs that say carrying something to a place, tried in order for "go to {y} with {x}".
const CARRYING_VERBS: &[&str] = &["bring", "take", "carry"];

/// "Go to table 3 with a dessert", "head over to the bar with the chips", "swing by table two
/// with a slice of cheesecake": a motion to a place with a thing is carrying the thing there. A cue whose phrases all have one slot and whose
/// words end with a motion preposition (or are followed by some), its place, `with` and a mention that ends the clause
/// become the lexicon's "bring {x} to {y}" (the first of [`CARRYING_VERBS`] it has with two
/// slots and "to", whose slots the thing and the place fit) with the thing before the place.
pub(crate) fn carry_with(lex: &Lexicon, items: &mut Vec<Item>) {
    let det = |x: &Item| matches!(x.it, It::Func(Function::Det));
    let ids = |x: &Item| match &x.it {
        It::Mention { ids, .. } => Some(ids.clone()),
        _ => None,
    };
    let mut k = 0;
    while k < items.len() {
        let It::Cue(senses) = &items[k].it else {
            k += 1;
            continue;
        };
        let motion_word = |w: &str| crate::lexicon::MOTION_PREPOSITIONS.contains(&w);
        // The motion preposition ends the cue ("go to") or follows it ("head over to").
        let mut a = k + 1;
        while items
            .get(a)
            .is_some_and(|x| matches!(x.it, It::Func(Function::Prep)) && motion_word(&x.text))
        {
            a += 1;
        }
        let motion = (a > k + 1 || items[k].text.rsplit(' ').next().is_some_and(motion_word))
            && senses
                .iter()
                .all(|&(p, _, _)| lex.phrases[p].slot_objects.len() == 1);
        let after_cue = a;
        while items.get(a).is_some_and(det) {
            a += 1;
        }
        let place = items.get(a).and_then(ids);
        let with = items.get(a + 1).is_some_and(|x| x.text == "with");
        let mut b = a + 2;
        while items.get(b).is_some_and(det) {
            b += 1;
        }
        // The thing: a noun group to the clause's end, "the chips", or one the scenario may
        // lack after a determiner, "a slice of cheesecake" (its words are then what the
        // request carries, asked about or read with knowledge like any object word).
        let b = b.min(items.len());
        let mut e = b;
        while items.get(e).is_some_and(|x| {
            matches!(x.it, It::Mention { .. } | It::Unknown { .. })
                || (e > b && (x.text == "of" || det(x)))
        }) {
            e += 1;
        }
        let headed = e > b && matches!(items[e - 1].it, It::Mention { .. } | It::Unknown { .. });
        let named: Vec<_> = items[b..e].iter().filter_map(ids).flatten().collect();
        let thing = (headed && (!named.is_empty() || b > a + 2)).then_some(named);
        let ends = items
            .get(e)
            .is_none_or(|x| matches!(x.it, It::Stop | It::Comma));
        let (Some(place), Some(thing), true, true, true) = (place, thing, motion, with, ends)
        else {
            k += 1;
            continue;
        };
        let b = e - 1;
        let fits = |&(p, pi, first): &CueSense| {
            let ph = &lex.phrases[p];
            !first
                && ph.slot_objects.len() == 2
                && ph.trailing[pi].iter().any(|w| w == "to")
                && thing.iter().all(|o| ph.slot_objects[0].contains(o))
                && place.iter().all(|o| ph.slot_objects[1].contains(o))
        };
        let carrying = CARRYING_VERBS.iter().find_map(|v| {
            let f = lex
                .longest(&[key(v)])
                .into_iter()
                .find(|f| f.keys.len() == 1)?;
            let crate::lexicon::Sense::Cue(s) = &f.sense else {
                return None;
            };
            let s: Vec<CueSense> = s.iter().copied().filter(fits).collect();
            (!s.is_empty()).then(|| (v.to_string(), s))
        });
        let Some((verb, s)) = carrying else {
            k += 1;
            continue;
        };
        let cue = Item {
            it: It::Cue(s),
            span: items[k].span.clone(),
            text: verb,
        };
        let to = Item {
            it: It::Func(Function::Prep),
            span: items[a + 1].span.clone(),
            text: "to".to_string(),
        };
        let mut rebuilt: Vec<Item> = vec![cue];
        rebuilt.extend(items[a + 2..=b].iter().cloned());
        rebuilt.push(to);
        rebuilt.extend(items[after_cue..=a].iter().cloned());
        let n = rebuilt.len();
        items.splice(k..=b, rebuilt);
        k += n;
    }
}
