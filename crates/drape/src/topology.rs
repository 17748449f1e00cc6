//! Mesh topology: grid triangulation, unique edges, interior edges and the
//! spring pairs derived from them. Pure index arithmetic, no physics.

use crate::error::ModelError;

/// Which role a spring plays. Each kind has its own stiffness and damping.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum SpringKind {
    /// Along mesh edges: resists stretch.
    Structural = 0,
    /// Across grid quads (both diagonals): resists shear.
    Shear = 1,
    /// Two vertices apart (grid) or across an interior edge (mesh): resists bending.
    Bend = 2,
}

impl SpringKind {
    pub const ALL: [SpringKind; 3] = [SpringKind::Structural, SpringKind::Shear, SpringKind::Bend];
    pub fn name(self) -> &'static str {
        match self {
            SpringKind::Structural => "structural",
            SpringKind::Shear => "shear",
            SpringKind::Bend => "bend",
        }
    }
}

/// Index of vertex (i, j) of an `nx`-wide grid: `j * nx + i`.
#[inline]
pub fn grid_index(nx: u32, i: u32, j: u32) -> u32 {
    j * nx + i
}

/// Two triangles per quad, split along the (i, j)–(i+1, j+1) diagonal,
/// counter-clockwise seen from the side the grid's normal `u × v` points to.
pub fn grid_triangles(nx: u32, ny: u32) -> Vec<[u32; 3]> {
    let mut tris = Vec::with_capacity(2 * (nx as usize - 1) * (ny as usize - 1));
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let a = grid_index(nx, i, j);
            let b = a + 1;
            let c = a + nx;
            let d = c + 1;
            tris.push([a, b, d]);
            tris.push([a, d, c]);
        }
    }
    tris
}

/// Spring pairs of a grid, in a fixed order: structural (rows, then columns),
/// shear (both diagonals of every quad), bend (two apart along rows, then columns).
pub fn grid_springs(nx: u32, ny: u32) -> Vec<(u32, u32, SpringKind)> {
    let mut s = Vec::new();
    let g = |i, j| grid_index(nx, i, j);
    for j in 0..ny {
        for i in 0..nx.saturating_sub(1) {
            s.push((g(i, j), g(i + 1, j), SpringKind::Structural));
        }
    }
    for j in 0..ny.saturating_sub(1) {
        for i in 0..nx {
            s.push((g(i, j), g(i, j + 1), SpringKind::Structural));
        }
    }
    for j in 0..ny.saturating_sub(1) {
        for i in 0..nx.saturating_sub(1) {
            s.push((g(i, j), g(i + 1, j + 1), SpringKind::Shear));
            s.push((g(i + 1, j), g(i, j + 1), SpringKind::Shear));
        }
    }
    for j in 0..ny {
        for i in 0..nx.saturating_sub(2) {
            s.push((g(i, j), g(i + 2, j), SpringKind::Bend));
        }
    }
    for j in 0..ny.saturating_sub(2) {
        for i in 0..nx {
            s.push((g(i, j), g(i, j + 2), SpringKind::Bend));
        }
    }
    s
}

/// An undirected edge with the triangles on its sides.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Edge {
    /// Endpoints, `a < b`.
    pub a: u32,
    pub b: u32,
    /// For each adjacent triangle, the vertex opposite the edge.
    pub opposite: Vec<u32>,
}

/// Unique edges of a triangle mesh, sorted by (a, b). Fails on an index out
/// of range or a triangle that repeats a vertex.
pub fn mesh_edges(triangles: &[[u32; 3]], vertex_count: u32, field: &str) -> Result<Vec<Edge>, ModelError> {
    let mut half: Vec<(u32, u32, u32)> = Vec::with_capacity(triangles.len() * 3);
    for (t, tri) in triangles.iter().enumerate() {
        for &v in tri {
            if v >= vertex_count {
                return Err(ModelError::mesh(
                    field,
                    format!("triangle {t} uses vertex {v}, but the mesh has only {vertex_count} vertices"),
                ));
            }
        }
        if tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2] {
            return Err(ModelError::mesh(field, format!("triangle {t} repeats a vertex: {tri:?}")));
        }
        for k in 0..3 {
            let (p, q, o) = (tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]);
            half.push((p.min(q), p.max(q), o));
        }
    }
    half.sort_unstable();
    let mut edges: Vec<Edge> = Vec::new();
    for (a, b, o) in half {
        match edges.last_mut() {
            Some(e) if e.a == a && e.b == b => e.opposite.push(o),
            _ => edges.push(Edge { a, b, opposite: vec![o] }),
        }
    }
    Ok(edges)
}

