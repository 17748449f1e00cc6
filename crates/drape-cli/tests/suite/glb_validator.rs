//! The GLB of a short run passes the Khronos glTF-Validator with no errors
//! and no warnings. Needs Node.js and the npm package `gltf-validator`
//! (installed by .ci/run under target/npm); required when CI=true, skipped
//! with a notice otherwise.

use crate::support;
use std::process::Command;
use support::*;

#[test]
fn glb_passes_the_khronos_validator() {
    let dir = scratch("validator");
    let o = drape(&dir, &["run", "hanging", "--frames", "6", "--format", "glb", "--out", "g", "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf_validate.js");
    let ci = std::env::var("CI").is_ok_and(|v| v == "true");
    let run = Command::new("node").arg(&script).arg(dir.join("g/animation.glb")).output();
    let out = match run {
        Ok(o) if o.status.code() == Some(0) => String::from_utf8_lossy(&o.stdout).into_owned(),
        other => {
            let why = match &other {
                Ok(o) => format!("exit {:?}: {}{}", o.status.code(), String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)),
                Err(e) => format!("cannot run node: {e}"),
            };
            assert!(!ci, "CI=true requires the glTF validator: {why}");
            println!("NOTICE: skipping the glTF-Validator check ({why}); run .ci/run or `npm install --prefix target/npm gltf-validator`");
            return;
        }
    };
    let first = out.lines().next().unwrap_or("");
    assert!(first.starts_with("errors 0 warnings 0 "), "validator report:\n{out}");
}
