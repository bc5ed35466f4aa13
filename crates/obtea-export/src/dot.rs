//! Graphviz.

use crate::ExportError;
use obtea_bt::Node;
use obtea_scenario::Scenario;
use std::fmt::Write as _;
use std::io::Write as _;
use std::process::{Command, Stdio};

/// `s` inside a dot string: control and bidi characters become visible escapes (Graphviz would
/// copy them into SVG, where XML forbids them), then `\\` and `"` are escaped.
fn esc(s: &str) -> String {
    obtea_logic::visible(s)
        .replace('\\', "\\\\")
        .replace('"', "\\\"")
}

/// The tree as a Graphviz digraph in the usual behavior-tree drawing: Sequence `→` and
/// Fallback `?` as boxes (with the sub-tree's cost to goal under the symbol when known),
/// conditions as ellipses (one line per literal), actions as filled rounded boxes with their
/// cost, Inverter as a diamond `¬`.
pub fn to_dot(root: &Node, sc: &Scenario) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "digraph \"{}\" {{", esc(&sc.name));
    o.push_str("  rankdir=TB;\n  ordering=out;\n  node [fontname=\"Helvetica\", fontsize=11];\n  edge [arrowhead=none];\n");
    let mut k = 0;
    emit(root, sc, &mut k, &mut o);
    o.push_str("}\n");
    o
}

fn emit(n: &Node, sc: &Scenario, k: &mut usize, o: &mut String) -> usize {
    let me = *k;
    *k += 1;
    let cost = |c: &Option<u64>| c.map_or(String::new(), |c| format!("\\ncost {c}"));
    match n {
        Node::Condition(lits) => {
            let text = if lits.is_empty() {
                "True".to_string()
            } else {
                lits.iter()
                    .map(|&l| esc(&sc.literal_name(l)))
                    .collect::<Vec<_>>()
                    .join("\\n")
            };
            let _ = writeln!(o, "  n{me} [shape=ellipse, label=\"{text}\"];");
        }
        Node::Action(a) => {
            let a = &sc.actions[*a as usize];
            let _ = writeln!(o, "  n{me} [shape=box, style=\"rounded,filled\", fillcolor=\"#d8e8ff\", label=\"{}\\n[cost {}]\"];", esc(&a.name), a.cost);
        }
        Node::Sequence { cost: c, .. } => {
            let _ = writeln!(
                o,
                "  n{me} [shape=box, label=\"→{}\", tooltip=\"Sequence\"];",
                cost(c)
            );
        }
        Node::Fallback { cost: c, .. } => {
            let _ = writeln!(
                o,
                "  n{me} [shape=box, label=\"?{}\", tooltip=\"Fallback\"];",
                cost(c)
            );
        }
        Node::Inverter(_) => {
            let _ = writeln!(
                o,
                "  n{me} [shape=diamond, label=\"¬\", tooltip=\"Inverter\"];"
            );
        }
    }
    for c in n.children() {
        let id = emit(c, sc, k, o);
        let _ = writeln!(o, "  n{me} -> n{id};");
    }
    me
}

/// Renders dot text to SVG with the Graphviz `dot` program.
pub fn render_svg(dot: &str) -> Result<String, ExportError> {
    let mut child = match Command::new("dot")
        .arg("-Tsvg")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
    {
        Ok(c) => c,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Err(ExportError::DotNotFound),
        Err(e) => return Err(ExportError::DotFailed(e.to_string())),
    };
    let input = dot.as_bytes().to_vec();
    let mut stdin = child
        .stdin
        .take()
        .ok_or_else(|| ExportError::DotFailed("no stdin".into()))?;
    let writer = std::thread::spawn(move || stdin.write_all(&input));
    let out = child
        .wait_with_output()
        .map_err(|e| ExportError::DotFailed(e.to_string()))?;
    let _ = writer.join();
    if !out.status.success() {
        return Err(ExportError::DotFailed(
            String::from_utf8_lossy(&out.stderr).trim().to_string(),
        ));
    }
    String::from_utf8(out.stdout).map_err(|e| ExportError::DotFailed(e.to_string()))
}
