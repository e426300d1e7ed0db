//! Line charts to SVG and PNG with plotters, with an embedded font (DejaVu Sans) so that text
//! renders on machines without system fonts.

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: Once = Once::new();

fn register_font() {
    FONT.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .map_err(|_| ())
            .expect("the embedded DejaVu font is valid");
        plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold())
            .map_err(|_| ())
            .expect("the embedded DejaVu font is valid");
    });
}

/// Writes one figure as `<stem>.svg` and `<stem>.png` (the extensions appended, since stems
/// such as `orbit_0.5619` contain dots), drawn by `svg` and `png` (the same drawing on each
/// backend) with the embedded font; the PNG goes through a partial file. `what` names the
/// figure in errors (`plot`, `map`).
pub fn save_figure(
    stem: &Path,
    size: (u32, u32),
    what: &str,
    svg: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<()>,
    png: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<()>,
) -> Result<()> {
    register_font();
    let with_ext = |ext: &str| {
        let mut name = stem.as_os_str().to_os_string();
        name.push(ext);
        std::path::PathBuf::from(name)
    };
    let svg_path = with_ext(".svg");
    let png_path = with_ext(".png");
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        svg(&root)?;
        root.present().map_err(|e| anyhow!("SVG {what}: {e}"))?;
    }
    crate::output::write_atomic(&svg_path, text.as_bytes())?;
    let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        png(&root)?;
        root.present()
            .map_err(|e| anyhow!("PNG {what} {}: {e}", png_path.display()))?;
    }
    crate::output::write_atomic(&png_path, &encode_png(&rgb, size)?)
}

/// PNG bytes of an RGB buffer: the encoder and settings plotters' own `save` uses, so the
/// files are the same, written through [`crate::output::write_atomic`] (never through a link).
fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>> {
    use image::ImageEncoder;
    let mut bytes = Vec::new();
    image::codecs::png::PngEncoder::new(&mut bytes)
        .write_image(rgb, w, h, image::ColorType::Rgb8)
        .map_err(|e| anyhow!("PNG encoding: {e}"))?;
    Ok(bytes)
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineStyle {
    /// Solid line.
    Solid,
    /// Dashed line.
    Dashed,
    /// Markers only.
    Points,
}

/// One series of a chart.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// `(x, y)` points; NaN breaks the line.
    pub points: Vec<(f64, f64)>,
    /// Drawing style.
    pub style: LineStyle,
    /// Palette index.
    pub color: usize,
}

/// A vertical marker line with a label (e.g. a natural frequency).
#[derive(Debug, Clone)]
pub struct Marker {
    /// Position on the x axis.
    pub x: f64,
    /// Text at the top.
    pub label: String,
    /// Major (solid, darker) or minor (dotted, lighter).
    pub major: bool,
}

/// A chart.
#[derive(Debug, Clone, Default)]
pub struct Chart {
    /// Title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Series.
    pub series: Vec<Series>,
    /// Vertical markers.
    pub markers: Vec<Marker>,
    /// Logarithmic y axis.
    pub log_y: bool,
    /// Equal scales on both axes (orbits).
    pub equal_axes: bool,
    /// Explicit x range.
    pub x_range: Option<(f64, f64)>,
    /// Explicit y range.
    pub y_range: Option<(f64, f64)>,
}

const PALETTE: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(127, 127, 127),
];

/// Palette colour `i`.
pub fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

impl Chart {
    /// Writes `<stem>.svg` and `<stem>.png` (1000×640 px by default).
    pub fn save(&self, stem: &Path, size: (u32, u32)) -> Result<()> {
        save_figure(stem, size, "plot", |r| self.draw(r), |r| self.draw(r))
    }

