//! The map of a study over two varied keys: a heat map of the largest p2p of every point, with
//! the stability boundary (between points whose rows are all stable and points with unstable
//! rows) drawn as thick lines along the cell edges; SVG and PNG.

use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// A heat map on a rectilinear grid.
#[derive(Debug, Clone)]
pub struct HeatMap {
    /// Title.
    pub title: String,
    /// x-axis label (the faster key).
    pub x_label: String,
    /// y-axis label (the slower key).
    pub y_label: String,
    /// Label of the colour scale.
    pub value_label: String,
    /// x values (any order).
    pub xs: Vec<f64>,
    /// y values (any order).
    pub ys: Vec<f64>,
    /// `values[iy][ix]`; `None`: no value (failed point).
    pub values: Vec<Vec<Option<f64>>>,
    /// `stable[iy][ix]`: every row stable (`Some(true)`), some unstable, or no verdict.
    pub stable: Vec<Vec<Option<bool>>>,
}

/// Cell edges of sorted values: midpoints, the outer cells as wide as their neighbours.
fn edges(sorted: &[f64]) -> Vec<f64> {
    let n = sorted.len();
    if n == 1 {
        let h = (sorted[0].abs() * 0.1).max(0.5);
        return vec![sorted[0] - h, sorted[0] + h];
    }
    let mut e = Vec::with_capacity(n + 1);
    e.push(sorted[0] - (sorted[1] - sorted[0]) / 2.0);
    for w in sorted.windows(2) {
        e.push((w[0] + w[1]) / 2.0);
    }
    e.push(sorted[n - 1] + (sorted[n - 1] - sorted[n - 2]) / 2.0);
    e
}

fn order(v: &[f64]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    idx
}

