//! The shortest path between two points among convex polygons: Dijkstra
//! over the tangent visibility graph (exact for polygonal obstacles).

use super::convex_polygon::{cross, ConvexPoly};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

#[derive(Clone, Copy, PartialEq)]
struct Item {
    dist: f64,
    node: usize,
}
impl Eq for Item {}
impl Ord for Item {
    fn cmp(&self, o: &Self) -> Ordering {
        o.dist.total_cmp(&self.dist).then(o.node.cmp(&self.node))
    }
}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// A graph node: its position and, for a polygon vertex, (polygon, vertex).
type Node = ([f64; 2], Option<(usize, usize)>);

/// Dijkstra over the tangent visibility graph: nodes are start, goal and
/// the polygon vertices not buried in another polygon; an edge joins two
/// nodes when the segment is tangent to the polygon at each vertex end (a
/// shortest path only bends around a vertex it wraps) and enters no
/// polygon. Exact for polygonal obstacles, overlapping ones included.
pub(crate) fn visibility_search(
    polys: &[ConvexPoly],
    start: [f64; 2],
    goal: [f64; 2],
) -> Option<(f64, Vec<[f64; 2]>)> {
    // (position, Some((polygon, vertex)) for polygon vertices)
    let mut nodes: Vec<Node> = vec![(start, None), (goal, None)];
    for (pi, p) in polys.iter().enumerate() {
        for (vi, &v) in p.v.iter().enumerate() {
            let buried = polys
                .iter()
                .enumerate()
                .any(|(qi, q)| qi != pi && q.strictly_contains(v));
            if !buried {
                nodes.push((v, Some((pi, vi))));
            }
        }
    }
    let tangent = |node: &Node, w: [f64; 2]| -> bool {
        let Some((pi, vi)) = node.1 else { return true };
        let p = &polys[pi];
        let m = p.v.len();
        let u = node.0;
        let (prev, next) = (p.v[(vi + m - 1) % m], p.v[(vi + 1) % m]);
        let c1 = cross(u, w, prev);
        let c2 = cross(u, w, next);
        let tol = 1e-12;
        !((c1 > tol && c2 < -tol) || (c1 < -tol && c2 > tol))
    };
    let visible = |a: [f64; 2], b: [f64; 2]| polys.iter().all(|p| !p.segment_enters(a, b));
    let len = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).hypot(a[1] - b[1]);

    let count = nodes.len();
    let mut dist = vec![f64::INFINITY; count];
    let mut prev = vec![usize::MAX; count];
    let mut done = vec![false; count];
    let mut heap = BinaryHeap::new();
    dist[0] = 0.0;
    heap.push(Item { dist: 0.0, node: 0 });
    // Edges are found lazily when a node is settled: most nodes far from
    // the optimum are never expanded.
    while let Some(Item { dist: d, node: a }) = heap.pop() {
        if done[a] {
            continue;
        }
        done[a] = true;
        if a == 1 {
            break;
        }
        let pa = nodes[a].0;
        for b in 0..count {
            if done[b] || b == a {
                continue;
            }
            let pb = nodes[b].0;
            let nd = d + len(pa, pb);
            if nd >= dist[b] {
                continue;
            }
            if tangent(&nodes[a], pb) && tangent(&nodes[b], pa) && visible(pa, pb) {
                dist[b] = nd;
                prev[b] = a;
                heap.push(Item { dist: nd, node: b });
            }
        }
    }
    if !dist[1].is_finite() {
        return None;
    }
    let mut path = vec![goal];
    let mut k = 1;
    while prev[k] != usize::MAX {
        k = prev[k];
        path.push(nodes[k].0);
    }
    path.reverse();
    Some((dist[1], path))
}
