//! Exact tests of the client and the feedback loop against a scripted in-process server.

mod common;

use common::{cafe, chat, config, refused_url, FakeServer, Reply};
use obtea_llm::{ChatBackend, ChatMessage, Client, Interpreter, LlmError};
use std::time::{Duration, Instant};

fn messages_of(body: &serde_json::Value) -> Vec<ChatMessage> {
    serde_json::from_value(body["messages"].clone()).expect("messages")
}

#[test]
fn invalid_invalid_valid_takes_two_feedback_rounds_and_keeps_the_conversation() {
    let sc = cafe();
    let server = FakeServer::start(vec![
        chat("Goal: Near_Bar & On_Coffee_Kitchen"),
        chat("On_Coffee_Table3 and Active_AC"),
        chat("```\nOn_Coffee_Table3 & Active_AC\n```"),
    ]);
    let client = Client::new(config(&server.url)).unwrap();
    let it = Interpreter::new(&sc, &client);
    let out = it.interpret("Bring a coffee to table 3 and switch the AC on.");
    let acc = out.result.as_ref().expect("accepted");
    assert_eq!(acc.rounds, 2);
    assert_eq!(
        acc.goal.formula.to_string(),
        "On(Coffee,Table3) & Active(AC)"
    );
    assert_eq!(out.transcript.rounds.len(), 3);
    assert!(out.transcript.rounds[2].valid);

    let reqs = server.chat_requests();
    assert_eq!(reqs.len(), 3, "one request per answer");
    // The request bodies show the whole conversation, growing by answer + feedback each round.
    let convs: Vec<Vec<ChatMessage>> = reqs.iter().map(|r| messages_of(&r.json())).collect();
    assert_eq!(
        convs.iter().map(Vec::len).collect::<Vec<_>>(),
        vec![2, 4, 6]
    );
    let roles: Vec<&str> = convs[2].iter().map(|m| m.role.as_str()).collect();
    assert_eq!(
        roles,
        ["system", "user", "assistant", "user", "assistant", "user"]
    );
    assert!(
        convs[1].starts_with(&convs[0]) && convs[2].starts_with(&convs[1]),
        "earlier messages are kept verbatim"
    );
    assert_eq!(convs[1][2].content, "Goal: Near_Bar & On_Coffee_Kitchen");
    assert_eq!(convs[2][4].content, "On_Coffee_Table3 and Active_AC");

    // First feedback: both semantic errors with suggestions.
    let fb1 = &convs[1][3].content;
    assert!(
        fb1.contains("unknown predicate `Near`") && fb1.contains("`RobotNear`"),
        "{fb1}"
    );
    assert!(fb1.contains("unknown object `Kitchen`"), "{fb1}");
    assert!(
        fb1.contains("[Predicate Blacklist] Near") && fb1.contains("[Object Blacklist] Kitchen"),
        "{fb1}"
    );
    // Second feedback: the syntax error, and both earlier blacklist entries still there.
    let fb2 = &convs[2][5].content;
    assert!(fb2.contains("syntax error"), "{fb2}");
    assert!(
        fb2.contains("[Syntax Blacklist] On_Coffee_Table3 and Active_AC"),
        "{fb2}"
    );
    assert!(fb2.contains("[Predicate Blacklist] Near"), "{fb2}");
    assert!(fb2.contains("[Object Blacklist] Kitchen"), "{fb2}");
    assert_eq!(out.transcript.rounds[1].blacklists.predicate, vec!["Near"]);
    assert_eq!(out.transcript.rounds[1].blacklists.object, vec!["Kitchen"]);
    assert_eq!(out.transcript.rounds[1].blacklists.syntax.len(), 1);

    // The transcript holds the whole conversation including the accepted answer.
    assert_eq!(out.transcript.messages.len(), 7);
    assert_eq!(&out.transcript.messages[..6], &convs[2][..]);
    assert_eq!(out.transcript.messages[6].role, "assistant");
    // Requests carry the settings.
    let b = reqs[0].json();
    assert_eq!(b["model"], "fake-model");
    assert_eq!(b["temperature"], 0.0);
    assert!(b.get("grammar").is_none());
}

