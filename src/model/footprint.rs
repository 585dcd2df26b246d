//! 2D footprints of 3D shapes in the ground plane, for planning, plots and
//! the "start is free, straight line is blocked" checks.
//!
//! A footprint is the projection onto the xy plane of the part of a shape
//! that could touch a ground robot: shapes entirely below
//! [`FOOTPRINT_Z_MIN`] (floor tiles, the ground plane) or entirely above
//! [`FOOTPRINT_Z_MAX`] (a shelf overhead) have none. The projection is of the
//! whole shape, not of its slice within the band, so a tilted shape gets a
//! footprint at least as large as the true slice (conservative).

use super::geometry::Shape;
use nalgebra::{Isometry3, Point2, Point3, Vector3};

/// Shapes reaching no higher than this (m above the world's z = 0) are
/// ignored: a robot drives over them.
pub const FOOTPRINT_Z_MIN: f64 = 0.02;
/// Shapes starting higher than this (m) are ignored: a ground robot passes
/// under them.
pub const FOOTPRINT_Z_MAX: f64 = 0.5;

/// Segments used to circumscribe tilted cylinders (polygon outside the
/// true ellipse, so the footprint errs on the side of "blocked").
const CIRCLE_SEGMENTS: usize = 32;

/// A footprint in the world's xy plane (metres).
#[derive(Debug, Clone, PartialEq)]
pub enum Footprint2d {
    /// A disc: upright cylinders and spheres.
    Circle {
        /// Centre (m).
        center: Point2<f64>,
        /// Radius (m).
        radius: f64,
    },
    /// A convex polygon, vertices counter-clockwise: boxes, tilted
    /// cylinders, meshes (their convex hull).
    Polygon {
        /// Corners (m), counter-clockwise.
        vertices: Vec<Point2<f64>>,
    },
}

impl Footprint2d {
    /// Euclidean distance from `p` to the footprint (0 inside it).
    pub fn distance_to_point(&self, p: Point2<f64>) -> f64 {
        match self {
            Self::Circle { center, radius } => ((p - center).norm() - radius).max(0.0),
            Self::Polygon { vertices } => {
                if polygon_contains(vertices, p) {
                    0.0
                } else {
                    edges(vertices)
                        .map(|(a, b)| point_segment_distance(p, a, b))
                        .fold(f64::INFINITY, f64::min)
                }
            }
        }
    }

    /// Distance from the segment `a`-`b` to the footprint (0 when they
    /// touch or overlap). A disc of radius r moving along the segment hits
    /// the footprint iff this is below r.
    pub fn distance_to_segment(&self, a: Point2<f64>, b: Point2<f64>) -> f64 {
        match self {
            Self::Circle { center, radius } => (point_segment_distance(*center, a, b) - radius).max(0.0),
            Self::Polygon { vertices } => {
                if polygon_contains(vertices, a) || polygon_contains(vertices, b) {
                    return 0.0;
                }
                let mut d = f64::INFINITY;
                for (p, q) in edges(vertices) {
                    if segments_intersect(a, b, p, q) {
                        return 0.0;
                    }
                    d = d
                        .min(point_segment_distance(p, a, b))
                        .min(point_segment_distance(a, p, q))
                        .min(point_segment_distance(b, p, q));
                }
                d
            }
        }
    }

    /// Axis-aligned bounds: (min corner, max corner).
    pub fn bounds(&self) -> (Point2<f64>, Point2<f64>) {
        match self {
            Self::Circle { center, radius } => (
                Point2::new(center.x - radius, center.y - radius),
                Point2::new(center.x + radius, center.y + radius),
            ),
            Self::Polygon { vertices } => {
                let mut lo = Point2::new(f64::INFINITY, f64::INFINITY);
                let mut hi = Point2::new(f64::NEG_INFINITY, f64::NEG_INFINITY);
                for v in vertices {
                    lo = lo.inf(v);
                    hi = hi.sup(v);
                }
                (lo, hi)
            }
        }
    }

    /// The footprint of `shape` placed at `pose` (shape frame -> world), or
    /// `None` when it lies outside the height band or is a plane.
    pub fn of_shape(shape: &Shape, pose: &Isometry3<f64>) -> Option<Self> {
        let (zmin, zmax) = z_range(shape, pose)?;
        if zmax <= FOOTPRINT_Z_MIN || zmin >= FOOTPRINT_Z_MAX {
            return None;
        }
        let c = pose.translation.vector;
        match shape {
            Shape::Sphere { radius } => Some(Self::Circle { center: Point2::new(c.x, c.y), radius: *radius }),
            Shape::Cylinder { radius, .. } if is_vertical(pose) => {
                Some(Self::Circle { center: Point2::new(c.x, c.y), radius: *radius })
            }
            _ => {
                let pts: Vec<Point2<f64>> =
                    hull_points(shape, pose).iter().map(|p| Point2::new(p.x, p.y)).collect();
                let hull = convex_hull(pts);
                (hull.len() >= 3).then_some(Self::Polygon { vertices: hull })
            }
        }
    }
}

