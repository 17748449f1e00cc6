//! Bad picture options are refused before anything is simulated or written:
//! exit code 2, one line on stderr, no file.
#![cfg(feature = "render")]

use crate::render_common;

use render_common::*;

fn refused(args: &[&str], file: &str, expect: &str) {
    let dir = scratch(&format!("render-bad-{}", file.replace('.', "-")));
    let out = drape(&dir, args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {}", log(&out));
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: one line, got {err:?}");
    assert!(err.starts_with("error: ") && err.contains(expect), "{args:?}: {err:?} should say {expect:?}");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert!(left.is_empty(), "{args:?} left {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_unknown_extension_is_refused() {
    refused(&["render", "drape-on-sphere", "--out", "x.bmp"], "x.bmp", "unknown output extension \"bmp\"; expected .png, .gif or .mp4");
    refused(&["run", "drape-on-sphere", "--out", "cache", "--render", "x.jpg"], "x.jpg", "unknown output extension \"jpg\"");
}

#[test]
fn a_zero_or_huge_size_is_refused() {
    refused(&["render", "drape-on-sphere", "--out", "x.png", "--size", "0x100"], "zero.png", "image size 0x100 is not allowed");
    refused(&["render", "drape-on-sphere", "--out", "x.gif", "--size", "100000x100000"], "huge.gif", "expected a width and height from 1 to 8192 pixels");
    refused(&["render", "drape-on-sphere", "--out", "x.png", "--size", "wide"], "word.png", "expected WIDTHxHEIGHT");
}

#[test]
fn a_frame_past_the_end_is_refused() {
    refused(&["render", "drape-on-sphere", "--out", "x.png", "--frames", "2", "--frame", "3"], "past.png", "frame 3 is past the end: the run has 3 frames (0 to 2)");
    refused(&["render", "drape-on-sphere", "--out", "x.gif", "--frame", "1"], "gif-frame.gif", "--frame picks the frame of a .png");
}

#[test]
fn picture_options_without_render_and_a_missing_folder_are_refused() {
    refused(&["run", "drape-on-sphere", "--out", "cache", "--size", "10x10"], "no-render", "--size is a picture option: it needs --render FILE");
    refused(&["render", "drape-on-sphere", "--out", "nowhere/x.png"], "nowhere", "the folder nowhere does not exist");
    refused(&["view", "drape-on-sphere", "--screenshot", "shot.gif"], "shot.gif", "a screenshot is written as .png");
}

#[test]
fn mp4_without_ffmpeg_suggests_a_gif() {
    let dir = scratch("render-mp4-missing");
    // An empty PATH: no ffmpeg to find.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_drape"))
        .current_dir(&dir)
        .env("PATH", "")
        .args(["render", "drape-on-sphere", "--out", "x.mp4"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{}", log(&out));
    assert_eq!(err.trim_end().lines().count(), 1, "{err:?}");
    assert!(err.contains("writing .mp4 needs ffmpeg") && err.contains("write a .gif instead"), "{err:?}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_camera_in_the_scene_is_refused_at_its_line_and_field() {
    let scene = std::env::temp_dir().join(format!("drape-cli-bad-camera-{}.toml", std::process::id()));
    let text = "[[cloth]]\ngrid = { width = 1.0, height = 1.0, nx = 4, ny = 4 }\n\n[camera]\nposition = [0.0, 1.0, 2.0]\ntarget = [0.0, 0.0, 0.0]\nfov = 200\n";
    std::fs::write(&scene, text).unwrap();
    let path = scene.to_str().unwrap();
    refused(&["render", path, "--out", "x.png"], "camera", &format!("{path}:7:7: camera.fov: expected a field of view between 0 and 180 degrees"));
    let _ = std::fs::remove_file(&scene);
}
