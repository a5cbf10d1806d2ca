//! Figures with `plotters`, each written as SVG and PNG side by side: the
//! planner's convergence (certified incumbent and bound against BBNodes
//! and against seconds), the annealing baseline's Q1 and energy against
//! steps, and
//! grouped bars for the benches' tables. Axes carry values and names; the
//! legend sits in a strip of its own above the charts, so it never covers
//! a curve. Text is set in DejaVu Sans, shipped in `fonts/` with its
//! licence, so the PNGs look the same on every machine.
//!
//! ```no_run
//! use mixcone_grasp::planner::Progress;
//! let history = [
//!     Progress { nodes: 1, seconds: 0.1, incumbent: 0.0, bound: 0.3 },
//!     Progress { nodes: 40, seconds: 2.0, incumbent: 0.1, bound: 0.1 },
//! ];
//! mixcone_grasp::report::plots::convergence(&history, std::path::Path::new("out/convergence")).unwrap();
//! // wrote out/convergence.svg and out/convergence.png
//! ```

use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::anneal::AnnealPoint;
use crate::error::GraspError;
use crate::planner::Progress;

/// An RGB colour (plotters' own, re-exported for figures' callers).
pub use plotters::style::RGBColor as Colour;

/// The font every figure uses, registered once as "sans-serif".
static FONT: &[u8] = include_bytes!("../../fonts/DejaVuSans.ttf");

/// Registers the shipped font with plotters (idempotent).
pub fn register_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // the shipped file is a valid TrueType font: a failure here is a
        // broken build, and text would then fail to draw with an error
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Figure size in pixels (PNG) and user units (SVG).
const SIZE: (u32, u32) = (1000, 420);

/// One named curve: its points and colour.
pub struct Curve<'a> {
    /// Legend text.
    pub name: &'a str,
    /// `(x, y)` points, in order.
    pub points: Vec<(f64, f64)>,
    /// Line colour.
    pub colour: RGBColor,
}

/// A chart of curves over one x axis.
pub struct Panel<'a> {
    /// The x axis's name.
    pub x: &'a str,
    /// The y axis's name.
    pub y: &'a str,
    /// Its curves.
    pub curves: Vec<Curve<'a>>,
}

/// Writes `stem.svg` and `stem.png`: a title, a legend strip, and the
/// panels side by side.
pub fn line_figure(stem: &Path, title: &str, panels: &[Panel]) -> Result<(), GraspError> {
    register_fonts();
    let svg = with_extension(stem, "svg");
    let png = with_extension(stem, "png");
    draw_lines(
        SVGBackend::new(&svg, SIZE).into_drawing_area(),
        title,
        panels,
    )
    .map_err(|m| failed(&svg, m))?;
    draw_lines(
        BitMapBackend::new(&png, SIZE).into_drawing_area(),
        title,
        panels,
    )
    .map_err(|m| failed(&png, m))?;
    Ok(())
}

/// The planner's convergence: certified incumbent and bound against
/// BBNodes and against seconds (`stem.svg`, `stem.png`).
pub fn convergence(history: &[Progress], stem: &Path) -> Result<(), GraspError> {
    let against = |x: fn(&Progress) -> f64| {
        let incumbent = steps(history.iter().map(|p| (x(p), p.incumbent)));
        let bound = steps(history.iter().map(|p| (x(p), p.bound)));
        vec![
            Curve {
                name: "incumbent (certified Q1 lower bound)",
                points: incumbent,
                colour: RGBColor(200, 30, 30),
            },
            Curve {
                name: "bound (best open BBNode)",
                points: bound,
                colour: RGBColor(20, 90, 200),
            },
        ]
    };
    line_figure(
        stem,
        "Convergence of the two-level branch-and-bound",
        &[
            Panel {
                x: "BBNodes",
                y: "Q1",
                curves: against(|p| p.nodes as f64),
            },
            Panel {
                x: "seconds",
                y: "Q1",
                curves: against(|p| p.seconds),
            },
        ],
    )
}

/// The annealing baseline against steps: Q1 over the fixed directions
/// (the current state's and the best of a state with every contact) and
/// the energy (the current state's and the lowest), side by side
/// (`stem.svg`, `stem.png`).
pub fn anneal_energy(history: &[AnnealPoint], stem: &Path) -> Result<(), GraspError> {
    let of = |y: fn(&AnnealPoint) -> f64| -> Vec<(f64, f64)> {
        history.iter().map(|p| (p.step as f64, y(p))).collect()
    };
    let grey = RGBColor(150, 150, 150);
    let red = RGBColor(200, 30, 30);
    line_figure(
        stem,
        "Simulated annealing: Q1 and energy -(30 Q_VEW + 100 Q1) + distance terms",
        &[
            Panel {
                x: "steps",
                y: "Q1 (fixed directions)",
                curves: vec![
                    Curve {
                        name: "current state",
                        points: of(|p| p.q1),
                        colour: grey,
                    },
                    Curve {
                        name: "best so far",
                        points: of(|p| p.best_q1),
                        colour: red,
                    },
                ],
            },
            Panel {
                x: "steps",
                y: "energy",
                curves: vec![
                    Curve {
                        name: "current state",
                        points: of(|p| p.energy),
                        colour: grey,
                    },
                    Curve {
                        name: "best so far",
                        points: of(|p| p.best_energy),
                        colour: red,
                    },
                ],
            },
        ],
    )
}