/// The largest horizontal distance from the z axis through the origin of
/// `pose`'s parent frame to any point of the shape (m). Planes: 0 (they have
/// no extent a footprint could use).
pub(crate) fn max_xy_distance(shape: &Shape, pose: &Isometry3<f64>) -> f64 {
    let c = pose.translation.vector;
    let cxy = (c.x * c.x + c.y * c.y).sqrt();
    match shape {
        Shape::Plane { .. } => 0.0,
        Shape::Sphere { radius } => cxy + radius,
        Shape::Cylinder { radius, .. } if is_vertical(pose) => cxy + radius,
        Shape::Cylinder { radius, length } => {
            // The farthest point lies on one of the two rim circles; sample
            // them finely (inscribed, so at most r(1 - cos(0.25 deg)) short).
            let axis = pose.rotation * Vector3::z();
            let u = pose.rotation * Vector3::x();
            let v = pose.rotation * Vector3::y();
            let mut best = 0.0f64;
            for end in [-0.5, 0.5] {
                let centre = c + axis * (length * end);
                for i in 0..720 {
                    let t = i as f64 * std::f64::consts::TAU / 720.0;
                    let p = centre + (u * t.cos() + v * t.sin()) * *radius;
                    best = best.max((p.x * p.x + p.y * p.y).sqrt());
                }
            }
            best
        }
        _ => hull_points(shape, pose)
            .iter()
            .map(|p| (p.x * p.x + p.y * p.y).sqrt())
            .fold(0.0, f64::max),
    }
}

fn is_vertical(pose: &Isometry3<f64>) -> bool {
    (pose.rotation * Vector3::z()).z.abs() > 1.0 - 1e-9
}

/// Lowest and highest z of the shape in the parent frame; `None` for planes.
fn z_range(shape: &Shape, pose: &Isometry3<f64>) -> Option<(f64, f64)> {
    let cz = pose.translation.vector.z;
    match shape {
        Shape::Plane { .. } => None,
        Shape::Sphere { radius } => Some((cz - radius, cz + radius)),
        Shape::Cylinder { radius, length } => {
            let az = (pose.rotation * Vector3::z()).z.abs().min(1.0);
            let half = 0.5 * length * az + radius * (1.0 - az * az).sqrt();
            Some((cz - half, cz + half))
        }
        _ => {
            let pts = hull_points(shape, pose);
            let lo = pts.iter().map(|p| p.z).fold(f64::INFINITY, f64::min);
            let hi = pts.iter().map(|p| p.z).fold(f64::NEG_INFINITY, f64::max);
            (lo <= hi).then_some((lo, hi))
        }
    }
}

/// Points (in the parent frame) whose convex hull contains the shape: box
/// corners, mesh vertices, the corners of prisms circumscribing a cylinder.
fn hull_points(shape: &Shape, pose: &Isometry3<f64>) -> Vec<Point3<f64>> {
    match shape {
        Shape::Box { size } => {
            let h = size * 0.5;
            let mut out = Vec::with_capacity(8);
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        out.push(pose * Point3::new(sx * h.x, sy * h.y, sz * h.z));
                    }
                }
            }
            out
        }
        Shape::Cylinder { radius, length } => {
            // Circumscribed polygon: vertex radius r / cos(pi / n).
            let rr = radius / (std::f64::consts::PI / CIRCLE_SEGMENTS as f64).cos();
            let mut out = Vec::with_capacity(2 * CIRCLE_SEGMENTS);
            for z in [-0.5 * length, 0.5 * length] {
                for i in 0..CIRCLE_SEGMENTS {
                    let t = i as f64 * std::f64::consts::TAU / CIRCLE_SEGMENTS as f64;
                    out.push(pose * Point3::new(rr * t.cos(), rr * t.sin(), z));
                }
            }
            out
        }
        Shape::Sphere { radius } => {
            let r = *radius;
            let mut out = Vec::with_capacity(8);
            for sx in [-r, r] {
                for sy in [-r, r] {
                    for sz in [-r, r] {
                        out.push(pose * Point3::new(sx, sy, sz));
                    }
                }
            }
            out
        }
        Shape::Mesh(m) => m.vertices.iter().map(|v| pose * v).collect(),
        Shape::Plane { .. } => Vec::new(),
    }
}