/// A perceptually ordered colour for `t` in [0, 1] (viridis, five stops).
fn colour(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |x: f64, y: f64| (x + (y - x) * f).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

impl HeatMap {
    /// Writes `<stem>.svg` and `<stem>.png`.
    pub fn save(&self, stem: &Path, size: (u32, u32)) -> Result<()> {
        rotordyn_io::plot::save_figure(stem, size, "map", |r| self.draw(r), |r| self.draw(r))
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let e = |x: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("map: {x:?}");
        root.fill(&WHITE).map_err(e)?;
        let (w, _) = root.dim_in_pixel();
        let (main, bar) = root.split_horizontally(w.saturating_sub(130));
        let ox = order(&self.xs);
        let oy = order(&self.ys);
        let sx: Vec<f64> = ox.iter().map(|&i| self.xs[i]).collect();
        let sy: Vec<f64> = oy.iter().map(|&i| self.ys[i]).collect();
        let (ex, ey) = (edges(&sx), edges(&sy));
        let (log, tlo, thi) = self.colour_range();
        let tf = |v: f64| if log { v.log10() } else { v };
        let scale = |v: f64| (tf(v) - tlo) / (thi - tlo);

        let mut chart = ChartBuilder::on(&main)
            .caption(&self.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(ex[0]..ex[ex.len() - 1], ey[0]..ey[ey.len() - 1])
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 15))
            .draw()
            .map_err(e)?;
        let label = sx.len() * sy.len() <= 144;
        for (py, &iy) in oy.iter().enumerate() {
            for (px, &ix) in ox.iter().enumerate() {
                let cell = [(ex[px], ey[py]), (ex[px + 1], ey[py + 1])];
                let v = self.values[iy][ix];
                let fill = match v {
                    Some(v) if v.is_finite() => colour(scale(v)),
                    _ => RGBColor(200, 200, 200),
                };
                chart
                    .draw_series(std::iter::once(Rectangle::new(cell, fill.filled())))
                    .map_err(e)?;
                let centre = ((ex[px] + ex[px + 1]) / 2.0, (ey[py] + ey[py + 1]) / 2.0);
                if self.stable[iy][ix] == Some(false) {
                    // above the value printed below the centre
                    let dot = (centre.0, centre.1 + 0.12 * (ey[py + 1] - ey[py]));
                    chart
                        .draw_series(std::iter::once(Circle::new(dot, 4, WHITE.filled())))
                        .map_err(e)?;
                }
                if label {
                    let text = v.map_or("failed".to_string(), |v| format!("{v:.3}"));
                    let dark = v.is_some_and(|v| scale(v) < 0.6);
                    let colour = if dark { WHITE } else { BLACK };
                    chart
                        .draw_series(std::iter::once(Text::new(
                            text,
                            centre,
                            ("sans-serif", 12).into_font().color(&colour).pos(
                                plotters::style::text_anchor::Pos::new(
                                    plotters::style::text_anchor::HPos::Center,
                                    plotters::style::text_anchor::VPos::Top,
                                ),
                            ),
                        )))
                        .map_err(e)?;
                }
            }
        }
        let segments = self.boundary(&ox, &oy, &ex, &ey);
        chart
            .draw_series(
                segments
                    .into_iter()
                    .map(|s| PathElement::new(s.to_vec(), BLACK.stroke_width(4))),
            )
            .map_err(e)?
            .label("stability boundary (● unstable rows)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(4)));
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(e)?;

        self.draw_colour_bar(&bar, log, (tlo, thi))
    }

    /// The colour scale: `(logarithmic, lo, hi)` of the finite values, logarithmic when they
    /// are positive and span more than a decade (lo and hi then in log10); a unit range when
    /// there is none or all are equal.
    fn colour_range(&self) -> (bool, f64, f64) {
        let finite: Vec<f64> = self
            .values
            .iter()
            .flatten()
            .flatten()
            .copied()
            .filter(|v| v.is_finite())
            .collect();
        let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let log = lo > 0.0 && hi / lo > 10.0;
        let tf = |v: f64| if log { v.log10() } else { v };
        let (tlo, thi) = if finite.is_empty() {
            (0.0, 1.0)
        } else if tf(hi) > tf(lo) {
            (tf(lo), tf(hi))
        } else {
            (tf(lo) - 0.5, tf(lo) + 0.5)
        };
        (log, tlo, thi)
    }

    /// The stability boundary: an edge between neighbouring cells (in the sorted orders `ox`,
    /// `oy`, cell edges `ex`, `ey`) whose verdicts differ.
    fn boundary(&self, ox: &[usize], oy: &[usize], ex: &[f64], ey: &[f64]) -> Vec<[(f64, f64); 2]> {
        let verdict = |py: usize, px: usize| self.stable[oy[py]][ox[px]];
        let (nx, ny) = (ox.len(), oy.len());
        let mut segments: Vec<[(f64, f64); 2]> = Vec::new();
        for py in 0..ny {
            for px in 0..nx {
                let here = verdict(py, px);
                if px + 1 < nx {
                    if let (Some(a), Some(b)) = (here, verdict(py, px + 1)) {
                        if a != b {
                            segments.push([(ex[px + 1], ey[py]), (ex[px + 1], ey[py + 1])]);
                        }
                    }
                }
                if py + 1 < ny {
                    if let (Some(a), Some(b)) = (here, verdict(py + 1, px)) {
                        if a != b {
                            segments.push([(ex[px], ey[py + 1]), (ex[px + 1], ey[py + 1])]);
                        }
                    }
                }
            }
        }
        segments
    }

    /// The colour bar over `(lo, hi)` (log10 of the values when `log`).
    fn draw_colour_bar<DB: DrawingBackend>(
        &self,
        bar: &DrawingArea<DB, Shift>,
        log: bool,
        (tlo, thi): (f64, f64),
    ) -> Result<()>
    where
        DB::ErrorType: 'static,
    {
        let e = |x: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("map: {x:?}");
        // the colour bar
        let mut cb = ChartBuilder::on(bar)
            .margin_top(44)
            .margin_bottom(57)
            .margin_right(8)
            .y_label_area_size(62)
            .build_cartesian_2d(0.0..1.0, tlo..thi)
            .map_err(e)?;
        let scale_desc = if log {
            format!("log10 {}", self.value_label)
        } else {
            self.value_label.clone()
        };
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(scale_desc.as_str())
            .label_style(("sans-serif", 12))
            .axis_desc_style(("sans-serif", 13))
            .draw()
            .map_err(e)?;
        let steps = 64;
        cb.draw_series((0..steps).map(|k| {
            let a = tlo + (thi - tlo) * k as f64 / steps as f64;
            let b = tlo + (thi - tlo) * (k + 1) as f64 / steps as f64;
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                colour((k as f64 + 0.5) / steps as f64).filled(),
            )
        }))
        .map_err(e)?;
        Ok(())
    }
}
