//! Scene text → validated scene. Never panics; an error is one located line;
//! an accepted scene has a finite rest shape, a positive finite step, and
//! one-line warnings.
#![no_main]

use drape_io::scene::{EmbeddedFiles, parse_scene};
use libfuzzer_sys::fuzz_target;

/// Files a fuzzed scene may name: a quad, a seam to repair, a closed
/// tetrahedron (a valid collider), and broken ones.
const FILES: EmbeddedFiles = EmbeddedFiles {
    files: &[
        ("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"),
        ("seam.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 0 0\nv 1 1 0\nv 0 1 0\nv 7 7 7\nf 1 2 3\nf 4 5 6\nf 1 2 2\n"),
        ("tetra.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"),
        ("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"),
        ("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n"),
    ],
};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match parse_scene("fuzz", "fuzz.toml", text, &FILES) {
        Ok(scene) => {
            assert!(scene.model.rest_positions().iter().all(|p| p.is_finite()));
            let dt = scene.timing.clock().step_dt();
            assert!(dt.is_finite() && dt > 0.0, "dt {dt}");
            assert!(scene.model.mass().iter().all(|m| m.is_finite() && *m > 0.0), "masses");
            for w in &scene.warnings {
                assert!(!w.contains('\n'), "one-line warning: {w:?}");
            }
        }
        Err(e) => {
            let line = e.to_string();
            assert!(!line.contains('\n') && !line.contains('\r'), "one-line error: {line:?}");
            assert!(line.starts_with("fuzz.toml:") || line.contains(".obj (built in):"), "located error: {line:?}");
        }
    }
});
