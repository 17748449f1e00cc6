//! The viewer opens a window under Xvfb, plays frames and saves a screenshot
//! that shows the cloth. Runs where `xvfb-run` exists; required on CI (CI=true).

use crate::common;

use common::*;
use drape_render::ClothColours;
use std::process::Command;

fn have_xvfb() -> bool {
    Command::new("xvfb-run").arg("--help").output().is_ok()
}

#[test]
fn viewer_screenshot_under_xvfb_shows_the_cloth() {
    if !have_xvfb() {
        assert_ne!(std::env::var("CI").as_deref(), Ok("true"), "CI must install xvfb (Debian package `xvfb`)");
        eprintln!("SKIPPED: xvfb-run is not installed");
        return;
    }
    let dir = std::env::temp_dir().join(format!("drape-viewer-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("view.png");
    let _ = std::fs::remove_file(&shot);
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x768x24"])
        .arg(env!("CARGO_BIN_EXE_drape-render-demo"))
        .args(["view", "--size", "800x450", "--frames", "3", "--screenshot"])
        .arg(&shot)
        .output()
        .unwrap();
    let log = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "viewer failed: {log}");
    let img = image::open(&shot).unwrap_or_else(|e| panic!("no screenshot ({e}): {log}")).to_rgba8();
    keep(&img, "viewer");
    assert_eq!(img.dimensions(), (800, 450), "the window's size");
    let front = count(&img, |p| is_shade_of(p, ClothColours::default().front));
    assert!(front > 800 * 450 / 20, "the cloth's front covers only {front} pixels");
    let _ = std::fs::remove_dir_all(&dir);
}
