//! "Did you mean …?" hints: the known name closest to a misspelt one, by case-insensitive edit
//! distance (`strsim`), shared by the scenario diagnostics, the goal checker and the LLM loop.

/// Edit distance (insertions, deletions, substitutions) between two strings, by characters.
pub use strsim::levenshtein;

/// ` (did you mean `X`?)` for the closest name within a small edit distance, else "".
pub fn suggest<'n>(name: &str, candidates: impl IntoIterator<Item = &'n String>) -> String {
    closest(name, candidates).map_or(String::new(), |c| format!(" (did you mean `{c}`?)"))
}

/// The candidate closest to `name` (case-insensitive edit distance; ties go to the smallest
/// name, so the answer does not depend on the order of the candidates), if close enough to
/// help: at most half the length of `name`, and at least 2.
pub fn closest<'n>(
    name: &str,
    candidates: impl IntoIterator<Item = &'n String>,
) -> Option<&'n String> {
    let lower = name.to_ascii_lowercase();
    let mut best: Option<(usize, &String)> = None;
    for c in candidates {
        let d = levenshtein(&lower, &c.to_ascii_lowercase());
        if best.is_none_or(|(bd, bc)| d < bd || (d == bd && c < bc)) {
            best = Some((d, c));
        }
    }
    let limit = (name.chars().count() / 2).max(2);
    best.filter(|&(d, _)| d <= limit).map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_is_case_insensitive_and_bounded() {
        let names: Vec<String> = ["Table1", "Table2", "Coffee"].map(String::from).to_vec();
        assert_eq!(closest("table1", &names), Some(&names[0]));
        assert_eq!(closest("Cofee", &names), Some(&names[2]));
        assert_eq!(closest("Yogurt", &names), None);
        assert_eq!(suggest("Tabel1", &names), " (did you mean `Table1`?)");
        assert_eq!(suggest("Zzzzzz", &names), "");
        // Ties go to the smaller name whatever the order.
        let rev: Vec<String> = names.iter().rev().cloned().collect();
        assert_eq!(closest("Table3", &rev), Some(&names[0]));
        assert_eq!(levenshtein("kitten", "sitting"), 3);
    }
}
