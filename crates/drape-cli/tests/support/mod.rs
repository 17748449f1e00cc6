//! Helpers of the command-line tests: run the built `drape` binary in a
//! fresh scratch folder and look at what it left there.
#![allow(dead_code)]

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
