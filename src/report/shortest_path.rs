//! The shortest collision-free path for the robot: the lower bound that
//! greedy paths are compared with.
//!
//! Model: the robot is a disc of radius `r` (`inflation_radius`) moving
//! freely in the plane (no turning-radius limit, no start heading), so its
//! configuration space is the plane minus every obstacle grown by `r`
//! (Minkowski sum with a disc). A disc grows into a disc of radius R + r; a
//! convex polygon grows into a rounded polygon. The exact shortest path
//! among such shapes is made of tangent segments and arcs.
//!
//! Method: the grown obstacles are replaced by convex polygons twice, and a
//! visibility graph (exact for polygons) is searched over each:
//!
//! - inner: every arc is replaced by the regular n-gon INSCRIBED in it
//!   (vertices on the circle), so each polygon lies inside the true grown
//!   obstacle. Its free space contains the true free space, so the length
//!   found, `lower_m`, is <= the true shortest length: a valid lower bound
//!   (its path may clip the true obstacles by at most the sagitta
//!   `rho * (1 - cos(pi/n))`);
//! - outer: arcs are replaced by the CIRCUMSCRIBED n-gon (vertices at
//!   `rho / cos(pi/n)`), each polygon contains the true grown obstacle, so
//!   the path found is collision-free and `upper_m` >= the true length.
//!
//! The true shortest length lies in `[lower_m, upper_m]`. The gap is the
//! chord-versus-arc error, about `(pi/n)^2 / 2` of the wrapped arc lengths
//! (n = 64: 0.12 %, i.e. about 1 mm per metre of arc), plus nothing on the
//! straight parts.
//!
//! Steps: at constant linear speed `v` (0.15 m/s) and control period `dt`
//! (0.2 s) a step covers at most `v * dt` = 0.03 m of arc length, and any
//! path that ends within `goal_tolerance` of the goal is at least
//! `lower_m - goal_tolerance` long, so `min_steps = ceil((lower_m -
//! goal_tolerance) / (v * dt))` is a lower bound on the control steps of any
//! successful episode of a disc robot of radius `r`.
//!
//! Trap: the bound is for a disc robot of radius `r`. A non-circular robot
//! contains its inscribed disc, so passing the inscribed radius gives a
//! strict bound for it; the footprint radius (the smallest disc AROUND the
//! robot, the usual choice and the default) gives the tighter number, valid
//! when the robot is treated as that disc, as the learner's collision test
//! (a minimum laser range) effectively does.
//! Non-convex input polygons are rejected, not hulled (a hull is larger).
//!
//! The plane geometry (convex polygons, the n-gons) is in
//! [`crate::model::convex_polygon`], the search in [`crate::model::visibility`].

use super::error::ReportError;
use super::world_map::Obstacle2d;
use crate::model::convex_polygon::{cross, hull, ngon, ConvexPoly};
use crate::model::visibility::visibility_search;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Options of [`shortest_path`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerOptions {
    /// Radius by which obstacles are grown, metres (default: 0.105, the
    /// footprint radius of a TurtleBot3 Burger).
    pub inflation_radius: f64,
    /// Sides of the polygons that stand in for circles and rounded corners
    /// (default: 64; the bound gap shrinks as 1/n^2).
    pub circle_segments: usize,
    /// Constant linear speed, m/s (default: 0.15, the paper's).
    pub linear_speed: f64,
    /// Control period, s (default: 0.2, a 5 Hz laser).
    pub control_period: f64,
    /// Distance to the goal that counts as reached, metres (default: 0.0).
    pub goal_tolerance: f64,
}

impl Default for PlannerOptions {
    fn default() -> Self {
        Self {
            inflation_radius: 0.105,
            circle_segments: 64,
            linear_speed: 0.15,
            control_period: 0.2,
            goal_tolerance: 0.0,
        }
    }
}

/// Result of [`shortest_path`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShortestPath {
    /// Length among the inner approximations, metres: <= the true shortest.
    pub lower_m: f64,
    /// Waypoints of the inner path, start to goal.
    pub lower_path: Vec<[f64; 2]>,
    /// Length among the outer approximations, metres: >= the true shortest;
    /// `None` when the outer polygons close the way (a gap within the
    /// approximation band) or cover the start or goal.
    pub upper_m: Option<f64>,
    /// Waypoints of the outer (collision-free) path.
    pub upper_path: Option<Vec<[f64; 2]>>,
    /// Lower bound on control steps (module docs).
    pub min_steps: u32,
    /// Options used.
    pub options: PlannerOptions,
}

