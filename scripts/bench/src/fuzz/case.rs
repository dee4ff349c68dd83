//! One fuzz case: its `pfem run` under the limits, and how it ended.

use super::{Args, Ended, Outcome};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Runs `pfem run file` and classifies how it ended.
pub(super) fn run_case(
    args: &Args,
    pfem_bin: &Path,
    file: &Path,
    out: &Path,
) -> Result<Ended, pfem::Error> {
    let start = Instant::now();
    let mut child = Command::new(pfem_bin)
        .arg("run")
        .arg(file)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .arg("--overwrite")
        .arg("--memory-gib")
        .arg(args.memory_gib.to_string())
        .arg("--disk-gib")
        .arg("1")
        .env("RAYON_NUM_THREADS", "1")
        .env("RUST_BACKTRACE", "0")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|source| pfem::Error::Io {
            path: pfem_bin.to_path_buf(),
            source,
        })?;
    let pid = rustix::process::Pid::from_raw(child.id() as i32);
    let bytes = (args.address_space_gib * 1024.0 * 1024.0 * 1024.0) as u64;
    let _ = rustix::process::prlimit(
        pid,
        rustix::process::Resource::As,
        rustix::process::Rlimit {
            current: Some(bytes),
            maximum: Some(bytes),
        },
    );
    let status_file = format!("/proc/{}/status", child.id());
    let mut stderr = child.stderr.take();
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        if let Some(e) = stderr.as_mut() {
            let _ = std::io::Read::read_to_string(e, &mut s);
        }
        s
    });
    let mut peak_kib = 0;
    let mut hung = false;
    let status = loop {
        if let Ok(text) = std::fs::read_to_string(&status_file) {
            if let Some(kib) = text
                .lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<u64>().ok())
            {
                peak_kib = peak_kib.max(kib);
            }
        }
        match child.try_wait() {
            Ok(Some(status)) => break Some(status),
            Ok(None) if start.elapsed().as_secs_f64() > args.hang_s => {
                let _ = child.kill();
                let _ = child.wait();
                hung = true;
                break None;
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(_) => break None,
        }
    };
    let seconds = start.elapsed().as_secs_f64();
    let err = reader.join().unwrap_or_default();
    let exit = status.and_then(|s| s.code());
    // The error's own line: a run may print progress (adapt cycles) first.
    let first = err
        .lines()
        .find(|l| l.starts_with("error"))
        .or_else(|| err.lines().next())
        .unwrap_or_default()
        .to_string();
    let file_name = file.display().to_string();
    let outcome = if hung {
        Outcome::Hang
    } else if err.contains("panicked") || exit == Some(101) {
        Outcome::Panic
    } else {
        match exit {
            Some(0) => {
                if outputs_finite(out) {
                    Outcome::Ran
                } else {
                    Outcome::NonFinite
                }
            }
            Some(2) => {
                let key = first
                    .strip_prefix("error: ")
                    .and_then(|r| r.split(": ").next())
                    .unwrap_or_default();
                if !key.is_empty()
                    && !key.contains(' ')
                    && err.contains(&file_name)
                    && err.contains("fix:")
                    && !out.exists()
                {
                    Outcome::Refused
                } else {
                    Outcome::Unlocated
                }
            }
            Some(1) if first.contains("step ") => Outcome::StepFailed,
            Some(1) => Outcome::Unlocated,
            _ => Outcome::Abort,
        }
    };
    Ok(Ended {
        exit,
        outcome,
        seconds,
        peak_kib,
        message: first,
    })
}

/// Whether summary.json and history.csv in `out` hold only finite numbers
/// (no NaN, inf or null).
fn outputs_finite(out: &Path) -> bool {
    let Ok(summary) = std::fs::read_to_string(out.join("summary.json")) else {
        return false;
    };
    let Ok(json) = serde_json::from_str::<serde_json::Value>(&summary) else {
        return false;
    };
    fn finite(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Null => false,
            serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
            serde_json::Value::Array(a) => a.iter().all(finite),
            serde_json::Value::Object(o) => o.values().all(finite),
            _ => true,
        }
    }
    if !finite(&json) {
        return false;
    }
    match std::fs::read_to_string(out.join("history.csv")) {
        Ok(h) => h.lines().skip(1).all(|l| {
            l.split(',').all(|c| {
                let lc = c.to_ascii_lowercase();
                !(lc.contains("nan") || lc.contains("inf"))
            })
        }),
        Err(_) => true,
    }
}