/// The convex hull of `pts` by Andrew's monotone chain: counter-clockwise,
/// no repeated first vertex, collinear points and points within 1e-12 m of
/// another dropped. Used for footprints here and for the inflated
/// obstacles of `report::shortest_path` (through `convex_polygon::hull`).
pub fn convex_hull(mut pts: Vec<Point2<f64>>) -> Vec<Point2<f64>> {
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup_by(|a, b| (a.x - b.x).abs() < 1e-12 && (a.y - b.y).abs() < 1e-12);
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: Point2<f64>, a: Point2<f64>, b: Point2<f64>| (a - o).perp(&(b - o));
    let mut lower: Vec<Point2<f64>> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<Point2<f64>> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

fn edges(v: &[Point2<f64>]) -> impl Iterator<Item = (Point2<f64>, Point2<f64>)> + '_ {
    (0..v.len()).map(move |i| (v[i], v[(i + 1) % v.len()]))
}

/// Inside or on the boundary of a counter-clockwise convex polygon.
fn polygon_contains(v: &[Point2<f64>], p: Point2<f64>) -> bool {
    v.len() >= 3 && edges(v).all(|(a, b)| (b - a).perp(&(p - a)) >= 0.0)
}

pub(crate) fn point_segment_distance(p: Point2<f64>, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 { ((p - a).dot(&ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (p - (a + ab * t)).norm()
}

fn segments_intersect(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>, d: Point2<f64>) -> bool {
    let o = |p: Point2<f64>, q: Point2<f64>, r: Point2<f64>| (q - p).perp(&(r - p));
    let (d1, d2, d3, d4) = (o(c, d, a), o(c, d, b), o(a, b, c), o(a, b, d));
    ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0)) && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::xml::xyz_rpy;

    #[test]
    fn rotated_box_footprint_and_distances() {
        // A 2 x 1 box turned 90 degrees about z at (3, 0): spans x 2.5..3.5, y -1..1.
        let shape = Shape::Box { size: Vector3::new(2.0, 1.0, 0.5) };
        let f = Footprint2d::of_shape(&shape, &xyz_rpy([3.0, 0.0, 0.25], [0.0, 0.0, std::f64::consts::FRAC_PI_2]))
            .unwrap();
        let (lo, hi) = f.bounds();
        assert!((lo - Point2::new(2.5, -1.0)).norm() < 1e-9 && (hi - Point2::new(3.5, 1.0)).norm() < 1e-9);
        assert!((f.distance_to_point(Point2::new(0.0, 0.0)) - 2.5).abs() < 1e-9);
        assert_eq!(f.distance_to_point(Point2::new(3.0, 0.9)), 0.0);
        // Crossing segment with both ends outside: distance 0.
        assert_eq!(f.distance_to_segment(Point2::new(2.0, 0.0), Point2::new(4.0, 0.0)), 0.0);
        // Passing above the box: 0.5 m clear.
        assert!((f.distance_to_segment(Point2::new(2.0, 1.5), Point2::new(4.0, 1.5)) - 0.5).abs() < 1e-9);
    }

    #[test]
    fn height_band_filters_floor_and_overhead_shapes() {
        let b = Shape::Box { size: Vector3::new(1.0, 1.0, 0.01) };
        assert!(Footprint2d::of_shape(&b, &xyz_rpy([0.0, 0.0, 0.005], [0.0; 3])).is_none());
        assert!(Footprint2d::of_shape(&b, &xyz_rpy([0.0, 0.0, 1.0], [0.0; 3])).is_none());
        assert!(Footprint2d::of_shape(&b, &xyz_rpy([0.0, 0.0, 0.3], [0.0; 3])).is_some());
        let plane = Shape::Plane { normal: Vector3::z() };
        assert!(Footprint2d::of_shape(&plane, &Isometry3::identity()).is_none());
    }

    #[test]
    fn lying_cylinder_is_a_conservative_rectangle() {
        // Radius 0.1, length 1, lying along x: true footprint 1 x 0.2.
        let c = Shape::Cylinder { radius: 0.1, length: 1.0 };
        let pose = xyz_rpy([0.0, 0.0, 0.1], [0.0, std::f64::consts::FRAC_PI_2, 0.0]);
        let f = Footprint2d::of_shape(&c, &pose).unwrap();
        let (lo, hi) = f.bounds();
        assert!((hi.x - 0.5).abs() < 1e-9 && (lo.x + 0.5).abs() < 1e-9);
        assert!(hi.y >= 0.1 && hi.y < 0.101, "{hi}");
        assert!((max_xy_distance(&c, &pose) - (0.5f64.powi(2) + 0.01).sqrt()).abs() < 1e-5);
    }

    #[test]
    fn hull_drops_interior_and_collinear_points() {
        let pts = vec![
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(2.0, 0.0),
            Point2::new(2.0, 2.0),
            Point2::new(0.0, 2.0),
            Point2::new(1.0, 1.0),
        ];
        assert_eq!(convex_hull(pts).len(), 4);
    }
}