impl ShortestPath {
    /// The collision-free path when there is one, else the inner path.
    pub fn drawable_path(&self) -> &[[f64; 2]] {
        self.upper_path.as_deref().unwrap_or(&self.lower_path)
    }
}

/// Plans the lower bound from `start` to `goal` among `obstacles`.
pub fn shortest_path(
    obstacles: &[Obstacle2d],
    start: [f64; 2],
    goal: [f64; 2],
    opts: &PlannerOptions,
) -> Result<ShortestPath, ReportError> {
    validate(obstacles, start, goal, opts)?;
    let r = opts.inflation_radius;
    let n = opts.circle_segments;
    let mut inner = Vec::new();
    let mut outer = Vec::new();
    for (i, o) in obstacles.iter().enumerate() {
        if let Some(p) = grow(o, r, n, false) {
            inner.push((i, p));
        }
        if let Some(p) = grow(o, r, n, true) {
            outer.push((i, p));
        }
    }
    for (which, pt) in [("start", start), ("goal", goal)] {
        if let Some((index, _)) = inner.iter().find(|(_, p)| p.strictly_contains(pt)) {
            return Err(ReportError::PointBlocked {
                which,
                x: pt[0],
                y: pt[1],
                index: *index,
                radius: r,
            });
        }
    }
    let inner_polys: Vec<ConvexPoly> = inner.into_iter().map(|(_, p)| p).collect();
    let outer_polys: Vec<ConvexPoly> = outer.into_iter().map(|(_, p)| p).collect();
    let (lower_m, lower_path) =
        visibility_search(&inner_polys, start, goal).ok_or(ReportError::NoPath {
            start_x: start[0],
            start_y: start[1],
            goal_x: goal[0],
            goal_y: goal[1],
            radius: r,
        })?;
    let blocked = outer_polys
        .iter()
        .any(|p| p.strictly_contains(start) || p.strictly_contains(goal));
    let upper = if blocked {
        None
    } else {
        visibility_search(&outer_polys, start, goal)
    };
    let step = opts.linear_speed * opts.control_period;
    let need = (lower_m - opts.goal_tolerance).max(0.0);
    // The 1e-9 keeps an exact multiple from rounding up to one step more.
    let min_steps = (need / step - 1e-9).ceil().max(0.0) as u32;
    Ok(ShortestPath {
        lower_m,
        lower_path,
        upper_m: upper.as_ref().map(|u| u.0),
        upper_path: upper.map(|u| u.1),
        min_steps,
        options: opts.clone(),
    })
}

fn validate(
    obstacles: &[Obstacle2d],
    start: [f64; 2],
    goal: [f64; 2],
    opts: &PlannerOptions,
) -> Result<(), ReportError> {
    let finite = |p: [f64; 2]| p[0].is_finite() && p[1].is_finite();
    if !finite(start) || !finite(goal) {
        return Err(ReportError::invalid(
            "shortest path",
            format!("start {start:?} and goal {goal:?} must be finite"),
        ));
    }
    if !(opts.inflation_radius >= 0.0 && opts.inflation_radius.is_finite()) {
        return Err(ReportError::invalid(
            "planner inflation_radius",
            format!("{} must be a finite number >= 0", opts.inflation_radius),
        ));
    }
    if opts.circle_segments < 8 {
        return Err(ReportError::invalid(
            "planner circle_segments",
            format!("{} is below the minimum of 8", opts.circle_segments),
        ));
    }
    let step = opts.linear_speed * opts.control_period;
    if !(step > 0.0 && step.is_finite()) {
        return Err(ReportError::invalid(
            "planner linear_speed * control_period",
            format!("{step} must be positive"),
        ));
    }
    for (index, o) in obstacles.iter().enumerate() {
        match o {
            Obstacle2d::Circle { center, radius } => {
                if !(finite(*center) && radius.is_finite() && *radius >= 0.0) {
                    return Err(ReportError::BadObstacle {
                        index,
                        message: format!(
                            "circle at {center:?} radius {radius} is not finite and >= 0"
                        ),
                    });
                }
            }
            Obstacle2d::Polygon { vertices } => {
                if vertices.is_empty() || !vertices.iter().all(|v| finite(*v)) {
                    return Err(ReportError::BadObstacle {
                        index,
                        message: "polygon needs at least one vertex, all finite".into(),
                    });
                }
                if !is_convex(vertices) {
                    return Err(ReportError::BadObstacle {
                        index,
                        message: format!(
                            "polygon {vertices:?} is not convex (split it into convex parts)"
                        ),
                    });
                }
            }
        }
    }
    Ok(())
}

