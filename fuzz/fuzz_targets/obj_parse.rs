//! OBJ text → mesh, three ways: the strict reader (colliders), the lenient
//! one (`drape check`) and the cloth reader with its repair. Never panics;
//! errors are one line naming the file and line; what is accepted is
//! consistent, and a repaired cloth mesh builds a model.
#![no_main]

use drape_io::mesh::{MAX_COORDINATE, cloth_mesh, parse_obj, parse_obj_for_check};
use libfuzzer_sys::fuzz_target;

fn check_error(e: &drape_io::MeshError) {
    let line = e.to_string();
    assert!(!line.contains('\n') && !line.contains('\r'), "one-line error: {line:?}");
    assert!(line.starts_with("f.obj:"), "located error: {line:?}");
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match parse_obj("f.obj", text) {
        Ok(m) => {
            assert!(m.positions.iter().all(|p| p.is_finite() && p.abs().max_element() <= MAX_COORDINATE));
            for t in &m.triangles {
                assert!(t.iter().all(|&v| (v as usize) < m.positions.len()));
                assert!(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
            }
        }
        Err(e) => check_error(&e),
    }
    match parse_obj_for_check("f.obj", text) {
        Ok((m, _)) => {
            assert!(m.triangles.iter().flatten().all(|&v| (v as usize) < m.positions.len()));
            // What `drape check` runs on it (bounded, to keep executions fast).
            if m.triangles.len() <= 512 {
                drape::intersect::count_self_intersections(&m.positions, &m.triangles);
                drape::intersect::skipped_triangles(&m.positions, &m.triangles);
            }
        }
        Err(e) => check_error(&e),
    }
    match cloth_mesh("f.obj", text) {
        Ok(c) => {
            let n = c.mesh.positions.len();
            let mut used = vec![false; n];
            for t in &c.mesh.triangles {
                assert!(t.iter().all(|&v| (v as usize) < n));
                assert!(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
                t.iter().for_each(|&v| used[v as usize] = true);
            }
            assert!(used.iter().all(|&u| u), "every vertex is used");
            for w in &c.warnings {
                assert!(!w.contains('\n') && w.starts_with("f.obj:"), "{w:?}");
            }
            if c.mesh.triangles.len() <= 4096 {
                let spec = drape::ClothSpec::mesh(c.mesh.positions, c.mesh.triangles);
                if let Err(e) = drape::ModelBuilder::new().cloth(spec).build() {
                    panic!("a repaired mesh is refused by the core: {e}");
                }
            }
        }
        Err(e) => check_error(&e),
    }
});
