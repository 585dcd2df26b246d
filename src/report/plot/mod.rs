//! PNG figures (plotters, bitmap backend, DejaVu Sans through fontconfig).
//!
//! - [`plot_curves`]: per-episode curves of several algorithms, mean over
//!   seeds with a shaded +-1 sd band and a moving average (the paper's
//!   Figs. 6, 9, 13 for the return; also the success rate over episodes);
//! - [`plot_paths`]: greedy paths over the world's obstacles, start and goal
//!   marked, the shortest collision-free path dashed (Figs. 7, 10, 14, 15),
//!   equal scale on both axes;
//! - [`plot_bars`]: grouped bars per world, ours (mean +- sd) beside the
//!   paper's numbers, the lower bound as a dashed line (Fig. 16).
mod bars;
mod curves;
mod map;
mod style;

pub use bars::{plot_bars, Bar, BarGroup, BarSeries};
pub use curves::{aggregate, plot_curves, CurvePlot, CurveSet};
pub use map::{plot_paths, LabeledPath};
pub use style::{palette, PlotSize};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Pose2;
    use crate::report::run_dir::test_dir;
    use crate::report::world_map::{Obstacle2d, WorldMap2d};
    use std::path::Path;

    /// Width, height and RGB pixels of a PNG file.
    fn read_png(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
        let file = std::fs::File::open(path).unwrap();
        let mut dec = png::Decoder::new(file);
        dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        let ch = info.color_type.samples();
        let px = buf[..info.buffer_size()]
            .chunks(ch)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        (info.width, info.height, px)
    }

    fn assert_not_blank(px: &[[u8; 3]], must_contain: &[[u8; 3]]) {
        let non_white = px.iter().filter(|p| **p != [255, 255, 255]).count();
        assert!(
            non_white > px.len() / 100,
            "only {non_white} non-white pixels"
        );
        for c in must_contain {
            assert!(px.iter().any(|p| p == c), "colour {c:?} missing");
        }
    }

    /// A legend keeps its spacing while it fits and packs its rows closer
    /// (down to the text's height) when it would run off the figure.
    #[test]
    fn legend_rows_fit_the_panel() {
        let wanted = style::legend_row_spacing(800, 5);
        assert_eq!(wanted, (style::LEGEND_PX as i32 * 3) / 2 + 4);
        assert_eq!(style::legend_row_spacing(800, 1), wanted);
        for n in [10, 24, 30] {
            let row = style::legend_row_spacing(800, n);
            let last = style::LEGEND_TOP + (n as i32 - 1) * row + style::LEGEND_PX as i32 / 2;
            assert!(last <= 800, "{n} entries: the last row ends at {last} px of 800");
            assert!(row >= style::LEGEND_PX as i32 + 2 && row <= wanted, "{n} entries: spacing {row}");
        }
        // 24 entries (the paths figure of the full comparison) no longer fit at the full spacing.
        assert!(style::legend_row_spacing(800, 24) < wanted);
        // Too many to fit at all: rows stay legible, as close as the text allows.
        assert_eq!(style::legend_row_spacing(800, 200), style::LEGEND_PX as i32 + 2);
    }

    #[test]
    fn tick_text() {
        assert_eq!(style::tick(&20.0), "20");
        assert_eq!(style::tick(&(0.1 * 3.0)), "0.3");
        assert_eq!(style::tick(&-1.5), "-1.5");
        assert_eq!(style::tick(&-0.0000001), "0");
    }

    fn rgb(c: plotters::style::RGBColor) -> [u8; 3] {
        [c.0, c.1, c.2]
    }

    #[test]
    fn curve_plot_smoke() {
        let dir = test_dir("plot_curves");
        let curve = |seed: usize, speed: f64| -> Vec<f64> {
            (0..120)
                .map(|i| {
                    let t = i as f64;
                    -50.0
                        + 100.0 * (1.0 - (-t / speed).exp())
                        + 8.0 * ((t * 0.7 + seed as f64).sin())
                })
                .collect()
        };
        let sets = [
            CurveSet {
                label: "Pro-Dueling DQN".into(),
                runs: (0..3).map(|s| curve(s, 25.0)).collect(),
                color: 0,
            },
            CurveSet {
                label: "DQN".into(),
                runs: (0..3).map(|s| curve(s, 60.0)).collect(),
                color: 1,
            },
        ];
        let spec = CurvePlot {
            title: "Average reward per episode (test)".into(),
            y_label: "episode return".into(),
            ..CurvePlot::default()
        };
        let out = dir.join("plots/reward.png");
        plot_curves(&out, &sets, &spec, PlotSize::default()).unwrap();
        let (w, h, px) = read_png(&out);
        assert_eq!((w, h), (1400, 800));
        assert_not_blank(&px, &[rgb(palette(0)), rgb(palette(1))]);
        // nothing to draw is an error, not an empty picture
        let empty = [CurveSet {
            label: "x".into(),
            runs: vec![vec![]],
            color: 0,
        }];
        assert!(plot_curves(&dir.join("e.png"), &empty, &spec, PlotSize::default()).is_err());
    }

    #[test]
    fn map_plot_smoke_and_equal_scale() {
        let dir = test_dir("plot_map");
        let map = WorldMap2d {
            name: "t".into(),
            obstacles: vec![Obstacle2d::Circle {
                center: [0.0, 0.0],
                radius: 1.0,
            }],
            start: Pose2::new(-2.5, 0.0, 0.0),
            goal: [2.5, 0.0],
            goal_tolerance: 0.2,
            robot_radius: 0.105,
            bounds: Some([-3.0, 3.0, -1.5, 1.5]),
        };
        let arc: Vec<[f64; 2]> = (0..=40)
            .map(|k| {
                let a = std::f64::consts::PI * (1.0 - k as f64 / 40.0);
                [2.5 * a.cos(), 1.3 * a.sin()]
            })
            .collect();
        let paths = [LabeledPath {
            label: "Pro-Dueling DQN".into(),
            points: arc,
            color: 0,
        }];
        let sp = [[-2.5, 0.0], [0.0, 1.2], [2.5, 0.0]];
        let out = dir.join("paths.png");
        plot_paths(
            &out,
            &map,
            &paths,
            Some((&sp, "shortest path".into())),
            "Paths (test)",
            PlotSize::default(),
        )
        .unwrap();
        let (w, h, px) = read_png(&out);
        assert_eq!((w, h), (1400, 800));
        assert_not_blank(&px, &[rgb(palette(0)), rgb(style::OBSTACLE)]);
        // the disc must come out round: its widest grey row and tallest
        // grey column (text anti-aliasing adds only stray pixels) agree
        let grey = rgb(style::OBSTACLE);
        let row_max = (0..h)
            .map(|y| (0..w).filter(|&x| px[(y * w + x) as usize] == grey).count())
            .max()
            .unwrap_or(0);
        let col_max = (0..w)
            .map(|x| (0..h).filter(|&y| px[(y * w + x) as usize] == grey).count())
            .max()
            .unwrap_or(0);
        assert!(row_max > 100, "disc only {row_max} px wide");
        assert!(
            (row_max as i64 - col_max as i64).abs() <= 3,
            "disc is {row_max} x {col_max} px"
        );
    }

    #[test]
    fn bar_plot_smoke() {
        let dir = test_dir("plot_bars");
        let series = [
            BarSeries {
                label: "Pro-Dueling DQN (ours)".into(),
                color: 0,
                light: false,
            },
            BarSeries {
                label: "DQN (ours)".into(),
                color: 1,
                light: false,
            },
            BarSeries {
                label: "Pro-Dueling DQN (paper)".into(),
                color: 0,
                light: true,
            },
            BarSeries {
                label: "DQN (paper)".into(),
                color: 1,
                light: true,
            },
        ];
        let groups: Vec<BarGroup> = ["discrete", "u_shape", "mixed1"]
            .iter()
            .enumerate()
            .map(|(i, w)| BarGroup {
                label: w.to_string(),
                bars: vec![
                    Some(Bar {
                        value: 220.0 + i as f64,
                        sd: Some(12.0),
                    }),
                    Some(Bar {
                        value: 260.0,
                        sd: Some(20.0),
                    }),
                    Some(Bar {
                        value: 235.0,
                        sd: None,
                    }),
                    if i == 2 {
                        None
                    } else {
                        Some(Bar {
                            value: 283.0,
                            sd: None,
                        })
                    },
                ],
                reference: Some(200.0),
            })
            .collect();
        let out = dir.join("steps.png");
        plot_bars(
            &out,
            &series,
            &groups,
            "Steps (test)",
            "steps",
            "lower bound",
            PlotSize::default(),
        )
        .unwrap();
        let (w, h, px) = read_png(&out);
        assert_eq!((w, h), (1400, 800));
        assert_not_blank(&px, &[rgb(palette(0)), rgb(palette(1))]);
        let bad = [BarGroup {
            label: "x".into(),
            bars: vec![None],
            reference: None,
        }];
        assert!(plot_bars(&out, &series, &bad, "t", "s", "r", PlotSize::default()).is_err());
    }
}