#[test]
fn no_valid_goal_after_n_rounds_is_a_clear_error() {
    let sc = cafe();
    let server = FakeServer::start((0..4).map(|_| chat("I cannot help with that.")).collect());
    let client = Client::new(config(&server.url)).unwrap();
    let mut it = Interpreter::new(&sc, &client);
    it.max_feedback = 3;
    let out = it.interpret("Dance for me.");
    match &out.result {
        Err(LlmError::NoValidGoal { rounds, .. }) => assert_eq!(*rounds, 3),
        other => panic!("expected NoValidGoal, got {other:?}"),
    }
    let msg = out.result.unwrap_err().to_string();
    assert!(
        msg.starts_with("no valid goal after 3 feedback round(s)"),
        "{msg}"
    );
    assert_eq!(server.chat_requests().len(), 4);
    assert_eq!(out.transcript.rounds.len(), 4);
    assert!(
        out.transcript.rounds[3].feedback.is_none(),
        "no feedback after the last answer"
    );
    assert!(out.transcript.error.is_some());
}

#[test]
fn grammar_is_sent_in_the_grammar_field() {
    let sc = cafe();
    let server = FakeServer::start(vec![chat("Active_AC")]);
    let client = Client::new(config(&server.url)).unwrap();
    let it = Interpreter::new(&sc, &client).with_grammar();
    let out = it.interpret("Turn the AC on.");
    assert_eq!(out.result.unwrap().rounds, 0);
    let b = server.chat_requests()[0].json();
    let g = b["grammar"].as_str().expect("grammar field");
    assert!(g.starts_with("root ::= "), "{g}");
    assert!(g.contains("\"Active_\""), "{g}");
    assert!(out.transcript.grammar);
}

#[test]
fn model_is_asked_from_the_server_when_not_configured() {
    let server = FakeServer::start(vec![chat("Active_AC")]);
    let mut cfg = config(&server.url);
    cfg.model = None;
    let client = Client::new(cfg).unwrap();
    let r = client.complete(&[ChatMessage::user("hi")], None).unwrap();
    assert_eq!(r.content, "Active_AC");
    assert_eq!(server.chat_requests()[0].json()["model"], "fake-model");
}

fn expect_transport(
    r: Result<obtea_llm::ChatResponse, LlmError>,
    attempts_wanted: u32,
    needle: &str,
) -> String {
    match r {
        Err(e @ LlmError::Transport { .. }) => {
            let LlmError::Transport {
                attempts, ref last, ..
            } = e
            else {
                unreachable!()
            };
            assert_eq!(attempts, attempts_wanted, "{e}");
            assert!(last.contains(needle), "`{last}` should mention `{needle}`");
            e.to_string()
        }
        other => panic!("expected a transport error, got {other:?}"),
    }
}

#[test]
fn refused_connection_is_retried_then_reported() {
    let client = Client::new(config(&refused_url())).unwrap();
    let msg = expect_transport(
        client.complete(&[ChatMessage::user("hi")], None),
        3,
        "refused",
    );
    assert!(msg.contains("failed after 3 attempt(s)"), "{msg}");
}

#[test]
fn timeout_is_retried_then_reported() {
    let slow = || Reply::Delay(Duration::from_millis(1500), Box::new(chat("Active_AC")));
    let server = FakeServer::start(vec![slow(), slow(), slow()]);
    let mut cfg = config(&server.url);
    cfg.timeout = Duration::from_millis(300);
    let client = Client::new(cfg).unwrap();
    let t0 = Instant::now();
    expect_transport(
        client.complete(&[ChatMessage::user("hi")], None),
        3,
        "timed out",
    );
    assert!(t0.elapsed() < Duration::from_secs(5));
}

