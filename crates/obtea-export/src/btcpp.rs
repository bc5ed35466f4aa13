//! BehaviorTree.CPP v4 XML.

use crate::ids::{bt_ident, used_leaves, NodeIds};
use obtea_bt::Node;
use obtea_scenario::{Literal, Scenario};
use std::fmt::Write as _;

/// `s` as XML attribute or text content. XML 1.0 forbids most control characters even as
/// character references, so they (and bidi overrides) become visible escapes first.
pub(crate) fn xml_escape(s: &str) -> String {
    let s = obtea_logic::visible(s);
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

/// The tree as a BehaviorTree.CPP v4 document:
///
/// ```xml
/// <root BTCPP_format="4" main_tree_to_execute="cafe">
///   <BehaviorTree ID="cafe">
///     <ReactiveFallback name="Fallback">
///       <On_Coffee_Table1 name="On(Coffee,Table1)"/> …
///   </BehaviorTree>
///   <TreeNodesModel>
///     <Action ID="PutDown_Coffee_Table1"/> …
///     <Condition ID="On_Coffee_Table1"/> …
///   </TreeNodesModel>
/// </root>
/// ```
///
/// Sequence → `ReactiveSequence`, Fallback → `ReactiveFallback` (obtea's composites have no
/// memory); a condition over several literals → a `ReactiveSequence` named with the conjunction,
/// of one leaf per literal in order; the empty condition → `AlwaysSuccess`; Inverter →
/// `Inverter`. Leaves are written in the compact form `<PickUp_Coffee name="PickUp(Coffee)"/>`
/// (the loader of BT.CPP 4 rejects the explicit `<Condition ID=…>` form), with only `name` as
/// attribute (simple nodes have no ports); `TreeNodesModel` says which IDs are Actions and which
/// Conditions.
/// The behaviour tree's ID is `tree_id` mangled by [`bt_ident`].
pub fn to_btcpp_xml(root: &Node, sc: &Scenario, tree_id: &str) -> String {
    document(root, sc, tree_id, None)
}

/// [`to_btcpp_xml`] with the tree under a root that keeps the tick contract of an OBTEA tree
/// for BT.CPP's usual idiom (synchronous actions, `tickWhileRunning()`):
///
/// ```xml
/// <ReactiveFallback name="Until the goal holds">
///   <goal: ReactiveFallback of the DNF terms, each a ReactiveSequence of its literals/>
///   <KeepRunningUntilFailure name="Re-tick after each action">
///     <the tree/>
///   </KeepRunningUntilFailure>
/// </ReactiveFallback>
/// ```
///
/// An OBTEA tree returns SUCCESS after *each* action that succeeds (the Sequence `(c, a)` is
/// done) and must be ticked again until its goal condition holds; BT.CPP's loop stops at the
/// first SUCCESS. With the wrapper the root returns SUCCESS only when `goal` (in DNF) holds,
/// RUNNING after an action (the tree is ticked again) or while one runs, and FAILURE when the
/// tree fails (no condition holds). Condition ticks then include the goal check.
pub fn to_btcpp_xml_until_goal(
    root: &Node,
    sc: &Scenario,
    tree_id: &str,
    goal: &[Vec<Literal>],
) -> String {
    document(root, sc, tree_id, Some(goal))
}

fn document(root: &Node, sc: &Scenario, tree_id: &str, goal: Option<&[Vec<Literal>]>) -> String {
    let ids = NodeIds::new(sc);
    let tree_id = bt_ident(tree_id);
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        out,
        "<!-- Exported by obtea from scenario `{}`. Reactive semantics: ReactiveSequence/ReactiveFallback \
re-tick from the first child. A condition over several literals is a ReactiveSequence of one-literal \
Conditions; IDs are mangled ground names, the ground name is in `name`. -->",
        xml_comment_text(&sc.name)
    );
    let _ = writeln!(
        out,
        "<root BTCPP_format=\"4\" main_tree_to_execute=\"{tree_id}\">"
    );
    let _ = writeln!(out, "  <BehaviorTree ID=\"{tree_id}\">");
    let mut lits_in_goal = Vec::new();
    match goal {
        None => node(root, sc, &ids, 2, &mut out),
        Some(terms) => {
            out.push_str("    <ReactiveFallback name=\"Until the goal holds\">\n");
            let goal_node = Node::Fallback {
                children: terms.iter().map(|t| Node::Condition(t.clone())).collect(),
                cost: None,
            };
            node(&goal_node, sc, &ids, 3, &mut out);
            out.push_str("      <KeepRunningUntilFailure name=\"Re-tick after each action\">\n");
            node(root, sc, &ids, 4, &mut out);
            out.push_str("      </KeepRunningUntilFailure>\n    </ReactiveFallback>\n");
            lits_in_goal = terms.iter().flatten().copied().collect();
        }
    }
    out.push_str("  </BehaviorTree>\n");
    let (acts, mut lits) = used_leaves(root);
    for l in lits_in_goal {
        if !lits.contains(&l) {
            lits.push(l);
        }
    }
    out.push_str("  <TreeNodesModel>\n");
    for a in acts {
        let _ = writeln!(out, "    <Action ID=\"{}\"/>", ids.action(a));
    }
    for l in lits {
        let _ = writeln!(out, "    <Condition ID=\"{}\"/>", ids.literal(l));
    }
    out.push_str("  </TreeNodesModel>\n</root>\n");
    out
}

