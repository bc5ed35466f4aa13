//! The builder's input as a document: a [`ScenarioBuilder`] written to and read from versioned
//! JSON, and the builder input that rebuilds a given scenario.
//!
//! This is what a scenario made in code (`Scenario.build`, the random generator) travels as
//! when it is pickled: the document, not the grounded tables, so the receiving process grounds
//! it again with the same checks. The JSON is the builder's own fields (serde) under a
//! `schema`/`version` header, so there is one description of the builder's input, here and in
//! `builder.rs`, and no mirror of it elsewhere.

use crate::builder::ScenarioBuilder;
use crate::model::{ObjectId, Scenario};

/// The `schema` of a builder document (the name earlier versions wrote too).
pub const BUILDER_SCHEMA: &str = "obtea-built-scenario";
/// The document version this build writes and reads.
pub const BUILDER_VERSION: u32 = 1;

/// A builder document that could not be read.
#[derive(Debug, thiserror::Error)]
pub enum SpecError {
    #[error("bad scenario document: {0}")]
    Json(#[from] serde_json::Error),
    #[error("unsupported scenario document {schema:?} version {version} (this build reads {BUILDER_SCHEMA:?} version {BUILDER_VERSION})")]
    Unsupported { schema: String, version: u32 },
}

#[derive(serde::Serialize)]
struct Written<'a> {
    schema: &'static str,
    version: u32,
    #[serde(flatten)]
    builder: &'a ScenarioBuilder,
}

#[derive(serde::Deserialize)]
struct Read {
    schema: String,
    version: u32,
    #[serde(flatten)]
    builder: ScenarioBuilder,
}

impl ScenarioBuilder {
    /// The builder's input as a JSON document (limits are not part of it).
    pub fn to_json(&self) -> String {
        let doc = Written {
            schema: BUILDER_SCHEMA,
            version: BUILDER_VERSION,
            builder: self,
        };
        // Only strings, numbers and sequences: serialising cannot fail.
        serde_json::to_string(&doc).expect("a builder document is plain data")
    }

    /// Reads a document written by [`ScenarioBuilder::to_json`]; the builder has default limits.
    pub fn from_json(json: &str) -> Result<Self, SpecError> {
        let doc: Read = serde_json::from_str(json)?;
        if doc.schema != BUILDER_SCHEMA || doc.version != BUILDER_VERSION {
            return Err(SpecError::Unsupported {
                schema: doc.schema,
                version: doc.version,
            });
        }
        Ok(doc.builder)
    }

    /// The builder input that grounds to `s`: its types, predicates, ground actions (as atom
    /// names), initial state, default goal, description and aliases. When `s` was itself made
    /// by a builder, `finish` gives the same atoms and actions in the same order; for a scenario
    /// read from TOML the result is equivalent (same atoms, actions, costs and initial state),
    /// with the schemas collapsed to one per action-name predicate.
    pub fn of(s: &Scenario) -> Self {
        let object = |o: &ObjectId| s.objects[*o as usize].name.clone();
        ScenarioBuilder {
            name: s.name.clone(),
            description: s.description.clone(),
            types: s
                .types
                .iter()
                .map(|t| (t.name.clone(), t.objects.iter().map(object).collect()))
                .collect(),
            predicates: s
                .predicates
                .iter()
                .map(|p| {
                    let params = p.params.iter().map(|&t| s.types[t as usize].name.clone());
                    (p.name.clone(), params.collect())
                })
                .collect(),
            actions: s
                .actions
                .iter()
                .map(|a| {
                    (
                        a.name.clone(),
                        s.literal_names(&a.pre),
                        s.atom_names(&a.add),
                        s.atom_names(&a.del),
                        a.cost,
                    )
                })
                .collect(),
            initial: s.state_names(&s.initial_state),
            default_goal: s.default_goal.clone(),
            aliases: s
                .aliases
                .iter()
                .map(|(a, o)| (a.clone(), object(o)))
                .collect(),
            // A scenario that holds only some atoms is rebuilt holding the same ones.
            held_atoms: (!s.holds_every_atom())
                .then(|| s.atoms.iter().map(|a| a.name.clone()).collect()),
            ..Default::default()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn switch() -> ScenarioBuilder {
        let mut b = ScenarioBuilder::new("switch");
        b.description("one lamp");
        b.add_type("Lamp", &["L1", "L2"]);
        b.add_predicate("On", &["Lamp"]);
        b.add_action("TurnOn(L1)", &["~On(L1)"], &["On(L1)"], &[], 3);
        b.add_action("TurnOff(L1)", &["On(L1)"], &[], &["On(L1)"], 1);
        b.initial(&["On(L2)"]);
        b.default_goal("On(L1)");
        b.alias("lamp", "L1");
        b
    }

    fn same(a: &Scenario, b: &Scenario) {
        assert_eq!(a.name, b.name);
        assert_eq!(a.description, b.description);
        assert_eq!(a.n_atoms(), b.n_atoms());
        assert_eq!(
            a.state_names(&a.initial_state),
            b.state_names(&b.initial_state)
        );
        assert_eq!(a.default_goal, b.default_goal);
        assert_eq!(a.aliases, b.aliases);
        assert_eq!(a.actions.len(), b.actions.len());
        for (x, y) in a.actions.iter().zip(&b.actions) {
            assert_eq!(x.name, y.name);
            assert_eq!(x.cost, y.cost);
            assert_eq!(a.condition_text(&x.pre), b.condition_text(&y.pre));
            assert_eq!(x.add, y.add);
            assert_eq!(x.del, y.del);
        }
    }

    #[test]
    fn json_round_trip_grounds_the_same_scenario() {
        let json = switch().to_json();
        let again = ScenarioBuilder::from_json(&json).unwrap();
        assert_eq!(again.to_json(), json);
        same(&switch().finish().unwrap(), &again.finish().unwrap());
    }

    #[test]
    fn of_a_built_scenario_rebuilds_it() {
        let s = switch().finish().unwrap();
        let doc = ScenarioBuilder::of(&s);
        assert_eq!(doc.to_json(), switch().to_json());
        same(&s, &doc.finish().unwrap());
    }

    #[test]
    fn of_a_toml_scenario_grounds_the_same_problem() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/cafe.toml");
        let s = Scenario::from_file(path).unwrap();
        let rebuilt = ScenarioBuilder::from_json(&ScenarioBuilder::of(&s).to_json())
            .unwrap()
            .finish()
            .unwrap();
        same(&s, &rebuilt);
    }

    #[test]
    fn other_schemas_and_versions_are_refused() {
        let json = switch().to_json();
        let v2 = json.replace("\"version\":1", "\"version\":2");
        assert!(matches!(
            ScenarioBuilder::from_json(&v2),
            Err(SpecError::Unsupported { version: 2, .. })
        ));
        let other = json.replace(BUILDER_SCHEMA, "something-else");
        assert!(matches!(
            ScenarioBuilder::from_json(&other),
            Err(SpecError::Unsupported { .. })
        ));
        assert!(matches!(
            ScenarioBuilder::from_json("{\"schema\":"),
            Err(SpecError::Json(_))
        ));
    }
}
