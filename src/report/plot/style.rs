//! Shared look: fonts, colours, the legend panel, error conversion.

use crate::report::error::ReportError;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Font family asked of fontconfig; DejaVu Sans on Debian.
pub(crate) const FONT: &str = "sans-serif";
pub(crate) const TITLE_PX: u32 = 30;
pub(crate) const LABEL_PX: u32 = 20;
pub(crate) const DESC_PX: u32 = 22;
pub(crate) const LEGEND_PX: u32 = 19;

/// Image size in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct PlotSize {
    /// Width in pixels (default: 1400).
    pub width: u32,
    /// Height in pixels (default: 800).
    pub height: u32,
}

impl Default for PlotSize {
    fn default() -> Self {
        Self {
            width: 1400,
            height: 800,
        }
    }
}

/// Colour `i` of a palette that stays readable on white and in greyscale
/// print (blue, red, green, purple, brown, teal).
pub fn palette(i: usize) -> RGBColor {
    const C: [RGBColor; 6] = [
        RGBColor(31, 100, 190),
        RGBColor(205, 40, 40),
        RGBColor(40, 150, 40),
        RGBColor(140, 80, 190),
        RGBColor(140, 86, 75),
        RGBColor(20, 150, 150),
    ];
    C[i % C.len()]
}

/// Obstacle fill: the paper's grey cylinders and walls.
pub(crate) const OBSTACLE: RGBColor = RGBColor(150, 150, 150);
pub(crate) const OBSTACLE_EDGE: RGBColor = RGBColor(90, 90, 90);
pub(crate) const GRID: RGBColor = RGBColor(225, 225, 225);
pub(crate) const GRID_FINE: RGBColor = RGBColor(242, 242, 242);

/// Turns any plotters error into a [`ReportError::Plot`] naming the file.
pub(crate) fn plot_err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> ReportError + '_ {
    move |e| ReportError::Plot {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// What a legend entry shows beside its text.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    Line { color: RGBAColor, width: u32 },
    Dashed { color: RGBAColor, width: u32 },
    Band { color: RGBAColor },
    Dot { color: RGBAColor },
    Square { color: RGBAColor },
}

/// Centre of the first legend row, in pixels from the panel's top.
pub(crate) const LEGEND_TOP: i32 = 70;

/// Pixels between legend rows: one and a half lines of legend text, or
/// less when that many rows would run off a panel `height` pixels tall
/// (a paths figure of 10 seeds x 2 algorithms has 24 entries), but never
/// closer than the text itself.
pub(crate) fn legend_row_spacing(height: u32, entries: usize) -> i32 {
    let text = LEGEND_PX as i32;
    let wanted = (text * 3) / 2 + 4;
    if entries < 2 {
        return wanted;
    }
    // The last row's text must end above the bottom edge.
    let room = height as i32 - LEGEND_TOP - text;
    let fits = room / (entries as i32 - 1);
    wanted.min(fits).max(text + 2)
}

/// Draws the legend as a column of entries at the top of `area` (a panel
/// beside the chart, so it never hides data).
pub(crate) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(Swatch, String)],
    path: &Path,
) -> Result<(), ReportError> {
    let err = plot_err(path);
    let font = TextStyle::from((FONT, LEGEND_PX).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    let row = legend_row_spacing(area.dim_in_pixel().1, entries.len());
    let x0 = 10;
    let x1 = 52;
    for (k, (swatch, label)) in entries.iter().enumerate() {
        let y = LEGEND_TOP + k as i32 * row;
        match *swatch {
            Swatch::Line { color, width } => area
                .draw(&PathElement::new(
                    vec![(x0, y), (x1, y)],
                    color.stroke_width(width),
                ))
                .map_err(&err)?,
            Swatch::Dashed { color, width } => {
                for s in (x0..x1).step_by(12) {
                    area.draw(&PathElement::new(
                        vec![(s, y), ((s + 7).min(x1), y)],
                        color.stroke_width(width),
                    ))
                    .map_err(&err)?;
                }
            }
            Swatch::Band { color } => area
                .draw(&Rectangle::new([(x0, y - 8), (x1, y + 8)], color.filled()))
                .map_err(&err)?,
            Swatch::Dot { color } => area
                .draw(&Circle::new(((x0 + x1) / 2, y), 8, color.filled()))
                .map_err(&err)?,
            Swatch::Square { color } => {
                area.draw(&Rectangle::new(
                    [(x0 + 11, y - 10), (x1 - 11, y + 10)],
                    color.filled(),
                ))
                .map_err(&err)?;
                area.draw(&Rectangle::new(
                    [(x0 + 11, y - 10), (x1 - 11, y + 10)],
                    BLACK.stroke_width(1),
                ))
                .map_err(&err)?
            }
        }
        area.draw(&Text::new(label.clone(), (x1 + 10, y), font.clone()))
            .map_err(&err)?;
    }
    Ok(())
}

/// Creates the parent directory of an output file.
pub(crate) fn ensure_parent(path: &Path) -> Result<(), ReportError> {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => {
            std::fs::create_dir_all(p).map_err(|e| ReportError::io(p, e))
        }
        _ => Ok(()),
    }
}

/// Width in pixels of a legend panel that fits these labels.
pub(crate) fn legend_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    entries: &[(Swatch, String)],
    path: &Path,
) -> Result<u32, ReportError> {
    let font = TextStyle::from((FONT, LEGEND_PX).into_font());
    let mut w = 0;
    for (_, label) in entries {
        w = w.max(
            area.estimate_text_size(label, &font)
                .map_err(plot_err(path))?
                .0,
        );
    }
    Ok(w + 52 + 10 + 40)
}

/// Axis tick text: no trailing zeros ("20", "0.25", "-1.5").
pub(crate) fn tick(v: &f64) -> String {
    let r = (v * 1e6).round() / 1e6;
    let s = format!("{r:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}
