//! `drape run` writes what it says: the frames of each format, progress and
//! summary, the same bits with any number of threads.

use crate::support;
use drape_io::mesh::parse_obj;
use support::*;

#[test]
fn obj_sequence_has_every_frame_with_normals_and_pins_in_place() {
    let dir = scratch("obj-seq");
    let o = drape(&dir, &["run", "hanging", "--frames", "4", "--out", "o"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let names: Vec<String> = (0..=4).map(|k| format!("frame_{k:04}.obj")).collect();
    assert_eq!(files_under(&dir.join("o")), names, "frames 0..=4 and nothing else (no temporaries)");
    let first = std::fs::read_to_string(dir.join("o/frame_0000.obj")).unwrap();
    let last = std::fs::read_to_string(dir.join("o/frame_0004.obj")).unwrap();
    let (m0, m4) = (parse_obj("0", &first).unwrap(), parse_obj("4", &last).unwrap());
    assert_eq!((m4.positions.len(), m4.triangles.len()), (32 * 32, 2 * 31 * 31));
    assert_eq!(last.lines().filter(|l| l.starts_with("vn ")).count(), 32 * 32);
    assert!(last.contains("f 1//1 2//2 34//34\n"));
    // Corners i0j0 and iNj0 are pinned; the free corner of the far edge has fallen.
    assert_eq!(m4.positions[0], m0.positions[0]);
    assert_eq!(m4.positions[31], m0.positions[31]);
    assert!(m4.positions[32 * 32 - 1].y < m0.positions[32 * 32 - 1].y - 0.01);
}

#[test]
fn ply_sequence_is_binary_with_the_declared_sizes() {
    let dir = scratch("ply-seq");
    let o = drape(&dir, &["run", "flag", "--frames", "2", "--out", "p", "--format", "ply", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(files_under(&dir.join("p")), vec!["frame_0000.ply", "frame_0001.ply", "frame_0002.ply"]);
    let bytes = std::fs::read(dir.join("p/frame_0002.ply")).unwrap();
    let end = b"end_header\n";
    let at = bytes.windows(end.len()).position(|w| w == end).unwrap() + end.len();
    let header = std::str::from_utf8(&bytes[..at]).unwrap();
    assert!(header.starts_with("ply\nformat binary_little_endian 1.0\n"));
    let (v, f) = (36 * 24, 2 * 35 * 23);
    assert!(header.contains(&format!("element vertex {v}\n")) && header.contains(&format!("element face {f}\n")));
    assert_eq!(bytes.len() - at, v * 24 + f * 13);
    let floats: Vec<f32> = bytes[at..at + v * 24].chunks(4).map(|c| f32::from_le_bytes(c.try_into().unwrap())).collect();
    assert!(floats.iter().all(|x| x.is_finite()));
}

#[test]
fn glb_holds_one_morph_target_per_frame_and_an_animation() {
    let dir = scratch("glb");
    let o = drape(&dir, &["run", "hanging", "--frames", "3", "--out", "g", "--format", "glb", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(files_under(&dir.join("g")), vec!["animation.glb"]);
    let bytes = std::fs::read(dir.join("g/animation.glb")).unwrap();
    assert_eq!(&bytes[..4], b"glTF");
    let json = drape_io::export::glb_json(&bytes).unwrap();
    let prim = &json["meshes"][0]["primitives"][0];
    assert_eq!(prim["targets"].as_array().unwrap().len(), 3);
    assert_eq!(json["meshes"][0]["extras"]["targetNames"][2], "frame_0003");
    let anim = &json["animations"][0];
    assert_eq!(anim["channels"][0]["target"]["path"], "weights");
    let input = anim["samplers"][0]["input"].as_u64().unwrap() as usize;
    assert_eq!(json["accessors"][input]["count"], 4);
    assert!((json["accessors"][input]["max"][0].as_f64().unwrap() - 0.1).abs() < 1e-6, "3 frames at 30 fps");
    let output = anim["samplers"][0]["output"].as_u64().unwrap() as usize;
    assert_eq!(json["accessors"][output]["count"], 12, "4 keys x 3 weights");
}

#[test]
fn progress_lines_and_summary() {
    let dir = scratch("summary");
    let o = drape(&dir, &["run", "hanging", "--frames", "3", "--out", "o"]);
    assert!(o.status.success());
    let (err, out) = (stderr(&o), stdout(&o));
    // stderr is not a terminal here: one plain line per frame.
    for k in 1..=3 {
        assert!(err.contains(&format!("frame {k}/3  t = ")), "{err}");
    }
    assert!(err.contains("steps/s") && err.contains("ETA"), "{err}");
    assert!(out.contains("hanging: 3 frames, 0.100 s simulated in 9 steps of 11.1111 ms (backward-euler)"), "{out}");
    assert!(out.contains("wall time ") && out.contains("steps/s"), "{out}");
    assert!(out.contains("max strain ") && out.contains("energy at the end "), "{out}");
    assert!(out.contains("linear solve: ") && out.contains(", 0 of 9 steps stopped at the iteration cap"), "{out}");
    assert!(out.contains("wrote 4 OBJ file(s) to o"), "{out}");
    let q = drape(&dir, &["run", "hanging", "--frames", "1", "--out", "q", "--quiet"]);
    assert!(q.status.success() && q.stdout.is_empty() && q.stderr.is_empty());
}

#[test]
fn same_bits_with_one_and_two_threads() {
    let dir = scratch("threads");
    for (n, out) in [("1", "t1"), ("2", "t2")] {
        let o = drape(&dir, &["run", "flag", "--frames", "3", "--threads", n, "--out", out, "-q"]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    for k in 0..=3 {
        let name = format!("frame_{k:04}.obj");
        assert_eq!(std::fs::read(dir.join("t1").join(&name)).unwrap(), std::fs::read(dir.join("t2").join(&name)).unwrap(), "{name}");
    }
}

#[test]
fn scene_output_settings_apply_and_arguments_override_them() {
    let dir = scratch("output-settings");
    let text = edited_hanging(|t| t.replace("format = \"obj\"", "format = \"ply\"").replace("frames = 120", "frames = 2"));
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let o = drape(&dir, &["run", "s.toml", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(files_under(&dir.join("out/hanging")), vec!["frame_0000.ply", "frame_0001.ply", "frame_0002.ply"]);
    let o = drape(&dir, &["run", "s.toml", "-q", "--format", "obj", "--frames", "1", "--out", "x"]);
    assert!(o.status.success());
    assert_eq!(files_under(&dir.join("x")), vec!["frame_0000.obj", "frame_0001.obj"]);
}

#[test]
fn help_explains_every_option() {
    let dir = scratch("help");
    let o = drape(&dir, &["run", "--help"]);
    let h = stdout(&o);
    for opt in ["--frames", "--out", "--format", "--threads", "--quiet", "built-in scene", "obj", "ply", "glb", "--checkpoint-every", "drape resume DIR", "--force", "2 GiB"] {
        assert!(h.contains(opt), "{opt} in\n{h}");
    }
    let top = stdout(&drape(&dir, &["--help"]));
    for cmd in ["run", "resume", "scenes", "init"] {
        assert!(top.contains(cmd), "{top}");
    }
}

#[test]
fn profile_accounts_for_every_step_and_the_phases_add_up() {
    let dir = scratch("profile");
    let o = drape(&dir, &["run", "pinned-middle", "--frames", "2", "--out", "p", "-q", "--profile", "--threads", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    // pinned-middle: 80 steps a frame on a 32 × 32 grid (see scenes/pinned-middle.toml), 2 frames.
    let header = text.lines().next().unwrap_or_default();
    assert!(header.starts_with("profile of 160 steps of 1024 vertices on 1 thread(s)"), "{text}");
    let mut share = 0.0;
    for phase in ["setup", "forces + integration + object response (fused)", "marbles", "blow-up guard", "output"] {
        let line = text.lines().find(|l| l.trim_start().starts_with(phase)).unwrap_or_else(|| panic!("no {phase} line: {text}"));
        let cols: Vec<&str> = line.split_whitespace().collect();
        let pct: f64 = cols[cols.len() - 2].trim_end_matches('%').parse().unwrap();
        share += pct;
        if phase.starts_with("forces") || phase == "marbles" {
            assert!(pct > 0.0, "{phase} takes time: {line}");
        }
    }
    assert!((90.0..=100.5).contains(&share), "the listed phases are nearly all of it: {share}%\n{text}");
    assert!(text.contains("parts run apart on the final state"), "{text}");
}

/// Regression: `--threads` failed with "the global thread pool has already
/// been initialized" once building a scene with marbles used the pool (the
/// parallel counting sort of the exemption search); the pool is now sized first.
#[test]
fn threads_option_is_applied_before_a_scene_build_that_uses_the_pool() {
    let dir = scratch("threads-before-build");
    let o = drape(&dir, &["run", "pinned-middle", "--frames", "2", "--threads", "2", "--checkpoint-every", "1", "--out", "m", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = drape(&dir, &["resume", "m", "--frames", "3", "--threads", "1", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("m/frame_0003.obj").exists());
}
