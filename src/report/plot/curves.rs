//! Per-episode curves over seeds: the reward figure and the success figure.

use super::style::*;
use crate::report::error::ReportError;
use crate::report::metrics::{rolling_mean, MeanSd};
use plotters::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One algorithm's curve: one value series per seed (index 0 = the first
/// episode); runs may differ in length.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveSet {
    /// Legend label (e.g. "Pro-Dueling DQN").
    pub label: String,
    pub runs: Vec<Vec<f64>>,
    /// Palette index of its colour.
    pub color: usize,
}

/// What a curve figure shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CurvePlot {
    /// Title (default: empty).
    pub title: String,
    /// X axis description (default: "episode").
    pub x_label: String,
    /// Y axis description (default: empty).
    pub y_label: String,
    /// Window of the moving average drawn thick over the per-episode mean;
    /// 0 or 1 draws the mean itself thick (default: 10).
    pub moving_average: usize,
    /// Fixed y range; `None` fits the data (default: none).
    pub y_range: Option<(f64, f64)>,
    /// Number of the first episode, for the x axis (default: 1).
    pub first_episode: u32,
    /// A dashed horizontal line at this value, with its legend text
    /// (default: none).
    pub reference: Option<(f64, String)>,
}

impl Default for CurvePlot {
    fn default() -> Self {
        Self {
            title: String::new(),
            x_label: "episode".into(),
            y_label: String::new(),
            moving_average: 10,
            y_range: None,
            first_episode: 1,
            reference: None,
        }
    }
}

/// Mean (and sd when 2+ runs have the index) at each index held by at
/// least one run, up to the longest run.
pub fn aggregate(runs: &[Vec<f64>]) -> Vec<MeanSd> {
    let len = runs.iter().map(Vec::len).max().unwrap_or(0);
    (0..len)
        .filter_map(|i| {
            let vals: Vec<f64> = runs.iter().filter_map(|r| r.get(i).copied()).collect();
            MeanSd::of(&vals)
        })
        .collect()
}

/// Draws the figure to a PNG at `path`.
pub fn plot_curves(
    path: &Path,
    sets: &[CurveSet],
    spec: &CurvePlot,
    size: PlotSize,
) -> Result<(), ReportError> {
    let err = plot_err(path);
    let ma = spec.moving_average.max(1);
    // Thin line: per-episode mean over seeds. Thick line and band: mean and
    // sd over seeds of each seed's own moving average, so the band shows
    // the spread between seeds rather than episode-to-episode noise.
    let raw: Vec<Vec<MeanSd>> = sets.iter().map(|s| aggregate(&s.runs)).collect();
    let smooth: Vec<Vec<MeanSd>> = sets
        .iter()
        .map(|s| {
            let runs: Vec<Vec<f64>> = s.runs.iter().map(|r| rolling_mean(r, ma)).collect();
            aggregate(&runs)
        })
        .collect();
    let len = raw.iter().map(Vec::len).max().unwrap_or(0);
    if len == 0 {
        return Err(ReportError::invalid(
            path.display().to_string(),
            "no data to plot (every run is empty)",
        ));
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    // The raw band is not drawn, so only the raw means count for the range.
    for m in raw.iter().flatten() {
        lo = lo.min(m.mean);
        hi = hi.max(m.mean);
    }
    for m in smooth.iter().flatten() {
        let sd = m.sd.unwrap_or(0.0);
        lo = lo.min(m.mean - sd);
        hi = hi.max(m.mean + sd);
    }
    let (y0, y1) = spec.y_range.unwrap_or_else(|| {
        let pad = ((hi - lo) * 0.05).max(1e-6);
        (lo - pad, hi + pad)
    });
    let x0 = spec.first_episode as f64;
    let x1 = x0 + (len.max(2) - 1) as f64;

    let mut legend = Vec::new();
    for (s, a) in sets.iter().zip(&smooth) {
        let c = palette(s.color);
        let n = s.runs.iter().filter(|r| !r.is_empty()).count();
        let seeds = if n == 1 {
            "1 run".to_string()
        } else {
            format!("mean of {n} seeds")
        };
        if ma > 1 {
            legend.push((
                Swatch::Line {
                    color: c.to_rgba(),
                    width: 3,
                },
                format!("{}: moving average of {ma}", s.label),
            ));
            legend.push((
                Swatch::Line {
                    color: c.mix(0.45),
                    width: 1,
                },
                format!("{}: per episode, {seeds}", s.label),
            ));
        } else {
            legend.push((
                Swatch::Line {
                    color: c.to_rgba(),
                    width: 3,
                },
                format!("{}, {seeds}", s.label),
            ));
        }
        if a.iter().any(|m| m.sd.is_some()) {
            legend.push((
                Swatch::Band { color: c.mix(0.2) },
                format!("{}: ±1 sd over seeds", s.label),
            ));
        }
    }

    if let Some((_, label)) = &spec.reference {
        legend.push((
            Swatch::Dashed {
                color: BLACK.mix(0.7),
                width: 2,
            },
            label.clone(),
        ));
    }

    ensure_parent(path)?;
    let root = BitMapBackend::new(path, (size.width, size.height)).into_drawing_area();
    root.fill(&WHITE).map_err(&err)?;
    let root = root.titled(&spec.title, (FONT, TITLE_PX)).map_err(&err)?;
    let lw = legend_width(&root, &legend, path)?;
    let (w, _) = root.dim_in_pixel();
    let (chart_area, legend_area) = root.split_horizontally(w.saturating_sub(lw));
    let mut chart = ChartBuilder::on(&chart_area)
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(&err)?;
    chart
        .configure_mesh()
        .x_desc(spec.x_label.as_str())
        .y_desc(spec.y_label.as_str())
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style((FONT, LABEL_PX))
        .axis_desc_style((FONT, DESC_PX))
        .bold_line_style(GRID)
        .light_line_style(GRID_FINE)
        .draw()
        .map_err(&err)?;

    let clamp = |v: f64| v.clamp(y0, y1);
    for ((s, r), a) in sets.iter().zip(&raw).zip(&smooth) {
        let c = palette(s.color);
        let xs = |i: usize| x0 + i as f64;
        if a.iter().any(|m| m.sd.is_some()) {
            let mut band: Vec<(f64, f64)> = a
                .iter()
                .enumerate()
                .map(|(i, m)| (xs(i), clamp(m.mean + m.sd.unwrap_or(0.0))))
                .collect();
            band.extend(
                a.iter()
                    .enumerate()
                    .rev()
                    .map(|(i, m)| (xs(i), clamp(m.mean - m.sd.unwrap_or(0.0)))),
            );
            chart
                .draw_series(std::iter::once(Polygon::new(band, c.mix(0.2).filled())))
                .map_err(&err)?;
        }
        if ma > 1 {
            chart
                .draw_series(LineSeries::new(
                    r.iter().enumerate().map(|(i, m)| (xs(i), m.mean)),
                    c.mix(0.35).stroke_width(1),
                ))
                .map_err(&err)?;
        }
        chart
            .draw_series(LineSeries::new(
                a.iter().enumerate().map(|(i, m)| (xs(i), m.mean)),
                c.stroke_width(3),
            ))
            .map_err(&err)?;
    }
    if let Some((v, _)) = &spec.reference {
        chart
            .draw_series(DashedLineSeries::new(
                [(x0, *v), (x1, *v)],
                10,
                6,
                BLACK.mix(0.7).stroke_width(2),
            ))
            .map_err(&err)?;
    }
    draw_legend(&legend_area, &legend, path)?;
    root.present().map_err(&err)?;
    Ok(())
}
