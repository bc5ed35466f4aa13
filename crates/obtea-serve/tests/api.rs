//! The API over real HTTP: a server on 127.0.0.1 (ephemeral port) with the repository's café
//! scenario, and reqwest as the client. After every hostile request the server must still
//! answer a plan.

use obtea_scenario::Scenario;
use obtea_serve::{App, ServeConfig};
use reqwest::{Client, StatusCode};
use serde_json::{json, Value};
use std::time::{Duration, Instant};

fn scenario(file: &str) -> Scenario {
    let path = format!("{}/../../scenarios/{file}", env!("CARGO_MANIFEST_DIR"));
    Scenario::from_toml(&path, &std::fs::read_to_string(&path).unwrap()).unwrap()
}

/// A server on a free port; returns its base URL.
async fn start(config: ServeConfig) -> String {
    let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.unwrap();
    let addr = listener.local_addr().unwrap();
    let app = App::new(vec![scenario("cafe.toml")], config);
    tokio::spawn(obtea_serve::serve(listener, app));
    format!("http://{addr}")
}

async fn post(c: &Client, base: &str, path: &str, body: Value) -> (StatusCode, Value) {
    let r = c
        .post(format!("{base}{path}"))
        .json(&body)
        .send()
        .await
        .unwrap();
    let status = r.status();
    (status, r.json().await.unwrap())
}

async fn get(c: &Client, base: &str, path: &str) -> Value {
    let r = c.get(format!("{base}{path}")).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::OK);
    r.json().await.unwrap()
}

/// The server still plans the café goal at its optimal cost.
async fn still_serving(c: &Client, base: &str) {
    let (s, v) = post(
        c,
        base,
        "/api/plan",
        json!({"scenario": "cafe", "goal": "On(Coffee,Table1)"}),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["cost"], 57);
}