/// Grouped bars: one group per label, one bar per series (`stem.svg`,
/// `stem.png`); a missing value leaves its bar out.
pub fn bar_figure(
    stem: &Path,
    title: &str,
    y: &str,
    labels: &[String],
    series: &[(&str, Vec<Option<f64>>)],
) -> Result<(), GraspError> {
    register_fonts();
    let svg = with_extension(stem, "svg");
    let png = with_extension(stem, "png");
    draw_bars(
        SVGBackend::new(&svg, SIZE).into_drawing_area(),
        title,
        y,
        labels,
        series,
    )
    .map_err(|m| failed(&svg, m))?;
    draw_bars(
        BitMapBackend::new(&png, SIZE).into_drawing_area(),
        title,
        y,
        labels,
        series,
    )
    .map_err(|m| failed(&png, m))?;
    Ok(())
}

/// The colours of successive series.
const PALETTE: [RGBColor; 6] = [
    RGBColor(200, 30, 30),
    RGBColor(20, 90, 200),
    RGBColor(30, 150, 60),
    RGBColor(230, 140, 20),
    RGBColor(120, 60, 170),
    RGBColor(90, 90, 90),
];

fn draw_bars<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    y: &str,
    labels: &[String],
    series: &[(&str, Vec<Option<f64>>)],
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    // the whole canvas, for text placed at the chart's pixel coordinates
    let canvas = root.clone();
    let root = root.titled(title, ("sans-serif", 22)).map_err(e)?;
    let (legend, chart_area) = root.split_vertically(36);
    let names: Vec<(&str, RGBColor)> = series
        .iter()
        .zip(PALETTE.iter().cycle())
        .map(|((n, _), c)| (*n, *c))
        .collect();
    draw_legend(&legend, &names).map_err(e)?;
    let top = series
        .iter()
        .flat_map(|(_, v)| v.iter().flatten())
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    let top = if top > 0.0 { 1.08 * top } else { 1.0 };
    let groups = labels.len().max(1);
    let mut chart = ChartBuilder::on(&chart_area)
        .margin(12)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..groups as f64, 0.0..top)
        .map_err(e)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_desc(y)
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(e)?;
    // each group's label under its centre
    let below =
        ("sans-serif", 14)
            .into_text_style(&canvas)
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Center,
                plotters::style::text_anchor::VPos::Top,
            ));
    for (g, label) in labels.iter().enumerate() {
        let (px, py) = chart.backend_coord(&(g as f64 + 0.5, 0.0));
        canvas
            .draw(&Text::new(label.clone(), (px, py + 8), below.clone()))
            .map_err(e)?;
    }
    let width = 0.8 / series.len().max(1) as f64;
    for (s, ((_, values), colour)) in series.iter().zip(PALETTE.iter().cycle()).enumerate() {
        let bars = values.iter().enumerate().filter_map(|(g, v)| {
            let v = (*v)?;
            v.is_finite().then(|| {
                let x0 = g as f64 + 0.1 + s as f64 * width;
                Rectangle::new([(x0, 0.0), (x0 + width, v)], colour.filled())
            })
        });
        chart.draw_series(bars).map_err(e)?;
    }
    root.present().map_err(e)
}

fn draw_lines<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    panels: &[Panel],
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(e)?;
    let (legend, charts) = root.split_vertically(36);
    let names: Vec<(&str, RGBColor)> = panels
        .first()
        .map(|p| p.curves.iter().map(|c| (c.name, c.colour)).collect())
        .unwrap_or_default();
    draw_legend(&legend, &names).map_err(e)?;
    let areas = charts.split_evenly((1, panels.len().max(1)));
    for (panel, area) in panels.iter().zip(&areas) {
        let finite = |f: fn(&(f64, f64)) -> f64| {
            panel
                .curves
                .iter()
                .flat_map(move |c| c.points.iter().map(f))
                .filter(|v| v.is_finite())
        };
        let x_max = finite(|p| p.0).fold(0.0, f64::max);
        let (y_lo, y_hi) = finite(|p| p.1).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let (y_lo, y_hi) = padded(y_lo, y_hi);
        let mut chart = ChartBuilder::on(area)
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..x_max.max(1e-9), y_lo..y_hi)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(panel.x)
            .y_desc(panel.y)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(e)?;
        for c in &panel.curves {
            let points = c
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite());
            chart
                .draw_series(LineSeries::new(points, c.colour.stroke_width(2)))
                .map_err(e)?;
        }
    }
    root.present().map_err(e)
}

/// A legend strip: a short line of each colour with its name.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    names: &[(&str, RGBColor)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut x = 80;
    for (name, colour) in names {
        area.draw(&PathElement::new(
            vec![(x, 18), (x + 30, 18)],
            colour.stroke_width(3),
        ))?;
        area.draw(&Text::new(
            name.to_string(),
            (x + 38, 9),
            ("sans-serif", 16),
        ))?;
        let (w, _) = area.estimate_text_size(name, &("sans-serif", 16).into_text_style(area))?;
        x += 38 + w as i32 + 40;
    }
    Ok(())
}

/// A y range around `[lo, hi]` with a margin, never empty.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let span = (hi - lo).max(1e-9 * (1.0 + hi.abs()));
    let lo = if lo >= 0.0 && lo < 0.3 * span {
        0.0
    } else {
        lo - 0.05 * span
    };
    (lo, hi + 0.05 * span)
}

/// A piecewise-constant curve through the points (each value holds until
/// the next point).
fn steps(points: impl Iterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (x, y) in points {
        if let Some(&(_, last)) = out.last() {
            out.push((x, last));
        }
        out.push((x, y));
    }
    out
}

fn with_extension(stem: &Path, ext: &str) -> PathBuf {
    let mut name = stem.as_os_str().to_owned();
    name.push(".");
    name.push(ext);
    PathBuf::from(name)
}

fn failed(path: &Path, message: String) -> GraspError {
    GraspError::Io {
        path: path.display().to_string(),
        source: std::io::Error::other(message),
    }
}
