//! Contact queries of points near a mesh's surface without a tree walk: a
//! uniform grid over the mesh's bounds, each cell listing the triangles
//! that come within `reach` of it. A point's closest triangle, if it is
//! within `reach`, is among its cell's few; a cell that lists none lies
//! wholly on one side of the surface, recorded once when the grid is built.

use super::ray_inside;
use glam::Vec3;
use parry3d::shape::TriMesh;

/// Cells at most: a grid finer than this would cost more memory than the
/// tree walks it saves.
const MAX_CELLS: usize = 1 << 22;
/// Cell–triangle entries at most (a fine mesh in a grid made coarse by
/// MAX_CELLS lists many triangles per cell): past it the mesh keeps its
/// tree walk only.
const MAX_ENTRIES: usize = 1 << 23;

/// Which feature of a triangle a closest point lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Feature {
    /// Corner 0, 1 or 2.
    Vertex(usize),
    /// Edge 0 (corners 0–1), 1 (1–2) or 2 (2–0).
    Edge(usize),
    Face,
}

/// What a grid query found.
pub(super) enum Near {
    /// The closest surface point, within `reach`, and the outward
    /// pseudo-normal of its feature (whose side decides inside).
    Closest { point: Vec3, pseudo_normal: Vec3 },
    /// Farther than `reach` from the surface, outside.
    FarOutside,
    /// Farther than `reach` from the surface, and not known which side.
    Far,
    /// Deep inside, farther than `reach` from the surface.
    FarInside,
}

#[derive(Clone)]
pub(super) struct SurfaceGrid {
    /// Corner of cell (0, 0, 0) [m], the cell edge [m] and its inverse [1/m].
    origin: Vec3,
    cell: f32,
    inv_cell: f32,
    dims: [usize; 3],
    /// Cell k lists `triangles[start[k]..start[k + 1]]`, nearest to its centre first.
    start: Vec<u32>,
    triangles: Vec<u32>,
    /// Per cell: the distance from its centre to the surface [m] (for a cell
    /// that lists nothing, a lower bound), and whether the centre is inside.
    clearance: Vec<f32>,
    inside: Vec<bool>,
    /// Distance within which a point's closest triangle is in its cell's list [m].
    pub reach: f32,
    /// Per triangle, a ball holding it: centroid [m] and radius [m].
    spheres: Vec<(Vec3, f32)>,
    /// Unit outward normals: per triangle; per triangle edge (the sum of the
    /// two faces'); per vertex (angle-weighted).
    face_normals: Vec<Vec3>,
    edge_normals: Vec<[Vec3; 3]>,
    vertex_normals: Vec<Vec3>,
}