fn action_names(node: &Value, out: &mut Vec<String>) {
    if node["type"] == "action" {
        out.push(node["name"].as_str().unwrap().to_string());
    }
    for c in node["children"].as_array().into_iter().flatten() {
        action_names(c, out);
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn plan_interpret_and_the_catalog_answer_what_the_cli_answers() {
    let base = start(ServeConfig::default()).await;
    let c = Client::new();
    let (s, v) = post(
        &c,
        &base,
        "/api/plan",
        json!({"scenario": "cafe", "goal": "On(Coffee,Table1)"}),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(v["cost"], 57);
    let mut acts = Vec::new();
    action_names(&v["tree"], &mut acts);
    for a in ["Make(Coffee)", "PickUp(Coffee)", "PutDown(Coffee,Table1)"] {
        assert!(acts.iter().any(|x| x == a), "{a} not in {acts:?}");
    }
    let (s, v) = post(
        &c,
        &base,
        "/api/interpret",
        json!({"scenario": "cafe", "instruction": "Please bring a coffee to table 3."}),
    )
    .await;
    assert_eq!(s, StatusCode::OK);
    assert_eq!(v["goal"], "On(Coffee,Table3)");
    assert_eq!(v["dnf"], json!([["On(Coffee,Table3)"]]));
    let cat = get(&c, &base, "/api/scenarios").await;
    assert_eq!(cat["scenarios"][0]["name"], "cafe");
    assert_eq!(cat["scenarios"][0]["counts"]["actions"], 174);
    let doc = get(&c, &base, "/api/openapi.json").await;
    for p in [
        "/api/scenarios",
        "/api/interpret",
        "/api/plan",
        "/api/simulate",
        "/api/export",
    ] {
        assert!(doc["paths"][p].is_object(), "{p} undocumented");
    }
    let page = c.get(&base).send().await.unwrap().text().await.unwrap();
    assert!(page.contains("<svg id=\"tree\""));
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_answer_continues_a_clarification() {
    let base = start(ServeConfig::default()).await;
    let c = Client::new();
    let ask = json!({"scenario": "cafe", "instruction": "Bring a coffee to the table."});
    let (s, v) = post(&c, &base, "/api/interpret", ask.clone()).await;
    assert_eq!(s, StatusCode::OK);
    let options = v["clarification"]["options"].as_array().unwrap().clone();
    assert!(options.contains(&json!("Table2")), "{v}");
    let mut by_text = ask.clone();
    by_text["answer"] = json!("Table2");
    let (s, v) = post(&c, &base, "/api/interpret", by_text).await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(v["goal"], "On(Coffee,Table2)", "{v}");
    let k = options.iter().position(|o| o == "Table1").unwrap() + 1;
    let mut by_number = ask.clone();
    by_number["answer"] = json!(k.to_string());
    let (_, v) = post(&c, &base, "/api/interpret", by_number).await;
    assert_eq!(v["goal"], "On(Coffee,Table1)", "{v}");
    let mut wrong = ask;
    wrong["answer"] = json!("the moon");
    let (s, v) = post(&c, &base, "/api/interpret", wrong).await;
    assert_eq!(s, StatusCode::BAD_REQUEST);
    assert_eq!(v["span"]["field"], "answer");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn bad_requests_are_located_4xx_and_the_server_goes_on() {
    let base = start(ServeConfig::default()).await;
    let c = Client::new();
    // Malformed JSON: located.
    let r = c
        .post(format!("{base}/api/plan"))
        .header("content-type", "application/json")
        .body("{\"scenario\": \"cafe\",\n \"goal\": }")
        .send()
        .await
        .unwrap();
    assert_eq!(r.status(), StatusCode::BAD_REQUEST);
    let v: Value = r.json().await.unwrap();
    assert_eq!(v["kind"], "invalid_json");
    assert_eq!(v["span"]["line"], 2);
    still_serving(&c, &base).await;
    // A 20 MB body. Sent over a plain socket that stops writing once it has sent more than the
    // server takes and then reads: a client still writing when the server has answered and
    // closed gets a reset, so an HTTP client would make this test racy.
    let answer = tokio::task::spawn_blocking({
        let addr = base.trim_start_matches("http://").to_string();
        move || oversized_body(&addr, 20 << 20, 2 << 20)
    })
    .await
    .unwrap();
    assert!(answer.starts_with("HTTP/1.1 413"), "{answer}");
    assert!(answer.contains("\"limit\":\"max_body_bytes\""), "{answer}");
    // The message names the limit and its value as the other limits' messages do.
    assert!(
        answer.contains("over the server's limit 1048576 bytes (max_body_bytes)"),
        "{answer}"
    );
    still_serving(&c, &base).await;
    // An unknown object: the CLI's located report, and its span in the goal.
    let (s, v) = post(
        &c,
        &base,
        "/api/plan",
        json!({"scenario": "cafe", "goal": "On(Coffee,Table1) & On(Unicorn,Table2)"}),
    )
    .await;
    assert_eq!(s, StatusCode::BAD_REQUEST);
    assert_eq!(v["kind"], "invalid_goal");
    let msg = v["error"].as_str().unwrap();
    assert!(
        msg.contains("goal:1:24:") && msg.contains("Unicorn"),
        "{msg}"
    );
    assert_eq!(v["span"]["start"], 23);
    still_serving(&c, &base).await;
    // Hostile names: control characters and markup echoed escaped, never raw.
    let hostile = "caf\u{1b}[2J<script>alert(1)</script>\0".repeat(50);
    let (s, v) = post(
        &c,
        &base,
        "/api/plan",
        json!({"scenario": hostile, "goal": "x"}),
    )
    .await;
    assert_eq!(s, StatusCode::NOT_FOUND);
    assert_eq!(v["kind"], "unknown_scenario");
    assert!(!v["error"].as_str().unwrap().chars().any(char::is_control));
    let (s, v) = post(
        &c,
        &base,
        "/api/plan",
        json!({"scenario": "cafe", "goal": format!("On(Coffee,{hostile})")}),
    )
    .await;
    assert_eq!(s, StatusCode::BAD_REQUEST, "{v}");
    assert!(!v["error"].as_str().unwrap().contains('\u{1b}'));
    let (s, v) = post(
        &c,
        &base,
        "/api/simulate",
        json!({"scenario": "cafe", "goal": "On(Coffee,Table1)", "state": ["Holding(Nothing)", "Bogus(\u{7})"]}),
    )
    .await;
    assert_eq!(s, StatusCode::BAD_REQUEST);
    assert_eq!(v["span"]["field"], "state[1]");
    // Wrong shapes and fields, an unknown endpoint.
    let (s, v) = post(&c, &base, "/api/plan", json!({"scenario": "cafe"})).await;
    assert_eq!(
        (s, v["kind"].as_str()),
        (StatusCode::BAD_REQUEST, Some("invalid_json"))
    );
    let (s, v) = post(
        &c,
        &base,
        "/api/plan",
        json!({"scenario": "cafe", "goal": "On(Coffee,Table1)", "planner": "magic"}),
    )
    .await;
    assert_eq!(
        (s, v["span"]["field"].as_str()),
        (StatusCode::BAD_REQUEST, Some("planner"))
    );
    let r = c.get(format!("{base}/api/nothing")).send().await.unwrap();
    assert_eq!(r.status(), StatusCode::NOT_FOUND);
    assert_eq!(r.json::<Value>().await.unwrap()["kind"], "not_found");
    still_serving(&c, &base).await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn limits_are_answered_with_their_names() {
    let config = ServeConfig {
        max_expanded: 3,
        ..ServeConfig::default()
    };
    let base = start(config).await;
    let c = Client::new();
    let (s, v) = post(
        &c,
        &base,
        "/api/plan",
        json!({"scenario": "cafe", "goal": "On(Coffee,Table1) & On(Water,Table2) & ~Active(AC)"}),
    )
    .await;
    assert_eq!(s, StatusCode::UNPROCESSABLE_ENTITY, "{v}");
    assert_eq!(
        (v["kind"].as_str(), v["limit"].as_str()),
        (Some("limit"), Some("max_expanded"))
    );
    let (s, v) = post(
        &c,
        &base,
        "/api/simulate",
        json!({"scenario": "cafe", "goal": "On(Coffee,Table1)", "steps": 1_000_000}),
    )
    .await;
    assert_eq!(
        (s, v["limit"].as_str()),
        (StatusCode::UNPROCESSABLE_ENTITY, Some("max_steps"))
    );
}

#[tokio::test(flavor = "multi_thread", worker_threads = 4)]
async fn a_hundred_concurrent_plans_are_all_answered_within_the_bounds() {
    let config = ServeConfig {
        workers: 2,
        max_queued: 8,
        ..ServeConfig::default()
    };
    let base = start(config).await;
    let c = Client::new();
    let goals = [
        "On(Coffee,Table1)",
        "On(Dessert,Table3) & On(Yogurt,Table3)",
        "On(Water,Table2) & ~Active(AC) & Closed(Curtain)",
    ];
    let t0 = Instant::now();
    let requests = (0..100).map(|i| {
        let (c, base) = (c.clone(), base.clone());
        let goal = goals[i % goals.len()];
        tokio::spawn(async move {
            post(
                &c,
                &base,
                "/api/plan",
                json!({"scenario": "cafe", "goal": goal}),
            )
            .await
        })
    });
    let answers = futures_join(requests.collect()).await;
    let ok = answers.iter().filter(|(s, _)| *s == StatusCode::OK).count();
    for (s, v) in &answers {
        match *s {
            StatusCode::OK => assert!(v["cost"].as_u64().unwrap() > 0),
            StatusCode::SERVICE_UNAVAILABLE => assert_eq!(v["limit"], "concurrent_plans"),
            other => panic!("{other}: {v}"),
        }
    }
    assert!(ok >= 10, "only {ok} of 100 planned");
    // Bounded in time: every request has its answer long before the server's plan timeout.
    assert!(t0.elapsed() < Duration::from_secs(60));
    still_serving(&c, &base).await;
}

/// Announces a body of `declared` bytes, sends `sent` of them, and returns the server's answer.
fn oversized_body(addr: &str, declared: usize, sent: usize) -> String {
    use std::io::{Read, Write};
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    let head = format!(
        "POST /api/plan HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {declared}\r\n\r\n"
    );
    s.write_all(head.as_bytes()).unwrap();
    // The server may answer and close before all of it is written: that is fine.
    let _ = s.write_all(&vec![b' '; sent]);
    let mut answer = Vec::new();
    let _ = s.read_to_end(&mut answer);
    String::from_utf8_lossy(&answer).into_owned()
}

async fn futures_join<T>(handles: Vec<tokio::task::JoinHandle<T>>) -> Vec<T> {
    let mut out = Vec::new();
    for h in handles {
        out.push(h.await.unwrap());
    }
    out
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn simulation_steps_recover_from_a_changed_world_and_replan_where_nothing_holds() {
    let base = start(ServeConfig::default()).await;
    let c = Client::new();
    let goal = "On(Coffee,Table1)";
    let (s, v) = post(
        &c,
        &base,
        "/api/simulate",
        json!({"scenario": "cafe", "goal": goal, "steps": 50}),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert_eq!(
        (v["outcome"].as_str(), v["cost"].as_u64()),
        (Some("success"), Some(57))
    );
    let ticks = v["ticks"].as_array().unwrap();
    let actions: Vec<&str> = ticks.iter().filter_map(|t| t["action"].as_str()).collect();
    assert_eq!(actions[0], "Make(Coffee)");
    assert_eq!(ticks[0]["path"][0], json!({"node": 0, "status": "Running"}));
    let tree = v["tree"].clone();
    // The coffee is made; someone takes it away (the world changed): the same tree makes a
    // new one — its reactivity, no replan.
    let mut state: Vec<Value> = ticks[0]["state"].as_array().unwrap().clone();
    assert!(state.contains(&json!("Exists(Coffee)")));
    state.retain(|a| a != "Exists(Coffee)");
    let (_, v) = post(
        &c,
        &base,
        "/api/simulate",
        json!({"scenario": "cafe", "goal": goal, "tree": tree, "state": state, "steps": 1}),
    )
    .await;
    assert_eq!(v["ticks"][0]["action"], "Make(Coffee)", "{v}");
    assert!(v["ticks"][0].get("replanned").is_none());
    // A tree for another goal: nothing in it covers ours once its own goal holds; replanned.
    let (_, other) = post(
        &c,
        &base,
        "/api/plan",
        json!({"scenario": "cafe", "goal": "Active(AC)"}),
    )
    .await;
    let (_, v) = post(
        &c,
        &base,
        "/api/simulate",
        json!({"scenario": "cafe", "goal": goal, "tree": other["tree"], "steps": 50}),
    )
    .await;
    assert_eq!(v["outcome"], "success", "{v}");
    let ticks = v["ticks"].as_array().unwrap();
    assert!(ticks.iter().any(|t| t.get("replanned").is_some()), "{v}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn exports_name_their_files() {
    let base = start(ServeConfig::default()).await;
    let c = Client::new();
    let (s, v) = post(
        &c,
        &base,
        "/api/export",
        json!({"scenario": "cafe", "goal": "On(Coffee,Table1)", "format": "btcpp"}),
    )
    .await;
    assert_eq!(s, StatusCode::OK, "{v}");
    assert!(v["files"][0]["text"]
        .as_str()
        .unwrap()
        .contains("PickUp_Coffee"));
    let (_, v) = post(
        &c,
        &base,
        "/api/export",
        json!({"scenario": "cafe", "goal": "On(Coffee,Table1)", "format": "pddl"}),
    )
    .await;
    let files = v["files"].as_array().unwrap();
    assert_eq!(files.len(), 2);
    assert!(files[0]["text"]
        .as_str()
        .unwrap()
        .contains("(define (domain"));
    let (s, _) = post(
        &c,
        &base,
        "/api/export",
        json!({"scenario": "cafe", "goal": "On(Coffee,Table1)", "format": "gif"}),
    )
    .await;
    assert_eq!(s, StatusCode::BAD_REQUEST);
}

/// Connects, sends `parts` one after the other `gap` apart (stopping when the server has
/// closed), then reads to the end; returns (the answer, seconds from connecting until the
/// server closed the connection).
fn slow_client(addr: &str, parts: &[&str], gap: Duration) -> (String, f64) {
    use std::io::{Read, Write};
    let t0 = Instant::now();
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    for (i, p) in parts.iter().enumerate() {
        if i > 0 {
            std::thread::sleep(gap);
        }
        if s.write_all(p.as_bytes()).is_err() {
            break;
        }
    }
    let mut answer = Vec::new();
    let _ = s.read_to_end(&mut answer);
    (
        String::from_utf8_lossy(&answer).into_owned(),
        t0.elapsed().as_secs_f64(),
    )
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_slow_client_is_cut_off_at_the_read_timeout() {
    let timeout = Duration::from_millis(800);
    let base = start(ServeConfig {
        read_timeout: timeout,
        ..ServeConfig::default()
    })
    .await;
    let addr = base.trim_start_matches("http://").to_string();
    let c = Client::new();
    let bound = timeout.as_secs_f64() + 0.5;
    let run = |parts: Vec<String>, gap_ms: u64| {
        let addr = addr.clone();
        tokio::task::spawn_blocking(move || {
            let refs: Vec<&str> = parts.iter().map(String::as_str).collect();
            slow_client(&addr, &refs, Duration::from_millis(gap_ms))
        })
    };
    // Headers one byte every 300 ms (the request line alone would take 6 s): closed at the
    // timeout, counted from the connection's opening, never answered.
    let head = format!("POST /api/plan HTTP/1.1\r\nHost: {addr}\r\n\r\n");
    let bytes: Vec<String> = head.chars().map(String::from).collect();
    // A connection that sends nothing, and a body that stalls 11 bytes into its 100.
    let body_head = format!(
        "POST /api/plan HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{{\"scenario\""
    );
    let (slow_head, idle, slow_body) = (
        run(bytes, 300),
        run(vec![String::new()], 0),
        run(vec![body_head], 0),
    );
    // Meanwhile the server answers others.
    still_serving(&c, &base).await;
    for (what, h) in [("slow headers", slow_head), ("idle", idle)] {
        let (answer, secs) = h.await.unwrap();
        assert!(!answer.contains("200 OK"), "{what}: {answer}");
        assert!(
            secs >= timeout.as_secs_f64() * 0.9 && secs <= bound,
            "{what}: closed after {secs:.2} s (timeout {timeout:?})"
        );
    }
    let (answer, secs) = slow_body.await.unwrap();
    assert!(answer.starts_with("HTTP/1.1 408"), "{answer}");
    assert!(answer.contains("\"limit\":\"read_timeout\""), "{answer}");
    assert!(secs <= bound, "slow body: answered after {secs:.2} s");
    still_serving(&c, &base).await;
}
