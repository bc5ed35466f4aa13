//! The protocol session: message shapes, state updates (full and as changes), and every kind of
//! protocol error, each with the world message's number.

use obtea_bt::Status;
use obtea_exec::protocol::{ProtocolError, Session, ToWorld, VERSION};
use obtea_scenario::Scenario;
use std::path::PathBuf;

fn cafe() -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/cafe.toml");
    Scenario::from_file(p).unwrap()
}

fn started(sc: &Scenario) -> Session<'_> {
    let mut s = Session::new(sc);
    s.hello("On(Coffee,Table1)");
    s.on_ready(r#"{"type":"ready","version":1}"#).unwrap();
    s
}

#[test]
fn hello_act_and_results_update_the_state() {
    let sc = cafe();
    let mut s = Session::new(&sc);
    let hello: serde_json::Value =
        serde_json::from_str(&s.hello("On(Coffee,Table1)").to_line()).unwrap();
    assert_eq!(hello["type"], "hello");
    assert_eq!(hello["version"], VERSION);
    assert_eq!(hello["scenario"], "cafe");
    assert_eq!(s.expected(), "ready");
    s.on_ready(r#"{"type":"ready","version":1,"state":["RobotNear(Bar)","Holding(Nothing)"]}"#)
        .unwrap();
    assert_eq!(s.state().atoms().count(), 2);
    let make = sc.action_by_name("Make(Coffee)").unwrap();
    assert_eq!(
        s.act(make, None),
        ToWorld::Act {
            seq: 1,
            action: "Make(Coffee)".into(),
            halt: None,
        }
    );
    let o = s
        .on_result(r#"{"type":"result","seq":1,"status":"running","changes":{"add":["Exists(Coffee)"],"del":["Holding(Nothing)"]}}"#)
        .unwrap();
    assert_eq!(o.status, Status::Running);
    assert!(s
        .state()
        .contains(sc.atom_by_name("Exists(Coffee)").unwrap()));
    assert!(!s
        .state()
        .contains(sc.atom_by_name("Holding(Nothing)").unwrap()));
    s.act(make, None);
    let o = s
        .on_result(r#"{"type":"result","seq":2,"status":"success","state":["RobotNear(Bar)"],"goal":"Active(AC)"}"#)
        .unwrap();
    assert_eq!(o.status, Status::Success);
    assert_eq!(o.goal.as_deref(), Some("Active(AC)"));
    assert_eq!(s.state().atoms().count(), 1);
}

#[test]
fn every_protocol_error_is_reported_with_the_message_number() {
    let sc = cafe();
    let a = sc.action_by_name("Make(Coffee)").unwrap();
    type Expect = fn(&ProtocolError) -> bool;
    let cases: Vec<(&str, Expect)> = vec![
        (r#"{"type":"result","seq":1,"status":"success""#, |e| {
            matches!(e, ProtocolError::Json { line: 2, .. })
        }),
        (r#"{"type":"result","seq":7,"status":"success"}"#, |e| {
            matches!(
                e,
                ProtocolError::Seq {
                    expected: 1,
                    got: 7,
                    ..
                }
            )
        }),
        (r#"{"type":"ready","version":1}"#, |e| {
            matches!(
                e,
                ProtocolError::OutOfOrder {
                    expected: "result",
                    ..
                }
            )
        }),
        (r#"{"type":"result","seq":1,"status":"finished"}"#, |e| {
            matches!(e, ProtocolError::Invalid { line: 2, .. })
        }),
        (
            r#"{"type":"result","seq":1,"status":"success","extra":0}"#,
            |e| matches!(e, ProtocolError::Invalid { .. }),
        ),
        (
            r#"{"type":"result","seq":1,"status":"success","state":[],"changes":{}}"#,
            |e| matches!(e, ProtocolError::Invalid { .. }),
        ),
        (
            r#"{"type":"result","seq":1,"status":"success","state":["Holding(Cofee)"]}"#,
            |e| matches!(e, ProtocolError::UnknownAtom { suggestion: Some(s), .. } if s == "Holding(Coffee)"),
        ),
        (
            r#"{"type":"result","seq":1,"status":"success","goal":" "}"#,
            |e| matches!(e, ProtocolError::Invalid { .. }),
        ),
        (r#"{"seq":1}"#, |e| {
            matches!(e, ProtocolError::Invalid { .. })
        }),
        (r#"{"type":"bye"}"#, |e| {
            matches!(e, ProtocolError::Invalid { .. })
        }),
        (r#""result""#, |e| {
            matches!(e, ProtocolError::Invalid { .. })
        }),
    ];
    for (line, ok) in cases {
        let mut s = started(&sc);
        s.act(a, None);
        let e = s.on_result(line).unwrap_err();
        assert!(ok(&e), "{line}: {e:?}");
        assert!(e.to_string().starts_with("world message "), "{e}");
    }
}

#[test]
fn ready_is_checked_too() {
    let sc = cafe();
    let mut s = Session::new(&sc);
    s.hello("Active(AC)");
    assert!(matches!(
        s.on_ready(r#"{"type":"ready","version":2}"#),
        Err(ProtocolError::Version { got: 2, .. })
    ));
    let mut s = Session::new(&sc);
    s.hello("Active(AC)");
    assert!(matches!(
        s.on_ready(r#"{"type":"result","seq":1,"status":"success"}"#),
        Err(ProtocolError::OutOfOrder {
            expected: "ready",
            ..
        })
    ));
    // A result before any act is out of order as well.
    let mut s = started(&sc);
    assert!(matches!(
        s.on_result(r#"{"type":"result","seq":1,"status":"success"}"#),
        Err(ProtocolError::OutOfOrder { .. })
    ));
}

#[test]
fn errors_quote_the_worlds_text_escaped() {
    // A world's names, message types and enum values reach the terminal through these errors:
    // control characters must arrive as visible escapes (found by the world_protocol target).
    let sc = cafe();
    let mut s = Session::new(&sc);
    s.hello("On(Coffee,Table1)");
    let e = s
        .on_ready("{\"type\":\"ready\",\"version\":1,\"state\":[\"Bar\\u001b[2J\"]}")
        .unwrap_err();
    assert!(matches!(e, ProtocolError::UnknownAtom { .. }), "{e:?}");
    for shown in [
        e.to_string(),
        started(&sc)
            .on_ready("{\"type\":\"x\\u0007\"}")
            .unwrap_err()
            .to_string(),
        {
            let mut s = started(&sc);
            s.act(0, None);
            s.on_result("{\"type\":\"result\",\"seq\":1,\"status\":\"\\u001b]0;owned\\u0007\"}")
                .unwrap_err()
                .to_string()
        },
    ] {
        assert!(!shown.chars().any(char::is_control), "{shown:?}");
        assert!(
            shown.contains("\\u{1b}") || shown.contains("\\u{7}"),
            "{shown}"
        );
    }
}