/// `s` for the inside of an XML comment: escaped as text, and no `--` (which ends a comment's
/// well-formedness): a space goes between every two adjacent `-`.
fn xml_comment_text(s: &str) -> String {
    let mut o = String::new();
    let escaped = xml_escape(s);
    let mut chars = escaped.chars().peekable();
    while let Some(c) = chars.next() {
        o.push(c);
        if c == '-' && chars.peek() == Some(&'-') {
            o.push(' ');
        }
    }
    o
}

fn indent(out: &mut String, depth: usize) {
    for _ in 0..depth {
        out.push_str("  ");
    }
}

fn composite_name(kind: &str, cost: &Option<u64>) -> String {
    match cost {
        Some(c) => format!("{kind} (cost to goal {c})"),
        None => kind.to_string(),
    }
}

fn node(n: &Node, sc: &Scenario, ids: &NodeIds, d: usize, out: &mut String) {
    indent(out, d);
    match n {
        Node::Condition(lits) if lits.is_empty() => {
            out.push_str("<AlwaysSuccess name=\"True\"/>\n")
        }
        Node::Condition(lits) if lits.len() == 1 => {
            let _ = writeln!(
                out,
                "<{} name=\"{}\"/>",
                ids.literal(lits[0]),
                xml_escape(&sc.literal_name(lits[0]))
            );
        }
        Node::Condition(lits) => {
            let text = lits
                .iter()
                .map(|&l| sc.literal_name(l))
                .collect::<Vec<_>>()
                .join(" & ");
            let _ = writeln!(out, "<ReactiveSequence name=\"{}\">", xml_escape(&text));
            for &l in lits {
                indent(out, d + 1);
                let _ = writeln!(
                    out,
                    "<{} name=\"{}\"/>",
                    ids.literal(l),
                    xml_escape(&sc.literal_name(l))
                );
            }
            indent(out, d);
            out.push_str("</ReactiveSequence>\n");
        }
        Node::Action(a) => {
            let act = &sc.actions[*a as usize];
            let _ = writeln!(
                out,
                "<{} name=\"{}\"/>",
                ids.action(*a),
                xml_escape(&act.name)
            );
        }
        Node::Sequence { children, .. } if children.is_empty() => {
            out.push_str("<AlwaysSuccess name=\"empty Sequence\"/>\n")
        }
        Node::Fallback { children, .. } if children.is_empty() => {
            out.push_str("<AlwaysFailure name=\"empty Fallback\"/>\n")
        }
        Node::Sequence { children, cost } | Node::Fallback { children, cost } => {
            let (tag, kind) = if matches!(n, Node::Sequence { .. }) {
                ("ReactiveSequence", "Sequence")
            } else {
                ("ReactiveFallback", "Fallback")
            };
            let _ = writeln!(
                out,
                "<{tag} name=\"{}\">",
                xml_escape(&composite_name(kind, cost))
            );
            for c in children {
                node(c, sc, ids, d + 1, out);
            }
            indent(out, d);
            let _ = writeln!(out, "</{tag}>");
        }
        Node::Inverter(c) => {
            out.push_str("<Inverter>\n");
            node(c, sc, ids, d + 1, out);
            indent(out, d);
            out.push_str("</Inverter>\n");
        }
    }
}
