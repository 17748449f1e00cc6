//! A bounding-volume hierarchy over triangle boxes: median splits along the
//! longest axis of the centroids' bounds, leaves of at most [`LEAF`]
//! triangles. Building is O(n log n) and deterministic; a box query visits
//! O(log n + hits) nodes on cloth-like meshes.

use glam::Vec3;

const LEAF: usize = 4;

/// An axis-aligned box [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Aabb {
    pub const EMPTY: Aabb = Aabb { min: Vec3::INFINITY, max: Vec3::NEG_INFINITY };
    pub fn of(points: &[Vec3]) -> Aabb {
        points.iter().fold(Aabb::EMPTY, |b, &p| Aabb { min: b.min.min(p), max: b.max.max(p) })
    }
    pub fn union(self, o: Aabb) -> Aabb {
        Aabb { min: self.min.min(o.min), max: self.max.max(o.max) }
    }
    /// Closed overlap: boxes that only touch overlap.
    #[inline]
    pub fn overlaps(&self, o: &Aabb) -> bool {
        self.min.cmple(o.max).all() && o.min.cmple(self.max).all()
    }
}

#[derive(Debug, Clone, Copy)]
struct Node {
    bounds: Aabb,
    /// Leaf: first index into `order`; inner: index of the left child.
    start: u32,
    /// Leaf: number of items; inner: 0.
    count: u32,
    /// Inner: index of the right child.
    right: u32,
}

/// The hierarchy over a set of boxes (item i has box `boxes[i]`).
#[derive(Debug, Clone, Default)]
pub struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
    boxes: Vec<Aabb>,
}

impl Bvh {
    pub fn build(boxes: Vec<Aabb>) -> Bvh {
        let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
        let centre = |i: u32| (boxes[i as usize].min + boxes[i as usize].max) * 0.5;
        let mut nodes = Vec::with_capacity(2 * boxes.len() / LEAF + 1);
        if boxes.is_empty() {
            return Bvh { nodes, order, boxes };
        }
        // Explicit stack of (node index, range) to fill.
        nodes.push(Node { bounds: Aabb::EMPTY, start: 0, count: 0, right: 0 });
        let mut stack = vec![(0usize, 0usize, boxes.len())];
        while let Some((node, lo, hi)) = stack.pop() {
            let items = &mut order[lo..hi];
            let bounds = items.iter().fold(Aabb::EMPTY, |b, &i| b.union(boxes[i as usize]));
            if items.len() <= LEAF {
                nodes[node] = Node { bounds, start: lo as u32, count: items.len() as u32, right: 0 };
                continue;
            }
            let cb = items.iter().fold(Aabb::EMPTY, |b, &i| { let c = centre(i); Aabb { min: b.min.min(c), max: b.max.max(c) } });
            let ext = cb.max - cb.min;
            let axis = if ext.x >= ext.y && ext.x >= ext.z { 0 } else if ext.y >= ext.z { 1 } else { 2 };
            let mid = items.len() / 2;
            items.select_nth_unstable_by(mid, |&a, &b| centre(a)[axis].total_cmp(&centre(b)[axis]).then(a.cmp(&b)));
            let left = nodes.len();
            nodes.push(Node { bounds: Aabb::EMPTY, start: 0, count: 0, right: 0 });
            nodes.push(Node { bounds: Aabb::EMPTY, start: 0, count: 0, right: 0 });
            nodes[node] = Node { bounds, start: left as u32, count: 0, right: left as u32 + 1 };
            stack.push((left + 1, lo + mid, hi));
            stack.push((left, lo, lo + mid));
        }
        Bvh { nodes, order, boxes }
    }

    /// Calls `f(item)` for every item whose box overlaps `query` (closed).
    pub fn query(&self, query: &Aabb, mut f: impl FnMut(u32)) {
        if self.nodes.is_empty() {
            return;
        }
        let mut stack: [u32; 64] = [0; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if !node.bounds.overlaps(query) {
                continue;
            }
            if node.count > 0 {
                for &i in &self.order[node.start as usize..(node.start + node.count) as usize] {
                    if self.boxes[i as usize].overlaps(query) {
                        f(i);
                    }
                }
            } else {
                // Median splits keep the depth at log2(n / LEAF) + 1 < 62.
                stack[top] = node.right;
                stack[top + 1] = node.start;
                top += 2;
            }
        }
    }

    pub fn item_box(&self, i: u32) -> &Aabb {
        &self.boxes[i as usize]
    }
}
