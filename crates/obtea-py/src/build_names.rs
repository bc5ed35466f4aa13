//! Names given to `Scenario.build` from Python, checked by the TOML loader's rule before the
//! builder sees them.

use crate::errors;
use obtea_scenario as sc;
use pyo3::PyResult;

/// The names `Scenario.build` is given, by the TOML loader's rule ([`sc::name_error`]); an
/// action name (a ground name such as `Move(a,b)`) must be non-empty and free of control
/// characters. Every problem is reported at once.
pub fn check_build_names(
    types: &[(String, Vec<String>)],
    predicates: &[(String, Vec<String>)],
    actions: &[sc::ActionSpec],
) -> PyResult<()> {
    use sc::NameKind;
    let mut problems = Vec::new();
    for (t, objs) in types {
        problems.extend(sc::name_error(NameKind::Type, t));
        problems.extend(
            objs.iter()
                .filter_map(|o| sc::name_error(NameKind::Object, o)),
        );
    }
    for (p, _) in predicates {
        problems.extend(sc::name_error(NameKind::Predicate, p));
    }
    for (n, ..) in actions {
        if n.trim().is_empty() || n.chars().any(char::is_control) {
            problems.push(format!(
                "`{}` is not a valid action name (non-empty, no control characters)",
                sc::echo(n)
            ));
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(errors::name_errors(&problems))
    }
}
