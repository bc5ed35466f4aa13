//! Goal formulas over ground atoms: parsing, evaluation and disjunctive normal form.
//!
//! Goals arrive as text — hand-written in scenarios, copied from the BTPG / LLM-OBTEA datasets or
//! produced by a language model — so the parser is strict about syntax but gives precise,
//! column-based errors, and never panics on any input. The planner works on a DNF (one plan
//! per alternative term), which [`to_dnf`] / [`to_dnf_limited`] compute within a term cap, a literal (memory) bound and
//! an optional deadline. Errors that quote user text go through [`excerpt`] / [`echo`].
//!
//! ```
//! use obtea_logic::{parse_formula, to_dnf, DEFAULT_MAX_DNF_TERMS};
//!
//! let goal = parse_formula("On_Dessert_Table3 & (On(Yogurt, Table3) | ~Active_AC)").unwrap();
//! assert_eq!(goal.to_string(), "On(Dessert,Table3) & (On(Yogurt,Table3) | ~Active(AC))");
//! let dnf = goal.dnf(DEFAULT_MAX_DNF_TERMS).unwrap();
//! assert_eq!(
//!     dnf.to_string(),
//!     "(On(Dessert,Table3) & On(Yogurt,Table3)) | (~Active(AC) & On(Dessert,Table3))"
//! );
//! ```

mod dnf;
mod echo;
mod expand;
mod formula;
mod parse;

pub use dnf::{Dnf, DnfError, DnfLimits, Literal, DEFAULT_MAX_DNF_LITERALS, DEFAULT_MAX_DNF_TERMS};
pub use echo::{
    echo, excerpt, is_unsafe_char, terminal_safe, visible, visible_lines, Excerpt, MAX_ECHO_CHARS,
};
pub use expand::{to_dnf, to_dnf_limited};
pub use formula::{Atom, Formula, Span};
pub use parse::{parse_formula, ParseError, MAX_NESTING};
