//! Figures: line and scatter charts written as SVG and PNG with plotters.
//!
//! PNG text is drawn with the bundled DejaVu Sans (fonts/, free licence), registered
//! with plotters' `ab_glyph` backend, so no system fontconfig is needed. Both files
//! are written atomically.

use crate::error::{Error, Result};
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

fn register_font() {
    static DONE: OnceLock<()> = OnceLock::new();
    DONE.get_or_init(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Style {
    Line,
    Dashed,
    Points,
}

/// One named series of (x, y) points.
#[derive(Debug, Clone)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub style: Style,
}

impl Series {
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points,
            style: Style::Line,
        }
    }
    pub fn dashed(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points,
            style: Style::Dashed,
        }
    }
    pub fn points(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points,
            style: Style::Points,
        }
    }
}

/// A chart: title, axis labels (with units), series, optional log axes.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
    pub x_log: bool,
    pub y_log: bool,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
];

const SIZE: (u32, u32) = (960, 640);

impl Chart {
    /// Writes `stem.svg` and `stem.png`; returns both paths.
    pub fn write(&self, stem: &Path) -> Result<Vec<PathBuf>> {
        register_font();
        let svg_path = stem.with_extension("svg");
        let png_path = stem.with_extension("png");
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
            self.draw(root)
                .map_err(|e| Error::Numerical(format!("plot {}: {e}", svg_path.display())))?;
        }
        crate::io::atomic_write(&svg_path, svg.as_bytes())?;
        let tmp = crate::io::temporary_sibling(&png_path);
        {
            let root = BitMapBackend::new(&tmp, SIZE).into_drawing_area();
            self.draw(root)
                .map_err(|e| Error::Numerical(format!("plot {}: {e}", png_path.display())))?;
        }
        crate::io::commit_temporary(&tmp, &png_path)?;
        Ok(vec![svg_path, png_path])
    }

    fn bounds(&self, log: bool, pick: impl Fn(&(f64, f64)) -> f64) -> (f64, f64) {
        let vals = self
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(&pick))
            .filter(|v| v.is_finite() && (!log || *v > 0.0));
        let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if !lo.is_finite() {
            return (0.0, 1.0);
        }
        if log {
            let (lo, hi) = if hi > lo {
                (lo, hi)
            } else {
                (lo / 2.0, lo * 2.0)
            };
            (lo / 1.1, hi * 1.1)
        } else {
            let pad = if hi > lo {
                0.05 * (hi - lo)
            } else {
                lo.abs().max(1.0) * 0.1
            };
            (lo - pad, hi + pad)
        }
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
    ) -> std::result::Result<(), String> {
        let (x0, x1) = self.bounds(self.x_log, |p| p.0);
        let (y0, y1) = self.bounds(self.y_log, |p| p.1);
        match (self.x_log, self.y_log) {
            (false, false) => self.draw_in(root, x0..x1, y0..y1),
            (true, false) => self.draw_in(root, (x0..x1).log_scale(), y0..y1),
            (false, true) => self.draw_in(root, x0..x1, (y0..y1).log_scale()),
            (true, true) => self.draw_in(root, (x0..x1).log_scale(), (y0..y1).log_scale()),
        }
    }

    /// The legend corner that covers the fewest data points (in axis fractions,
    /// log-scaled where the axis is), so the legend hides as little as possible.
    fn emptiest_corner(&self) -> SeriesLabelPosition {
        let (x0, x1) = self.bounds(self.x_log, |p| p.0);
        let (y0, y1) = self.bounds(self.y_log, |p| p.1);
        let frac = |v: f64, lo: f64, hi: f64, log: bool| {
            if log {
                (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
            } else {
                (v - lo) / (hi - lo)
            }
        };
        let pts: Vec<(f64, f64)> = self
            .series
            .iter()
            .flat_map(|s| s.points.iter())
            .map(|&(x, y)| (frac(x, x0, x1, self.x_log), frac(y, y0, y1, self.y_log)))
            .filter(|(u, v)| u.is_finite() && v.is_finite())
            .collect();
        let count = |right: bool, top: bool| {
            pts.iter()
                .filter(|(u, v)| {
                    (if right { *u > 0.55 } else { *u < 0.45 })
                        && (if top { *v > 0.65 } else { *v < 0.35 })
                })
                .count()
        };
        [
            (SeriesLabelPosition::UpperRight, count(true, true)),
            (SeriesLabelPosition::UpperLeft, count(false, true)),
            (SeriesLabelPosition::LowerRight, count(true, false)),
            (SeriesLabelPosition::LowerLeft, count(false, false)),
        ]
        .into_iter()
        .min_by_key(|(_, n)| *n)
        .map(|(p, _)| p)
        .unwrap_or(SeriesLabelPosition::UpperRight)
    }

    fn draw_in<DB, X, Y>(
        &self,
        root: DrawingArea<DB, plotters::coord::Shift>,
        x: X,
        y: Y,
    ) -> std::result::Result<(), String>
    where
        DB: DrawingBackend,
        X: AsRangedCoord<Value = f64>,
        Y: AsRangedCoord<Value = f64>,
        X::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y::CoordDescType: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let e = |err: &dyn std::fmt::Display| err.to_string();
        root.fill(&WHITE).map_err(|x| e(&x))?;
        // Tick positions accumulate round-off (a zero tick can come out as −2e-16):
        // values below 1e-9 of the axis span are zero.
        let span = |axis: fn(&(f64, f64)) -> f64| -> f64 {
            self.series
                .iter()
                .flat_map(|s| s.points.iter().map(axis))
                .filter(|v| v.is_finite())
                .fold(0.0, |m: f64, v| m.max(v.abs()))
        };
        let (x_span, y_span) = (span(|p| p.0), span(|p| p.1));
        let snap = |v: f64, span: f64| if v.abs() < 1e-9 * span { 0.0 } else { v };
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 24))
            .margin(16)
            .x_label_area_size(56)
            .y_label_area_size(96)
            .build_cartesian_2d(x, y)
            .map_err(|x| e(&x))?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .x_label_formatter(&|v| tick_label(snap(*v, x_span)))
            .y_label_formatter(&|v| tick_label(snap(*v, y_span)))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(|x| e(&x))?;
        for (i, s) in self.series.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let pts = s
                .points
                .iter()
                .copied()
                .filter(|(a, b)| a.is_finite() && b.is_finite());
            let anno = match s.style {
                Style::Line => chart.draw_series(LineSeries::new(pts, color.stroke_width(2))),
                Style::Dashed => {
                    chart.draw_series(DashedLineSeries::new(pts, 8, 6, color.stroke_width(2)))
                }
                Style::Points => chart.draw_series(pts.map(|p| Circle::new(p, 4, color.filled()))),
            }
            .map_err(|x| e(&x))?;
            if !s.label.is_empty() {
                let points = s.style == Style::Points;
                anno.label(s.label.clone()).legend(move |(lx, ly)| {
                    // A marker for point series, a line segment otherwise.
                    let marker =
                        Circle::new((lx + 10, ly), if points { 4 } else { 0 }, color.filled());
                    let line = PathElement::new(
                        if points {
                            vec![]
                        } else {
                            vec![(lx, ly), (lx + 20, ly)]
                        },
                        color.stroke_width(2),
                    );
                    EmptyElement::at((0, 0)) + marker + line
                });
            }
        }
        if self.series.iter().any(|s| !s.label.is_empty()) {
            chart
                .configure_series_labels()
                .position(self.emptiest_corner())
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 16))
                .draw()
                .map_err(|x| e(&x))?;
        }
        root.present().map_err(|x| e(&x))?;
        Ok(())
    }
}

