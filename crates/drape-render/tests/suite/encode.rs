//! Encoders: GIF frame counts, MP4 through ffmpeg, the clear error without it,
//! and no partial files left behind.

use drape_render::RenderError;
use drape_render::encode::{AnimationWriter, EncoderSettings, save_png};
use image::{AnimationDecoder, Rgba, RgbaImage};
use std::path::{Path, PathBuf};
use std::process::Command;

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("drape-render-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Frame k: a vertical bar at column 4k on a grey field.
fn frame(k: u32, w: u32, h: u32) -> RgbaImage {
    RgbaImage::from_fn(w, h, |x, _| if x / 4 == k { Rgba([220, 40, 30, 255]) } else { Rgba([128, 128, 128, 255]) })
}

fn only_file(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

#[test]
fn gif_has_the_requested_frames_size_and_timing() {
    let dir = temp_dir("gif");
    let path = dir.join("anim.gif");
    let mut w = AnimationWriter::create(&path, 40, 24, 25).unwrap();
    for k in 0..7 {
        w.push(&frame(k, 40, 24)).unwrap();
    }
    assert!(!path.exists(), "the GIF must appear only when finished");
    w.finish().unwrap();
    let decoder = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap())).unwrap();
    let frames = decoder.into_frames().collect_frames().unwrap();
    assert_eq!(frames.len(), 7);
    for (k, f) in frames.iter().enumerate() {
        assert_eq!(f.buffer().dimensions(), (40, 24));
        let (num, den) = f.delay().numer_denom_ms();
        assert_eq!(num / den, 40, "25 fps is 40 ms a frame");
        // The bar is where frame k put it (colours survive quantisation).
        let bar = f.buffer().get_pixel(4 * k as u32 + 1, 10);
        assert!(bar.0[0] > 180 && bar.0[1] < 90, "frame {k}: {bar:?}");
    }
    assert_eq!(only_file(&dir), vec!["anim.gif"]);
}

#[test]
fn frames_of_the_wrong_size_are_refused_and_nothing_is_left() {
    let dir = temp_dir("size");
    let path = dir.join("a.gif");
    let mut w = AnimationWriter::create(&path, 40, 24, 30).unwrap();
    w.push(&frame(0, 40, 24)).unwrap();
    let e = w.push(&frame(0, 41, 24)).unwrap_err();
    assert_eq!(e.to_string(), format!("{}: frame 1 is 41x24, but the animation is 40x24", path.display()));
    drop(w);
    assert!(only_file(&dir).is_empty(), "{:?}", only_file(&dir));
    assert!(AnimationWriter::create(&dir.join("b.png"), 4, 4, 30).unwrap_err().to_string().contains("write an animation as .gif or .mp4"));
    assert!(AnimationWriter::create(&dir.join("c.gif"), 4, 4, 0).unwrap_err().to_string().contains("frame rate 0 fps"));
    assert!(AnimationWriter::create(&path, 40, 24, 30).unwrap().finish().unwrap_err().to_string().contains("at least one frame"));
    assert!(only_file(&dir).is_empty());
}

#[test]
fn png_is_written_whole() {
    let dir = temp_dir("png");
    let path = dir.join("f.png");
    save_png(&path, &frame(2, 16, 8)).unwrap();
    assert_eq!(image::open(&path).unwrap().to_rgba8(), frame(2, 16, 8));
    let e = save_png(&dir.join("missing/f.png"), &frame(0, 4, 4)).unwrap_err();
    assert!(e.to_string().starts_with(&dir.join("missing/f.png").display().to_string()));
    assert_eq!(only_file(&dir), vec!["f.png"]);
}

fn have(program: &str) -> bool {
    Command::new(program).arg("-version").output().is_ok_and(|o| o.status.success())
}

#[test]
fn mp4_without_ffmpeg_says_to_install_it_or_write_a_gif() {
    let dir = temp_dir("noffmpeg");
    let path = dir.join("v.mp4");
    let settings = EncoderSettings { ffmpeg: dir.join("no-such-ffmpeg").into_os_string(), ..EncoderSettings::default() };
    let e = AnimationWriter::create_with(&path, 32, 32, &settings).err().unwrap();
    assert!(matches!(e, RenderError::FfmpegMissing { .. }));
    let msg = e.to_string();
    assert!(msg.contains("needs ffmpeg") && msg.contains("apt-get install ffmpeg") && msg.contains("write a .gif instead"), "{msg}");
    assert!(only_file(&dir).is_empty());
}

#[test]
fn mp4_through_ffmpeg_has_every_frame() {
    if !have("ffmpeg") {
        assert_ne!(std::env::var("CI").as_deref(), Ok("true"), "CI must install ffmpeg (Debian package `ffmpeg`)");
        eprintln!("SKIPPED: ffmpeg is not on PATH");
        return;
    }
    let dir = temp_dir("mp4");
    let path = dir.join("v.mp4");
    // Odd sides: the encoder pads them for yuv420p.
    let (w, h) = (41, 23);
    let mut writer = AnimationWriter::create(&path, w, h, 24).unwrap();
    for k in 0..9 {
        writer.push(&frame(k, w, h)).unwrap();
    }
    writer.finish().unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[4..8], b"ftyp", "an MP4 starts with its ftyp box");
    assert_eq!(only_file(&dir), vec!["v.mp4"]);
    if have("ffprobe") {
        let out = Command::new("ffprobe")
            .args(["-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries", "stream=nb_read_frames,width,height", "-of", "csv=p=0"])
            .arg(&path)
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout).trim().to_string();
        assert_eq!(text, "42,24,9", "width,height,frames");
    }
}
