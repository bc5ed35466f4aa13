//! `obtea run --world stdio` against hostile worlds: a message longer than
//! `--max-message-bytes` ends the run with exit 10 and a clear message, without reading the
//! rest of it into memory.

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Stdio};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

#[test]
fn an_overlong_world_message_is_refused_with_exit_10() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_obtea"))
        .args([
            "run",
            "scenarios/cafe.toml",
            "--goal",
            "On(Coffee,Table1)",
            "--max-message-bytes",
            "1024",
            "--world-timeout",
            "20",
        ])
        .current_dir(root())
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run obtea");
    let mut stdin = child.stdin.take().unwrap();
    // 64 KiB without a newline: the cap, not the end of the line, must end the read. The write
    // may fail once obtea has stopped reading; that is the point.
    let _ = stdin.write_all(&vec![b' '; 64 << 10]);
    drop(stdin);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(10), "{err}");
    assert!(err.contains("longer than 1024 bytes"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // The world was told why.
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.contains("\"type\":\"error\""), "{said}");
}
