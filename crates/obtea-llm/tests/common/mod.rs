//! A scripted OpenAI-compatible server for exact tests: each connection gets the next scripted
//! reply (`GET …/models` is answered without using the script) and every request is recorded.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::Duration;

#[derive(Clone, Debug)]
pub enum Reply {
    /// Status and body (JSON content type).
    Json(u16, String),
    /// Status, extra headers, body.
    WithHeaders(u16, Vec<(String, String)>, String),
    /// Wait, then reply.
    Delay(Duration, Box<Reply>),
    /// Close the connection without answering.
    Close,
    /// Reply with the request's headers echoed in the body (to test that secrets are scrubbed).
    EchoHeaders(u16),
    /// Read the request, then never answer (the connection stays open for a minute).
    Hang,
    /// Status 200 and a body with no Content-Length (read until the connection closes).
    Unsized(String),
}

#[derive(Clone, Debug)]
pub struct Recorded {
    pub method: String,
    pub path: String,
    pub headers: Vec<(String, String)>,
    pub body: String,
}

impl Recorded {
    pub fn json(&self) -> serde_json::Value {
        serde_json::from_str(&self.body).expect("request body is JSON")
    }
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(k, _)| k.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
}

pub struct FakeServer {
    pub url: String,
    pub requests: Arc<Mutex<Vec<Recorded>>>,
}

/// The answer to `GET …/models` unless told otherwise.
pub const MODELS: &str = r#"{"object":"list","data":[{"id":"fake-model","object":"model"}]}"#;

/// The path of a request target without its query.
pub fn path_only(target: &str) -> &str {
    target.split('?').next().unwrap_or(target)
}

impl FakeServer {
    pub fn start(script: Vec<Reply>) -> FakeServer {
        FakeServer::start_with_models(MODELS, script)
    }

    /// A server whose `GET …/models` answers `models` (a JSON body).
    pub fn start_with_models(models: &str, script: Vec<Reply>) -> FakeServer {
        let models = models.to_string();
        let listener = TcpListener::bind("127.0.0.1:0").expect("bind");
        let url = format!("http://{}/v1", listener.local_addr().unwrap());
        let requests = Arc::new(Mutex::new(Vec::new()));
        let script = Arc::new(Mutex::new(std::collections::VecDeque::from(script)));
        let reqs = requests.clone();
        std::thread::spawn(move || {
            for stream in listener.incoming() {
                let Ok(stream) = stream else { continue };
                let reqs = reqs.clone();
                let script = script.clone();
                let models = models.clone();
                std::thread::spawn(move || handle(stream, &reqs, &script, &models));
            }
        });
        FakeServer { url, requests }
    }

    /// Chat-completion requests only, in arrival order.
    pub fn chat_requests(&self) -> Vec<Recorded> {
        self.requests
            .lock()
            .unwrap()
            .iter()
            .filter(|r| path_only(&r.path).ends_with("/chat/completions"))
            .cloned()
            .collect()
    }
}

/// A successful chat completion whose answer is `content`.
pub fn chat(content: &str) -> Reply {
    Reply::Json(
        200,
        serde_json::json!({
            "id": "chatcmpl-test", "object": "chat.completion", "model": "fake-model",
            "choices": [{"index": 0, "message": {"role": "assistant", "content": content}, "finish_reason": "stop"}]
        })
        .to_string(),
    )
}

