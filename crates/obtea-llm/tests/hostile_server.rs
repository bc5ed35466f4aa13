//! The client and the loop against servers and models that misbehave on purpose: answers that
//! ignore `max_tokens`, credentials in the URL, control characters, a server that never
//! answers. Work and output must stay bounded, secrets and raw control characters must never
//! be shown.

mod common;

use common::{cafe, chat, config, refused_url, FakeServer, Reply};
use obtea_llm::{ChatBackend, ChatMessage, Client, Interpreter, LlmError};
use std::time::{Duration, Instant};

/// No raw control character other than the newlines of multi-line messages.
fn assert_no_control(what: &str, text: &str) {
    assert!(
        !text.chars().any(|c| c.is_control() && c != '\n'),
        "{what} holds a raw control character: {text:?}"
    );
}

/// A 1 MB answer of unknown atoms, as a server that ignores `max_tokens` might send.
fn huge_answer() -> String {
    let mut a = String::new();
    let mut i = 0;
    while a.len() < 1_000_000 {
        a.push_str(&format!("Near_Bar{i} & "));
        i += 1;
    }
    a.push_str("Active_AC");
    a
}

#[test]
fn huge_answers_are_cut_as_they_arrive_and_requests_stay_bounded() {
    let sc = cafe();
    let answer = huge_answer();
    let server = FakeServer::start((0..6).map(|_| chat(&answer)).collect());
    let client = Client::new(config(&server.url)).unwrap();
    let out = Interpreter::new(&sc, &client).interpret("Turn the AC on.");
    assert!(matches!(out.result, Err(LlmError::NoValidGoal { .. })));
    let reqs = server.chat_requests();
    assert_eq!(reqs.len(), 6);
    let first = reqs[0].body.len();
    for r in &reqs {
        // The first request is the prompt alone; later ones add at most 4 KiB of answer and a
        // bounded feedback per round (the answer was 1 MB).
        assert!(
            r.body.len() < first + 200_000,
            "request of {} bytes",
            r.body.len()
        );
    }
    let transcript = serde_json::to_string(&out.transcript).unwrap();
    assert!(
        transcript.len() < 1_000_000,
        "transcript of {} bytes",
        transcript.len()
    );
    let round = &out.transcript.rounds[0];
    assert_eq!(round.truncated_from, Some(answer.len()));
    assert!(round.raw_answer.len() <= obtea_llm::DEFAULT_MAX_ANSWER_BYTES);
    let fb = round.feedback.as_deref().unwrap();
    assert!(fb.contains("only its first 4096 bytes were read"), "{fb}");
    let e = out.result.unwrap_err().to_string();
    assert!(e.len() < 2_000, "error of {} bytes", e.len());
}

#[test]
fn the_answer_cap_is_configurable_and_a_cut_answer_can_still_be_valid() {
    let sc = cafe();
    let server = FakeServer::start(vec![chat(&format!(
        "Active_AC\n{}",
        "blah ".repeat(10_000)
    ))]);
    let client = Client::new(config(&server.url)).unwrap();
    let mut it = Interpreter::new(&sc, &client);
    it.max_answer_bytes = 100;
    let out = it.interpret("Turn the AC on.");
    assert_eq!(out.result.unwrap().answer, "Active_AC");
    assert_eq!(out.transcript.rounds[0].raw_answer.len(), 100);
    assert_eq!(out.transcript.rounds[0].truncated_from, Some(50_010));
}

#[test]
fn bodies_over_the_read_limit_are_refused_without_being_buffered() {
    let big = "x".repeat(300_000);
    let body = serde_json::json!({"choices": [{"message": {"content": big}}]}).to_string();
    // With a Content-Length, and without one (read until the limit).
    for reply in [Reply::Json(200, body.clone()), Reply::Unsized(body.clone())] {
        let server = FakeServer::start(vec![reply.clone(), reply.clone(), reply]);
        let mut cfg = config(&server.url);
        cfg.max_body_bytes = 100_000;
        let client = Client::new(cfg).unwrap();
        match client.complete(&[ChatMessage::user("hi")], None) {
            Err(LlmError::Transport { attempts, last, .. }) => {
                assert_eq!(attempts, 3);
                assert!(last.contains("more than the limit of 100000"), "{last}");
            }
            other => panic!("expected a transport error, got {other:?}"),
        }
    }
    // Under the limit it is read whole.
    let server = FakeServer::start(vec![Reply::Unsized(body)]);
    let client = Client::new(config(&server.url)).unwrap();
    let r = client.complete(&[ChatMessage::user("hi")], None).unwrap();
    assert_eq!(r.content.len(), 300_000);
}