/// Convex (either winding, collinear vertices allowed) and simple. One or
/// two vertices (a point, a segment) count as convex.
fn is_convex(v: &[[f64; 2]]) -> bool {
    let pts: Vec<[f64; 2]> = {
        let mut p: Vec<[f64; 2]> = Vec::new();
        for &x in v {
            if p.last().map_or(true, |l: &[f64; 2]| {
                (l[0] - x[0]).hypot(l[1] - x[1]) > 1e-12
            }) {
                p.push(x);
            }
        }
        while p.len() > 1 && {
            let (f, l) = (p[0], p[p.len() - 1]);
            (f[0] - l[0]).hypot(f[1] - l[1]) <= 1e-12
        } {
            p.pop();
        }
        p
    };
    let m = pts.len();
    if m < 3 {
        return true;
    }
    let scale = v
        .iter()
        .fold(0.0f64, |s, p| s.max(p[0].abs()).max(p[1].abs()))
        .max(1.0);
    let tol = 1e-12 * scale * scale;
    let mut sign = 0.0;
    let mut turning = 0.0;
    for i in 0..m {
        let (a, b, c) = (pts[i], pts[(i + 1) % m], pts[(i + 2) % m]);
        let z = cross(a, b, c);
        if z.abs() > tol {
            if sign == 0.0 {
                sign = z.signum();
            } else if z.signum() != sign {
                return false;
            }
        }
        let h1 = (b[1] - a[1]).atan2(b[0] - a[0]);
        let h2 = (c[1] - b[1]).atan2(c[0] - b[0]);
        turning += super::metrics::wrap_angle(h2 - h1);
    }
    // A star polygon turns the same way at every vertex but winds twice.
    (turning.abs() - 2.0 * PI).abs() < 1e-6
}

