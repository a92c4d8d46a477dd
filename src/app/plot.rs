//! Ports no original routine: PNG figures of the validation commands (plotters, bitmap
//! backend, bundled font).
//!
//! No original routine: SPHM draws its figures with MATLAB's `plot`/`quiver` (paper
//! Fig. 11 shock-tube profiles, Fig. 13 cavity velocity field); Liu & Liu write data
//! only. Inputs: curves or particle data; output: a PNG file. The font (DejaVu Sans,
//! `assets/DejaVuSans.ttf`, free licence in `assets/DejaVuSans.LICENSE`) is compiled
//! in, so that no system font library is needed.
//!
//! The drawing needs the cargo feature `plot` (on by default, and in the `sphm` binary);
//! without it [`ENABLED`] is false and [`panels`], [`quiver`] refuse with a message, so
//! that the library builds without plotters.

use anyhow::Result;
#[cfg(feature = "plot")]
use anyhow::{anyhow, Context};
#[cfg(feature = "plot")]
use plotters::coord::Shift;
#[cfg(feature = "plot")]
use plotters::prelude::*;
#[cfg(feature = "plot")]
use std::ops::Range;
use std::path::Path;
#[cfg(feature = "plot")]
use std::sync::Once;

/// Whether this build draws figures (the `plot` feature).
pub const ENABLED: bool = cfg!(feature = "plot");

/// What a command prints where it would have drawn a figure.
pub const DISABLED_NOTE: &str =
    "no PNG figures: this build has no plotting (cargo feature `plot`, on in the sphm binary)";

#[cfg(feature = "plot")]
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
#[cfg(feature = "plot")]
static REGISTER: Once = Once::new();

/// A colour (red, green, blue).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

/// Pixel size of one panel.
pub const PANEL_SIZE: (u32, u32) = (640, 480);
/// Pixel size of the velocity-field figure.
#[cfg(feature = "plot")]
const QUIVER_SIZE: (u32, u32) = (760, 720);
/// Relative margin added around the data range of an axis.
#[cfg(feature = "plot")]
const AXIS_MARGIN: f64 = 0.05;
/// Colour of the minor grid lines.
#[cfg(feature = "plot")]
const LIGHT_GRID: RGBColor = RGBColor(240, 240, 240);
/// Colours of the curves, in order.
pub const PALETTE: [Rgb; 6] = [
    Rgb(0, 0, 0),
    Rgb(31, 119, 180),
    Rgb(214, 39, 40),
    Rgb(44, 160, 44),
    Rgb(148, 103, 189),
    Rgb(255, 127, 14),
];

#[cfg(feature = "plot")]
fn rgb(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

#[cfg(feature = "plot")]
fn register_font() {
    REGISTER.call_once(|| {
        // The bytes are a valid TTF compiled into the binary; a failure is a build defect.
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT)
            .map_err(|_| ())
            .expect("the bundled DejaVu Sans font is valid");
    });
}

/// How a curve is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mark {
    Line,
    Points,
    LinePoints,
}

/// One curve.
#[derive(Clone, Debug)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub mark: Mark,
    pub color: Rgb,
}

/// One panel of line plots.
#[derive(Clone, Debug)]
pub struct Panel {
    pub title: String,
    pub xlabel: String,
    pub ylabel: String,
    pub series: Vec<Series>,
    /// Logarithmic axes (both).
    pub loglog: bool,
}

#[cfg(feature = "plot")]
fn range(series: &[Series], pick: impl Fn(&(f64, f64)) -> f64, log: bool) -> Range<f64> {
    let vals = series
        .iter()
        .flat_map(|s| s.points.iter().map(&pick))
        .filter(|v| v.is_finite() && (!log || *v > 0.0));
    let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return if log { 1.0..10.0 } else { 0.0..1.0 };
    }
    if log {
        let f = (hi / lo).powf(AXIS_MARGIN).max(1.1);
        (lo / f)..(hi * f)
    } else {
        let pad = ((hi - lo) * AXIS_MARGIN).max(1e-12 * hi.abs().max(1.0));
        (lo - pad)..(hi + pad)
    }
}

#[cfg(feature = "plot")]
/// Number of tick labels per axis (a hint to plotters).
const TICKS: usize = 8;

#[cfg(feature = "plot")]
/// Tick values below this are round-off of 0 (e.g. -0.4 + 2 x 0.2).
const ROUND_OFF_ZERO: f64 = 1e-14;

