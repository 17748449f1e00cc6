//! The cloth's edges, derived once from the model's triangles: what the
//! edge–edge tests iterate over.

/// Unique edges (a < b), the edges of each triangle, and each edge's first
/// triangle (so an edge met through either of its triangles is tested once).
#[derive(Debug, Clone, Default)]
pub(crate) struct Edges {
    pub ends: Vec<[u32; 2]>,
    pub of_triangle: Vec<[u32; 3]>,
    pub first_triangle: Vec<u32>,
    /// The triangle count this was derived for.
    triangles: usize,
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
        let mut e = Edges { ends: Vec::new(), of_triangle: vec![[0; 3]; triangles.len()], first_triangle: Vec::new(), triangles: triangles.len() };
        for (i, &(ends, t, k)) in all.iter().enumerate() {
            if i == 0 || all[i - 1].0 != ends {
                e.ends.push(ends);
                e.first_triangle.push(t);
            }
            e.of_triangle[t as usize][k as usize] = e.ends.len() as u32 - 1;
        }
        e
    }

    /// Derived for a model with this many triangles.
    pub fn fits(&self, triangles: usize) -> bool {
        self.triangles == triangles && (triangles == 0 || !self.ends.is_empty())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
    }
}
