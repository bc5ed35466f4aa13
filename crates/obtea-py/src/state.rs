//! States between Python and Rust: a state is the set of its true atoms' names.

use fixedbitset::FixedBitSet;
use obtea_logic::Formula;
use obtea_scenario as sc;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyFrozenSet;

/// A state as Python sees it: the set of true atom names.
pub fn state_to_py<'py>(
    py: Python<'py>,
    sc: &sc::Scenario,
    s: &sc::State,
) -> PyResult<Bound<'py, PyFrozenSet>> {
    PyFrozenSet::new(py, s.atoms().map(|a| sc.atom_name(a)))
}

fn unknown_atom(sc: &sc::Scenario, name: &str) -> PyErr {
    let names = sc.atoms.iter().map(|a| &a.name);
    match sc::closest(name, names) {
        Some(s) => PyValueError::new_err(format!("unknown atom `{name}` (did you mean `{s}`?)")),
        None => PyValueError::new_err(format!("unknown atom `{name}`")),
    }
}

/// Resolves one atom written `On(Coffee,Table3)`, `On(Coffee, Table3)` or `On_Coffee_Table3`.
pub fn atom_from_name(sc: &sc::Scenario, name: &str) -> PyResult<sc::AtomId> {
    if let Some(a) = sc.atom_by_name(name) {
        return Ok(a);
    }
    // The dataset form goes through the goal parser, which knows both syntaxes.
    if let Ok(Formula::Atom(atom)) = obtea_logic::parse_formula(name) {
        if let Some(a) = sc.atom_by_name(&atom.key()) {
            return Ok(a);
        }
    }
    Err(unknown_atom(sc, name))
}

/// A state from an iterable of atom names; `None` is the scenario's initial state.
pub fn state_from_py(sc: &sc::Scenario, state: Option<&Bound<'_, PyAny>>) -> PyResult<sc::State> {
    let Some(state) = state else {
        return Ok(sc.initial_state.clone());
    };
    if state.is_none() {
        return Ok(sc.initial_state.clone());
    }
    if state.is_instance_of::<pyo3::types::PyString>() {
        return Err(pyo3::exceptions::PyTypeError::new_err(
            "a state is an iterable of atom names, not one string",
        ));
    }
    let mut bits = FixedBitSet::with_capacity(sc.n_atoms());
    for item in state.try_iter()? {
        let name: String = item?.extract()?;
        bits.insert(atom_from_name(sc, &name)? as usize);
    }
    Ok(sc::State(bits))
}