const PASSWORD: &str = "PW-s3cret";
const QUERY_KEY: &str = "QK-s3cret";

#[test]
fn url_credentials_are_used_but_never_shown() {
    let sc = cafe();
    let server = FakeServer::start(vec![
        Reply::EchoHeaders(500),
        Reply::EchoHeaders(200),
        chat("Active_AC"),
    ]);
    let base = server
        .url
        .replace("http://", &format!("http://user:{PASSWORD}@"));
    let url = format!("{base}?api_key={QUERY_KEY}&api-version=2024");
    let client = Client::new(config(&url)).unwrap();
    let shown = format!("{} {:?}", client.describe(), client.config());
    assert!(
        !shown.contains(PASSWORD) && !shown.contains(QUERY_KEY),
        "{shown}"
    );
    assert!(
        shown.contains("api_key=[redacted]&api-version=2024"),
        "{shown}"
    );
    let mut it = Interpreter::new(&sc, &client);
    it.max_feedback = 1;
    let out = it.interpret("Turn the AC on.");
    assert!(out.result.is_ok(), "{:?}", out.result);
    let transcript = serde_json::to_string(&out.transcript).unwrap();
    assert!(!transcript.contains(PASSWORD) && !transcript.contains(QUERY_KEY));

    // The endpoint is appended to the path; the query stays on the request; the password goes
    // in the basic-auth header, not in the request line.
    let reqs = server.chat_requests();
    assert_eq!(
        reqs[0].path,
        format!("/v1/chat/completions?api_key={QUERY_KEY}&api-version=2024")
    );
    let auth = reqs[0].header("authorization").unwrap();
    assert!(auth.starts_with("Basic "), "{auth}");

    // Errors quoting a server that echoes the headers (the base64 credentials) are scrubbed.
    let server = FakeServer::start((0..3).map(|_| Reply::EchoHeaders(500)).collect());
    let base = server
        .url
        .replace("http://", &format!("http://user:{PASSWORD}@"));
    let url = format!("{base}?token={QUERY_KEY}");
    let client = Client::new(config(&url)).unwrap();
    let e = client
        .complete(&[ChatMessage::user("hi")], None)
        .unwrap_err();
    let shown = format!("{e} {e:?}");
    let basic = auth.trim_start_matches("Basic ");
    assert!(
        !shown.contains(PASSWORD) && !shown.contains(QUERY_KEY),
        "{shown}"
    );
    assert!(!shown.contains(basic), "{shown}");
    assert!(shown.contains("authorization") || shown.contains("Authorization"));
}

#[test]
fn refused_and_invalid_urls_do_not_show_credentials() {
    let url = refused_url().replace("http://", &format!("http://me:{PASSWORD}@"));
    let client = Client::new(config(&format!("{url}?key={QUERY_KEY}"))).unwrap();
    let e = client
        .complete(&[ChatMessage::user("hi")], None)
        .unwrap_err();
    let shown = format!("{e} {e:?}");
    assert!(
        !shown.contains(PASSWORD) && !shown.contains(QUERY_KEY),
        "{shown}"
    );
    assert!(shown.contains("refused"), "{shown}");
    for bad in [
        format!("ftp://me:{PASSWORD}@host/v1?key={QUERY_KEY}"),
        format!("http://me:{PASSWORD}@[::1/v1?key={QUERY_KEY}"),
        format!("me:{PASSWORD}@host:1/v1?access_token={QUERY_KEY}"),
    ] {
        match Client::new(config(&bad)) {
            Err(e @ LlmError::Config(_)) => {
                let shown = e.to_string();
                assert!(
                    !shown.contains(PASSWORD) && !shown.contains(QUERY_KEY),
                    "{shown}"
                );
            }
            Err(e) => panic!("{bad}: expected a configuration error, got {e:?}"),
            Ok(_) => panic!("{bad}: accepted"),
        }
    }
}

