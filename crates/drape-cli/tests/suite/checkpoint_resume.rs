//! `drape run --checkpoint-every N` and `drape resume DIR`: a run of 100
//! frames straight and one of 50 frames resumed for 50 more write the same
//! bytes; corrupt, truncated, foreign and other-version checkpoints are
//! refused with one clear line.

use crate::support;
use drape_io::checkpoint::{CHECKPOINT_FILE_NAME, Checkpoint, Fnv, MAGIC};
use support::*;

/// Colliders, marbles (back-up), a keyframed pin and a moving ball: every
/// part of a step whose state could hide outside `State`.
const BUSY: &str = r#"
description = "resume test: collider, marbles, moving pin"
[simulation]
fps = 30
substeps = 40
[[cloth]]
grid = { width = 0.8, height = 0.8, nx = 12, ny = 12, origin = [-0.4, 0.6, 0.4] }
[[cloth.pin]]
corners = ["i0j0"]
keyframes = [{ time = 0 }, { time = 2, translation = [0.3, 0.2, 0], rotation = [0, 40, 0] }]
[[collider]]
shape = "sphere"
radius = 0.25
velocity = [0.05, 0, 0]
response = "friction"
mu = 0.4
[[collider]]
shape = "plane"
[self_collision]
"#;

/// A mesh cloth (its OBJ stored in the checkpoint) written as GLB, with RK4.
const MESH_GLB: &str = "[simulation]\nintegrator = \"rk4\"\nsubsteps = 30\n[[cloth]]\nmesh = \"sheet.obj\"\n[[cloth.pin]]\nvertices = [0]\n[output]\nformat = \"glb\"\n";

fn sheet_obj() -> String {
    let n = 6;
    let mut s = String::new();
    for j in 0..n {
        for i in 0..n {
            s += &format!("v {} 1 {}\n", i as f32 * 0.1, -(j as f32) * 0.1);
        }
    }
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let a = j * n + i + 1;
            s += &format!("f {} {} {}\nf {} {} {}\n", a, a + 1, a + n + 1, a, a + n + 1, a + n);
        }
    }
    s
}

fn ok(o: &std::process::Output) {
    assert!(o.status.success(), "exit {:?}: {}", o.status.code(), stderr(o));
}

