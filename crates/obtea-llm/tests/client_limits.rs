//! The client's bounds against servers that stall or ask for no delay: model discovery stays
//! within the interpretation's deadline, and `Retry-After: 0` cannot make many retries hammer.

mod common;

use common::{config, FakeServer, Reply};
use obtea_llm::{ChatBackend, ChatMessage, Client, Deadline};
use std::net::TcpListener;
use std::time::{Duration, Instant};

#[test]
fn model_discovery_stops_at_the_deadline() {
    // Accepts connections and never answers (GET /models hangs).
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let url = format!("http://{}/v1", listener.local_addr().unwrap());
    std::thread::spawn(move || {
        let mut held = Vec::new();
        for s in listener.incoming().flatten() {
            held.push(s);
        }
    });
    let mut cfg = config(&url);
    cfg.model = None;
    cfg.timeout = Duration::from_secs(3);
    cfg.retries = 3;
    let client = Client::new(cfg).unwrap();
    let t0 = Instant::now();
    let e = client.model_by(Deadline::after(Duration::from_secs(1)));
    assert!(e.is_err());
    assert!(
        t0.elapsed() < Duration::from_millis(1500),
        "{:?}",
        t0.elapsed()
    );
}

#[test]
fn retry_after_zero_still_backs_off() {
    let script = (0..1001)
        .map(|_| Reply::WithHeaders(429, vec![("Retry-After".into(), "0".into())], "{}".into()))
        .collect();
    let server = FakeServer::start(script);
    let mut cfg = config(&server.url);
    cfg.retries = 1000;
    cfg.backoff = Duration::ZERO;
    let client = Client::new(cfg).unwrap();
    let deadline = Deadline::after(Duration::from_secs(1));
    let r = client.complete_by(&[ChatMessage::user("hi")], None, deadline);
    assert!(r.is_err());
    // Delays of at least 50, 100, 200, 400 ms fit in one second: a handful of requests, not
    // the 1 001 sent in 0.6 s before the floor.
    let n = server.chat_requests().len();
    assert!((2..=6).contains(&n), "{n} requests");
}
