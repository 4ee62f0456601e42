//! `case-study` through the binary: it shows its stages on stderr as it goes (issue
//! 12 §6, "prints nothing for minutes"). The run is stopped once the second stage
//! has begun, so the test takes seconds, not the minutes of a full run (the full
//! run is CI's README command).

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

#[test]
fn case_study_shows_its_stages_on_stderr_while_running() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(["case-study", "--json"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("binary runs");
    let stderr = child.stderr.take().expect("stderr piped");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            if tx.send(line).is_err() {
                break;
            }
        }
    });
    let mut lines = Vec::new();
    // Stage 1 (the field campaign) takes about a second; 120 s leaves room for a
    // loaded machine. Nothing printed in that time is the defect itself.
    while let Ok(line) = rx.recv_timeout(Duration::from_secs(120)) {
        let second = line.contains("[2/5]");
        lines.push(line);
        if second {
            break;
        }
    }
    let _ = child.kill();
    let _ = child.wait();
    let text = lines.join("\n");
    assert!(
        lines
            .first()
            .is_some_and(|l| l.contains("[1/5]") && l.contains("field")),
        "first stderr line announces stage 1, got:\n{text}"
    );
    assert!(
        text.contains("[2/5]") && text.contains("stage 1 took"),
        "stage 2 and the time of stage 1 on stderr, got:\n{text}"
    );
}

#[test]
fn case_study_help_documents_quiet_and_the_report() {
    // Running with --quiet would take the whole study's minutes; the help shows the
    // flag and what --out writes.
    let out = Command::new(env!("CARGO_BIN_EXE_corrugation"))
        .args(["case-study", "--help"])
        .output()
        .expect("binary runs");
    let help = String::from_utf8_lossy(&out.stdout);
    assert!(
        help.contains("--quiet") && help.contains("report.html"),
        "{help}"
    );
}
