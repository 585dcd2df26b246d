//! Greedy paths over the world map, equal scale on both axes.

use super::style::*;
use crate::report::error::ReportError;
use crate::report::world_map::{Obstacle2d, WorldMap2d};
use plotters::prelude::*;
use std::path::Path;

/// A path to draw, world-frame positions in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct LabeledPath {
    pub label: String,
    pub points: Vec<[f64; 2]>,
    /// Palette index of its colour.
    pub color: usize,
}

/// Side of the goal box, metres (the paper draws the goal as a grey box).
const GOAL_BOX_M: f64 = 0.2;

/// Draws obstacles, start, goal, the paths and (dashed) the shortest
/// collision-free path to a PNG at `path`. The map keeps 1 m = 1 m on both
/// axes: the data range of the shorter side is widened to the plot area's
/// aspect ratio.
pub fn plot_paths(
    path: &Path,
    map: &WorldMap2d,
    paths: &[LabeledPath],
    shortest: Option<(&[[f64; 2]], String)>,
    title: &str,
    size: PlotSize,
) -> Result<(), ReportError> {
    let err = plot_err(path);
    let mut b = map.bounds.unwrap_or_else(|| {
        let mut e = map.extent();
        for p in paths.iter().flat_map(|p| p.points.iter()) {
            e[0] = e[0].min(p[0]);
            e[1] = e[1].max(p[0]);
            e[2] = e[2].min(p[1]);
            e[3] = e[3].max(p[1]);
        }
        [e[0] - 0.3, e[1] + 0.3, e[2] - 0.3, e[3] + 0.3]
    });
    if !(b.iter().all(|v| v.is_finite()) && b[1] > b[0] && b[3] > b[2]) {
        return Err(ReportError::invalid(
            path.display().to_string(),
            format!("map bounds {b:?} are empty or not finite"),
        ));
    }

    let mut legend = Vec::new();
    for p in paths {
        legend.push((
            Swatch::Line {
                color: palette(p.color).to_rgba(),
                width: 3,
            },
            p.label.clone(),
        ));
    }
    if let Some((_, label)) = &shortest {
        legend.push((
            Swatch::Dashed {
                color: BLACK.to_rgba(),
                width: 2,
            },
            label.clone(),
        ));
    }
    legend.push((
        Swatch::Dot {
            color: RGBColor(30, 160, 60).to_rgba(),
        },
        "start".into(),
    ));
    legend.push((
        Swatch::Square {
            color: RGBColor(190, 190, 190).to_rgba(),
        },
        "goal".into(),
    ));
    legend.push((
        Swatch::Band {
            color: OBSTACLE.to_rgba(),
        },
        "obstacles".into(),
    ));

    ensure_parent(path)?;
    let root = BitMapBackend::new(path, (size.width, size.height)).into_drawing_area();
    root.fill(&WHITE).map_err(&err)?;
    let root = root.titled(title, (FONT, TITLE_PX)).map_err(&err)?;
    let lw = legend_width(&root, &legend, path)?;
    let (w, h) = root.dim_in_pixel();
    let (chart_area, legend_area) = root.split_horizontally(w.saturating_sub(lw));
    const MARGIN: u32 = 20;
    const XLA: u32 = 60;
    const YLA: u32 = 80;
    let pw = (w.saturating_sub(lw + 2 * MARGIN + YLA)).max(1) as f64;
    let ph = (h.saturating_sub(2 * MARGIN + XLA)).max(1) as f64;
    // Widen the narrower data side so metres per pixel match on both axes.
    let (dx, dy) = (b[1] - b[0], b[3] - b[2]);
    if dx / dy < pw / ph {
        let grow = dy * pw / ph - dx;
        b[0] -= grow / 2.0;
        b[1] += grow / 2.0;
    } else {
        let grow = dx * ph / pw - dy;
        b[2] -= grow / 2.0;
        b[3] += grow / 2.0;
    }
    let mut chart = ChartBuilder::on(&chart_area)
        .margin(MARGIN)
        .x_label_area_size(XLA)
        .y_label_area_size(YLA)
        .build_cartesian_2d(b[0]..b[1], b[2]..b[3])
        .map_err(&err)?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, LABEL_PX))
        .axis_desc_style((FONT, DESC_PX))
        .bold_line_style(GRID)
        .light_line_style(GRID_FINE)
        .draw()
        .map_err(&err)?;

    for o in &map.obstacles {
        let pts = outline(o);
        chart
            .draw_series(std::iter::once(Polygon::new(
                pts.clone(),
                OBSTACLE.filled(),
            )))
            .map_err(&err)?;
        let mut closed = pts;
        if let Some(f) = closed.first().copied() {
            closed.push(f);
        }
        chart
            .draw_series(LineSeries::new(closed, OBSTACLE_EDGE.stroke_width(1)))
            .map_err(&err)?;
    }
    if let Some((sp, _)) = &shortest {
        chart
            .draw_series(DashedLineSeries::new(
                sp.iter().map(|p| (p[0], p[1])),
                12,
                8,
                BLACK.stroke_width(2),
            ))
            .map_err(&err)?;
    }
    for p in paths {
        chart
            .draw_series(LineSeries::new(
                p.points.iter().map(|q| (q[0], q[1])),
                palette(p.color).stroke_width(3),
            ))
            .map_err(&err)?;
    }
    // Goal: grey box with a dotted circle of the goal tolerance.
    let (gx, gy, hb) = (map.goal[0], map.goal[1], GOAL_BOX_M / 2.0);
    chart
        .draw_series([
            Rectangle::new(
                [(gx - hb, gy - hb), (gx + hb, gy + hb)],
                RGBColor(190, 190, 190).filled(),
            ),
            Rectangle::new(
                [(gx - hb, gy - hb), (gx + hb, gy + hb)],
                BLACK.stroke_width(2),
            ),
        ])
        .map_err(&err)?;
    if map.goal_tolerance > 0.0 {
        let ring: Vec<(f64, f64)> = (0..=72)
            .map(|k| {
                let a = k as f64 / 72.0 * std::f64::consts::TAU;
                (
                    gx + map.goal_tolerance * a.cos(),
                    gy + map.goal_tolerance * a.sin(),
                )
            })
            .collect();
        chart
            .draw_series(DashedLineSeries::new(
                ring,
                4,
                4,
                BLACK.mix(0.6).stroke_width(1),
            ))
            .map_err(&err)?;
    }
    // Start: a dot with a short stroke along the start heading.
    let s = map.start;
    let arrow = 0.25;
    chart
        .draw_series([PathElement::new(
            vec![
                (s.x, s.y),
                (s.x + arrow * s.yaw.cos(), s.y + arrow * s.yaw.sin()),
            ],
            RGBColor(30, 160, 60).stroke_width(3),
        )])
        .map_err(&err)?;
    chart
        .draw_series([Circle::new((s.x, s.y), 8, RGBColor(30, 160, 60).filled())])
        .map_err(&err)?;
    draw_legend(&legend_area, &legend, path)?;
    root.present().map_err(&err)?;
    Ok(())
}

/// Outline of an obstacle as a polygon in metres (circles: 72 sides).
fn outline(o: &Obstacle2d) -> Vec<(f64, f64)> {
    match o {
        Obstacle2d::Circle { center, radius } => (0..72)
            .map(|k| {
                let a = k as f64 / 72.0 * std::f64::consts::TAU;
                (center[0] + radius * a.cos(), center[1] + radius * a.sin())
            })
            .collect(),
        Obstacle2d::Polygon { vertices } => vertices.iter().map(|v| (v[0], v[1])).collect(),
    }
}
