//! Reading back the vertex positions of a frame file drape wrote (OBJ or
//! binary PLY), for the film of a resumed run: the frames before its
//! checkpoint exist only on disk. Positions come back bit for bit (OBJ
//! writes the shortest decimal that reads back as the same `f32`).

use super::{Format, frame_file_name};
use crate::mesh::parse_obj;
use glam::Vec3;
use std::path::Path;

/// The positions of frame `index` in the run folder `dir`, which must hold
/// `vertices` of them; an error names the file and what is wrong.
pub fn read_frame_positions(dir: &Path, index: usize, format: Format, vertices: usize) -> Result<Vec<Vec3>, String> {
    let path = dir.join(frame_file_name(index, format.name()));
    let label = path.display().to_string();
    let bytes = std::fs::read(&path).map_err(|e| format!("{label}: cannot read frame {index}: {e}"))?;
    let positions = match format {
        Format::Obj => {
            let text = String::from_utf8(bytes).map_err(|_| format!("{label}: not text"))?;
            parse_obj(&label, &text).map_err(|e| e.to_string())?.positions
        }
        Format::Ply => ply_positions(&bytes).map_err(|m| format!("{label}: {m}"))?,
        Format::Glb => return Err(format!("{label}: a GLB run keeps its frames in its checkpoint, not in frame files")),
    };
    if positions.len() != vertices {
        return Err(format!("{label}: {} vertices, but the run's cloth has {vertices}", positions.len()));
    }
    Ok(positions)
}

/// The vertex positions of a PLY as [`super::ply::write_ply`] writes it:
/// binary little-endian, six floats per vertex (position, normal).
fn ply_positions(bytes: &[u8]) -> Result<Vec<Vec3>, String> {
    const END: &[u8] = b"end_header\n";
    let end = bytes.windows(END.len()).position(|w| w == END).ok_or("no PLY header")? + END.len();
    let header = std::str::from_utf8(&bytes[..end]).map_err(|_| "a PLY header that is not text")?;
    let mut lines = header.lines();
    if lines.next() != Some("ply") || lines.next() != Some("format binary_little_endian 1.0") {
        return Err("not a binary little-endian PLY".into());
    }
    let n: usize = header
        .lines()
        .find_map(|l| l.strip_prefix("element vertex "))
        .and_then(|s| s.trim().parse().ok())
        .ok_or("no vertex count in the PLY header")?;
    let properties: Vec<&str> = header.lines().skip_while(|l| !l.starts_with("element vertex")).skip(1).take_while(|l| l.starts_with("property")).collect();
    if properties != ["property float x", "property float y", "property float z", "property float nx", "property float ny", "property float nz"] {
        return Err("vertex properties other than drape's (x y z nx ny nz as float)".into());
    }
    let body = &bytes[end..];
    if body.len() / 24 < n {
        return Err(format!("truncated: {n} vertices announced, {} bytes of data", body.len()));
    }
    let f = |k: usize| f32::from_le_bytes([body[4 * k], body[4 * k + 1], body[4 * k + 2], body[4 * k + 3]]);
    Ok((0..n).map(|v| Vec3::new(f(6 * v), f(6 * v + 1), f(6 * v + 2))).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_written_as_obj_and_ply_read_back_bit_for_bit() {
        let dir = std::env::temp_dir().join(format!("drape-read-back-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = vec![Vec3::new(0.1, -2.0e-7, 3.5), Vec3::new(1.0 / 3.0, 0.0, -0.0), Vec3::new(12345.678, 1e-30, -0.25)];
        let n = vec![Vec3::Y; 3];
        let t = [[0u32, 1, 2]];
        let mut ply = Vec::new();
        super::super::ply::write_ply(&mut ply, "test", &p, &n, &t).unwrap();
        std::fs::write(dir.join(frame_file_name(4, "ply")), &ply).unwrap();
        let mut obj = Vec::new();
        crate::mesh::write_obj(&mut obj, "test", &[crate::mesh::ObjGroup { name: "c", positions: &p, normals: &n, triangles: &t }]).unwrap();
        std::fs::write(dir.join(frame_file_name(4, "obj")), &obj).unwrap();
        for format in [Format::Obj, Format::Ply] {
            let back = read_frame_positions(&dir, 4, format, 3).unwrap();
            let bits = |v: &[Vec3]| v.iter().map(|x| x.to_array().map(f32::to_bits)).collect::<Vec<_>>();
            assert_eq!(bits(&back), bits(&p), "{format:?}");
            let e = read_frame_positions(&dir, 4, format, 4).unwrap_err();
            assert!(e.ends_with("3 vertices, but the run's cloth has 4"), "{e}");
            let e = read_frame_positions(&dir, 5, format, 3).unwrap_err();
            assert!(e.contains("cannot read frame 5"), "{e}");
        }
        std::fs::write(dir.join(frame_file_name(4, "ply")), &ply[..ply.len() - 30]).unwrap();
        let e = read_frame_positions(&dir, 4, Format::Ply, 3).unwrap_err();
        assert!(e.contains("truncated"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
