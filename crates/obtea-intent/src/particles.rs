//! Coordinated objects that each carry their own particle ("turn the faucet off and the TV
//! on") become one frame each.

use crate::frames::{Conns, Frame};
use crate::lexicon::Lexicon;

/// "turn the faucet off and the TV on": a verb whose coordinated objects each have their own
/// particle is one request per object, each with its particle.
pub(crate) fn particles_distributed(lex: &Lexicon, frames: Vec<Frame>) -> Vec<Frame> {
    let mut out = Vec::with_capacity(frames.len());
    for f in frames {
        let particles: Vec<&String> = f
            .senses
            .iter()
            .flat_map(|&(p, pat, _)| lex.phrases[p].particles[pat].iter())
            .collect();
        // (word index, arguments before it) of each particle written after an argument.
        let marks: Vec<(usize, usize)> = (0..f.words.len())
            .filter(|&w| f.words_at[w] > 0 && particles.contains(&&f.words[w]))
            .map(|w| (w, f.words_at[w]))
            .collect();
        let distinct = marks
            .windows(2)
            .any(|m| m[0].1 < m[1].1 && f.words[m[0].0] != f.words[m[1].0]);
        let coordinated = f.args.iter().skip(1).all(|a| a.conns.and_without_or());
        if !distinct || !coordinated || marks.last().is_some_and(|m| m.1 != f.args.len()) {
            out.push(f);
            continue;
        }
        let plain: Vec<usize> = (0..f.words.len())
            .filter(|w| !marks.iter().any(|m| m.0 == *w))
            .collect();
        let mut from = 0;
        for &(w, upto) in &marks {
            if upto <= from {
                continue;
            }
            let mut part = f.clone();
            part.args = f.args[from..upto].to_vec();
            part.words = plain.iter().map(|&i| f.words[i].clone()).collect();
            part.words.push(f.words[w].clone());
            part.words_at = vec![0; part.words.len()];
            if from > 0 {
                part.conns = part.args[0].conns;
                part.args[0].conns = Conns::default();
            }
            out.push(part);
            from = upto;
        }
    }
    out
}