impl SurfaceGrid {
    /// The grid of a closed, outward-wound mesh, for points within `reach`
    /// [m] of its surface; `None` when it would hold too many entries.
    pub fn new(mesh: &TriMesh, reach: f32) -> Option<SurfaceGrid> {
        let (pos, tris) = (mesh.vertices(), mesh.indices());
        let (lo, hi) = pos.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        // Four cells of padding on every side: the boundary cells, farther
        // than reach + half a diagonal from the mesh (cells are at least half
        // the reach), list nothing and lie outside.
        let cells_for = |cell: f32| ((hi - lo) / cell + 8.0).ceil().to_array().map(|d| d as usize);
        // Cells of half the reach: each lists the triangles within 1.43 reach of its centre.
        let mut cell = 0.5 * reach;
        while cells_for(cell).iter().product::<usize>() > MAX_CELLS {
            cell *= 1.25;
        }
        let dims = cells_for(cell);
        let lo = lo - Vec3::splat(4.0 * cell);
        let index = |i: usize, j: usize, k: usize| (k * dims[1] + j) * dims[0] + i;
        // Each triangle goes into every cell whose centre is within reach + half a diagonal.
        let within = reach + 0.5 * 3f32.sqrt() * cell;
        let mut pairs: Vec<(u32, u32, u32)> = Vec::new();
        for (t, tri) in tris.iter().enumerate() {
            let [a, b, c] = tri.map(|i| pos[i as usize]);
            let (tlo, thi) = (a.min(b).min(c) - Vec3::splat(within), a.max(b).max(c) + Vec3::splat(within));
            let first = ((tlo - lo) / cell).floor().max(Vec3::ZERO).to_array().map(|x| x as usize);
            let last = ((thi - lo) / cell).floor().to_array().map(|x| x as usize);
            for k in first[2]..=last[2].min(dims[2] - 1) {
                for j in first[1]..=last[1].min(dims[1] - 1) {
                    for i in first[0]..=last[0].min(dims[0] - 1) {
                        let centre = lo + (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * cell;
                        let d = (closest_on_triangle(centre, a, b, c).0 - centre).length();
                        if d <= within {
                            // Nearest first: a query's bounding-sphere test then skips most of the rest.
                            pairs.push((index(i, j, k) as u32, d.to_bits(), t as u32));
                        }
                    }
                }
            }
            if pairs.len() > MAX_ENTRIES {
                return None;
            }
        }
        pairs.sort_unstable();
        let cells = dims.iter().product::<usize>();
        let mut start = vec![0u32; cells + 1];
        for &(c, _, _) in &pairs {
            start[c as usize + 1] += 1;
        }
        for k in 0..cells {
            start[k + 1] += start[k];
        }
        let triangles = pairs.iter().map(|&(_, _, t)| t).collect();
        let (face_normals, edge_normals, vertex_normals) = pseudo_normals(pos, tris);
        let spheres = tris
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| pos[i as usize]);
                let centre = (a + b + c) / 3.0;
                (centre, (a - centre).length().max((b - centre).length()).max((c - centre).length()))
            })
            .collect();
        let mut grid =
            SurfaceGrid { origin: lo, cell, inv_cell: 1.0 / cell, dims, start, triangles, clearance: Vec::new(), inside: Vec::new(), reach, spheres, face_normals, edge_normals, vertex_normals };
        // Each cell centre's distance from the surface and side; for the cells
        // that list nothing, at least `within`, and the side their region has.
        let regions = sides(mesh, dims, &grid.start, |c| grid.centre(c));
        (grid.clearance, grid.inside) = (0..cells)
            .map(|c| match grid.closest(mesh, grid.centre(c), grid.list(c)) {
                Some((d2, point, normal)) => (d2.sqrt(), (grid.centre(c) - point).dot(normal) < 0.0),
                None => (within, regions[c]),
            })
            .unzip();
        Some(grid)
    }

    fn centre(&self, cell: usize) -> Vec3 {
        let [nx, ny, _] = self.dims;
        let (i, j, k) = (cell % nx, (cell / nx) % ny, cell / (nx * ny));
        self.origin + (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * self.cell
    }

    fn list(&self, cell: usize) -> &[u32] {
        &self.triangles[self.start[cell] as usize..self.start[cell + 1] as usize]
    }

    /// The closest point to `p` of the triangles `list`: squared distance,
    /// point, and the outward pseudo-normal of its feature.
    #[inline]
    fn closest(&self, mesh: &TriMesh, p: Vec3, list: &[u32]) -> Option<(f32, Vec3, Vec3)> {
        let (pos, tris) = (mesh.vertices(), mesh.indices());
        let (mut best, mut found) = (f32::INFINITY, None);
        for &t in list {
            let (centre, radius) = self.spheres[t as usize];
            let gap = (p - centre).length() - radius;
            if gap > 0.0 && gap * gap >= best {
                continue;
            }
            let [a, b, c] = tris[t as usize].map(|v| pos[v as usize]);
            let (q, feature) = closest_on_triangle(p, a, b, c);
            let d2 = (p - q).length_squared();
            if d2 < best {
                (best, found) = (d2, Some((q, t, feature)));
            }
        }
        let (point, t, feature) = found?;
        let normal = match feature {
            Feature::Face => self.face_normals[t as usize],
            Feature::Edge(e) => self.edge_normals[t as usize][e],
            Feature::Vertex(v) => self.vertex_normals[tris[t as usize][v] as usize],
        };
        Some((best, point, normal))
    }

    /// The closest surface point to `p` (collider frame) if `p` may be
    /// within `margin` ≤ `reach` of the surface, else which side it is on.
    #[inline]
    pub fn near(&self, mesh: &TriMesh, p: Vec3, margin: f32) -> Near {
        let f = (p - self.origin) * self.inv_cell;
        if f.cmplt(Vec3::ZERO).any() {
            return Near::FarOutside;
        }
        // Truncation is the floor here, and cheaper where floor is a libm call.
        let [i, j, k] = f.to_array().map(|x| x as usize);
        if i >= self.dims[0] || j >= self.dims[1] || k >= self.dims[2] {
            return Near::FarOutside;
        }
        let cell = (k * self.dims[1] + j) * self.dims[0] + i;
        let centre = self.origin + (Vec3::new(i as f32, j as f32, k as f32) + 0.5) * self.cell;
        // No surface within the cell centre's clearance: a point closer to the
        // centre than that, by more than `margin`, is on its side and clear.
        if self.clearance[cell] - (p - centre).length() > margin {
            return if self.inside[cell] { Near::FarInside } else { Near::FarOutside };
        }
        match self.closest(mesh, p, self.list(cell)) {
            Some((d2, point, pseudo_normal)) if d2 <= self.reach * self.reach => Near::Closest { point, pseudo_normal },
            // Farther than reach: the closest triangle may not be listed.
            Some(_) => Near::Far,
            None if self.inside[cell] => Near::FarInside,
            None => Near::FarOutside,
        }
    }
}

