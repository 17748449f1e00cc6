//! Shared by the render_*.rs tests: running `drape`, scratch folders, pixels.

use drape_render::{ClothColours, RenderOptions};
use image::{Rgba, RgbaImage};
use std::path::PathBuf;
use std::process::{Command, Output};

/// A fresh, empty scratch folder for one test.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("drape-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Runs `drape ARGS` in `dir`.
pub fn drape(dir: &std::path::Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_drape")).current_dir(dir).args(args).output().unwrap()
}

pub fn log(out: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr))
}

/// True (with a notice) when rendering failed only because this machine has
/// no graphics adapter and this is not CI; on CI (CI=true) that is a failure.
pub fn no_adapter_here(out: &Output) -> bool {
    let missing = !out.status.success() && String::from_utf8_lossy(&out.stderr).contains("no graphics adapter");
    if missing {
        assert_ne!(std::env::var("CI").as_deref(), Ok("true"), "CI must have a Vulkan driver (Debian `mesa-vulkan-drivers`): {}", log(out));
        eprintln!("SKIPPED (no graphics adapter here; CI requires one)");
    }
    missing
}

/// Pixels that are not the background colour (within a small tolerance).
pub fn not_background(img: &RgbaImage) -> usize {
    let bg = RenderOptions::default().background;
    img.pixels().filter(|p| (0..3).any(|i| (p.0[i] as i32 - bg[i] as i32).abs() > 6)).count()
}

/// Pixels that are a shade of the cloth's front colour: the same hue, any
/// brightness (ratios of the channels within 25 %).
pub fn front_coloured(img: &RgbaImage) -> usize {
    let f = ClothColours::default().front.map(|c| c as f32);
    let is_front = |p: &Rgba<u8>| {
        let s = (p.0[0] as f32 + p.0[1] as f32 + p.0[2] as f32).max(1.0);
        let q = [0, 1, 2].map(|i| p.0[i] as f32 / s);
        let t = [0, 1, 2].map(|i| f[i] / (f[0] + f[1] + f[2]));
        s > 60.0 && (0..3).all(|i| (q[i] - t[i]).abs() < 0.25 * t[i] + 0.02)
    };
    img.pixels().filter(|p| is_front(p)).count()
}
