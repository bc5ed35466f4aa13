//! Running the `obtea` binary from the CLI's integration tests (each test file that needs it
//! declares `mod common;`).

// Each test file is its own crate and uses only part of this module.
#![allow(dead_code)]

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// What one run of `obtea` gave.
pub struct Run {
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

/// The workspace root, for tests that name files as the README does (`scenarios/cafe.toml`).
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs `obtea` with `args` and waits for it; asserts that it did not panic.
pub fn obtea<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    output_of(Command::new(env!("CARGO_BIN_EXE_obtea")).args(args))
}

/// [`obtea`] run from the workspace root.
pub fn obtea_at_root<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    output_of(
        Command::new(env!("CARGO_BIN_EXE_obtea"))
            .args(args)
            .current_dir(repo_root()),
    )
}

/// [`obtea_at_root`] with `input` on its standard input.
pub fn obtea_at_root_fed<I, S>(args: I, input: &[u8]) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    use std::io::Write as _;
    let mut child = Command::new(env!("CARGO_BIN_EXE_obtea"))
        .args(args)
        .current_dir(repo_root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the obtea binary runs");
    let mut stdin = child.stdin.take().expect("a piped stdin");
    stdin.write_all(input).expect("the child reads its input");
    drop(stdin);
    run_of(child.wait_with_output().expect("the obtea binary runs"))
}

fn output_of(command: &mut Command) -> Run {
    run_of(command.output().expect("the obtea binary runs"))
}

fn run_of(out: std::process::Output) -> Run {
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

/// Writes `content` to `dir/name` and returns the path.
pub fn write_file(dir: &Path, name: &str, content: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, content).expect("the test file is written");
    path
}

/// One run of `obtea` measured from outside: its wall time and peak RSS beside what it said.
pub struct Measured {
    pub code: Option<i32>,
    pub wall: Duration,
    pub peak_rss_mib: f64,
    pub stderr: String,
}

/// Runs `obtea args…` with stdout and stderr to files in `dir`; the peak RSS comes from
/// `wait4`'s rusage. Asserts that the child neither panicked nor died by a signal.
// The child is reaped by `wait4` (for its rusage), not by `Child::wait`.
#[allow(clippy::zombie_processes)]
pub fn obtea_measured(dir: &Path, args: &[&str]) -> Measured {
    let err_path = dir.join("stderr.txt");
    let file = |p: PathBuf| Stdio::from(std::fs::File::create(p).expect("a scratch file"));
    let t = Instant::now();
    let child = Command::new(env!("CARGO_BIN_EXE_obtea"))
        .args(args)
        .stdout(file(dir.join("stdout.txt")))
        .stderr(file(err_path.clone()))
        .spawn()
        .expect("the obtea binary runs");
    let mut status = 0;
    // SAFETY: rusage is plain data, and the pid is our own child, waited for once.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut usage) };
    assert_eq!(pid, child.id() as libc::pid_t);
    let wall = t.elapsed();
    let stderr = std::fs::read_to_string(&err_path).expect("the child's stderr");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!libc::WIFSIGNALED(status), "killed by a signal: {stderr}");
    Measured {
        code: libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status)),
        wall,
        peak_rss_mib: usage.ru_maxrss as f64 / 1024.0,
        stderr,
    }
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
