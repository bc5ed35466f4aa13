//! Human-readable indented text of trees, with scenario names. (The JSON form of a tree is
//! obtea-export's versioned `obtea-tree` document, the one JSON shape.)

use crate::Node;
use obtea_scenario::Scenario;

/// An indented drawing:
/// ```text
/// Fallback
/// ├─ Condition On(Coffee,Table1)
/// └─ Sequence  (cost to goal 20)
///    ├─ Condition Holding(Coffee) & RobotNear(Table1)
///    └─ Action PutDown(Coffee,Table1)  [cost 20]
/// ```
pub fn to_text(root: &Node, sc: &Scenario) -> String {
    let mut out = String::new();
    line(root, sc, "", "", &mut out);
    out
}

fn label(n: &Node, sc: &Scenario) -> String {
    let cost = |c: &Option<u64>| c.map_or(String::new(), |c| format!("  (cost to goal {c})"));
    match n {
        Node::Condition(l) if l.is_empty() => "Condition True".into(),
        Node::Condition(l) => {
            format!(
                "Condition {}",
                l.iter()
                    .map(|&x| sc.literal_name(x))
                    .collect::<Vec<_>>()
                    .join(" & ")
            )
        }
        Node::Action(a) => {
            let a = &sc.actions[*a as usize];
            format!("Action {}  [cost {}]", a.name, a.cost)
        }
        Node::Sequence { cost: c, .. } => format!("Sequence{}", cost(c)),
        Node::Fallback { cost: c, .. } => format!("Fallback{}", cost(c)),
        Node::Inverter(_) => "Inverter".into(),
    }
}

fn line(n: &Node, sc: &Scenario, first: &str, rest: &str, out: &mut String) {
    out.push_str(first);
    out.push_str(&label(n, sc));
    out.push('\n');
    let kids = n.children();
    for (i, c) in kids.iter().enumerate() {
        let last = i + 1 == kids.len();
        let (f, r) = if last {
            ("└─ ", "   ")
        } else {
            ("├─ ", "│  ")
        };
        line(c, sc, &format!("{rest}{f}"), &format!("{rest}{r}"), out);
    }
}