/// A short tick label: up to 4 significant digits, trailing zeros dropped, and
/// scientific notation outside 1e-3 ≤ |v| < 1e5 (log axes give values such as
/// 4.000000004e-9 that must not print as such).
fn tick_label(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.3e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        format!("{m}e{e}")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn tick_labels_are_short() {
        assert_eq!(super::tick_label(4.000000004e-9), "4e-9");
        assert_eq!(super::tick_label(100.0), "100");
        assert_eq!(super::tick_label(0.25), "0.25");
        assert_eq!(super::tick_label(1.5e6), "1.5e6");
        assert_eq!(super::tick_label(-12.5), "-12.5");
    }

    use super::*;

    #[test]
    fn writes_svg_and_png() {
        let dir = std::env::temp_dir().join(format!("corr-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let chart = Chart {
            title: "t".into(),
            x_label: "wavelength (mm)".into(),
            y_label: "G".into(),
            series: vec![Series::line(
                "a",
                vec![(10.0, 1.0), (100.0, 2.0), (1000.0, 1.5)],
            )],
            x_log: true,
            y_log: false,
        };
        let files = chart.write(&dir.join("fig")).unwrap();
        let svg = std::fs::read_to_string(&files[0]).unwrap();
        assert!(svg.contains("wavelength (mm)"));
        let png = std::fs::read(&files[1]).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
