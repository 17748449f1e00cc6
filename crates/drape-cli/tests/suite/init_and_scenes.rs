//! `drape scenes` and `drape init`.

use crate::support;
use support::*;

#[test]
fn scenes_lists_every_scene_file_of_the_repository() {
    let dir = scratch("scenes-list");
    let o = drape(&dir, &["scenes"]);
    assert!(o.status.success());
    let listed: Vec<String> = stdout(&o).lines().map(|l| l.split_whitespace().next().unwrap().to_string()).collect();
    let mut files: Vec<String> = std::fs::read_dir(scenes_dir())
        .unwrap()
        .flatten()
        .filter_map(|e| e.file_name().to_str().and_then(|n| n.strip_suffix(".toml")).map(str::to_string))
        .collect();
    files.sort();
    let mut sorted = listed.clone();
    sorted.sort();
    assert_eq!(sorted, files, "every scenes/*.toml is built in, and nothing else");
    for line in stdout(&o).lines() {
        assert!(line.split_whitespace().count() > 3, "a description: {line}");
    }
}

#[test]
fn init_writes_the_builtin_scene_verbatim_and_it_runs() {
    let dir = scratch("init");
    let o = drape(&dir, &["init", "flag"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let written = std::fs::read_to_string(dir.join("flag.toml")).unwrap();
    assert_eq!(written, std::fs::read_to_string(scenes_dir().join("flag.toml")).unwrap());
    // Into a folder, and under a chosen name.
    std::fs::create_dir(dir.join("sub")).unwrap();
    assert!(drape(&dir, &["init", "hanging", "sub"]).status.success());
    assert!(dir.join("sub/hanging.toml").is_file());
    assert!(drape(&dir, &["init", "hanging", "mine.toml"]).status.success());
    let o = drape(&dir, &["run", "mine.toml", "--frames", "1", "--out", "o", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(files_under(&dir.join("o")).len(), 2);
}

#[test]
fn init_does_not_overwrite_without_force_and_refuses_unknown_names() {
    let dir = scratch("init-force");
    std::fs::write(dir.join("hanging.toml"), "mine").unwrap();
    let o = drape(&dir, &["init", "hanging"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("hanging.toml: already exists (use --force to overwrite)"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(dir.join("hanging.toml")).unwrap(), "mine");
    assert!(drape(&dir, &["init", "hanging", "--force"]).status.success());
    assert_ne!(std::fs::read_to_string(dir.join("hanging.toml")).unwrap(), "mine");
    let o = drape(&dir, &["init", "nope"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown built-in scene `nope`"));
}
