//! Durations given in seconds from Python (`timeout=`), checked as the CLI checks them
//! (`obtea-cli/src/args.rs`): finite, not negative, at most one year. A value such as `1e20`
//! or `inf` is a ValueError, never a panic inside `Duration::from_secs_f64`.

use pyo3::exceptions::PyValueError;
use pyo3::PyResult;
use std::time::Duration;

/// Longest duration accepted: one year, as on the command line.
pub const MAX_SECONDS: f64 = 365.0 * 24.0 * 3600.0;

/// `value` seconds as a duration; `allow_zero` says whether 0 is a valid value of `name`.
pub fn seconds(name: &str, value: f64, allow_zero: bool) -> PyResult<Duration> {
    let in_range = value.is_finite() && (0.0..=MAX_SECONDS).contains(&value);
    if !in_range || (!allow_zero && value == 0.0) {
        let low = if allow_zero { "from 0" } else { "more than 0" };
        return Err(PyValueError::new_err(format!(
            "{name} must be a number of seconds {low} up to {MAX_SECONDS} (one year), not {value}"
        )));
    }
    Ok(Duration::from_secs_f64(value))
}
