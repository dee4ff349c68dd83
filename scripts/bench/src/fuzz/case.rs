//! One fuzz case: its `pfem run` under the limits, and how it ended.

use super::{Args, Ended, Outcome};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How a case calls `pfem run` besides its scene.
pub(super) struct Call<'a> {
    /// `--out` or `--resume`.
    pub(super) flag: &'a str,
    /// The directory it names.
    pub(super) out: &'a Path,
    /// Whether `--overwrite` is passed.
    pub(super) overwrite: bool,
    /// `--parts`, when given.
    pub(super) parts: Option<usize>,
}

/// Runs `pfem run file` and classifies how it ended. A refusal is located
/// when its message names the key (or flag), the scene file or the
/// directory, and a fix; whether it left the directory as it was is
/// judged apart ([`super::dirs::judge`]).
pub(super) fn run_case(
    args: &Args,
    pfem_bin: &Path,
    file: &Path,
    call: &Call,
) -> Result<Ended, pfem::Error> {
    let out = call.out;
    let start = Instant::now();
    let mut cmd = Command::new(pfem_bin);
    cmd.arg("run")
        .arg(file)
        .arg(call.flag)
        .arg(out)
        .arg("--quiet");
    if call.overwrite {
        cmd.arg("--overwrite");
    }
    if let Some(p) = call.parts {
        cmd.arg("--parts").arg(p.to_string());
    }
    let mut child = cmd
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
    let dir_name = out.display().to_string();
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
                    && (err.contains(&file_name) || err.contains(&dir_name))
                    && err.contains("fix:")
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

/// Where the run of `file` at `--parts 3` into `out3` (which does not
/// exist) differs from the finished run in `out`: its exit, history.csv or
/// summary.json bytes. `None` when they are the same.
pub(super) fn parts_differ(
    args: &Args,
    pfem_bin: &Path,
    file: &Path,
    out: &Path,
    out3: &Path,
) -> Result<Option<String>, pfem::Error> {
    let call = Call {
        flag: "--out",
        out: out3,
        overwrite: false,
        parts: Some(3),
    };
    let ended = run_case(args, pfem_bin, file, &call)?;
    if ended.outcome != Outcome::Ran {
        return Ok(Some(format!(
            "--parts 3: {} ({})",
            ended.outcome.name(),
            ended.message
        )));
    }
    for name in ["history.csv", "summary.json"] {
        if std::fs::read(out.join(name)).ok() != std::fs::read(out3.join(name)).ok() {
            return Ok(Some(format!(
                "{name} differs between --parts 1 and --parts 3"
            )));
        }
    }
    Ok(None)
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
