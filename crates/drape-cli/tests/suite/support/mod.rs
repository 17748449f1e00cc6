//! Helpers of the command-line tests: run the built `drape` binary in a
//! fresh scratch folder and look at what it left there.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh, empty folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("drape-cli").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `drape ARGS` in `dir`, with stderr not a terminal.
pub fn drape(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_drape")).args(args).current_dir(dir).output().expect("the drape binary runs")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The repository's `scenes/` folder.
pub fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

/// Everything under `dir`, as sorted relative paths.
pub fn files_under(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    fn walk(base: &Path, d: &Path, out: &mut Vec<String>) {
        let Ok(entries) = std::fs::read_dir(d) else { return };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(base, &p, out);
            }
            out.push(p.strip_prefix(base).unwrap().display().to_string());
        }
    }
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// A scene that is a copy of `hanging` with `edit` applied to its text.
pub fn edited_hanging(edit: impl Fn(&str) -> String) -> String {
    let text = std::fs::read_to_string(scenes_dir().join("hanging.toml")).unwrap();
    let out = edit(&text);
    assert_ne!(out, text, "the edit changed the scene");
    out
}

/// Starts `drape ARGS` in `dir` without waiting for it.
pub fn spawn_drape(dir: &Path, args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_drape"))
        .args(args)
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the drape binary starts")
}

/// Waits until `path` exists (polling every 5 ms), at most `seconds`.
pub fn wait_for(path: &Path, seconds: u64) -> bool {
    let end = std::time::Instant::now() + std::time::Duration::from_secs(seconds);
    while std::time::Instant::now() < end {
        if path.exists() {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    path.exists()
}

/// Asserts that frames 0..=last of `ext` are byte-for-byte the same in both folders.
pub fn assert_same_frames(a: &Path, b: &Path, last: usize, ext: &str) {
    for k in 0..=last {
        let name = format!("frame_{k:04}.{ext}");
        let (x, y) = (std::fs::read(a.join(&name)), std::fs::read(b.join(&name)));
        let (x, y) = (x.unwrap_or_else(|e| panic!("{}: {e}", a.join(&name).display())), y.unwrap_or_else(|e| panic!("{}: {e}", b.join(&name).display())));
        assert!(x == y, "{name} differs between {} and {}", a.display(), b.display());
    }
}
