//! Running the `obtea` binary from the CLI's integration tests (each test file that needs it
//! declares `mod common;`).

// Each test file is its own crate and uses only part of this module.
#![allow(dead_code)]

use std::ffi::OsStr;
use std::path::PathBuf;
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

/// What one run of `obtea` gave.
pub struct Run {
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

/// Runs `obtea` with `args` and waits for it; asserts that it did not panic.
pub fn obtea<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let out = Command::new(env!("CARGO_BIN_EXE_obtea"))
        .args(args)
        .output()
        .expect("the obtea binary runs");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    let run = Run {
        code: out.status.code(),
        stdout: text(&out.stdout),
        stderr: text(&out.stderr),
    };
    assert!(!run.stderr.contains("panicked"), "{}", run.stderr);
    run
}

/// A fresh directory for one run, named after `tag`, the process and a counter (tests of one
/// file run on parallel threads).
pub fn fresh_dir(tag: &str) -> PathBuf {
    static RUNS: AtomicUsize = AtomicUsize::new(0);
    let n = RUNS.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("obtea-{tag}-{}-{n}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("the temporary directory is writable");
    dir
}

/// `obtea plan --domain domain.pddl --problem p1.pddl EXTRA…` on the two texts, written to a
/// fresh directory.
pub fn plan_pddl(tag: &str, domain: &str, problem: &str, extra: &[&str]) -> Run {
    let dir = fresh_dir(tag);
    let (d, p) = (dir.join("domain.pddl"), dir.join("p1.pddl"));
    std::fs::write(&d, domain).expect("the domain is written");
    std::fs::write(&p, problem).expect("the problem is written");
    let mut args: Vec<&OsStr> = vec!["plan".as_ref(), "--domain".as_ref(), d.as_ref()];
    args.extend(["--problem".as_ref(), p.as_os_str()]);
    args.extend(extra.iter().map(OsStr::new));
    obtea(args)
}
