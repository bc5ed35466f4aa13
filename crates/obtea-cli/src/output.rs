//! Everything the CLI writes: output formats, tree exports, result tables and their `--out`
//! files, and the one stdout writer. Writing never panics: a full device or a closed stdout is
//! an [`OutputError`] (exit 1), a reader that stopped reading (`obtea … | head`) ends the
//! process quietly, as it does other Unix tools, and notes on stderr ignore write failures.

use clap::ValueEnum;
use obtea_bt::Node;
use obtea_export::ExportError;
use obtea_scenario::Scenario;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("cannot write output: {0}")]
    Stdout(std::io::Error),
    #[error("cannot write output: standard output is closed")]
    StdoutClosed,
    #[error("cannot write {path}: {source}")]
    File {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("--out {}: use a .csv, .json or .md file name", .0.display())]
    BadOutName(PathBuf),
}

/// Formats of `obtea plan`.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum Format {
    Text,
    Json,
    /// BehaviorTree.CPP v4 XML.
    Btcpp,
    /// A py_trees Python module with `create_root()`.
    #[value(name = "py_trees", alias = "py-trees")]
    PyTrees,
    /// Graphviz dot.
    Dot,
    /// SVG drawn by Graphviz `dot`, which must be on PATH.
    Svg,
    /// The versioned `obtea-tree` JSON document, importable again.
    TreeJson,
}

impl Format {
    /// The name as written on the command line.
    pub fn name(self) -> String {
        self.to_possible_value()
            .map_or_else(String::new, |v| v.get_name().to_string())
    }
}

/// Formats of the commands that report rather than export (check, interpret, eval-llm).
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum ReportFormat {
    Text,
    Json,
}

/// The exported text of `tree` in `format`; `None` for text and json, which the plan command
/// writes itself. With `until_goal` (the goal's DNF terms), the BT.CPP export gets the root
/// that returns SUCCESS only once the goal holds (docs: README, "Tick contract").
pub fn render_tree(
    format: Format,
    tree: &Node,
    sc: &Scenario,
    until_goal: Option<&[Vec<obtea_scenario::Literal>]>,
) -> Result<Option<String>, ExportError> {
    Ok(Some(match format {
        Format::Btcpp => match until_goal {
            Some(goal) => obtea_export::to_btcpp_xml_until_goal(tree, sc, &sc.name, goal),
            None => obtea_export::to_btcpp_xml(tree, sc, &sc.name),
        },
        Format::PyTrees => obtea_export::to_py_trees_module(tree, sc),
        Format::Dot => obtea_export::to_dot(tree, sc),
        Format::Svg => {
            let svg = obtea_export::render_svg(&obtea_export::to_dot(tree, sc))?;
            // A `dot` that stops reading early and exits 0 leaves no drawing behind.
            if !svg.contains("</svg>") {
                return Err(ExportError::DotFailed(
                    "it ended without writing an SVG drawing".into(),
                ));
            }
            svg
        }
        Format::TreeJson => obtea_export::to_json_string(tree, sc),
        Format::Text | Format::Json => return Ok(None),
    }))
}

/// Pretty JSON text of a value (a `serde_json::Value` always serialises).
pub fn pretty_json(v: &serde_json::Value) -> String {
    let text = serde_json::to_string_pretty(v).unwrap_or_else(|_| v.to_string());
    obtea_logic::terminal_safe(&text).into_owned()
}

/// One-line JSON text of a value, unsafe characters escaped as in [`pretty_json`] (serde_json
/// writes DEL, C1 controls and bidi overrides raw).
pub fn json_line(v: &serde_json::Value) -> String {
    obtea_logic::terminal_safe(&v.to_string()).into_owned()
}

/// Writes `text` to standard output and flushes it.
pub fn write_stdout(text: &str) -> Result<(), OutputError> {
    if stdout_was_closed() {
        return Err(OutputError::StdoutClosed);
    }
    // The last filter: whatever a command forgot to echo safely, no raw control or bidi
    // character reaches the terminal (or the program reading it).
    let text = obtea_logic::terminal_safe(text);
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => end_on_broken_pipe(),
        r => r.map_err(OutputError::Stdout),
    }
}

