//! Grouped bars: steps per world, ours beside the paper's (Fig. 16).

use super::style::*;
use crate::report::error::ReportError;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// One series of bars (one per group), e.g. "Pro-Dueling DQN (ours)".
#[derive(Debug, Clone, PartialEq)]
pub struct BarSeries {
    pub label: String,
    /// Palette index of its colour.
    pub color: usize,
    /// Drawn light with a solid outline (the paper's numbers), not filled.
    pub light: bool,
}

/// One bar: a value with an optional spread (drawn as an error bar).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bar {
    pub value: f64,
    pub sd: Option<f64>,
}

/// One group of bars (a world).
#[derive(Debug, Clone, PartialEq)]
pub struct BarGroup {
    pub label: String,
    /// One entry per series, in series order; `None` leaves a gap.
    pub bars: Vec<Option<Bar>>,
    /// Drawn as a dashed line across the group (the lower bound).
    pub reference: Option<f64>,
}

/// Draws the grouped bar chart to a PNG at `path`. `reference_label`
/// names the dashed per-group line in the legend.
pub fn plot_bars(
    path: &Path,
    series: &[BarSeries],
    groups: &[BarGroup],
    title: &str,
    y_label: &str,
    reference_label: &str,
    size: PlotSize,
) -> Result<(), ReportError> {
    let err = plot_err(path);
    if groups.is_empty() || series.is_empty() {
        return Err(ReportError::invalid(
            path.display().to_string(),
            "no bars to plot",
        ));
    }
    if let Some(g) = groups.iter().find(|g| g.bars.len() != series.len()) {
        return Err(ReportError::invalid(
            path.display().to_string(),
            format!(
                "group '{}' has {} bars for {} series",
                g.label,
                g.bars.len(),
                series.len()
            ),
        ));
    }
    let top = groups
        .iter()
        .flat_map(|g| {
            g.bars
                .iter()
                .flatten()
                .map(|b| b.value + b.sd.unwrap_or(0.0))
                .chain(g.reference)
        })
        .fold(0.0f64, f64::max);
    let y1 = if top > 0.0 { top * 1.15 } else { 1.0 };

    let mut legend: Vec<(Swatch, String)> = series
        .iter()
        .map(|s| {
            let c = palette(s.color);
            let sw = if s.light {
                Swatch::Band { color: c.mix(0.35) }
            } else {
                Swatch::Band { color: c.to_rgba() }
            };
            (sw, s.label.clone())
        })
        .collect();
    if groups.iter().any(|g| g.reference.is_some()) {
        legend.push((
            Swatch::Dashed {
                color: BLACK.to_rgba(),
                width: 2,
            },
            reference_label.to_string(),
        ));
    }
    if groups
        .iter()
        .any(|g| g.bars.iter().flatten().any(|b| b.sd.is_some()))
    {
        legend.push((
            Swatch::Line {
                color: BLACK.to_rgba(),
                width: 2,
            },
            "error bar: ±1 sd over seeds".into(),
        ));
    }

    ensure_parent(path)?;
    let full = BitMapBackend::new(path, (size.width, size.height)).into_drawing_area();
    full.fill(&WHITE).map_err(&err)?;
    let root = full.titled(title, (FONT, TITLE_PX)).map_err(&err)?;
    let lw = legend_width(&root, &legend, path)?;
    let (w, _) = root.dim_in_pixel();
    let (chart_area, legend_area) = root.split_horizontally(w.saturating_sub(lw));
    let n = groups.len();
    let mut chart = ChartBuilder::on(&chart_area)
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d(-0.5..n as f64 - 0.5, 0.0..y1)
        .map_err(&err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        // group names are drawn under the groups below, not at ticks
        .x_labels(0)
        .y_desc(y_label)
        .y_label_formatter(&tick)
        .label_style((FONT, LABEL_PX))
        .axis_desc_style((FONT, DESC_PX))
        .bold_line_style(GRID)
        .light_line_style(GRID_FINE)
        .draw()
        .map_err(&err)?;

    let k = series.len() as f64;
    let width = 0.8 / k;
    let value_font = TextStyle::from((FONT, 16).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Bottom));
    for (gi, g) in groups.iter().enumerate() {
        let left = gi as f64 - 0.4;
        for (si, (s, bar)) in series.iter().zip(&g.bars).enumerate() {
            let Some(bar) = bar else { continue };
            let c = palette(s.color);
            let (a, z) = (
                left + si as f64 * width + 0.01,
                left + (si + 1) as f64 * width - 0.01,
            );
            let fill = if s.light {
                c.mix(0.35).filled()
            } else {
                c.filled()
            };
            chart
                .draw_series([
                    Rectangle::new([(a, 0.0), (z, bar.value)], fill),
                    Rectangle::new([(a, 0.0), (z, bar.value)], c.stroke_width(2)),
                ])
                .map_err(&err)?;
            let mid = (a + z) / 2.0;
            let mut label_y = bar.value;
            if let Some(sd) = bar.sd {
                let cap = width * 0.2;
                let (lo, hi) = ((bar.value - sd).max(0.0), bar.value + sd);
                chart
                    .draw_series([
                        PathElement::new(vec![(mid, lo), (mid, hi)], BLACK.stroke_width(2)),
                        PathElement::new(
                            vec![(mid - cap, lo), (mid + cap, lo)],
                            BLACK.stroke_width(2),
                        ),
                        PathElement::new(
                            vec![(mid - cap, hi), (mid + cap, hi)],
                            BLACK.stroke_width(2),
                        ),
                    ])
                    .map_err(&err)?;
                label_y = hi;
            }
            chart
                .draw_series([Text::new(
                    format!("{:.0}", bar.value),
                    (mid, label_y + y1 * 0.01),
                    value_font.clone(),
                )])
                .map_err(&err)?;
        }
        if let Some(r) = g.reference {
            chart
                .draw_series(DashedLineSeries::new(
                    [(left, r), (left + 0.8, r)],
                    10,
                    6,
                    BLACK.stroke_width(2),
                ))
                .map_err(&err)?;
        }
    }
    let name_font = TextStyle::from((FONT, DESC_PX).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Center, VPos::Top));
    for (gi, g) in groups.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(gi as f64, 0.0));
        full.draw(&Text::new(
            g.label.clone(),
            (px, py + 12),
            name_font.clone(),
        ))
        .map_err(&err)?;
    }
    draw_legend(&legend_area, &legend, path)?;
    root.present().map_err(&err)?;
    Ok(())
}