#[test]
fn server_errors_are_retried_and_can_recover() {
    let server = FakeServer::start(vec![
        Reply::Json(500, r#"{"error":"boom"}"#.into()),
        Reply::WithHeaders(
            429,
            vec![("Retry-After".into(), "0".into())],
            r#"{"error":"slow down"}"#.into(),
        ),
        chat("Active_AC"),
    ]);
    let client = Client::new(config(&server.url)).unwrap();
    let r = client.complete(&[ChatMessage::user("hi")], None).unwrap();
    assert_eq!(r.content, "Active_AC");
    assert_eq!(r.attempts, 3);

    let server = FakeServer::start(
        (0..3)
            .map(|_| Reply::Json(500, r#"{"error":"boom"}"#.into()))
            .collect(),
    );
    let client = Client::new(config(&server.url)).unwrap();
    let msg = expect_transport(
        client.complete(&[ChatMessage::user("hi")], None),
        3,
        "HTTP 500",
    );
    assert!(msg.contains("boom"), "{msg}");
}

#[test]
fn garbage_json_and_dropped_connections_are_retried_then_reported() {
    let server = FakeServer::start(vec![
        Reply::Json(200, "this is not json".into()),
        Reply::Close,
        Reply::Json(200, r#"{"choices": []}"#.into()),
    ]);
    let client = Client::new(config(&server.url)).unwrap();
    expect_transport(
        client.complete(&[ChatMessage::user("hi")], None),
        3,
        "no choices",
    );
    let server = FakeServer::start(
        (0..3)
            .map(|_| Reply::Json(200, "{\"choices\": 5".into()))
            .collect(),
    );
    let client = Client::new(config(&server.url)).unwrap();
    expect_transport(
        client.complete(&[ChatMessage::user("hi")], None),
        3,
        "malformed JSON",
    );
}

#[test]
fn client_errors_are_not_retried() {
    let server = FakeServer::start(vec![
        Reply::Json(400, r#"{"error":"bad grammar"}"#.into()),
        chat("Active_AC"),
    ]);
    let client = Client::new(config(&server.url)).unwrap();
    match client.complete(&[ChatMessage::user("hi")], None) {
        Err(LlmError::Rejected {
            status: 400, body, ..
        }) => assert!(body.contains("bad grammar")),
        other => panic!("expected Rejected, got {other:?}"),
    }
    assert_eq!(server.chat_requests().len(), 1);
}

#[test]
fn transport_failure_inside_the_loop_is_an_error_not_a_panic() {
    let sc = cafe();
    let client = Client::new(config(&refused_url())).unwrap();
    let out = Interpreter::new(&sc, &client).interpret("Turn the AC on.");
    let e = out.result.unwrap_err();
    assert!(e.is_transport(), "{e}");
    assert!(out.transcript.error.unwrap().contains("refused"));
}

#[test]
fn the_api_key_never_appears_in_any_output() {
    const KEY: &str = "sk-test-SECRET-0123456789";
    let sc = cafe();
    let server = FakeServer::start(vec![
        Reply::EchoHeaders(500),
        Reply::EchoHeaders(200), // "malformed JSON" with the headers in the snippet
        chat(&format!("Goal: Active_{KEY}")), // a model that repeats the key
        chat("Active_AC"),
    ]);
    let cfg = config(&server.url).with_api_key(Some(KEY.into()));
    assert!(cfg.has_api_key());
    assert!(!format!("{cfg:?}").contains(KEY));
    let client = Client::new(cfg).unwrap();
    let mut it = Interpreter::new(&sc, &client);
    it.max_feedback = 2;
    let out = it.interpret("Turn the AC on.");
    assert_eq!(out.result.as_ref().unwrap().rounds, 1);
    let transcript = serde_json::to_string(&out.transcript).unwrap();
    assert!(!transcript.contains(KEY), "{transcript}");
    assert!(transcript.contains("[redacted]"));
    // It is sent, as a bearer token, and only there.
    let reqs = server.chat_requests();
    assert_eq!(
        reqs[0].header("authorization"),
        Some(format!("Bearer {KEY}").as_str())
    );
    assert!(reqs.iter().all(|r| !r.body.contains(KEY)));

    // Errors that quote the server's answer are scrubbed too.
    let server = FakeServer::start((0..3).map(|_| Reply::EchoHeaders(500)).collect());
    let client = Client::new(config(&server.url).with_api_key(Some(KEY.into()))).unwrap();
    let e = client
        .complete(&[ChatMessage::user("hi")], None)
        .unwrap_err();
    let shown = format!("{e} {e:?}");
    assert!(!shown.contains(KEY), "{shown}");
    assert!(
        shown.contains("authorization") || shown.contains("Authorization"),
        "{shown}"
    );
}