/// A line on stderr (progress notes, warnings); a failure to write it is ignored, since there
/// is nowhere left to report it.
pub fn note(message: impl std::fmt::Display) {
    let text = message.to_string();
    let _ = writeln!(
        std::io::stderr().lock(),
        "{}",
        obtea_logic::terminal_safe(&text)
    );
}

/// The reader of our stdout went away: end as if killed by SIGPIPE (the default action other
/// tools get), which a shell treats as a quiet, normal end of a pipeline. Rust ignores SIGPIPE,
/// so the error surfaces here, and a Graphviz child that stops reading is an error instead of
/// killing us.
fn end_on_broken_pipe() -> ! {
    #[cfg(unix)]
    // SAFETY: restoring the default action of SIGPIPE and raising it only ends the process.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        libc::raise(libc::SIGPIPE);
    }
    std::process::exit(1)
}

#[cfg(target_os = "linux")]
mod closed_stdout {
    //! Rust's start-up code silently reopens a closed stdout on /dev/null, after which every
    //! write "succeeds". This records, before that start-up code runs, whether fd 1 was open.

    use std::sync::atomic::{AtomicBool, Ordering};

    static CLOSED: AtomicBool = AtomicBool::new(false);

    extern "C" fn record() {
        // SAFETY: F_GETFD only queries the descriptor flags of fd 1.
        let closed = unsafe { libc::fcntl(1, libc::F_GETFD) } == -1;
        CLOSED.store(closed, Ordering::Relaxed);
    }

    // Functions in .init_array run before `main` and before Rust's runtime initialisation.
    #[used]
    #[link_section = ".init_array"]
    static RECORD: extern "C" fn() = record;

    pub fn was_closed() -> bool {
        CLOSED.load(Ordering::Relaxed)
    }
}

fn stdout_was_closed() -> bool {
    #[cfg(target_os = "linux")]
    return closed_stdout::was_closed();
    #[cfg(not(target_os = "linux"))]
    false
}

/// Writes a whole file.
pub fn write_file(path: &Path, text: &str) -> Result<(), OutputError> {
    std::fs::write(path, obtea_logic::terminal_safe(text).as_bytes()).map_err(|source| {
        OutputError::File {
            path: path.to_path_buf(),
            source,
        }
    })
}

/// A table: header and rows of cells.
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
}

impl Table {
    pub fn markdown(&self) -> String {
        let mut s = format!(
            "| {} |\n|{}\n",
            self.header.join(" | "),
            "---|".repeat(self.header.len())
        );
        for r in &self.rows {
            s.push_str(&format!("| {} |\n", r.join(" | ")));
        }
        s
    }

    pub fn csv(&self) -> String {
        let q = |c: &String| {
            if c.contains(',') || c.contains('"') {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.clone()
            }
        };
        let mut s = self.header.iter().map(q).collect::<Vec<_>>().join(",") + "\n";
        for r in &self.rows {
            s.push_str(&(r.iter().map(q).collect::<Vec<_>>().join(",") + "\n"));
        }
        s
    }
}

#[derive(Clone, Copy)]
enum OutKind {
    Csv,
    Json,
    Markdown,
}

fn out_kind(p: &Path) -> Result<OutKind, OutputError> {
    match p.extension().and_then(|e| e.to_str()) {
        Some("csv") => Ok(OutKind::Csv),
        Some("json") => Ok(OutKind::Json),
        Some("md") => Ok(OutKind::Markdown),
        _ => Err(OutputError::BadOutName(p.to_path_buf())),
    }
}

/// Checks every `--out` name before a long run starts.
pub fn check_out_names(outs: &[PathBuf]) -> Result<(), OutputError> {
    outs.iter().try_for_each(|p| out_kind(p).map(|_| ()))
}

/// Writes the table (or, for `.json`, the full result) to every `--out` file.
pub fn write_outputs(
    outs: &[PathBuf],
    table: &Table,
    json: &serde_json::Value,
) -> Result<(), OutputError> {
    for p in outs {
        let text = match out_kind(p)? {
            OutKind::Csv => table.csv(),
            OutKind::Json => pretty_json(json) + "\n",
            OutKind::Markdown => table.markdown(),
        };
        write_file(p, &text)?;
    }
    Ok(())
}

/// One decimal, the precision of the benchmark tables.
pub fn f1(x: f64) -> String {
    format!("{x:.1}")
}