#[cfg(feature = "plot")]
/// A tick label with 3 significant digits, in scientific notation outside 1e-3..1e4.
fn tick(v: &f64) -> String {
    let a = v.abs();
    if a < ROUND_OFF_ZERO {
        "0".into()
    } else if !(1e-3..1e4).contains(&a) {
        format!("{v:.1e}")
    } else {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

#[cfg(feature = "plot")]
fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("plotting failed: {e:?}")
}

#[cfg(feature = "plot")]
macro_rules! draw_panel {
    ($area:expr, $panel:expr, $xr:expr, $yr:expr) => {{
        let panel = $panel;
        let mut chart = ChartBuilder::on($area)
            .caption(&panel.title, ("sans-serif", 22))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d($xr, $yr)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(panel.xlabel.as_str())
            .y_desc(panel.ylabel.as_str())
            .x_labels(TICKS)
            .y_labels(TICKS)
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .label_style(("sans-serif", 14))
            .light_line_style(LIGHT_GRID)
            .draw()
            .map_err(err)?;
        for s in &panel.series {
            let color = rgb(s.color);
            let pts: Vec<(f64, f64)> = s
                .points
                .iter()
                .copied()
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .filter(|(x, y)| !panel.loglog || (*x > 0.0 && *y > 0.0))
                .collect();
            let mut legend_done = false;
            if matches!(s.mark, Mark::Line | Mark::LinePoints) {
                chart
                    .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                    .map_err(err)?
                    .label(s.label.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
                legend_done = true;
            }
            if matches!(s.mark, Mark::Points | Mark::LinePoints) {
                let ann = chart
                    .draw_series(
                        pts.iter()
                            .map(|&(x, y)| Circle::new((x, y), 2, color.filled())),
                    )
                    .map_err(err)?;
                if !legend_done {
                    ann.label(s.label.as_str())
                        .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
                }
            }
        }
        chart
            .configure_series_labels()
            .position(if panel.loglog {
                SeriesLabelPosition::UpperRight
            } else {
                SeriesLabelPosition::MiddleRight
            })
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(err)?;
    }};
}

#[cfg(feature = "plot")]
fn draw_one(area: &DrawingArea<BitMapBackend<'_>, Shift>, panel: &Panel) -> Result<()> {
    let xr = range(&panel.series, |p| p.0, panel.loglog);
    let yr = range(&panel.series, |p| p.1, panel.loglog);
    if panel.loglog {
        let (kx, ky) = (log_keys(&xr), log_keys(&yr));
        draw_panel!(
            area,
            panel,
            xr.log_scale().with_key_points(kx),
            yr.log_scale().with_key_points(ky)
        );
    } else {
        draw_panel!(area, panel, xr, yr);
    }
    Ok(())
}

#[cfg(feature = "plot")]
/// Tick positions 1, 2, 5 x 10^k inside a logarithmic range.
fn log_keys(r: &Range<f64>) -> Vec<f64> {
    let (lo, hi) = (r.start.max(f64::MIN_POSITIVE), r.end);
    let mut keys = Vec::new();
    let mut decade = 10f64.powf(lo.log10().floor());
    while decade <= hi {
        for m in [1.0, 2.0, 5.0] {
            let v = m * decade;
            if v >= lo && v <= hi {
                keys.push(v);
            }
        }
        decade *= 10.0;
    }
    keys
}

/// Draw `panels` on a grid of `cols` columns into the PNG `path`.
#[cfg(not(feature = "plot"))]
pub fn panels(_path: &Path, _panels: &[Panel], _cols: usize) -> Result<()> {
    anyhow::bail!(DISABLED_NOTE)
}

/// A velocity field as arrows from each particle.
#[cfg(not(feature = "plot"))]
pub fn quiver(
    _path: &Path,
    _title: &str,
    _xy: &[[f64; 2]],
    _uv: &[[f64; 2]],
    _arrow: f64,
    _box: ((f64, f64), (f64, f64)),
) -> Result<()> {
    anyhow::bail!(DISABLED_NOTE)
}

/// Draw `panels` on a grid of `cols` columns into the PNG `path`.
#[cfg(feature = "plot")]
pub fn panels(path: &Path, panels: &[Panel], cols: usize) -> Result<()> {
    register_font();
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols).max(1);
    let size = (PANEL_SIZE.0 * cols as u32, PANEL_SIZE.1 * rows as u32);
    {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let areas = root.split_evenly((rows, cols));
        for (area, panel) in areas.iter().zip(panels) {
            draw_one(area, panel)?;
        }
        root.present()
            .map_err(err)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

/// A velocity field as arrows from each particle (SPHM paper Fig. 13, MATLAB `quiver`):
/// `xy` positions, `uv` velocities; arrows are scaled so that the largest is `arrow`
/// (in the units of x). `box_` is the plotted region ((x0, x1), (y0, y1)).
#[cfg(feature = "plot")]
pub fn quiver(
    path: &Path,
    title: &str,
    xy: &[[f64; 2]],
    uv: &[[f64; 2]],
    arrow: f64,
    box_: ((f64, f64), (f64, f64)),
) -> Result<()> {
    register_font();
    let vmax = uv
        .iter()
        .map(|v| v[0].hypot(v[1]))
        .filter(|s| s.is_finite())
        .fold(0.0, f64::max);
    let scale = if vmax > 0.0 { arrow / vmax } else { 0.0 };
    let ((x0, x1), (y0, y1)) = box_;
    let root = BitMapBackend::new(path, QUIVER_SIZE).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .label_style(("sans-serif", 14))
        .light_line_style(LIGHT_GRID)
        .draw()
        .map_err(err)?;
    let blue = rgb(PALETTE[1]);
    chart
        .draw_series(xy.iter().zip(uv).map(|(p, v)| {
            let tip = (p[0] + scale * v[0], p[1] + scale * v[1]);
            PathElement::new(vec![(p[0], p[1]), tip], blue.stroke_width(1))
        }))
        .map_err(err)?;
    // Arrow heads: two short strokes at the tip, 30 degrees off the shaft.
    const HEAD: f64 = 0.3;
    const HEAD_ANGLE: f64 = std::f64::consts::PI / 6.0;
    chart
        .draw_series(xy.iter().zip(uv).flat_map(|(p, v)| {
            let (dx, dy) = (scale * v[0], scale * v[1]);
            let tip = (p[0] + dx, p[1] + dy);
            [HEAD_ANGLE, -HEAD_ANGLE].map(|a| {
                let (s, c) = a.sin_cos();
                let hx = -HEAD * (c * dx - s * dy);
                let hy = -HEAD * (s * dx + c * dy);
                PathElement::new(vec![tip, (tip.0 + hx, tip.1 + hy)], blue.stroke_width(1))
            })
        }))
        .map_err(err)?;
    root.present()
        .map_err(err)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}
