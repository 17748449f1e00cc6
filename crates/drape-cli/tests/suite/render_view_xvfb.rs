//! `drape view --screenshot` opens the viewer under Xvfb, plays frames and
//! saves a PNG that shows the cloth. Runs where `xvfb-run` exists; required
//! on CI (CI=true).
#![cfg(feature = "render")]

use crate::render_common;

use render_common::*;
use std::process::Command;

fn have_xvfb() -> bool {
    Command::new("xvfb-run").arg("--help").output().is_ok()
}

#[test]
fn view_screenshot_under_xvfb_writes_a_png_of_the_cloth() {
    if !have_xvfb() {
        assert_ne!(std::env::var("CI").as_deref(), Ok("true"), "CI must install xvfb (Debian package `xvfb`)");
        eprintln!("SKIPPED: xvfb-run is not installed");
        return;
    }
    let dir = scratch("view-xvfb");
    let shot = dir.join("view.png");
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x768x24"])
        .arg(env!("CARGO_BIN_EXE_drape"))
        .args(["view", "pinned-middle", "--size", "640x400", "--frames", "2", "--screenshot"])
        .arg(&shot)
        .output()
        .unwrap();
    if no_adapter_here(&out) {
        return;
    }
    assert!(out.status.success(), "viewer failed: {}", log(&out));
    let img = image::open(&shot).unwrap_or_else(|e| panic!("no screenshot ({e}): {}", log(&out))).to_rgba8();
    assert_eq!(img.dimensions(), (640, 400), "the window's size");
    let front = front_coloured(&img);
    assert!(front > 640 * 400 / 50, "the cloth's front covers only {front} pixels");
    let _ = std::fs::remove_dir_all(&dir);
}
