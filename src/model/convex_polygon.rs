//! Convex polygons in the plane (metres) for the shortest-path bound:
//! containment and segment tests with a small tolerance (touching an edge
//! is free), hulls of point sets and the regular n-gons that stand in for
//! discs.

use super::footprint::convex_hull;
use nalgebra::Point2;
use std::f64::consts::PI;

/// The z component of `(a - o) x (b - o)`: positive when `o, a, b` turn
/// counter-clockwise.
pub(crate) fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// A convex polygon, counter-clockwise, with unit outward edge normals.
#[derive(Debug, Clone)]
pub(crate) struct ConvexPoly {
    pub(crate) v: Vec<[f64; 2]>,
    /// Normal of the edge from `v[i]` to `v[i+1]`.
    n: Vec<[f64; 2]>,
    bbox: [f64; 4],
}

/// Depth (metres) a point must reach inside a polygon to count as inside:
/// touching and sliding along an edge is free.
const EPS: f64 = 1e-9;

impl ConvexPoly {
    /// From a CCW hull of at least 3 points.
    pub(crate) fn new(v: Vec<[f64; 2]>) -> Self {
        let m = v.len();
        let mut n = Vec::with_capacity(m);
        let mut bbox = [
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for i in 0..m {
            let (a, b) = (v[i], v[(i + 1) % m]);
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let len = dx.hypot(dy);
            n.push([dy / len, -dx / len]);
            bbox[0] = bbox[0].min(a[0]);
            bbox[1] = bbox[1].max(a[0]);
            bbox[2] = bbox[2].min(a[1]);
            bbox[3] = bbox[3].max(a[1]);
        }
        Self { v, n, bbox }
    }

    pub(crate) fn strictly_contains(&self, p: [f64; 2]) -> bool {
        let b = self.bbox;
        if p[0] <= b[0] || p[0] >= b[1] || p[1] <= b[2] || p[1] >= b[3] {
            return false;
        }
        self.v
            .iter()
            .zip(&self.n)
            .all(|(v, n)| n[0] * (p[0] - v[0]) + n[1] * (p[1] - v[1]) < -EPS)
    }

    /// Does the segment reach deeper than `EPS` into the interior?
    /// (Cyrus-Beck clipping against the shrunken half-planes.)
    pub(crate) fn segment_enters(&self, p: [f64; 2], q: [f64; 2]) -> bool {
        let b = self.bbox;
        if p[0].max(q[0]) <= b[0]
            || p[0].min(q[0]) >= b[1]
            || p[1].max(q[1]) <= b[2]
            || p[1].min(q[1]) >= b[3]
        {
            return false;
        }
        let d = [q[0] - p[0], q[1] - p[1]];
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for (v, n) in self.v.iter().zip(&self.n) {
            let num = n[0] * (p[0] - v[0]) + n[1] * (p[1] - v[1]) + EPS;
            let den = n[0] * d[0] + n[1] * d[1];
            if den.abs() < 1e-15 {
                if num >= 0.0 {
                    return false;
                }
            } else if den > 0.0 {
                hi = hi.min(-num / den);
            } else {
                lo = lo.max(-num / den);
            }
            if lo >= hi {
                return false;
            }
        }
        lo < hi
    }
}

/// Counter-clockwise convex hull without collinear points
/// ([`convex_hull`], on plain coordinate pairs).
pub(crate) fn hull(pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    convex_hull(pts.into_iter().map(|p| Point2::new(p[0], p[1])).collect())
        .into_iter()
        .map(|p| [p.x, p.y])
        .collect()
}

/// Regular n-gon offsets of circumradius `rho` (inner) or of inradius `rho`
/// (outer: circumradius `rho / cos(pi/n)`).
pub(crate) fn ngon(rho: f64, n: usize, outer: bool) -> Vec<[f64; 2]> {
    let big = if outer {
        rho / (PI / n as f64).cos()
    } else {
        rho
    };
    (0..n)
        .map(|k| {
            let a = 2.0 * PI * k as f64 / n as f64;
            [big * a.cos(), big * a.sin()]
        })
        .collect()
}
