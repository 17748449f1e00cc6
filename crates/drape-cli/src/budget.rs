//! Guard rails checked before a run starts, from the scene's size alone
//! (nothing big is allocated yet): the disk the output will take, and the
//! memory the simulation will need, against what the machine has.

use anyhow::{Result, bail};
use drape_io::Format;
use drape_io::export::{MeshCounts, checkpoint_bytes, output_bytes};
use drape_io::scene::SceneSize;
use std::path::Path;

/// A run whose output is estimated above this many bytes needs `--force`: 2 GiB.
pub const DISK_LIMIT: u64 = 2 << 30;

/// Bytes of memory per vertex and per spring while simulating: model arrays
/// (rest shape, masses, triangle lists), state, solver scratch (RK4 stages,
/// spatial hash), the exporter's normals, and the model build's temporaries.
/// A grid has about 6 springs per vertex, so 1000 B per grid vertex; the
/// measured peak (maximum resident set of `drape run` on a 600 × 600 grid,
/// PLY, with and without marbles) is about 650 B per vertex above 15 MB.
const BYTES_PER_VERTEX: u64 = 400;
const BYTES_PER_SPRING: u64 = 100;
/// The program itself and its fixed buffers.
const BASE_BYTES: u64 = 64 << 20;

/// What a run will cost, estimated up front.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Estimate {
    /// Bytes of output files, plus the largest checkpoint (twice: the new one
    /// is written before the old one goes).
    pub disk: u64,
    /// Bytes of memory at the peak (for GLB: at the end, with every frame kept
    /// and the file assembled).
    pub memory: u64,
}

/// Estimates the cost of `frames` frames of a scene of `size` in `format`.
pub fn estimate(size: SceneSize, format: Format, frames: u32, checkpoints: bool, source_bytes: u64) -> Estimate {
    let m = MeshCounts { vertices: size.vertices, triangles: size.triangles, cloths: size.cloths };
    let f = frames as u64;
    let checkpoint = if checkpoints { checkpoint_bytes(format, m, f, source_bytes).saturating_mul(2) } else { 0 };
    let disk = output_bytes(format, m, f).saturating_add(checkpoint);
    let model = size.vertices.saturating_mul(BYTES_PER_VERTEX).saturating_add(size.springs.saturating_mul(BYTES_PER_SPRING));
    // GLB keeps every frame (12 B per vertex) and assembles the file (its
    // morph targets, then the whole file once more) at the end.
    let kept = if format == Format::Glb { size.vertices.saturating_mul(12).saturating_mul(f + 1).saturating_add(output_bytes(format, m, f).saturating_mul(2)) } else { 0 };
    Estimate { disk, memory: BASE_BYTES.saturating_add(model).saturating_add(kept) }
}

/// Memory the machine can give a new process [bytes]: `MemAvailable` of
/// /proc/meminfo (`MemTotal` on old kernels); `None` where there is no /proc.
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kb = |key: &str| text.lines().find_map(|l| l.strip_prefix(key)?.trim().strip_suffix("kB")?.trim().parse::<u64>().ok());
    kb("MemAvailable:").or_else(|| kb("MemTotal:")).map(|k| k.saturating_mul(1024))
}

/// `12.3 GiB`, `456 MiB`, `789 kB`.
pub fn human(bytes: u64) -> String {
    let b = bytes as f64;
    match bytes {
        0..1_000_000 => format!("{:.0} kB", b / 1e3),
        1_000_000..1_000_000_000 => format!("{:.0} MiB", b / (1u64 << 20) as f64),
        _ => format!("{:.1} GiB", b / (1u64 << 30) as f64),
    }
}

/// Refuses a run that needs more memory than the machine has, or more disk
/// than [`DISK_LIMIT`]; `--force` skips both.
pub fn check(e: Estimate, frames: u32, format: Format, dir: &Path, force: bool) -> Result<()> {
    if force {
        return Ok(());
    }
    if let Some(available) = available_memory()
        && e.memory > available
    {
        bail!(
            "this run needs an estimated {} of memory{}, but the machine has {} available: use a coarser cloth{}, or --force to try anyway",
            human(e.memory),
            if format == Format::Glb { format!(" (the GLB keeps all {} frames in memory)", frames as u64 + 1) } else { String::new() },
            human(available),
            if format == Format::Glb { ", fewer frames or the obj/ply format" } else { "" }
        );
    }
    if e.disk > DISK_LIMIT {
        bail!(
            "{}: this run would write an estimated {} ({} frames as {}), more than the {} limit: use fewer --frames, a coarser cloth or another --format, or --force to write it anyway",
            dir.display(),
            human(e.disk),
            frames as u64 + 1,
            format.name(),
            human(DISK_LIMIT)
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimates_grow_with_the_scene_and_glb_keeps_frames() {
        let small = SceneSize { vertices: 1024, triangles: 1922, springs: 5890, cloths: 1 };
        let e = estimate(small, Format::Obj, 100, false, 0);
        assert!(e.memory < 200 << 20, "{}", human(e.memory));
        let glb = estimate(small, Format::Glb, 100, false, 0);
        assert!(glb.memory > e.memory + 12 * 1024 * 101, "frames kept");
        let huge = SceneSize { vertices: 7000 * 7000, triangles: 2 * 6999 * 6999, springs: 6 * 7000 * 7000, cloths: 1 };
        assert!(estimate(huge, Format::Obj, 1, false, 0).memory > 30 << 30);
        let with = estimate(small, Format::Obj, 100, true, 1000);
        assert!(with.disk > e.disk + 2 * 24 * 1024, "two checkpoints at a time");
    }

    #[test]
    fn sizes_read_as_people_write_them() {
        assert_eq!(human(999), "1 kB");
        assert_eq!(human(5 << 20), "5 MiB");
        assert_eq!(human(3 << 30), "3.0 GiB");
        assert!(available_memory().is_none_or(|m| m > 1 << 20));
    }

    #[test]
    fn force_skips_both_checks() {
        let e = Estimate { disk: u64::MAX, memory: u64::MAX };
        assert!(check(e, 10, Format::Obj, Path::new("o"), true).is_ok());
        let msg = check(e, 10, Format::Obj, Path::new("o"), false).unwrap_err().to_string();
        assert!(msg.contains("of memory") || msg.contains("more than the 2.0 GiB limit"), "{msg}");
        let disk_only = Estimate { disk: 3 << 30, memory: 1 << 20 };
        let msg = check(disk_only, 10, Format::Ply, Path::new("o"), false).unwrap_err().to_string();
        assert_eq!(msg, "o: this run would write an estimated 3.0 GiB (11 frames as ply), more than the 2.0 GiB limit: use fewer --frames, a coarser cloth or another --format, or --force to write it anyway");
    }
}
