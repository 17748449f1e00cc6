//! Signals: SIGINT and SIGTERM make a run finish its frame, write a
//! checkpoint and exit with 130; after SIGKILL every frame file present is
//! complete. Either way `drape resume` goes on to the same bytes as a run
//! that was never stopped.

use crate::support;
use drape_io::checkpoint::{CHECKPOINT_FILE_NAME, Checkpoint};
use drape_io::mesh::parse_obj;
use std::path::Path;
use support::*;

/// Long enough never to finish while the test watches it (a million
/// frames, past the disk guard rail: it needs --force).
const LONG: &str = "[simulation]\nsubsteps = 40\nframes = 1000000\n[[cloth]]\ngrid = { width = 0.6, height = 0.6, nx = 10, ny = 10 }\n[[cloth.pin]]\ncorners = [\"i0j0\", \"iNj0\"]\n";

fn signal(child: &std::process::Child, sig: i32) {
    // SAFETY: kill(2) on the pid of a child this test spawned and has not waited for.
    let r = unsafe { libc::kill(child.id() as i32, sig) };
    assert_eq!(r, 0, "kill");
}

/// The frame numbers of the OBJ files in `dir`, sorted; each file is
/// checked to be a complete frame of the 10 × 10 cloth.
fn complete_frames(dir: &Path) -> Vec<usize> {
    let mut frames = Vec::new();
    for name in files_under(dir) {
        let Some(k) = name.strip_prefix("frame_").and_then(|n| n.strip_suffix(".obj")) else { continue };
        let text = std::fs::read_to_string(dir.join(&name)).unwrap();
        let m = parse_obj(&name, &text).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((m.positions.len(), m.triangles.len()), (100, 162), "{name} is complete");
        assert!(text.ends_with('\n'), "{name} ends with its last line");
        frames.push(k.parse().unwrap());
    }
    frames.sort();
    frames
}

/// Runs the long scene into `out`, signals it once frame 5 is on disk, and
/// returns its exit code and stderr.
fn interrupted(dir: &Path, out: &str, sig: i32, extra: &[&str]) -> (Option<i32>, String) {
    std::fs::write(dir.join("long.toml"), LONG).unwrap();
    let mut args = vec!["run", "long.toml", "--out", out, "--force"];
    args.extend_from_slice(extra);
    let child = spawn_drape(dir, &args);
    assert!(wait_for(&dir.join(out).join("frame_0005.obj"), 60), "frames appear");
    signal(&child, sig);
    let o = child.wait_with_output().unwrap();
    (o.status.code(), stderr(&o))
}

/// Resumes `out` to `last` and compares every frame with a straight run.
fn resume_matches_a_straight_run(dir: &Path, out: &str, last: usize) {
    let o = drape(dir, &["resume", out, "--frames", &last.to_string(), "-q", "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(files_under(&dir.join(out)).iter().all(|f| !f.ends_with(".tmp")), "no temporary file is left");
    let straight = format!("{out}-straight");
    let o = drape(dir, &["run", "long.toml", "--frames", &last.to_string(), "--out", &straight, "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same_frames(&dir.join(&straight), &dir.join(out), last, "obj");
}

#[test]
fn sigint_and_sigterm_checkpoint_the_last_frame_and_exit_130() {
    let dir = scratch("sigint");
    for (sig, out) in [(libc::SIGINT, "int"), (libc::SIGTERM, "term")] {
        let (code, err) = interrupted(&dir, out, sig, &[]);
        assert_eq!(code, Some(130), "{err}");
        let last = err.lines().last().unwrap_or("");
        assert!(last.starts_with("interrupted after frame ") && last.ends_with(&format!("continue with `drape resume {out}`")), "{err}");
        let frames = complete_frames(&dir.join(out));
        let c = Checkpoint::read(&std::fs::read(dir.join(out).join(CHECKPOINT_FILE_NAME)).unwrap()).unwrap();
        let k = c.frame as usize;
        assert!(k >= 5, "the checkpoint is at the last frame written");
        assert_eq!(frames, (0..=k).collect::<Vec<_>>(), "frames 0..={k}, no more, no gap");
        assert!(last.contains(&format!("after frame {k} of 1000000")), "{last}");
        resume_matches_a_straight_run(&dir, out, k + 7);
    }
}

#[test]
fn after_sigkill_every_frame_present_is_complete_and_the_run_resumes() {
    let dir = scratch("sigkill");
    let (code, _) = interrupted(&dir, "kill", libc::SIGKILL, &["--checkpoint-every", "4"]);
    assert_eq!(code, None, "killed by a signal");
    let out = dir.join("kill");
    let frames = complete_frames(&out);
    let c = Checkpoint::read(&std::fs::read(out.join(CHECKPOINT_FILE_NAME)).unwrap()).unwrap();
    let k = c.frame as usize;
    assert!(k >= 4 && k.is_multiple_of(4), "a periodic checkpoint, at frame {k}");
    assert!(frames.len() > k && frames.iter().enumerate().all(|(i, &f)| i == f), "frames 0..={}: {frames:?}", frames.len() - 1);
    // Resume goes on from the checkpoint, rewriting the frames after it identically.
    resume_matches_a_straight_run(&dir, "kill", frames.len() + 3);
}
