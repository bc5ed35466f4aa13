//! PDDL in and out, with an own small parser (the `pddl` crate is EUPL-1.2, copyleft).
//!
//! Import supports the STRIPS fragment IPC domains use: `:typing` (hierarchies, `object` as the
//! root, `(either …)` in `:types`, parameters and typed lists), domain `:constants` and objects
//! typed in the domain, `:negative-preconditions`, `:equality` (`=` and its negation in
//! preconditions), `:action-costs` (`(increase (total-cost) N)` or `(increase (total-cost) (f ?x
//! …))` with `f`'s values from `:init`), `:init`, and a `:goal`; and ADL: `forall`, `exists`,
//! `imply`, `or` and negated conjunctions in preconditions, goals and effect conditions,
//! universal and conditional effects, and `:derived` predicates, all compiled exactly into
//! STRIPS-with-negation ground actions (`adl`, `derived`, `variants`) — or, for an action with
//! more cases of its conditional effects than [`GroundOptions::max_variants`], kept native and
//! planned at import, the scenario holding the optimal plan's specialised steps (`native`). Durative actions,
//! numeric fluents and the like are a [`PddlErrorKind::Unsupported`] error at their
//! `file:line:col`. Names are lower-cased.
//!
//! The modules, in the order input flows through them:
//! - [`sexp`]: text → located S-expressions;
//! - [`parse`], `parse_action`: S-expressions → the [`ast`] ([`Domain`], [`Problem`]);
//! - `objects`: types, objects and predicates resolved;
//! - `schema`, `disjuncts`, `reach`, `ground`: relaxed-reachability grounding (only what can happen; static predicates
//!   evaluated away; a disjunctive precondition explored per disjunct; costs required of reachable actions only; bounded by [`GroundOptions`]);
//! - `adl`, `derived`, `variants`: an ADL ground action's conditions grounded (derived atoms
//!   replaced by their formulas) and the action compiled into STRIPS-with-negation variants;
//! - `native`: a task with actions kept native planned at import, its plan's steps specialised;
//! - `import`: the obtea [`obtea_scenario::Scenario`] and the checked goal ([`Imported`]);
//! - `validate`: replays a plan on the PDDL task itself, with ADL semantics ([`validate_plan`]), for tests and
//!   `obtea bench pddl`;
//! - `export`: a scenario as PDDL ([`scenario_to_pddl`]): one parameterless action per ground
//!   action, and a problem with its initial state and a goal in DNF.

mod adl;
pub mod ast;
mod derived;
mod disjuncts;
mod error;
mod export;
mod ground;
mod import;
mod mutex;
mod native;
mod objects;
pub mod parse;
mod parse_action;
mod reach;
mod schema;
pub mod sexp;
mod validate;
mod variants;

pub use ast::{Domain, Problem};
pub use error::{PddlError, PddlErrorKind};
pub use export::{pddl_names, scenario_to_pddl};
pub use ground::GroundStats;
pub use import::{from_files, from_files_with, to_scenario, to_scenario_with, Imported};
pub use parse::{parse_domain, parse_problem};
pub use reach::GroundOptions;
pub use sexp::{Loc, Sexp};
pub use validate::{validate_plan, PlanInvalid};