/// Inside flags for the cells that list no triangle. Such cells hold no
/// surface point, so each connected region of them lies on one side: the
/// one around the grid's boundary outside, every other decided by one ray.
fn sides(mesh: &TriMesh, dims: [usize; 3], start: &[u32], centre: impl Fn(usize) -> Vec3) -> Vec<bool> {
    let cells = dims.iter().product::<usize>();
    let empty = |c: usize| start[c] == start[c + 1];
    let mut region = vec![u32::MAX; cells];
    let mut inside = vec![false; cells];
    let mut stack = Vec::new();
    let mut regions = 0u32;
    for seed in 0..cells {
        if !empty(seed) || region[seed] != u32::MAX {
            continue;
        }
        // The first region found is the one holding cell (0, 0, 0), on the boundary.
        let side = regions > 0 && ray_inside::is_inside(mesh, centre(seed));
        region[seed] = regions;
        stack.push(seed);
        while let Some(c) = stack.pop() {
            inside[c] = side;
            let (i, j, k) = (c % dims[0], (c / dims[0]) % dims[1], c / (dims[0] * dims[1]));
            let steps = [(i > 0, c.wrapping_sub(1)), (i + 1 < dims[0], c + 1), (j > 0, c.wrapping_sub(dims[0])), (j + 1 < dims[1], c + dims[0])];
            let layer = dims[0] * dims[1];
            for (ok, n) in steps.into_iter().chain([(k > 0, c.wrapping_sub(layer)), (k + 1 < dims[2], c + layer)]) {
                if ok && empty(n) && region[n] == u32::MAX {
                    region[n] = regions;
                    stack.push(n);
                }
            }
        }
        regions += 1;
    }
    inside
}

/// Face, edge and angle-weighted vertex normals of a closed mesh.
#[allow(clippy::type_complexity)]
fn pseudo_normals(pos: &[Vec3], tris: &[[u32; 3]]) -> (Vec<Vec3>, Vec<[Vec3; 3]>, Vec<Vec3>) {
    let faces: Vec<Vec3> = tris.iter().map(|t| (pos[t[1] as usize] - pos[t[0] as usize]).cross(pos[t[2] as usize] - pos[t[0] as usize]).normalize_or_zero()).collect();
    let mut vertex = vec![Vec3::ZERO; pos.len()];
    for (t, tri) in tris.iter().enumerate() {
        for c in 0..3 {
            let (o, u, w) = (pos[tri[c] as usize], pos[tri[(c + 1) % 3] as usize], pos[tri[(c + 2) % 3] as usize]);
            vertex[tri[c] as usize] += (u - o).angle_between(w - o) * faces[t];
        }
    }
    // Each directed edge (a, b) of a closed, consistently wound mesh has its twin (b, a).
    let mut directed: Vec<(u32, u32, u32)> = tris.iter().enumerate().flat_map(|(t, tri)| (0..3).map(move |e| (tri[e], tri[(e + 1) % 3], t as u32))).collect();
    directed.sort_unstable();
    let twin = |a: u32, b: u32| directed.binary_search_by(|e| (e.0, e.1).cmp(&(b, a))).ok().map(|i| directed[i].2 as usize);
    let edges = tris.iter().enumerate().map(|(t, tri)| std::array::from_fn(|e| (faces[t] + twin(tri[e], tri[(e + 1) % 3]).map_or(faces[t], |u| faces[u])).normalize_or(faces[t]))).collect();
    (faces, edges, vertex.into_iter().map(|n| n.normalize_or_zero()).collect())
}

/// The point of triangle abc closest to `p`, and the feature it lies on
/// (Ericson, Real-Time Collision Detection, 5.1.5).
fn closest_on_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> (Vec3, Feature) {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(ap), ac.dot(ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, Feature::Vertex(0));
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(bp), ac.dot(bp));
    if d3 >= 0.0 && d4 <= d3 {
        return (b, Feature::Vertex(1));
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return (a + ab * (d1 / (d1 - d3)), Feature::Edge(0));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(cp), ac.dot(cp));
    if d6 >= 0.0 && d5 <= d6 {
        return (c, Feature::Vertex(2));
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return (a + ac * (d2 / (d2 - d6)), Feature::Edge(2));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), Feature::Edge(1));
    }
    let denom = 1.0 / (va + vb + vc);
    (a + ab * (vb * denom) + ac * (vc * denom), Feature::Face)
}
