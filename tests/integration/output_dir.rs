//! The output directory is the user's: a fresh run refuses a directory that
//! holds another run or files that are not pfem's unless `--overwrite` is
//! given, two runs never share a directory (the second names the holder of
//! the lock), a resume never cuts a run short, and an `--out` that is a
//! file or a `--resume` that does not exist is a usage error naming the
//! flag. Every refusal exits 2 and leaves every file as it was (compared
//! byte for byte).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const SCENE: &str = "tests/scenes/column_tiny.toml";

fn pfem(args: &[&str], scene: &Path, dir_flag: &str, dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pfem"))
        .arg("run")
        .arg(scene)
        .arg(dir_flag)
        .arg(dir)
        .arg("--quiet")
        .args(args)
        .output()
        .unwrap()
}

/// Every file under `dir` (one level) and its bytes.
fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect()
}

/// Exit 2, the flag and `why` in the message, no panic.
fn assert_refused(o: &Output, flag: &str, why: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "exit {:?}\n{err}", o.status);
    assert!(err.contains(flag) && err.contains(why), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// A short copy of the tiny column (`steps` steps) beside the outputs.
fn scene_with_steps(steps: usize, dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(SCENE).unwrap();
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join(format!("column_tiny_{steps}.toml"));
    std::fs::write(
        &path,
        text.replace("steps = 40\n", &format!("steps = {steps}\n")),
    )
    .unwrap();
    path
}

#[test]
fn a_fresh_run_into_another_runs_directory_is_refused_untouched() {
    let root = crate::common::fresh_dir("output_dir", "another_run");
    let scene = scene_with_steps(10, &root);
    let dir = root.join("run");
    assert!(pfem(&[], &scene, "--out", &dir).status.success());
    // A user's file beside the run's.
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    let before = snapshot(&dir);
    assert!(before.contains_key("summary.json") && before.contains_key("history.csv"));
    let o = pfem(&[], &scene, "--out", &dir);
    assert_refused(&o, "--out", "holds the files of another run");
    assert_eq!(
        snapshot(&dir),
        before,
        "a refused run changed the directory"
    );
    // --overwrite replaces the run and keeps the user's file.
    assert!(pfem(&["--overwrite"], &scene, "--out", &dir)
        .status
        .success());
    assert_eq!(std::fs::read(dir.join("notes.txt")).unwrap(), b"mine");
    assert_eq!(
        std::fs::read(dir.join("summary.json")).unwrap(),
        before["summary.json"]
    );
}

#[test]
fn a_fresh_run_into_a_directory_of_other_files_is_refused_untouched() {
    let root = crate::common::fresh_dir("output_dir", "other_files");
    let scene = scene_with_steps(2, &root);
    let dir = root.join("mine");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("thesis.tex"), "chapter 1").unwrap();
    let before = snapshot(&dir);
    let o = pfem(&[], &scene, "--out", &dir);
    assert_refused(&o, "--out", "not pfem's");
    assert_eq!(snapshot(&dir), before);
    // An empty directory is fine.
    let empty = root.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    assert!(pfem(&[], &scene, "--out", &empty).status.success());
}

#[test]
fn a_second_run_into_a_directory_in_use_is_refused_naming_the_holder() {
    let root = crate::common::fresh_dir("output_dir", "concurrent");
    let scene = scene_with_steps(40, &root);
    let (a, reference) = (root.join("a"), root.join("reference"));
    let first = Command::new(env!("CARGO_BIN_EXE_pfem"))
        .arg("run")
        .arg(&scene)
        .arg("--out")
        .arg(&a)
        .arg("--quiet")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !a.join("history.csv").exists() {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "first run wrote nothing"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    // Paused, the first run certainly holds its lock while the second tries.
    let pid = rustix::process::Pid::from_child(&first);
    rustix::process::kill_process(pid, rustix::process::Signal::STOP).unwrap();
    let second = pfem(&["--overwrite"], &scene, "--out", &a);
    rustix::process::kill_process(pid, rustix::process::Signal::CONT).unwrap();
    assert_refused(
        &second,
        "--out",
        &format!("is in use by another pfem run (pid {})", first.id()),
    );
    let done = first.wait_with_output().unwrap();
    assert!(
        done.status.success(),
        "{}",
        String::from_utf8_lossy(&done.stderr)
    );
    // The first run's files are those of a run alone.
    assert!(pfem(&[], &scene, "--out", &reference).status.success());
    for f in ["summary.json", "series.pvd", "particles_00040.vtu"] {
        crate::common::assert_same_bytes(&reference.join(f), &a.join(f));
    }
    crate::common::assert_history_equal(&reference, &a);
}

#[test]
fn a_resume_with_fewer_steps_than_recorded_is_refused_untouched() {
    let root = crate::common::fresh_dir("output_dir", "short_resume");
    let dir = root.join("run");
    let long = scene_with_steps(40, &root);
    assert!(pfem(&[], &long, "--out", &dir).status.success());
    let before = snapshot(&dir);
    // The last checkpoint is at step 30 (every 10, the last step's is not
    // kept), so 35 steps reach it but are fewer than the 40 recorded.
    let short = scene_with_steps(35, &root);
    let o = pfem(&[], &short, "--resume", &dir);
    assert_refused(&o, "--resume", "already recorded 40 steps");
    assert!(String::from_utf8_lossy(&o.stderr).contains("time.steps to 40"));
    assert_eq!(snapshot(&dir), before);
}

#[test]
fn an_out_that_is_a_file_or_a_missing_resume_is_a_usage_error() {
    let root = crate::common::fresh_dir("output_dir", "paths");
    let scene = scene_with_steps(2, &root);
    let file = root.join("a_file");
    std::fs::write(&file, "x").unwrap();
    assert_refused(&pfem(&[], &scene, "--out", &file), "--out", "is a file");
    assert_eq!(std::fs::read(&file).unwrap(), b"x");
    let missing = root.join("no_such_run");
    assert_refused(
        &pfem(&[], &scene, "--resume", &missing),
        "--resume",
        "does not exist",
    );
    assert!(!missing.exists());
}