fn handle(
    mut stream: TcpStream,
    reqs: &Mutex<Vec<Recorded>>,
    script: &Mutex<std::collections::VecDeque<Reply>>,
    models: &str,
) {
    let _ = stream.set_read_timeout(Some(Duration::from_secs(10)));
    let mut reader = BufReader::new(stream.try_clone().unwrap());
    let mut line = String::new();
    if reader.read_line(&mut line).unwrap_or(0) == 0 {
        return;
    }
    let mut parts = line.split_whitespace();
    let method = parts.next().unwrap_or("").to_string();
    let path = parts.next().unwrap_or("").to_string();
    let mut headers = Vec::new();
    let mut len = 0usize;
    loop {
        let mut h = String::new();
        if reader.read_line(&mut h).unwrap_or(0) == 0 {
            break;
        }
        let h = h.trim_end();
        if h.is_empty() {
            break;
        }
        if let Some((k, v)) = h.split_once(':') {
            if k.eq_ignore_ascii_case("content-length") {
                len = v.trim().parse().unwrap_or(0);
            }
            headers.push((k.trim().to_string(), v.trim().to_string()));
        }
    }
    let mut body = vec![0u8; len];
    let _ = reader.read_exact(&mut body);
    let rec = Recorded {
        method,
        path: path.clone(),
        headers,
        body: String::from_utf8_lossy(&body).into_owned(),
    };
    reqs.lock().unwrap().push(rec.clone());
    let reply = if path_only(&path).ends_with("/models") {
        Reply::Json(200, models.to_string())
    } else {
        script
            .lock()
            .unwrap()
            .pop_front()
            .unwrap_or(Reply::Json(500, r#"{"error":"script exhausted"}"#.into()))
    };
    respond(&mut stream, reply, &rec);
}

fn respond(stream: &mut TcpStream, reply: Reply, rec: &Recorded) {
    match reply {
        Reply::Close => {
            let _ = stream.shutdown(std::net::Shutdown::Both);
        }
        Reply::Delay(d, r) => {
            std::thread::sleep(d);
            respond(stream, *r, rec);
        }
        Reply::Json(status, body) => write(stream, status, &[], &body),
        Reply::Hang => std::thread::sleep(Duration::from_secs(60)),
        Reply::Unsized(body) => {
            let head =
                "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nConnection: close\r\n\r\n";
            let _ = stream.write_all(head.as_bytes());
            let _ = stream.write_all(body.as_bytes());
            let _ = stream.shutdown(std::net::Shutdown::Both);
        }
        Reply::WithHeaders(status, h, body) => write(stream, status, &h, &body),
        Reply::EchoHeaders(status) => {
            let body = rec
                .headers
                .iter()
                .map(|(k, v)| format!("{k}: {v}"))
                .collect::<Vec<_>>()
                .join("\n");
            write(stream, status, &[], &body)
        }
    }
}

fn write(stream: &mut TcpStream, status: u16, headers: &[(String, String)], body: &str) {
    let mut r = format!(
        "HTTP/1.1 {status} X\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n",
        body.len()
    );
    for (k, v) in headers {
        r.push_str(&format!("{k}: {v}\r\n"));
    }
    r.push_str("\r\n");
    r.push_str(body);
    let _ = stream.write_all(r.as_bytes());
    let _ = stream.flush();
}

/// A port nothing listens on.
pub fn refused_url() -> String {
    let l = TcpListener::bind("127.0.0.1:0").unwrap();
    let port = l.local_addr().unwrap().port();
    drop(l);
    format!("http://127.0.0.1:{port}/v1")
}

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn cafe() -> obtea_scenario::Scenario {
    obtea_scenario::Scenario::from_file(repo().join("scenarios/cafe.toml")).expect("cafe scenario")
}

/// A client configuration for `url` with a fixed model and quick, bounded retries.
pub fn config(url: &str) -> obtea_llm::LlmConfig {
    let mut c = obtea_llm::LlmConfig::default();
    c.base_url = url.to_string();
    c.model = Some("fake-model".into());
    c.retries = 2;
    c.backoff = Duration::from_millis(10);
    c.timeout = Duration::from_secs(5);
    c
}

/// The real server of `OBTEA_LLM_URL` for the real-server tests (obtea-llm's and
/// obtea-intent's), set up for repeatable answers with `max_tokens`: `None` with a notice when
/// the variable is unset; a panic when `OBTEA_REQUIRE_LLM=1` but it is unset, or when the server
/// does not answer. `what` names the skipped test in the notice.
pub fn real_server_config(what: &str, max_tokens: u32) -> Option<obtea_llm::LlmConfig> {
    let url = std::env::var("OBTEA_LLM_URL")
        .ok()
        .filter(|u| !u.trim().is_empty());
    let required = std::env::var("OBTEA_REQUIRE_LLM").is_ok_and(|v| v.trim() == "1");
    let Some(url) = url else {
        if required {
            panic!("OBTEA_REQUIRE_LLM=1 but OBTEA_LLM_URL is unset: start scripts/llm-server.sh and export OBTEA_LLM_URL");
        }
        eprintln!("notice: OBTEA_LLM_URL is unset; skipping the {what} (run `scripts/llm-server.sh start` and export OBTEA_LLM_URL=$(scripts/llm-server.sh url))");
        return None;
    };
    let mut cfg = obtea_llm::LlmConfig::from_env();
    cfg.base_url = url.clone();
    cfg.temperature = 0.0;
    cfg.seed = Some(0);
    cfg.max_tokens = max_tokens;
    cfg.timeout = Duration::from_secs(120);
    cfg.retries = 1;
    let client = obtea_llm::Client::new(cfg.clone()).expect("client");
    if let Err(e) = client.model() {
        panic!("the LLM server at {url} does not answer ({e}); start it with `scripts/llm-server.sh start`");
    }
    Some(cfg)
}
