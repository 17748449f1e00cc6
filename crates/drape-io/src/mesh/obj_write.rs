//! Writes triangle meshes as OBJ text, one `o` group per object, with
//! per-vertex normals.

use super::number_text::push_f32;
use glam::Vec3;
use std::io::{self, Write};

/// One named object of an OBJ file.
pub struct ObjGroup<'a> {
    pub name: &'a str,
    pub positions: &'a [Vec3],
    /// Unit normals, one per position; empty to write none.
    pub normals: &'a [Vec3],
    /// Indices into this group's `positions`.
    pub triangles: &'a [[u32; 3]],
}

/// Writes the groups in order; indices are offset so that they refer to the
/// file's global vertex list. Numbers are written in the shortest form that
/// reads back to the same `f32`.
pub fn write_obj(w: &mut impl Write, header: &str, groups: &[ObjGroup<'_>]) -> io::Result<()> {
    for line in header.lines() {
        writeln!(w, "# {line}")?;
    }
    let mut base = 1u64;
    for g in groups {
        writeln!(w, "o {}", g.name.replace(char::is_whitespace, "_"))?;
        // Lines built in a buffer with fast number formatting (the same
        // characters as `{}`), written in pieces of about 64 KiB.
        let mut line = Vec::with_capacity(1 << 16);
        let (mut floats, mut ints) = (zmij::Buffer::new(), itoa::Buffer::new());
        for (key, values) in [(&b"v"[..], g.positions), (&b"vn"[..], g.normals)] {
            for p in values {
                line.extend_from_slice(key);
                for c in p.to_array() {
                    line.push(b' ');
                    push_f32(&mut line, c, &mut floats);
                }
                line.push(b'\n');
                flush_when_full(w, &mut line)?;
            }
        }
        let with_normals = g.normals.len() == g.positions.len() && !g.normals.is_empty();
        for t in g.triangles {
            line.push(b'f');
            for i in t.map(|i| i as u64 + base) {
                let i = ints.format(i).as_bytes();
                line.push(b' ');
                line.extend_from_slice(i);
                if with_normals {
                    line.extend_from_slice(b"//");
                    line.extend_from_slice(i);
                }
            }
            line.push(b'\n');
            flush_when_full(w, &mut line)?;
        }
        w.write_all(&line)?;
        base += g.positions.len() as u64;
    }
    Ok(())
}

/// Writes out and empties `line` once it holds about 60 KB.
fn flush_when_full(w: &mut impl Write, line: &mut Vec<u8>) -> io::Result<()> {
    if line.len() > 60_000 {
        w.write_all(line)?;
        line.clear();
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::parse_obj;

    #[test]
    fn written_obj_reads_back_bit_for_bit() {
        let a = [Vec3::new(0.1, -0.2, 1e-7), Vec3::new(1.0 / 3.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0)];
        let b = [Vec3::new(5.0, 5.0, 5.0), Vec3::new(6.0, 5.0, 5.0), Vec3::new(5.0, 6.0, 5.0)];
        let n = [Vec3::Z; 3];
        let groups = [
            ObjGroup { name: "first cloth", positions: &a, normals: &n, triangles: &[[0, 1, 2]] },
            ObjGroup { name: "second", positions: &b, normals: &[], triangles: &[[0, 2, 1]] },
        ];
        let mut text = Vec::new();
        write_obj(&mut text, "test", &groups).unwrap();
        let text = String::from_utf8(text).unwrap();
        assert!(text.contains("o first_cloth\n"));
        assert!(text.contains("f 1//1 2//2 3//3\n"));
        let m = parse_obj("t.obj", &text).unwrap();
        assert_eq!(m.positions, [a, b].concat());
        assert_eq!(m.triangles, vec![[0, 1, 2], [3, 5, 4]]);
    }
}