    fn bounds(&self) -> ((f64, f64), (f64, f64)) {
        let finite = |v: f64| v.is_finite() && (!self.log_y || v > 0.0);
        let mut xs = (f64::INFINITY, f64::NEG_INFINITY);
        let mut ys = (f64::INFINITY, f64::NEG_INFINITY);
        for s in &self.series {
            for &(x, y) in &s.points {
                if x.is_finite() && finite(y) {
                    xs = (xs.0.min(x), xs.1.max(x));
                    ys = (ys.0.min(y), ys.1.max(y));
                }
            }
        }
        if !xs.0.is_finite() {
            xs = (0.0, 1.0);
            ys = if self.log_y { (1e-3, 1.0) } else { (0.0, 1.0) };
        }
        if xs.1 <= xs.0 {
            xs = (xs.0 - 0.5, xs.1 + 0.5);
        }
        if ys.1 <= ys.0 {
            let d = if ys.0 == 0.0 { 1.0 } else { ys.0.abs() * 0.1 };
            ys = (ys.0 - d, ys.1 + d);
        }
        let xs = self.x_range.unwrap_or(xs);
        // headroom above the data for the legend and the marker labels
        let marked = !self.markers.is_empty();
        let mut ys = self.y_range.unwrap_or(if self.log_y {
            (ys.0 / 1.5, ys.1 * if marked { 10.0 } else { 1.5 })
        } else {
            let pad = 0.05 * (ys.1 - ys.0);
            (ys.0 - pad, ys.1 + if marked { 6.0 } else { 1.0 } * pad)
        });
        let mut xs = xs;
        if self.equal_axes {
            let half = 0.5 * (xs.1 - xs.0).max(ys.1 - ys.0);
            let (cx, cy) = (0.5 * (xs.0 + xs.1), 0.5 * (ys.0 + ys.1));
            xs = (cx - half, cx + half);
            ys = (cy - half, cy + half);
        }
        (xs, ys)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        self.draw_labelled(root, &[])
    }

    /// Writes `<stem>.svg` and `<stem>.png` with a text at each of `labels`, drawn over a dot at
    /// its point (e.g. each named resonance at its peak).
    pub fn save_labelled(
        &self,
        labels: &[PointLabel],
        stem: &Path,
        size: (u32, u32),
    ) -> Result<()> {
        save_figure(
            stem,
            size,
            "plot",
            |r| self.draw_labelled(r, labels),
            |r| self.draw_labelled(r, labels),
        )
    }

    fn draw_labelled<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        labels: &[PointLabel],
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let e = |err: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("plot: {err}");
        root.fill(&WHITE).map_err(e)?;
        let ((x0, x1), (y0, y1)) = self.bounds();
        let mut builder = ChartBuilder::on(root);
        builder
            .caption(&self.title, ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(78);
        if self.log_y {
            let mut chart = builder
                .build_cartesian_2d(x0..x1, (y0..y1).log_scale())
                .map_err(e)?;
            chart
                .configure_mesh()
                .x_desc(self.x_label.as_str())
                .y_desc(self.y_label.as_str())
                .label_style(("sans-serif", 15))
                .axis_desc_style(("sans-serif", 17))
                .y_label_formatter(&|v| format!("{v:.0e}"))
                .draw()
                .map_err(e)?;
            self.draw_markers(&mut chart, y0, y1).map_err(e)?;
            self.draw_series(&mut chart).map_err(e)?;
            draw_point_labels(&mut chart, labels, true).map_err(e)?;
            finish_legend(&mut chart, self.series.iter().any(|s| !s.label.is_empty()))
                .map_err(e)?;
        } else {
            let mut chart = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(e)?;
            chart
                .configure_mesh()
                .x_desc(self.x_label.as_str())
                .y_desc(self.y_label.as_str())
                .label_style(("sans-serif", 15))
                .axis_desc_style(("sans-serif", 17))
                .draw()
                .map_err(e)?;
            self.draw_markers(&mut chart, y0, y1).map_err(e)?;
            self.draw_series(&mut chart).map_err(e)?;
            draw_point_labels(&mut chart, labels, false).map_err(e)?;
            finish_legend(&mut chart, self.series.iter().any(|s| !s.label.is_empty()))
                .map_err(e)?;
        }
        Ok(())
    }