#[test]
fn fifty_frames_and_a_resume_for_fifty_equal_a_hundred_straight() {
    let dir = scratch("resume-100");
    std::fs::write(dir.join("busy.toml"), BUSY).unwrap();
    ok(&drape(&dir, &["run", "busy.toml", "--frames", "100", "--out", "straight", "-q"]));
    ok(&drape(&dir, &["run", "busy.toml", "--frames", "50", "--checkpoint-every", "20", "--out", "split", "-q"]));
    // After a finished run with checkpoints, the last one is at its last frame.
    let c = Checkpoint::read(&std::fs::read(dir.join("split").join(CHECKPOINT_FILE_NAME)).unwrap()).unwrap();
    assert_eq!((c.frame, c.run.frames, c.run.checkpoint_every), (50, 50, 20));
    assert!(!dir.join("split/frame_0051.obj").exists());
    let o = drape(&dir, &["resume", "split", "--frames", "100"]);
    ok(&o);
    assert!(stdout(&o).contains("busy: 50 frames, resumed at frame 50, "), "{}", stdout(&o));
    assert_same_frames(&dir.join("straight"), &dir.join("split"), 100, "obj");
    let c = Checkpoint::read(&std::fs::read(dir.join("split").join(CHECKPOINT_FILE_NAME)).unwrap()).unwrap();
    assert_eq!(c.frame, 100);
    // The run is complete: resuming again is refused, extending it is not.
    let o = drape(&dir, &["resume", "split"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("the run is complete (frame 100 of 100); pass --frames N to extend it"), "{}", stderr(&o));
    let o = drape(&dir, &["resume", "split", "--frames", "90"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    // A new run into a folder with a checkpoint must be asked for.
    let o = drape(&dir, &["run", "busy.toml", "--frames", "2", "--out", "split"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("holds the checkpoint of an earlier run: continue it with `drape resume split`"), "{}", stderr(&o));
}

/// The summary's maxima (strain, contacts, marble overlaps,
/// self-intersections and their frame) after a resume cover the whole run:
/// the checkpoint carries them. From a version-1 checkpoint, which does not,
/// the summary says they cover only the resumed frames.
#[test]
fn a_resumed_runs_summary_covers_every_frame() {
    let dir = scratch("resume-summary");
    std::fs::write(dir.join("busy.toml"), BUSY).unwrap();
    let maxima = |o: &std::process::Output| -> Vec<String> {
        stdout(o).lines().filter(|l| l.starts_with("max strain") || l.starts_with("contacts:") || l.starts_with("marbles:") || l.starts_with("self-intersecting")).map(str::to_string).collect()
    };
    let straight = drape(&dir, &["run", "busy.toml", "--frames", "60", "--check-intersections", "--out", "straight"]);
    ok(&straight);
    let want = maxima(&straight);
    assert_eq!(want.len(), 4, "{}", stdout(&straight));
    ok(&drape(&dir, &["run", "busy.toml", "--frames", "30", "--check-intersections", "--checkpoint-every", "30", "--out", "split", "-q"]));
    let checkpoint = dir.join("split").join(CHECKPOINT_FILE_NAME);
    let old = std::fs::read(&checkpoint).unwrap();
    let o = drape(&dir, &["resume", "split", "--frames", "60"]);
    ok(&o);
    assert!(stdout(&o).contains("maxima below over all frames 0..=60"), "{}", stdout(&o));
    assert_eq!(maxima(&o), want, "resumed:\n{}\nstraight:\n{}", stdout(&o), stdout(&straight));
    // The same checkpoint as drape wrote it before run totals existed.
    let mut c = Checkpoint::read(&old).unwrap();
    assert!(c.totals.is_some());
    c.totals = None;
    let mut v1 = Vec::new();
    c.write(&mut v1).unwrap();
    assert_eq!(u32::from_le_bytes(v1[8..12].try_into().unwrap()), 1);
    std::fs::write(&checkpoint, v1).unwrap();
    let o = drape(&dir, &["resume", "split", "--frames", "60"]);
    ok(&o);
    assert!(stdout(&o).contains("maxima below over frames 30..=60 only: the run was resumed from a checkpoint of a drape that did not keep them"), "{}", stdout(&o));
    assert_same_frames(&dir.join("straight"), &dir.join("split"), 60, "obj");
    // As a version-2 file: the maxima, but not the figures added in version 3 (the 89 bytes at the end).
    let payload = &old[20..old.len() - 8 - 89];
    let mut v2 = MAGIC.to_vec();
    v2.extend_from_slice(&2u32.to_le_bytes());
    v2.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    v2.extend_from_slice(payload);
    let mut h = Fnv::new();
    h.write(payload);
    v2.extend_from_slice(&h.finish().to_le_bytes());
    std::fs::write(&checkpoint, v2).unwrap();
    let o = drape(&dir, &["resume", "split", "--frames", "60"]);
    ok(&o);
    let line = "maxima below over all frames 0..=60, the solve, guaranteed-contact and collider-crossing figures over frames 30..=60 only: the run was resumed from a checkpoint of a drape that did not keep them";
    assert!(stdout(&o).contains(line), "{}", stdout(&o));
    assert_eq!(maxima(&o), want, "resumed from version 2:\n{}\nstraight:\n{}", stdout(&o), stdout(&straight));
}

/// The solve, guaranteed-contact and collider-crossing lines of a resumed
/// run's summary are those of the straight run too, the first unmet
/// condition included, and so are its frames: a held vertex in a rising
/// ball's way (explicit), and the thin board (backward Euler).
#[test]
fn a_resumed_runs_contact_and_solve_figures_cover_every_frame() {
    let dir = scratch("resume-contact");
    let lines = |o: &std::process::Output| -> Vec<String> {
        stdout(o).lines().filter(|l| ["linear solve:", "guaranteed contact:", "cloth edges inside colliders"].iter().any(|p| l.starts_with(p))).map(str::to_string).collect()
    };
    let held = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/scenes/held_vertex_in_a_rising_ball.toml");
    for (scene, name, count) in [(held.to_str().unwrap(), "held", 2), ("thin-board", "board", 3)] {
        let straight = drape(&dir, &["run", scene, "--frames", "4", "--check-intersections", "--out", &format!("{name}-straight")]);
        ok(&straight);
        let want = lines(&straight);
        assert_eq!(want.len(), count, "{}", stdout(&straight));
        ok(&drape(&dir, &["run", scene, "--frames", "3", "--check-intersections", "--checkpoint-every", "3", "--out", &format!("{name}-split"), "-q"]));
        let o = drape(&dir, &["resume", &format!("{name}-split"), "--frames", "4"]);
        ok(&o);
        assert_eq!(lines(&o), want, "resumed:\n{}\nstraight:\n{}", stdout(&o), stdout(&straight));
        // And the same frames: the implicit step's resting contacts come from the state alone.
        assert_same_frames(&dir.join(format!("{name}-straight")), &dir.join(format!("{name}-split")), 4, "obj");
    }
}

#[test]
fn a_glb_of_a_mesh_cloth_resumes_to_the_same_bytes_without_its_files() {
    let dir = scratch("resume-glb");
    std::fs::write(dir.join("m.toml"), MESH_GLB).unwrap();
    std::fs::write(dir.join("sheet.obj"), sheet_obj()).unwrap();
    ok(&drape(&dir, &["run", "m.toml", "--frames", "12", "--out", "straight", "-q"]));
    ok(&drape(&dir, &["run", "m.toml", "--frames", "5", "--checkpoint-every", "5", "--out", "split", "-q"]));
    // Resume needs nothing but the checkpoint: the scene and its mesh are gone.
    std::fs::remove_file(dir.join("m.toml")).unwrap();
    std::fs::remove_file(dir.join("sheet.obj")).unwrap();
    ok(&drape(&dir, &["resume", "split", "--frames", "12", "-q"]));
    let (a, b) = (std::fs::read(dir.join("straight/animation.glb")).unwrap(), std::fs::read(dir.join("split/animation.glb")).unwrap());
    assert!(a == b, "the GLB of 12 frames differs after a resume");
}

/// Writes a checkpoint, then returns its folder and bytes.
fn checkpointed(name: &str) -> (std::path::PathBuf, Vec<u8>) {
    let dir = scratch(name);
    ok(&drape(&dir, &["run", "hanging", "--frames", "3", "--checkpoint-every", "3", "--out", "o", "-q"]));
    let bytes = std::fs::read(dir.join("o").join(CHECKPOINT_FILE_NAME)).unwrap();
    (dir, bytes)
}

fn resume_fails(dir: &std::path::Path, bytes: &[u8]) -> String {
    std::fs::write(dir.join("o").join(CHECKPOINT_FILE_NAME), bytes).unwrap();
    let before = files_under(dir);
    let o = drape(dir, &["resume", "o", "--frames", "6"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert_eq!(files_under(dir), before, "nothing written");
    e
}

#[test]
fn corrupt_truncated_foreign_and_other_version_checkpoints_are_refused() {
    let (dir, good) = checkpointed("resume-bad");
    let e = resume_fails(&dir, &good[..good.len() / 2]);
    assert!(e.starts_with("error: o/checkpoint.drape: truncated: the file ends in the middle of"), "{e}");
    let mut flipped = good.clone();
    flipped[good.len() - 20] ^= 0x10;
    assert_eq!(resume_fails(&dir, &flipped), "error: o/checkpoint.drape: corrupt: its content does not match its checksum\n");
    let mut later = good.clone();
    later[8] = 4;
    let e = resume_fails(&dir, &later);
    assert!(e.starts_with("error: o/checkpoint.drape: checkpoint format version 4, but this drape ("), "{e}");
    let e = resume_fails(&dir, b"[[cloth]]\n");
    assert_eq!(e, "error: o/checkpoint.drape: not a drape checkpoint (it does not start with `DRAPECKP`)\n");
    // A well-formed checkpoint whose model is not what this drape builds.
    let mut c = Checkpoint::read(&good).unwrap();
    c.model_fingerprint ^= 1;
    let mut other = Vec::new();
    c.write(&mut other).unwrap();
    let e = resume_fails(&dir, &other);
    assert!(e.contains("builds another model from the stored scene than drape 0.1.0 did"), "{e}");
    std::fs::remove_file(dir.join("o").join(CHECKPOINT_FILE_NAME)).unwrap();
    let o = drape(&dir, &["resume", "o"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("o/checkpoint.drape: no checkpoint to resume from"), "{}", stderr(&o));
    // The good one still resumes.
    std::fs::write(dir.join("o").join(CHECKPOINT_FILE_NAME), &good).unwrap();
    ok(&drape(&dir, &["resume", "o", "--frames", "4", "-q"]));
    assert!(dir.join("o/frame_0004.obj").exists());
}
