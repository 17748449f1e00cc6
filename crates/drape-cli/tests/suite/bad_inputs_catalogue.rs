//! Runs every file of the bad-input catalogue, `tests/bad_inputs/` at the
//! repository root, as its manifest `catalogue.toml` says: refused inputs
//! exit with code 2 and one error line naming the file, line and field, with
//! no panic and no output; repaired cloth meshes run with one warning line.

use crate::support;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use support::*;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Catalogue {
    refused: Vec<Refused>,
    repaired: Vec<Repaired>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Refused {
    file: String,
    location: String,
    field: Option<String>,
    message: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Repaired {
    file: String,
    warning: String,
    vertices: usize,
    triangles: usize,
}

fn catalogue_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad_inputs")
}

fn catalogue() -> Catalogue {
    toml::from_str(&std::fs::read_to_string(catalogue_dir().join("catalogue.toml")).unwrap()).unwrap()
}

/// Runs a case with `drape run ... --out OUT --frames 2`: a `.obj` as the
/// mesh of a scene written into `scratch`, anything else as the scene
/// itself, from the catalogue folder.
fn run_case(file: &str, scratch: &Path, out: &Path) -> std::process::Output {
    let out = out.to_str().unwrap();
    if file.ends_with(".obj") {
        let mesh = catalogue_dir().join(file).canonicalize().unwrap();
        std::fs::write(scratch.join("scene.toml"), format!("[[cloth]]\nmesh = {:?}\n", mesh.to_str().unwrap())).unwrap();
        drape(scratch, &["run", "scene.toml", "--out", out, "--frames", "2"])
    } else {
        drape(&catalogue_dir(), &["run", file, "--out", out, "--frames", "2"])
    }
}

#[test]
fn every_file_of_the_catalogue_is_a_case() {
    let c = catalogue();
    let mut listed: Vec<&str> = c.refused.iter().map(|r| r.file.as_str()).chain(c.repaired.iter().map(|r| r.file.as_str())).collect();
    listed.sort();
    let mut files: Vec<String> = std::fs::read_dir(catalogue_dir()).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).filter(|n| n != "catalogue.toml").collect();
    files.sort();
    assert_eq!(listed, files, "each file once in catalogue.toml, and nothing else");
    assert!(c.refused.len() >= 30, "{} refused cases", c.refused.len());
}

#[test]
fn every_refused_input_exits_2_with_one_located_line_and_no_output() {
    let before = files_under(&catalogue_dir());
    let mut failures = Vec::new();
    for case in catalogue().refused {
        let dir = scratch(&format!("catalogue-{}", case.file));
        let out = dir.join("out");
        let o = run_case(&case.file, &dir, &out);
        let err = stderr(&o);
        let line = err.lines().next().unwrap_or("");
        let mut problems = Vec::new();
        if o.status.code() != Some(2) {
            problems.push(format!("exit code {:?}", o.status.code()));
        }
        if err.contains("panicked") || err.lines().count() != 1 || !line.starts_with("error: ") {
            problems.push("not exactly one `error: ` line".into());
        }
        // The location first; then the field and the message (a mesh
        // file's error names the scene's field after the message).
        let rest = match line.find(&format!("{}:", case.location)) {
            Some(i) => &line[i + case.location.len()..],
            None => {
                problems.push(format!("no `{}:`", case.location));
                ""
            }
        };
        for part in [case.field.as_ref(), Some(&case.message)].into_iter().flatten() {
            if !rest.contains(part.as_str()) {
                problems.push(format!("no `{part}` after the location"));
            }
        }
        if out.exists() || !o.stdout.is_empty() {
            problems.push("output written".into());
        }
        if !problems.is_empty() {
            failures.push(format!("{}: {}\n    stderr: {err}", case.file, problems.join(", ")));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(files_under(&catalogue_dir()), before, "the catalogue folder is unchanged");
}

#[test]
fn repaired_meshes_run_with_a_warning_line() {
    for case in catalogue().repaired {
        let dir = scratch(&format!("catalogue-{}", case.file));
        let out = dir.join("out");
        let o = run_case(&case.file, &dir, &out);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "{}: {err}", case.file);
        let warnings: Vec<&str> = err.lines().filter(|l| l.starts_with("warning: ")).collect();
        assert_eq!(warnings.len(), 1, "{}: {err}", case.file);
        assert!(warnings[0].contains(&case.warning) && warnings[0].ends_with("(the mesh of cloth[0].mesh)"), "{}: {}", case.file, warnings[0]);
        let text = std::fs::read_to_string(out.join("frame_0002.obj")).unwrap();
        let m = drape_io::mesh::parse_obj("frame", &text).unwrap();
        assert_eq!((m.positions.len(), m.triangles.len()), (case.vertices, case.triangles), "{}", case.file);
    }
}
