//! Geodesic distance to a goal over a world's free space, on a grid: the
//! length of the shortest 8-connected grid path that keeps a disc of a given
//! radius clear of every obstacle footprint. Used as the potential of
//! potential-based reward shaping (`rl::reward::Shaping::Geodesic`), where
//! the straight-line distance would point into dead ends such as the U.

use super::World;
use nalgebra::Point2;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Distances (m) from every grid cell to the goal; `INFINITY` where the cell
/// is blocked or cannot reach the goal.
#[derive(Debug, Clone, PartialEq)]
pub struct GeodesicField {
    /// Centre of cell (0, 0), world frame (m).
    origin: [f64; 2],
    /// Cell size (m).
    resolution: f64,
    nx: usize,
    ny: usize,
    dist: Vec<f64>,
    /// Largest finite distance (what unreachable places get).
    max_finite: f64,
}

#[derive(PartialEq)]
struct Item(f64, usize);
impl Eq for Item {}
impl Ord for Item {
    fn cmp(&self, o: &Self) -> Ordering {
        // Min-heap on distance, then index, so the order is total and the
        // field does not depend on the heap's tie-breaking.
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
impl PartialOrd for Item {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

impl GeodesicField {
    /// The field of `goal` in `world`: a cell is free when its centre is at
    /// least `clearance` m from every footprint. The goal's own cell is free
    /// whatever its clearance. `bounds` = `[xmin, xmax, ymin, ymax]`
    /// (default: the footprints' extent, or 10 m around the goal in a world
    /// without any).
    pub fn to_goal(world: &World, goal: [f64; 2], clearance: f64, resolution: f64, bounds: Option<[f64; 4]>) -> Self {
        assert!(resolution > 0.0 && resolution.is_finite(), "resolution must be > 0");
        let b = bounds.unwrap_or_else(|| match world.bounds_2d() {
            Some((lo, hi)) => [lo.x, hi.x, lo.y, hi.y],
            None => [goal[0] - 5.0, goal[0] + 5.0, goal[1] - 5.0, goal[1] + 5.0],
        });
        let nx = (((b[1] - b[0]) / resolution).ceil() as usize).max(1) + 1;
        let ny = (((b[3] - b[2]) / resolution).ceil() as usize).max(1) + 1;
        let origin = [b[0], b[2]];
        let footprints = world.footprint_2d();
        let mut free = vec![false; nx * ny];
        for j in 0..ny {
            for i in 0..nx {
                let p = Point2::new(origin[0] + i as f64 * resolution, origin[1] + j as f64 * resolution);
                free[j * nx + i] = footprints.iter().all(|f| f.distance_to_point(p) >= clearance);
            }
        }
        let mut field = Self { origin, resolution, nx, ny, dist: vec![f64::INFINITY; nx * ny], max_finite: 0.0 };
        let Some(g) = field.cell_of(goal) else {
            // Goal outside the grid: nothing is reachable.
            return field;
        };
        free[g] = true;
        let diag = resolution * std::f64::consts::SQRT_2;
        let mut heap = BinaryHeap::new();
        field.dist[g] = 0.0;
        heap.push(Item(0.0, g));
        while let Some(Item(d, k)) = heap.pop() {
            if d > field.dist[k] {
                continue;
            }
            let (i, j) = ((k % nx) as i64, (k / nx) as i64);
            for (di, dj) in [(-1, -1), (0, -1), (1, -1), (-1, 0), (1, 0), (-1, 1), (0, 1), (1, 1)] {
                let (a, c) = (i + di, j + dj);
                if a < 0 || c < 0 || a >= nx as i64 || c >= ny as i64 {
                    continue;
                }
                let n = c as usize * nx + a as usize;
                // A diagonal move must not cut a blocked corner.
                if !free[n] || (di != 0 && dj != 0 && !(free[j as usize * nx + a as usize] && free[c as usize * nx + i as usize])) {
                    continue;
                }
                let nd = d + if di != 0 && dj != 0 { diag } else { resolution };
                if nd < field.dist[n] {
                    field.dist[n] = nd;
                    heap.push(Item(nd, n));
                }
            }
        }
        field.max_finite = field.dist.iter().copied().filter(|d| d.is_finite()).fold(0.0, f64::max);
        field
    }

    fn cell_of(&self, p: [f64; 2]) -> Option<usize> {
        let i = ((p[0] - self.origin[0]) / self.resolution).round();
        let j = ((p[1] - self.origin[1]) / self.resolution).round();
        if !(i >= 0.0 && j >= 0.0 && (i as usize) < self.nx && (j as usize) < self.ny) {
            return None;
        }
        Some(j as usize * self.nx + i as usize)
    }

    /// Geodesic distance (m) from `p` to the goal: the nearest cell's value
    /// plus the offset to that cell's centre, so the value changes smoothly
    /// enough for 3 cm steps. Places off the grid, blocked or cut off get the
    /// largest distance of the field.
    pub fn distance(&self, p: [f64; 2]) -> f64 {
        match self.cell_of(p) {
            Some(k) if self.dist[k].is_finite() => {
                let c = [
                    self.origin[0] + (k % self.nx) as f64 * self.resolution,
                    self.origin[1] + (k / self.nx) as f64 * self.resolution,
                ];
                self.dist[k] + (p[0] - c[0]).hypot(p[1] - c[1])
            }
            _ => self.max_finite,
        }
    }

    /// Cell size (m).
    pub fn resolution(&self) -> f64 {
        self.resolution
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{find_task, load_tasks, load_world, ModelSearchPath, TaskSpec};
    use std::path::PathBuf;

    fn paper_world(name: &str) -> (World, TaskSpec) {
        let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
        let tasks = load_tasks(&root.join("config/tasks.yaml")).unwrap();
        let task = find_task(&tasks, name).unwrap().clone();
        let world = load_world(&task.world_path(&root), &ModelSearchPath::from_env(&root)).unwrap();
        (world, task)
    }

    #[test]
    fn open_space_is_close_to_euclidean() {
        let world = World { name: "open".into(), models: Vec::new(), source: PathBuf::new() };
        let f = GeodesicField::to_goal(&world, [0.0, 0.0], 0.1, 0.05, Some([-3.0, 3.0, -3.0, 3.0]));
        for p in [[2.0f64, 0.0], [1.0, 1.0], [-2.0, 1.5]] {
            let e = p[0].hypot(p[1]);
            let d = f.distance(p);
            // 8-connected paths overestimate by at most 1 / cos(22.5 deg) - 1 = 8.2 %.
            assert!(d >= e - 1e-9 && d <= e * 1.083 + 0.05, "{p:?}: {d} vs {e}");
        }
        assert_eq!(f.distance([0.0, 0.0]), 0.0);
        assert_eq!(f.distance([50.0, 0.0]), f.distance([-50.0, 0.0]), "off the grid: the largest distance");
    }

    #[test]
    fn the_u_is_a_detour_not_a_shortcut() {
        // In the U world the goal lies behind the U's back wall: from inside
        // the U the way out and round is much longer than the straight line.
        let (world, task) = paper_world("u_shape");
        let f = GeodesicField::to_goal(&world, task.goal, 0.105, 0.05, None);
        let inside = [0.1, 0.4];
        let straight = (inside[0] - task.goal[0]).hypot(inside[1] - task.goal[1]);
        assert!(f.distance(inside) > straight + 1.5, "{} vs {straight}", f.distance(inside));
        // From the start it is longer than the straight line, yet finite.
        let s = [task.start_pose().x, task.start_pose().y];
        let d0 = f.distance(s);
        assert!(d0.is_finite() && d0 > (s[0] - task.goal[0]).hypot(s[1] - task.goal[1]));
        // And no shorter than the exact lower bound of the report's planner
        // (4.47 m for this world, README), minus the goal radius it uses.
        assert!(d0 > 4.47 - 0.2 - 0.05, "{d0}");
    }
}
