//! `drape render` and `drape run --render` write pictures that show the cloth.
#![cfg(feature = "render")]

use crate::render_common;

use render_common::*;

#[test]
fn a_png_of_drape_on_sphere_has_the_size_and_shows_the_cloth() {
    let dir = scratch("render-png");
    let out = drape(&dir, &["render", "drape-on-sphere", "--out", "x.png", "--size", "160x100", "--frames", "6", "--quiet"]);
    if no_adapter_here(&out) {
        return;
    }
    assert!(out.status.success(), "{}", log(&out));
    let img = image::open(dir.join("x.png")).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (160, 100));
    let (others, front) = (not_background(&img), front_coloured(&img));
    assert!(others > 160 * 100 / 4, "only {others} pixels differ from the background");
    // The cloth is framed on the run: a plausible share of the picture, neither a speck nor all of it.
    assert!(front > 160 * 100 / 50 && front < 160 * 100 * 3 / 4, "the cloth's front colour covers {front} pixels");
    let _ = std::fs::remove_dir_all(&dir);
}

fn gif_frames(path: &std::path::Path) -> Vec<image::RgbaImage> {
    use image::AnimationDecoder;
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    image::codecs::gif::GifDecoder::new(file).unwrap().into_frames().map(|f| f.unwrap().into_buffer()).collect()
}

#[test]
fn a_gif_holds_frames_zero_to_n_and_the_cloth_moves() {
    let dir = scratch("render-gif");
    let out = drape(&dir, &["render", "drape-on-sphere", "--out", "s.gif", "--size", "96x64", "--frames", "4"]);
    if no_adapter_here(&out) {
        return;
    }
    assert!(out.status.success(), "{}", log(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("5 picture(s)"), "{}", log(&out));
    let frames = gif_frames(&dir.join("s.gif"));
    assert_eq!(frames.len(), 5, "--frames 4 is frames 0..=4");
    assert!(frames.iter().all(|f| f.dimensions() == (96, 64)));
    assert_ne!(frames[0], frames[4], "the cloth falls between the first and the last frame");
    // At 10 fps of a 30 fps scene, every third frame: 0, 3, 6.
    let out = drape(&dir, &["render", "drape-on-sphere", "--out", "t.gif", "--size", "96x64", "--frames", "6", "--fps", "10", "-q"]);
    assert!(out.status.success(), "{}", log(&out));
    assert_eq!(gif_frames(&dir.join("t.gif")).len(), 3, "frames 0, 3 and 6");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_with_render_writes_the_cache_and_the_film_from_one_simulation() {
    let dir = scratch("run-render");
    let out = drape(&dir, &["run", "drape-on-sphere", "--frames", "3", "--out", "cache", "--render", "r.gif", "--size", "64x48"]);
    if no_adapter_here(&out) {
        return;
    }
    assert!(out.status.success(), "{}", log(&out));
    let objs = std::fs::read_dir(dir.join("cache")).unwrap().filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "obj")).count();
    assert_eq!(objs, 4);
    assert_eq!(gif_frames(&dir.join("r.gif")).len(), 4, "one picture per written frame");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn compare_puts_two_runs_side_by_side() {
    let dir = scratch("render-compare");
    let out = drape(&dir, &["render", "--compare", "pinned-middle-no-self", "pinned-middle", "--out", "c.png", "--size", "120x90", "--frames", "2", "-q"]);
    if no_adapter_here(&out) {
        return;
    }
    assert!(out.status.success(), "{}", log(&out));
    let img = image::open(dir.join("c.png")).unwrap().to_rgba8();
    assert!(img.width() >= 240 && img.height() > 90, "two 120x90 sides and a label band, got {:?}", img.dimensions());
    let (w, h) = img.dimensions();
    let half = |x0: u32| image::imageops::crop_imm(&img, x0, 0, w / 2, h).to_image();
    assert!(front_coloured(&half(0)) > 100 && front_coloured(&half(w / 2)) > 100, "each side shows its cloth");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_mp4_is_written_through_ffmpeg_when_it_is_installed() {
    if std::process::Command::new("ffmpeg").arg("-version").output().is_err() {
        assert_ne!(std::env::var("CI").as_deref(), Ok("true"), "CI must install ffmpeg (Debian package `ffmpeg`)");
        eprintln!("SKIPPED: ffmpeg is not installed");
        return;
    }
    let dir = scratch("render-mp4");
    let out = drape(&dir, &["render", "hanging", "--out", "h.mp4", "--size", "95x63", "--frames", "3", "-q"]);
    if no_adapter_here(&out) {
        return;
    }
    assert!(out.status.success(), "{}", log(&out));
    let bytes = std::fs::read(dir.join("h.mp4")).unwrap();
    assert!(bytes.len() > 100 && &bytes[4..8] == b"ftyp", "an MP4 starts with its ftyp box");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `drape resume --render` films the whole run: the frames before the
/// checkpoint read back from the run folder (OBJ, PLY) or the checkpoint
/// (GLB), the rest as they are simulated — the very pictures of a straight
/// `drape run --render`.
#[test]
fn a_resumed_run_renders_the_film_of_the_whole_run() {
    let dir = scratch("resume-render");
    let out = drape(&dir, &["run", "drape-on-sphere", "--frames", "6", "--out", "straight", "--render", "straight.gif", "--size", "64x48", "-q"]);
    if no_adapter_here(&out) {
        return;
    }
    assert!(out.status.success(), "{}", log(&out));
    let want = gif_frames(&dir.join("straight.gif"));
    assert_eq!(want.len(), 7);
    for format in ["obj", "ply", "glb"] {
        let split = format!("split-{format}");
        let out = drape(&dir, &["run", "drape-on-sphere", "--frames", "3", "--format", format, "--checkpoint-every", "3", "--out", &split, "-q"]);
        assert!(out.status.success(), "{format}: {}", log(&out));
        let film = format!("{format}.gif");
        let out = drape(&dir, &["resume", &split, "--frames", "6", "--render", &film, "--size", "64x48", "-q"]);
        assert!(out.status.success(), "{format}: {}", log(&out));
        assert!(gif_frames(&dir.join(&film)) == want, "{format}: the resumed run's film differs from the straight run's");
    }
    // Without an earlier frame there is no film of the whole run.
    std::fs::remove_file(dir.join("split-obj/frame_0001.obj")).unwrap();
    let out = drape(&dir, &["resume", "split-obj", "--frames", "8", "--render", "x.gif", "--size", "64x48", "-q"]);
    assert_eq!(out.status.code(), Some(2), "{}", log(&out));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--render needs every frame of the run: split-obj/frame_0001.obj: cannot read frame 1"), "{}", log(&out));
    assert!(!dir.join("x.gif").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
