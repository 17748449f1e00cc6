//! The guard rails of `drape run`: output estimated above 2 GiB needs
//! `--force`; a scene estimated to need more memory than the machine has is
//! refused up front, before its model is allocated.

use crate::support;
use std::path::Path;
use support::*;

/// Runs `drape ARGS` in `dir`; returns exit code, stderr and the child's
/// peak resident memory [bytes] (from wait4, which reaps the child: clippy
/// does not see that).
#[allow(clippy::zombie_processes)]
fn run_measured(dir: &Path, args: &[&str]) -> (Option<i32>, String, u64) {
    let child = spawn_drape(dir, args);
    let pid = child.id() as i32;
    let (mut status, mut usage) = (0i32, unsafe { std::mem::zeroed::<libc::rusage>() });
    // SAFETY: waits for our own child; `status` and `usage` are valid out-pointers.
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(r, pid);
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.expect("piped"), &mut err).unwrap();
    let code = libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status));
    (code, err, usage.ru_maxrss as u64 * 1024)
}

#[test]
fn output_above_2_gib_needs_force() {
    let dir = scratch("disk-guard");
    // 100 000 frames of a 32 × 32 cloth as OBJ: about 14 GB.
    let o = drape(&dir, &["run", "hanging", "--frames", "100000", "--out", "o"]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.starts_with("error: o: this run would write an estimated ") && e.contains("(100001 frames as obj), more than the 2.0 GiB limit"), "{e}");
    assert!(e.contains("--force"), "{e}");
    assert!(files_under(&dir).is_empty(), "nothing written");
    // The same run as PLY is smaller but still too big; a few frames are fine.
    let o = drape(&dir, &["run", "hanging", "--frames", "100000", "--format", "ply", "--out", "o"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(drape(&dir, &["run", "hanging", "--frames", "2", "--out", "o", "-q"]).status.success());
}

#[test]
fn a_scene_bigger_than_the_machine_is_refused_before_it_is_built() {
    if !Path::new("/proc/meminfo").exists() {
        println!("NOTICE: no /proc/meminfo: drape cannot tell the machine's memory here, so it does not refuse; skipped");
        return;
    }
    let dir = scratch("memory-guard");
    // 49 million vertices, and a GLB that keeps 100 001 frames of them in memory.
    let scene = "[simulation]\nframes = 100000\n[[cloth]]\ngrid = { width = 10, height = 10, nx = 7000, ny = 7000 }\n[output]\nformat = \"glb\"\n";
    std::fs::write(dir.join("huge.toml"), scene).unwrap();
    let (code, e, peak) = run_measured(&dir, &["run", "huge.toml", "--out", "o"]);
    assert_eq!(code, Some(2), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(e.starts_with("error: this run needs an estimated ") && e.contains(" GiB of memory (the GLB keeps all 100001 frames in memory), but the machine has "), "{e}");
    assert!(peak < 256 << 20, "refused without allocating the model: peak {peak} bytes");
    assert_eq!(files_under(&dir), vec!["huge.toml"]);
}