/// The grown obstacle as a convex polygon; `None` when it has no interior.
fn grow(o: &Obstacle2d, r: f64, n: usize, outer: bool) -> Option<ConvexPoly> {
    let pts: Vec<[f64; 2]> = match o {
        Obstacle2d::Circle { center, radius } => {
            let rho = radius + r;
            if rho <= 0.0 {
                return None;
            }
            ngon(rho, n, outer)
                .into_iter()
                .map(|d| [center[0] + d[0], center[1] + d[1]])
                .collect()
        }
        Obstacle2d::Polygon { vertices } => {
            if r > 0.0 {
                let disc = ngon(r, n, outer);
                vertices
                    .iter()
                    .flat_map(|v| disc.iter().map(move |d| [v[0] + d[0], v[1] + d[1]]))
                    .collect()
            } else {
                vertices.clone()
            }
        }
    };
    let h = hull(pts);
    (h.len() >= 3).then(|| ConvexPoly::new(h))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::metrics::path_length;

    fn opts(r: f64, n: usize) -> PlannerOptions {
        PlannerOptions {
            inflation_radius: r,
            circle_segments: n,
            ..PlannerOptions::default()
        }
    }

    /// Two tangents and an arc around a disc of radius rho centred between
    /// start and goal at distance a each.
    fn around_disc(a: f64, rho: f64) -> f64 {
        2.0 * (a * a - rho * rho).sqrt() + rho * (PI - 2.0 * (rho / a).acos())
    }

    #[test]
    fn one_circle_matches_the_closed_form() {
        let obs = [Obstacle2d::Circle {
            center: [0.0, 0.0],
            radius: 0.4,
        }];
        let exact = around_disc(2.0, 0.5);
        for n in [16, 64, 256] {
            let sp = shortest_path(&obs, [-2.0, 0.0], [2.0, 0.0], &opts(0.1, n)).unwrap();
            let upper = sp.upper_m.unwrap();
            assert!(
                sp.lower_m <= exact && exact <= upper,
                "n={n}: {} {exact} {upper}",
                sp.lower_m
            );
            // gap of the order of (pi/n)^2 / 2 of the wrapped arc
            let arc = 0.5 * (PI - 2.0 * (0.5f64 / 2.0).acos());
            assert!(
                upper - sp.lower_m < arc * (PI / n as f64).powi(2),
                "n={n}: gap {}",
                upper - sp.lower_m
            );
            assert!((path_length(&sp.lower_path) - sp.lower_m).abs() < 1e-9);
            assert!((path_length(sp.upper_path.as_ref().unwrap()) - upper).abs() < 1e-9);
        }
        let sp = shortest_path(&obs, [-2.0, 0.0], [2.0, 0.0], &opts(0.1, 64)).unwrap();
        assert!((sp.lower_m - exact).abs() / exact < 2e-4);
        // the feasible path keeps out of the grown disc everywhere
        for w in sp.upper_path.unwrap().windows(2) {
            for k in 0..=50 {
                let t = k as f64 / 50.0;
                let p = [
                    w[0][0] + t * (w[1][0] - w[0][0]),
                    w[0][1] + t * (w[1][1] - w[0][1]),
                ];
                assert!(p[0].hypot(p[1]) >= 0.5 - 1e-9, "{p:?}");
            }
        }
        // steps: metres / (0.15 m/s * 0.2 s), rounded up
        assert_eq!(sp.min_steps, (sp.lower_m / 0.03).ceil() as u32);
    }

    #[test]
    fn wall_with_a_gap_goes_through_the_gap_round_the_corner() {
        // a wall along x = 0 (0.1 m thick) with a gap for y in (0.5, 1.0)
        let obs = [
            Obstacle2d::rect([0.0, -1.25], [0.1, 3.5]),
            Obstacle2d::rect([0.0, 2.0], [0.1, 2.0]),
        ];
        let r = 0.1;
        let sp = shortest_path(&obs, [-1.0, 0.0], [1.0, 0.0], &opts(r, 128)).unwrap();
        // Closed form: tangent from the start to the rounded corner (centre
        // (-0.05, 0.5), radius r), an arc to the top of it (heading +x),
        // 0.1 m along the grown wall top at y = 0.6, then the mirror image.
        let d = 0.95f64.hypot(0.5);
        let turn = 0.5f64.atan2(0.95) + (r / d).asin();
        let exact = 2.0 * ((d * d - r * r).sqrt() + r * turn) + 0.1;
        let upper = sp.upper_m.unwrap();
        assert!(
            sp.lower_m <= exact && exact <= upper,
            "{} {exact} {upper}",
            sp.lower_m
        );
        assert!(upper - sp.lower_m < 1e-3);
        for p in sp.upper_path.as_ref().unwrap() {
            if p[0].abs() <= 0.05 + r {
                assert!(p[1] > 0.5 && p[1] < 1.0, "crosses the wall at {p:?}");
            }
        }
        // a gap narrower than the robot (0.17 m < 2r): the path goes over
        // the top end of the wall, longer than the uninflated way round it
        let narrow = [
            Obstacle2d::rect([0.0, -1.25], [0.1, 3.5]),
            Obstacle2d::rect([0.0, 1.67], [0.1, 2.0]),
        ];
        let sp = shortest_path(&narrow, [-1.0, 0.0], [1.0, 0.0], &opts(r, 64)).unwrap();
        let over_top_uninflated = 2.0 * 0.95f64.hypot(2.67) + 0.1;
        assert!(sp.lower_m >= over_top_uninflated, "{}", sp.lower_m);
        assert!(
            sp.lower_path.iter().any(|p| p[1] > 2.67),
            "{:?}",
            sp.lower_path
        );
    }

    #[test]
    fn overlapping_polygons_and_no_inflation() {
        // a plus sign of two overlapping bars; start and goal left and right
        let obs = [
            Obstacle2d::rect([0.0, 0.0], [2.0, 0.2]),
            Obstacle2d::rect([0.0, 0.0], [0.2, 2.0]),
        ];
        let sp = shortest_path(&obs, [-1.5, 0.0], [1.5, 0.0], &opts(0.0, 64)).unwrap();
        let exact = 2.0 * 1.4f64.hypot(1.0) + 0.2;
        assert!((sp.lower_m - exact).abs() < 1e-9, "{}", sp.lower_m);
        assert!((sp.upper_m.unwrap() - exact).abs() < 1e-9);
        assert_eq!(sp.lower_path.len(), 4);
    }

    #[test]
    fn free_line_is_straight_and_steps_round_up() {
        let obs = [Obstacle2d::Circle {
            center: [0.0, 5.0],
            radius: 1.0,
        }];
        let sp = shortest_path(&obs, [0.0, 0.0], [3.0, 0.0], &opts(0.105, 64)).unwrap();
        assert_eq!(sp.lower_m, 3.0);
        assert_eq!(sp.lower_path, vec![[0.0, 0.0], [3.0, 0.0]]);
        assert_eq!(sp.min_steps, 100); // exactly 3 / 0.03, not 101
        let o = PlannerOptions {
            goal_tolerance: 0.2,
            ..opts(0.105, 64)
        };
        let sp = shortest_path(&obs, [0.0, 0.0], [3.01, 0.0], &o).unwrap();
        assert_eq!(sp.min_steps, 94); // (3.01 - 0.2) / 0.03 = 93.67
    }

    #[test]
    fn blocked_and_impossible_inputs_are_errors() {
        let obs = [Obstacle2d::Circle {
            center: [1.0, 0.0],
            radius: 0.2,
        }];
        match shortest_path(&obs, [0.75, 0.0], [3.0, 0.0], &opts(0.1, 64)) {
            Err(ReportError::PointBlocked {
                which: "start",
                index: 0,
                ..
            }) => {}
            other => panic!("{other:?}"),
        }
        // the goal boxed in by four walls
        let boxed = [
            Obstacle2d::rect([0.0, 1.0], [2.2, 0.2]),
            Obstacle2d::rect([0.0, -1.0], [2.2, 0.2]),
            Obstacle2d::rect([1.0, 0.0], [0.2, 2.2]),
            Obstacle2d::rect([-1.0, 0.0], [0.2, 2.2]),
        ];
        assert!(matches!(
            shortest_path(&boxed, [3.0, 0.0], [0.0, 0.0], &opts(0.1, 32)),
            Err(ReportError::NoPath { .. })
        ));
        let concave = [Obstacle2d::Polygon {
            vertices: vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [1.0, 0.5], [0.0, 2.0]],
        }];
        assert!(matches!(
            shortest_path(&concave, [-1.0, 0.0], [3.0, 0.0], &opts(0.1, 32)),
            Err(ReportError::BadObstacle { index: 0, .. })
        ));
        let star: Vec<[f64; 2]> = (0..5)
            .map(|k| {
                let a = 4.0 * PI * k as f64 / 5.0;
                [a.cos(), a.sin()]
            })
            .collect();
        assert!(!is_convex(&star));
        assert!(is_convex(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [2.0, 1.0]]));
        assert!(shortest_path(&[], [f64::NAN, 0.0], [1.0, 0.0], &opts(0.1, 32)).is_err());
        assert!(shortest_path(&[], [0.0, 0.0], [1.0, 0.0], &opts(-0.1, 32)).is_err());
    }

    #[test]
    fn a_segment_obstacle_grows_into_a_stadium() {
        // a zero-thickness wall from (0,-1) to (0,1), robot radius 0.2:
        // the path wraps the rounded end like a disc of radius 0.2 at (0, 1)
        let obs = [Obstacle2d::Polygon {
            vertices: vec![[0.0, -1.0], [0.0, 1.0]],
        }];
        let sp = shortest_path(&obs, [-1.0, 1.0], [1.0, 1.0], &opts(0.2, 128)).unwrap();
        let exact = around_disc(1.0, 0.2);
        assert!(sp.lower_m <= exact && exact <= sp.upper_m.unwrap());
        assert!(sp.upper_m.unwrap() - sp.lower_m < 1e-3);
    }
}