/// Spring pairs of a general triangle mesh: every edge is structural (the
/// triangle edges carry shear too); every interior edge (two triangles) gives
/// a bend spring between its two opposite vertices, unless those are already
/// joined by an edge or by an earlier bend spring. An edge shared by more than
/// two triangles is refused: a cloth is a manifold surface.
pub fn mesh_springs(triangles: &[[u32; 3]], vertex_count: u32, field: &str) -> Result<Vec<(u32, u32, SpringKind)>, ModelError> {
    let edges = mesh_edges(triangles, vertex_count, field)?;
    let mut s: Vec<(u32, u32, SpringKind)> = edges.iter().map(|e| (e.a, e.b, SpringKind::Structural)).collect();
    let mut bends: Vec<(u32, u32)> = Vec::new();
    for e in &edges {
        if e.opposite.len() > 2 {
            return Err(ModelError::mesh(
                field,
                format!(
                    "edge between vertices {} and {} is shared by {} triangles; a cloth mesh must be manifold (at most 2 per edge)",
                    e.a, e.b, e.opposite.len()
                ),
            ));
        }
        if let [p, q] = e.opposite[..] {
            if p != q {
                bends.push((p.min(q), p.max(q)));
            }
        }
    }
    bends.sort_unstable();
    bends.dedup();
    for (p, q) in bends {
        let is_edge = edges.binary_search_by(|e| (e.a, e.b).cmp(&(p, q))).is_ok();
        if !is_edge {
            s.push((p, q, SpringKind::Bend));
        }
    }
    Ok(s)
}

/// Compressed sparse rows: for each row `r`, the items `offsets[r]..offsets[r+1]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Csr {
    pub offsets: Vec<u32>,
    pub items: Vec<u32>,
}

impl Csr {
    /// Builds rows from `(row, item)` pairs; items keep the order of `pairs` within a row.
    pub fn from_pairs(rows: usize, pairs: impl Iterator<Item = (u32, u32)> + Clone) -> Csr {
        let mut counts = vec![0u32; rows + 1];
        for (r, _) in pairs.clone() {
            counts[r as usize + 1] += 1;
        }
        for r in 0..rows {
            counts[r + 1] += counts[r];
        }
        let offsets = counts.clone();
        let mut fill = counts;
        let mut items = vec![0u32; offsets[rows] as usize];
        for (r, it) in pairs {
            let slot = &mut fill[r as usize];
            items[*slot as usize] = it;
            *slot += 1;
        }
        Csr { offsets, items }
    }
    /// Sorts the items of every row.
    pub fn sort_rows(&mut self) {
        for r in 0..self.rows() {
            self.items[self.offsets[r] as usize..self.offsets[r + 1] as usize].sort_unstable();
        }
    }
    #[inline]
    pub fn row(&self, r: usize) -> &[u32] {
        &self.items[self.offsets[r] as usize..self.offsets[r + 1] as usize]
    }
    pub fn rows(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }
}

/// Unique edges (a < b), the edges of each triangle, and each edge's first
/// triangle (so an edge met through either of its triangles is tested once).
#[derive(Debug, Clone, Default)]
pub(crate) struct Edges {
    pub ends: Vec<[u32; 2]>,
    pub of_triangle: Vec<[u32; 3]>,
    pub first_triangle: Vec<u32>,
}