    fn draw_markers<'a, DB: DrawingBackend, Y>(
        &self,
        chart: &mut ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
        y0: f64,
        y1: f64,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
    where
        Y: Ranged<ValueType = f64>,
    {
        // labels in up to four rows under the top edge; majors are placed first, and a label
        // that would overlap the ones already in every row is left out (its line stays)
        let xr = chart.x_range();
        let (x0, x1) = (xr.start, xr.end);
        let char_w = 0.0075 * (x1 - x0);
        let mut order: Vec<usize> = (0..self.markers.len()).collect();
        order.sort_by_key(|&i| !self.markers[i].major);
        let mut rows: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 6];
        // the legend sits in the top right corner: labels there go to the lower rows
        let legend_x = x1 - 0.2 * (x1 - x0);
        for &i in &order {
            let m = &self.markers[i];
            let c = if m.major {
                RGBColor(90, 90, 90)
            } else {
                RGBColor(185, 185, 185)
            };
            let pts = vec![(m.x, y0), (m.x, y1)];
            if m.major {
                chart.draw_series(LineSeries::new(pts, c.stroke_width(1)))?;
            } else {
                chart.draw_series(DashedLineSeries::new(pts, 4, 4, c.stroke_width(1)))?;
            }
            let w = char_w * (m.label.chars().count() as f64 + 1.0);
            let span = (m.x + 0.2 * char_w, m.x + 0.2 * char_w + w);
            let first = if span.1 > legend_x { 4 } else { 0 };
            let Some(row) = (first..rows.len())
                .find(|&r| rows[r].iter().all(|&(a, b)| span.1 < a || span.0 > b))
            else {
                continue;
            };
            rows[row].push(span);
            let yl = if self.log_y {
                y1 / (y1 / y0).powf(0.035 * (row as f64 + 1.0))
            } else {
                y1 - (y1 - y0) * 0.035 * (row as f64 + 1.0)
            };
            chart.draw_series(std::iter::once(Text::new(
                m.label.clone(),
                (span.0, yl),
                ("sans-serif", if m.major { 13 } else { 11 })
                    .into_font()
                    .color(&c),
            )))?;
        }
        Ok(())
    }

    fn draw_series<'a, DB: DrawingBackend, Y>(
        &self,
        chart: &mut ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
    where
        Y: Ranged<ValueType = f64>,
    {
        for s in &self.series {
            let c = color(s.color);
            let segments = split_at_nan(&s.points, self.log_y);
            let mut first = true;
            for seg in segments {
                let anno = match s.style {
                    LineStyle::Solid => {
                        chart.draw_series(LineSeries::new(seg, c.stroke_width(2)))?
                    }
                    LineStyle::Dashed => {
                        chart.draw_series(DashedLineSeries::new(seg, 6, 4, c.stroke_width(2)))?
                    }
                    LineStyle::Points => {
                        chart.draw_series(seg.into_iter().map(|p| Circle::new(p, 3, c.filled())))?
                    }
                };
                if first && !s.label.is_empty() {
                    let style = s.style;
                    anno.label(s.label.clone())
                        .legend(move |(x, y)| match style {
                            LineStyle::Points => {
                                PathElement::new(vec![(x + 8, y), (x + 10, y)], c.stroke_width(6))
                            }
                            _ => PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)),
                        });
                    first = false;
                }
            }
        }
        Ok(())
    }
}

fn finish_legend<'a, DB: DrawingBackend + 'a, X: Ranged, Y: Ranged>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<X, Y>>,
    any: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    if any {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 14))
            .position(SeriesLabelPosition::UpperRight)
            .draw()?;
    }
    Ok(())
}

fn split_at_nan(points: &[(f64, f64)], log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let mut out = vec![Vec::new()];
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() && (!log_y || y > 0.0) {
            out.last_mut().expect("non-empty").push((x, y));
        } else if !out.last().expect("non-empty").is_empty() {
            out.push(Vec::new());
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

/// A text attached to a point of a chart.
#[derive(Debug, Clone)]
pub struct PointLabel {
    /// Position on the x axis.
    pub x: f64,
    /// Position on the y axis (the text sits just above it).
    pub y: f64,
    /// The text.
    pub text: String,
}

fn draw_point_labels<'a, DB: DrawingBackend, Y>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, Y>>,
    labels: &[PointLabel],
    log_y: bool,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    Y: Ranged<ValueType = f64>,
{
    let dark = RGBColor(20, 20, 20);
    // alternate the height of neighbouring labels so that close peaks stay readable
    let xr = chart.x_range();
    let near = 0.04 * (xr.end - xr.start);
    let mut placed: Vec<(f64, usize)> = Vec::new();
    for l in labels {
        if !(l.x.is_finite() && l.y.is_finite()) || (log_y && l.y <= 0.0) {
            continue;
        }
        let level = (0..4)
            .find(|k| !placed.iter().any(|(x, j)| (x - l.x).abs() < near && j == k))
            .unwrap_or(0);
        placed.push((l.x, level));
        let lift = 1.0 + 0.35 * (level as f64 + 1.0);
        let y = if log_y {
            l.y * lift
        } else {
            l.y + 0.04 * (level as f64 + 1.0) * l.y.abs().max(1e-300)
        };
        chart.draw_series(std::iter::once(Circle::new((l.x, l.y), 3, dark.filled())))?;
        chart.draw_series(std::iter::once(Text::new(
            l.text.clone(),
            (l.x, y),
            ("sans-serif", 13).into_font().color(&dark),
        )))?;
    }
    Ok(())
}