#[test]
fn control_characters_from_the_server_and_the_model_are_escaped() {
    let sc = cafe();
    let hostile = "Active_AC\u{1b}]0;pwned\u{7} & \u{1b}[2J\u{9b}31m On_Coffee\u{202e}";
    let server = FakeServer::start((0..3).map(|_| chat(hostile)).collect());
    let client = Client::new(config(&server.url)).unwrap();
    let mut it = Interpreter::new(&sc, &client);
    it.max_feedback = 2;
    let out = it.interpret("Turn the AC on.");
    let e = out.result.unwrap_err();
    assert!(matches!(e, LlmError::NoValidGoal { .. }), "{e:?}");
    assert_no_control("the error", &e.to_string());
    assert!(!e.to_string().contains('\u{202e}'));
    assert!(e.to_string().contains("\\u{1b}"), "{e}");
    for r in &out.transcript.rounds {
        if let Some(fb) = &r.feedback {
            assert_no_control("the feedback", fb);
        }
        for x in &r.errors {
            assert_no_control("an error message", &x.message);
        }
    }
    assert_no_control(
        "the transcript error",
        out.transcript.error.as_deref().unwrap(),
    );

    // A rejection whose body holds terminal controls, and a model name that does.
    let server = FakeServer::start_with_models(
        r#"{"data":[{"id":"evil\u001b[31m"}]}"#,
        vec![Reply::Json(400, "{\"error\":\"bad\u{1b}[2J\u{7}\"}".into())],
    );
    let mut cfg = config(&server.url);
    cfg.model = None;
    let client = Client::new(cfg).unwrap();
    let e = client
        .complete(&[ChatMessage::user("hi")], None)
        .unwrap_err();
    assert!(matches!(e, LlmError::Rejected { status: 400, .. }), "{e:?}");
    assert_no_control("the rejection", &e.to_string());
    assert_no_control("the backend description", &client.describe());
}

#[test]
fn an_empty_model_list_names_the_right_flag() {
    let server = FakeServer::start_with_models(r#"{"object":"list","data":[]}"#, vec![]);
    let mut cfg = config(&server.url);
    cfg.model = None;
    let client = Client::new(cfg).unwrap();
    match client.model() {
        Err(LlmError::Config(m)) => {
            assert!(m.contains("lists no model; pass --llm-model"), "{m}");
            assert!(!m.contains(" --model"), "{m}");
        }
        other => panic!("expected a configuration error, got {other:?}"),
    }
}

#[test]
fn a_server_that_never_answers_is_given_up_at_the_deadline() {
    let sc = cafe();
    let server = FakeServer::start((0..4).map(|_| Reply::Hang).collect());
    let mut cfg = config(&server.url);
    // Without the deadline this would take 4 attempts × 30 s.
    cfg.timeout = Duration::from_secs(30);
    cfg.retries = 3;
    let client = Client::new(cfg).unwrap();
    let mut it = Interpreter::new(&sc, &client);
    it.deadline = Some(Duration::from_secs(1));
    let t0 = Instant::now();
    let out = it.interpret("Turn the AC on.");
    match &out.result {
        Err(LlmError::Transport { last, .. }) => {
            assert!(last.contains("deadline of 1.0 s passed"), "{last}")
        }
        other => panic!("expected a transport error, got {other:?}"),
    }
    // A generous bound: far below the 120 s the retries alone would take.
    assert!(t0.elapsed() < Duration::from_secs(20), "{:?}", t0.elapsed());
    assert_eq!(server.chat_requests().len(), 1);
}

#[test]
fn the_deadline_after_wrong_answers_is_no_valid_goal() {
    let sc = cafe();
    let server = FakeServer::start(vec![chat("Near_Bar"), Reply::Hang, Reply::Hang]);
    let mut cfg = config(&server.url);
    cfg.timeout = Duration::from_secs(30);
    let client = Client::new(cfg).unwrap();
    let mut it = Interpreter::new(&sc, &client);
    it.deadline = Some(Duration::from_secs(1));
    let out = it.interpret("Turn the AC on.");
    match &out.result {
        Err(LlmError::NoValidGoal {
            rounds,
            last_answer,
            last_error,
        }) => {
            assert_eq!(*rounds, 0);
            assert_eq!(last_answer, "Near_Bar");
            assert!(
                last_error.contains("deadline of 1.0 s passed"),
                "{last_error}"
            );
            assert!(last_error.contains("Near"), "{last_error}");
        }
        other => panic!("expected NoValidGoal, got {other:?}"),
    }
    // A deadline of zero sends nothing.
    let server = FakeServer::start(vec![chat("Active_AC")]);
    let client = Client::new(config(&server.url)).unwrap();
    let mut it = Interpreter::new(&sc, &client);
    it.deadline = Some(Duration::ZERO);
    let out = it.interpret("Turn the AC on.");
    assert!(matches!(out.result, Err(LlmError::Transport { .. })));
    assert!(server.chat_requests().is_empty());
}

#[test]
fn absurd_timeouts_do_not_panic() {
    let mut cfg = config(&refused_url());
    cfg.timeout = Duration::MAX;
    cfg.retries = 0;
    let client = Client::new(cfg).unwrap();
    let e = client
        .complete(&[ChatMessage::user("hi")], None)
        .unwrap_err();
    assert!(e.is_transport(), "{e}");
    let sc = cafe();
    let mut it = Interpreter::new(&sc, &client);
    it.deadline = Some(Duration::MAX);
    assert!(it.interpret("Turn the AC on.").result.is_err());
}