impl Edges {
    pub fn new(triangles: &[[u32; 3]]) -> Edges {
        let mut all: Vec<([u32; 2], u32, u8)> = Vec::with_capacity(3 * triangles.len());
        for (t, tri) in triangles.iter().enumerate() {
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                all.push(([a.min(b), a.max(b)], t as u32, k as u8));
            }
        }
        all.sort_unstable();
        let mut e = Edges { ends: Vec::new(), of_triangle: vec![[0; 3]; triangles.len()], first_triangle: Vec::new() };
        for (i, &(ends, t, k)) in all.iter().enumerate() {
            if i == 0 || all[i - 1].0 != ends {
                e.ends.push(ends);
                e.first_triangle.push(t);
            }
            e.of_triangle[t as usize][k as usize] = e.ends.len() as u32 - 1;
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(s: &[(u32, u32, SpringKind)], k: SpringKind) -> usize {
        s.iter().filter(|x| x.2 == k).count()
    }

    #[test]
    fn grid_spring_counts_match_closed_formulas() {
        for (nx, ny) in [(2u32, 2u32), (3, 5), (7, 4), (16, 16), (2, 9)] {
            let s = grid_springs(nx, ny);
            let (n, m) = (nx as usize, ny as usize);
            assert_eq!(count(&s, SpringKind::Structural), (n - 1) * m + n * (m - 1), "{nx}x{ny}");
            assert_eq!(count(&s, SpringKind::Shear), 2 * (n - 1) * (m - 1), "{nx}x{ny}");
            assert_eq!(
                count(&s, SpringKind::Bend),
                n.saturating_sub(2) * m + n * m.saturating_sub(2),
                "{nx}x{ny}"
            );
            assert_eq!(grid_triangles(nx, ny).len(), 2 * (n - 1) * (m - 1));
        }
    }

    #[test]
    fn mesh_bend_springs_come_from_interior_edges() {
        // Two triangles sharing edge 1-2: one interior edge, one bend spring 0-3.
        let tris = [[0, 1, 2], [2, 1, 3]];
        let s = mesh_springs(&tris, 4, "mesh").unwrap();
        assert_eq!(count(&s, SpringKind::Structural), 5);
        assert_eq!(count(&s, SpringKind::Shear), 0);
        let bends: Vec<_> = s.iter().filter(|x| x.2 == SpringKind::Bend).map(|x| (x.0, x.1)).collect();
        assert_eq!(bends, vec![(0, 3)]);
    }

    #[test]
    fn mesh_bend_count_equals_interior_edge_count_on_a_grid_mesh() {
        // The triangulated grid read as a general mesh: interior edges = E - boundary edges.
        let (nx, ny) = (6u32, 5u32);
        let tris = grid_triangles(nx, ny);
        let edges = mesh_edges(&tris, nx * ny, "m").unwrap();
        let interior = edges.iter().filter(|e| e.opposite.len() == 2).count();
        let boundary = 2 * ((nx - 1) + (ny - 1)) as usize;
        assert_eq!(interior, edges.len() - boundary);
        let s = mesh_springs(&tris, nx * ny, "m").unwrap();
        assert_eq!(count(&s, SpringKind::Bend), interior);
    }

    #[test]
    fn mesh_errors_name_the_problem() {
        let e = mesh_springs(&[[0, 1, 5]], 3, "cloth.mesh").unwrap_err();
        assert!(e.to_string().contains("vertex 5"), "{e}");
        let e = mesh_springs(&[[0, 1, 2], [0, 1, 3], [1, 0, 4]], 5, "m").unwrap_err();
        assert!(e.to_string().contains("manifold"), "{e}");
        let e = mesh_springs(&[[0, 0, 2]], 3, "m").unwrap_err();
        assert!(e.to_string().contains("repeats"), "{e}");
    }

    #[test]
    fn csr_keeps_order_within_rows() {
        let pairs = [(1u32, 10u32), (0, 5), (1, 11), (2, 7), (0, 6)];
        let c = Csr::from_pairs(3, pairs.iter().copied());
        assert_eq!(c.row(0), &[5, 6]);
        assert_eq!(c.row(1), &[10, 11]);
        assert_eq!(c.row(2), &[7]);
    }

    #[test]
    fn a_grid_has_its_edges_once() {
        // 2 × 1 cells: 6 vertices, 4 triangles, 9 edges.
        let t = crate::model::grid_triangles(3, 2);
        let e = Edges::new(&t);
        assert_eq!((t.len(), e.ends.len()), (4, 9));
        for (ti, tri) in t.iter().enumerate() {
            for k in 0..3 {
                let [a, b] = e.ends[e.of_triangle[ti][k] as usize];
                let (x, y) = (tri[k], tri[(k + 1) % 3]);
                assert_eq!([a, b], [x.min(y), x.max(y)]);
            }
        }
        assert!(e.first_triangle.iter().enumerate().all(|(i, &t)| e.of_triangle[t as usize].contains(&(i as u32))));
        // Sorted, each once, whichever triangle it is met through.
        assert_eq!(Edges::new(&[[0, 1, 2], [2, 1, 3]]).ends, vec![[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]]);
    }
}
