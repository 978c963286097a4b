//! The one figure writer of flexhelix (reproduce, sweeps, and later continuation and shape plots):
//! journal-style panels on plotters, written as vector SVG and as a 300 dpi PNG.
//!
//! * A [`Figure`] is one or more panels ([`Chart`]) in a grid, `size` inches wide and high (6 x 4.5
//!   by default: 1800 x 1350 px at [`DPI`]). Panels get (a), (b), ... labels when there are several.
//! * A [`Chart`] has two [`Axis`] (linear or log, range given or fitted to the data), series with
//!   a line style and/or a [`Marker`] (use markers where the data are discrete), a legend position
//!   and an equal-aspect option (for shapes). No title is drawn: the caption belongs in the text
//!   that shows the figure (report.md).
//! * Ticks point inward on all four sides; tick labels carry only the decimals the tick step
//!   needs (5, 10, not 5.0, 10.0); log axes are labelled at decades as 10 with a raised exponent.
//! * The PNG is drawn at 3x and box-filtered down, so lines and text are antialiased. Text uses
//!   the Liberation Sans font compiled into the binary (plotters' `ab_glyph` backend): no system
//!   fonts and no fontconfig are needed. The SVG names the generic `sans-serif` family (Liberation
//!   Sans is metric-compatible with Arial/Helvetica, so the layout matches what viewers show).

use crate::output::{UserError, write_atomic};
use anyhow::Context;
use plotters::coord::Shift;
use plotters::element::{DashedPathElement, DottedPathElement};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontStyle, FontTransform};
use std::path::{Path, PathBuf};

/// Dots per inch of the PNG.
pub const DPI: f64 = 300.0;
/// Supersampling factor of the PNG (drawn this many times larger, then averaged down).
const SUPERSAMPLE: u32 = 3;
/// Default figure size, inches: 1800 x 1350 px at 300 dpi.
pub const DEFAULT_SIZE: (f64, f64) = (6.0, 4.5);

/// The font compiled into the binary (SIL Open Font License 1.1, fonts/OFL.txt).
const FONT: &[u8] = include_bytes!("../fonts/LiberationSans-Regular.ttf");
const FAMILY: &str = "sans-serif";

// Sizes in points (1/72 in).
const TICK_FONT: f64 = 9.0;
const LABEL_FONT: f64 = 10.0;
const LEGEND_FONT: f64 = 8.0;
const LINE_WIDTH: f64 = 1.1;
const FRAME_WIDTH: f64 = 0.7;
const TICK_LENGTH: f64 = 3.5;
const MINOR_TICK_LENGTH: f64 = 2.0;
const MARKER_SIZE: f64 = 2.4;

/// How a series is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineStyle {
    Solid,
    Dashed,
    Dotted,
    /// Markers only.
    None,
}

/// A marker at every data point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
}

impl Marker {
    /// Distinct markers, in order.
    pub const ALL: [Marker; 4] = [Marker::Circle, Marker::Square, Marker::Triangle, Marker::Diamond];
}

/// Where the legend box goes inside the plotting area.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendPosition {
    UpperLeft,
    UpperRight,
    LowerLeft,
    LowerRight,
    LowerMiddle,
    MiddleRight,
    /// Outside the plotting area, to its right (the plot narrows to make room).
    OutsideRight,
    /// No legend.
    Hidden,
}

/// Linear or logarithmic axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    Linear,
    /// Base 10; only positive values are drawn (or only negative ones, mirrored: see [`Axis`]).
    Log,
}

/// One axis: its label, scale and range.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub label: String,
    pub scale: Scale,
    /// `None`: fitted to the data (a small margin; a linear axis whose data start within 5 % of
    /// zero starts at zero).
    pub range: Option<(f64, f64)>,
}

impl Axis {
    pub fn linear(label: impl Into<String>) -> Self {
        Axis { label: label.into(), scale: Scale::Linear, range: None }
    }
    pub fn log(label: impl Into<String>) -> Self {
        Axis { label: label.into(), scale: Scale::Log, range: None }
    }
    /// The same axis over a given range.
    pub fn range(self, lo: f64, hi: f64) -> Self {
        Axis { range: Some((lo, hi)), ..self }
    }
}

/// One curve or set of points: (x, y) drawn in order; non-finite points break the line.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub style: LineStyle,
    /// sRGB colour.
    pub color: (u8, u8, u8),
    pub marker: Option<Marker>,
}

impl Series {
    /// A line without markers.
    pub fn line(
        name: impl Into<String>,
        points: Vec<(f64, f64)>,
        style: LineStyle,
        color: (u8, u8, u8),
    ) -> Self {
        Series { name: name.into(), points, style, color, marker: None }
    }
    /// The same series with a marker at every point.
    pub fn with_marker(self, marker: Marker) -> Self {
        Series { marker: Some(marker), ..self }
    }
}

/// One panel.
#[derive(Debug, Clone)]
pub struct Chart {
    pub x: Axis,
    pub y: Axis,
    pub series: Vec<Series>,
    pub legend: LegendPosition,
    /// One unit of x as long as one unit of y (linear axes; the ranges grow to fill the panel).
    pub equal_aspect: bool,
    /// What the figure shows, for the text that presents it (report.md); not drawn.
    pub caption: String,
}

impl Chart {
    pub fn new(x: Axis, y: Axis, series: Vec<Series>) -> Self {
        Chart {
            x,
            y,
            series,
            legend: LegendPosition::UpperRight,
            equal_aspect: false,
            caption: String::new(),
        }
    }
}

/// Panels in a grid.
#[derive(Debug, Clone)]
pub struct Figure {
    pub panels: Vec<Chart>,
    /// Panels per row.
    pub columns: usize,
    /// Width and height, inches.
    pub size: (f64, f64),
}

impl Figure {
    /// One panel at the default size.
    pub fn single(chart: Chart) -> Self {
        Figure { panels: vec![chart], columns: 1, size: DEFAULT_SIZE }
    }
    /// Pixel size of the PNG.
    pub fn pixels(&self) -> (u32, u32) {
        ((self.size.0 * DPI).round() as u32, (self.size.1 * DPI).round() as u32)
    }
}

/// Colours that stay distinct in print and for common colour-vision deficiencies (Okabe-Ito).
pub const PALETTE: [(u8, u8, u8); 4] = [(0, 0, 0), (0, 114, 178), (213, 94, 0), (0, 158, 115)];

// ---------------------------------------------------------------------------------------------
// Ranges and ticks.

/// The range covering every finite value in `values` (positive ones on a log axis), with a
/// margin of 3 % (of the span, or of the decades on a log axis). A linear range whose low end is
/// within 5 % of the span above zero starts at zero (and likewise below zero).
pub fn fit_range(values: impl IntoIterator<Item = f64>, scale: Scale) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite() && (scale == Scale::Linear || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !(lo.is_finite() && hi.is_finite()) {
        return if scale == Scale::Log { (1.0, 10.0) } else { (0.0, 1.0) };
    }
    match scale {
        Scale::Log => {
            let (a, b) = (lo.log10(), hi.log10());
            let pad = if b > a { 0.03 * (b - a) } else { 0.5 };
            (10f64.powf(a - pad), 10f64.powf(b + pad))
        }
        Scale::Linear => {
            if hi == lo {
                let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
                return (lo - pad, hi + pad);
            }
            let span = hi - lo;
            let (mut a, mut b) = (lo - 0.03 * span, hi + 0.03 * span);
            if lo >= 0.0 && lo <= 0.05 * span {
                a = 0.0;
            }
            if hi <= 0.0 && -hi <= 0.05 * span {
                b = 0.0;
            }
            (a, b)
        }
    }
}

/// A "nice" step near `raw`: 1, 2, 2.5 or 5 times a power of ten, and its decimal exponent.
fn nice_step(raw: f64) -> (f64, i32, f64) {
    let e = raw.log10().floor() as i32;
    let base = 10f64.powi(e);
    let m = raw / base;
    let nice = [1.0, 2.0, 2.5, 5.0, 10.0].into_iter().find(|c| m <= c * 1.0001).unwrap_or(10.0);
    let (nice, e) = if nice == 10.0 { (1.0, e + 1) } else { (nice, e) };
    (nice * 10f64.powi(e), e, nice)
}

/// A tick: its value and its label (a main text and an optional raised exponent).
#[derive(Debug, Clone, PartialEq)]
pub struct Tick {
    pub value: f64,
    pub label: Option<(String, Option<String>)>,
    pub major: bool,
}

/// Text of a number with `decimals` decimals, a real minus sign, and no "-0".
fn decimal(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let zero = s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.');
    let s = if zero { s.trim_start_matches('-').to_string() } else { s };
    s.replace('-', "\u{2212}")
}

/// Text of `v` with no spurious digits: the shortest decimal that reads back as `v` to 12
/// significant digits, in plain form between 1e-4 and 1e6, else mantissa x 10^exponent.
fn plain(v: f64) -> (String, Option<String>) {
    if v == 0.0 {
        return ("0".into(), None);
    }
    let e = v.abs().log10().floor() as i32;
    if (-4..6).contains(&e) {
        for d in 0..12usize {
            let s = format!("{v:.d$}");
            if let Ok(x) = s.parse::<f64>()
                && (x - v).abs() <= 1e-9 * v.abs()
            {
                return (decimal(v, d), None);
            }
        }
        return (decimal(v, 6), None);
    }
    let m = v / 10f64.powi(e);
    let (mantissa, _) = plain(m);
    let exp = e.to_string().replace('-', "\u{2212}");
    if mantissa == "1" { ("10".into(), Some(exp)) } else { (format!("{mantissa}\u{d7}10"), Some(exp)) }
}

/// Ticks of an axis over `range`: about `target` labelled ticks on a linear axis (step 1, 2, 2.5
/// or 5 x 10^k, labels with just the decimals the step needs); decades on a log axis (labelled
/// 10^k, with unlabelled minor ticks at 2..9), or 1-2-5 ticks if the range spans under two
/// decades.
pub fn ticks(range: (f64, f64), scale: Scale, target: usize) -> Vec<Tick> {
    let (lo, hi) = range;
    match scale {
        Scale::Linear => {
            let (step, e, m) = nice_step((hi - lo) / target.max(1) as f64);
            let decimals = ((-e).max(0) + i32::from(m == 2.5 && e <= 0)) as usize;
            let big = lo.abs().max(hi.abs());
            let sci = !(1e-4..1e6).contains(&big);
            let first = (lo / step - 1e-9).ceil() as i64;
            let last = (hi / step + 1e-9).floor() as i64;
            (first..=last)
                .map(|k| {
                    let v = k as f64 * step;
                    let label = if sci { plain(v) } else { (decimal(v, decimals), None) };
                    Tick { value: v, label: Some(label), major: true }
                })
                .collect()
        }
        Scale::Log => {
            let (a, b) = (lo.log10(), hi.log10());
            let decades: Vec<i32> = ((a - 1e-9).ceil() as i32..=(b + 1e-9).floor() as i32).collect();
            let mut out = Vec::new();
            let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
            let few = decades.len() < 2;
            for k in (a.floor() as i32)..=(b.ceil() as i32) {
                let p = 10f64.powi(k);
                for m in 1..10 {
                    let v = m as f64 * p;
                    if !inside(v) {
                        continue;
                    }
                    let labelled = m == 1 || (few && (m == 2 || m == 5));
                    let label = labelled.then(|| {
                        if few {
                            plain(v)
                        } else {
                            ("10".to_string(), Some(k.to_string().replace('-', "\u{2212}")))
                        }
                    });
                    out.push(Tick { value: v, label, major: labelled });
                }
            }
            out
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Drawing.

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are compiled in and known to parse (tested); a failure would show as text
        // missing from the figures, not as a crash.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// Pixel geometry of one drawing pass.
#[derive(Debug, Clone, Copy)]
struct Pass {
    /// Pixels per point.
    k: f64,
    /// Vertical shift of text in this backend, in units of the font size (plotters' SVG and
    /// bitmap text place the baseline differently).
    text_dy: f64,
}

impl Pass {
    fn px(&self, pt: f64) -> i32 {
        (pt * self.k).round() as i32
    }
    fn font(&self, pt: f64) -> f64 {
        pt * self.k * 1.24
    }
}

type Err = anyhow::Error;

fn text_style(size: f64, h: HPos, v: VPos) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK).pos(Pos::new(h, v))
}

/// Draws `text` with its box's (h, v) point at `at` (v: Top or Bottom), returning its width.
fn put_text<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pass: Pass,
    text: &str,
    size_pt: f64,
    at: (i32, i32),
    h: HPos,
    v: VPos,
    rotate: bool,
) -> Result<(), Err>
where
    DB::ErrorType: 'static,
{
    let size = pass.font(size_pt);
    let mut style = text_style(size, h, VPos::Top);
    let height = (size / 1.24) as i32;
    let shift = (pass.text_dy * size) as i32;
    let at = if rotate {
        style = style.transform(FontTransform::Rotate270);
        let x = match v {
            VPos::Top => at.0,
            VPos::Center => at.0 - height / 2,
            VPos::Bottom => at.0 - height,
        };
        (x + shift, at.1)
    } else {
        let y = match v {
            VPos::Top => at.1,
            VPos::Center => at.1 - height / 2,
            VPos::Bottom => at.1 - height,
        };
        (at.0, y + shift)
    };
    area.draw_text(text, &style, at).map_err(|e| anyhow::anyhow!("plotting: {e}"))
}

fn text_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pass: Pass,
    text: &str,
    size_pt: f64,
) -> i32 {
    let style = text_style(pass.font(size_pt), HPos::Left, VPos::Top);
    area.estimate_text_size(text, &style)
        .map_or((text.len() as f64 * size_pt * pass.k * 0.55) as i32, |s| s.0 as i32)
}

/// Width of a tick label (main text and raised exponent).
fn label_width<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pass: Pass,
    label: &(String, Option<String>),
) -> i32 {
    text_width(area, pass, &label.0, TICK_FONT)
        + label.1.as_ref().map_or(0, |e| text_width(area, pass, e, TICK_FONT * 0.72))
}

/// Draws a tick label centred (h) or right-aligned at `at`, top or bottom edge at at.1.
fn put_label<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pass: Pass,
    label: &(String, Option<String>),
    at: (i32, i32),
    h: HPos,
    v: VPos,
) -> Result<(), Err>
where
    DB::ErrorType: 'static,
{
    let w = label_width(area, pass, label);
    let left = match h {
        HPos::Left => at.0,
        HPos::Center => at.0 - w / 2,
        HPos::Right => at.0 - w,
    };
    put_text(area, pass, &label.0, TICK_FONT, (left, at.1), HPos::Left, v, false)?;
    if let Some(e) = &label.1 {
        let x = left + text_width(area, pass, &label.0, TICK_FONT);
        let raise = pass.px(TICK_FONT * 0.38);
        put_text(area, pass, e, TICK_FONT * 0.72, (x, at.1 - raise), HPos::Left, v, false)?;
    }
    Ok(())
}

/// Maps data to pixels inside the plot rectangle.
#[derive(Debug, Clone, Copy)]
struct Map {
    rect: (i32, i32, i32, i32),
    x: (f64, f64),
    y: (f64, f64),
    xlog: bool,
    ylog: bool,
}

impl Map {
    fn t(v: f64, (lo, hi): (f64, f64), log: bool) -> f64 {
        if log { (v.log10() - lo.log10()) / (hi.log10() - lo.log10()) } else { (v - lo) / (hi - lo) }
    }
    /// Pixel position (not rounded; may lie outside the rectangle).
    fn at(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let (x0, y0, x1, y1) = self.rect;
        let u = Self::t(x, self.x, self.xlog);
        let v = Self::t(y, self.y, self.ylog);
        (x0 as f64 + u * (x1 - x0) as f64, y1 as f64 - v * (y1 - y0) as f64)
    }
    fn px(&self, p: (f64, f64)) -> Option<(f64, f64)> {
        let ok = p.0.is_finite() && p.1.is_finite() && (!self.xlog || p.0 > 0.0) && (!self.ylog || p.1 > 0.0);
        ok.then(|| self.at(p))
    }
    fn inside(&self, (x, y): (f64, f64)) -> bool {
        let (x0, y0, x1, y1) = self.rect;
        let e = 0.5;
        x >= x0 as f64 - e && x <= x1 as f64 + e && y >= y0 as f64 - e && y <= y1 as f64 + e
    }
}

/// Liang-Barsky: the part of segment a-b inside the rectangle, if any.
fn clip(a: (f64, f64), b: (f64, f64), r: (i32, i32, i32, i32)) -> Option<((f64, f64), (f64, f64))> {
    let (x0, y0, x1, y1) = (r.0 as f64, r.1 as f64, r.2 as f64, r.3 as f64);
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-dx, a.0 - x0), (dx, x1 - a.0), (-dy, a.1 - y0), (dy, y1 - a.1)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then_some(((a.0 + t0 * dx, a.1 + t0 * dy), (a.0 + t1 * dx, a.1 + t1 * dy)))
}

/// Runs of the series clipped to the rectangle, in pixels: lines leave the plot at its edge.
fn clipped_runs(points: &[(f64, f64)], map: &Map) -> Vec<Vec<(i32, i32)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    for p in points {
        let q = map.px(*p);
        match (prev, q) {
            (Some(a), Some(b)) => match clip(a, b, map.rect) {
                Some((c, d)) => {
                    if cur.last().is_none_or(|l| (l.0 - c.0).abs() > 1e-9 || (l.1 - c.1).abs() > 1e-9) {
                        if !cur.is_empty() {
                            out.push(std::mem::take(&mut cur));
                        }
                        cur.push(c);
                    }
                    cur.push(d);
                }
                None => {
                    if !cur.is_empty() {
                        out.push(std::mem::take(&mut cur));
                    }
                }
            },
            _ => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
                // A lone point inside still makes a (zero-length) run for its marker.
            }
        }
        prev = q;
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out.into_iter()
        .map(|r| r.into_iter().map(|(x, y)| (x.round() as i32, y.round() as i32)).collect())
        .collect()
}

fn rgb(c: (u8, u8, u8)) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

fn draw_marker<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pass: Pass,
    m: Marker,
    (x, y): (i32, i32),
    color: RGBColor,
) -> Result<(), Err>
where
    DB::ErrorType: 'static,
{
    let r = pass.px(MARKER_SIZE);
    let fill = color.filled();
    let edge = ShapeStyle { color: WHITE.to_rgba(), filled: false, stroke_width: pass.px(0.4).max(1) as u32 };
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("plotting: {e}");
    match m {
        Marker::Circle => {
            area.draw(&Circle::new((x, y), r, fill)).map_err(e)?;
            area.draw(&Circle::new((x, y), r, edge)).map_err(e)?;
        }
        Marker::Square => {
            let s = (r as f64 * 0.88) as i32;
            area.draw(&Rectangle::new([(x - s, y - s), (x + s, y + s)], fill)).map_err(e)?;
        }
        Marker::Triangle => {
            let s = (r as f64 * 1.2) as i32;
            let pts = vec![(x, y - s), (x + s, y + s * 3 / 4), (x - s, y + s * 3 / 4)];
            area.draw(&Polygon::new(pts, fill)).map_err(e)?;
        }
        Marker::Diamond => {
            let s = (r as f64 * 1.25) as i32;
            let pts = vec![(x, y - s), (x + s, y), (x, y + s), (x - s, y)];
            area.draw(&Polygon::new(pts, fill)).map_err(e)?;
        }
    }
    Ok(())
}

/// A line (run of pixel points) in a style; round joins for solid lines.
fn draw_run<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pass: Pass,
    run: &[(i32, i32)],
    style: LineStyle,
    color: RGBColor,
) -> Result<(), Err>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("plotting: {e}");
    let w = pass.px(LINE_WIDTH).max(1) as u32;
    let stroke = ShapeStyle { color: color.to_rgba(), filled: false, stroke_width: w };
    if run.len() < 2 {
        return Ok(());
    }
    match style {
        LineStyle::Solid => {
            area.draw(&PathElement::new(run.to_vec(), stroke)).map_err(e)?;
            if w > 2 {
                // Round joins: the bitmap rasteriser butts each segment.
                for p in &run[1..run.len() - 1] {
                    area.draw(&Circle::new(*p, (w / 2) as i32, color.filled())).map_err(e)?;
                }
            }
        }
        LineStyle::Dashed => {
            area.draw(&DashedPathElement::new(run.to_vec(), pass.px(4.0), pass.px(2.5), stroke))
                .map_err(e)?;
        }
        LineStyle::Dotted => {
            let r = (w as f64 * 0.6).round().max(1.0) as i32;
            area.draw(&DottedPathElement::new(run.to_vec(), 0, pass.px(2.2), move |c| {
                Circle::new(c, r, color.filled())
            }))
            .map_err(e)?;
        }
        LineStyle::None => {}
    }
    Ok(())
}

/// The legend sample of a series at (x, y) (left end, vertical centre), `len` pixels long.
fn legend_sample<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pass: Pass,
    s: &Series,
    (x, y): (i32, i32),
    len: i32,
) -> Result<(), Err>
where
    DB::ErrorType: 'static,
{
    let color = rgb(s.color);
    draw_run(area, pass, &[(x, y), (x + len, y)], s.style, color)?;
    if let Some(m) = s.marker {
        draw_marker(area, pass, m, (x + len / 2, y), color)?;
    }
    Ok(())
}

/// The axis ranges a chart is drawn with: given, or fitted to its series; equal aspect grows
/// one range so that a unit has the same length on both axes in a `w` x `h` pixel rectangle.
fn ranges(c: &Chart, w: f64, h: f64) -> ((f64, f64), (f64, f64)) {
    let pts = || c.series.iter().flat_map(|s| s.points.iter().copied());
    let mut x = c.x.range.unwrap_or_else(|| fit_range(pts().map(|p| p.0), c.x.scale));
    let mut y = c.y.range.unwrap_or_else(|| fit_range(pts().map(|p| p.1), c.y.scale));
    if c.equal_aspect && c.x.scale == Scale::Linear && c.y.scale == Scale::Linear && w > 0.0 && h > 0.0 {
        let (sx, sy) = ((x.1 - x.0) / w, (y.1 - y.0) / h);
        if sx > sy {
            let half = 0.5 * sx * h;
            let mid = 0.5 * (y.0 + y.1);
            y = (mid - half, mid + half);
        } else {
            let half = 0.5 * sy * w;
            let mid = 0.5 * (x.0 + x.1);
            x = (mid - half, mid + half);
        }
    }
    (x, y)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pass: Pass,
    c: &Chart,
    tag: Option<&str>,
) -> Result<(), Err>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("plotting: {e}");
    let (w, h) = area.dim_in_pixel();
    let (w, h) = (w as i32, h as i32);
    let font_px = |pt: f64| (pt * pass.k) as i32;
    // First pass over the ranges with a provisional rectangle, to measure the y tick labels.
    let (_, y0r) = ranges(c, w as f64, h as f64);
    let yt = ticks(y0r, c.y.scale, 5);
    let ylab_w =
        yt.iter().filter_map(|t| t.label.as_ref()).map(|l| label_width(area, pass, l)).max().unwrap_or(0);
    let left = pass.px(5.0) + font_px(LABEL_FONT) + pass.px(5.0) + ylab_w + pass.px(4.0);
    let bottom = pass.px(4.0) + font_px(TICK_FONT) + pass.px(6.0) + font_px(LABEL_FONT) + pass.px(5.0);
    let top = pass.px(if tag.is_some() { 14.0 } else { 8.0 });
    let right = pass.px(10.0)
        + if c.legend == LegendPosition::OutsideRight {
            legend_size(area, pass, c).0 + pass.px(4.0)
        } else {
            0
        };
    let rect = (left, top, w - right, h - bottom);
    let (xr, yr) = ranges(c, (rect.2 - rect.0) as f64, (rect.3 - rect.1) as f64);
    anyhow::ensure!(
        xr.0 < xr.1 && yr.0 < yr.1 && xr.0.is_finite() && yr.1.is_finite(),
        "internal error: empty plot range {xr:?} x {yr:?}"
    );
    let map = Map { rect, x: xr, y: yr, xlog: c.x.scale == Scale::Log, ylog: c.y.scale == Scale::Log };

    // Series, clipped to the rectangle.
    for s in &c.series {
        let color = rgb(s.color);
        for run in clipped_runs(&s.points, &map) {
            draw_run(area, pass, &run, s.style, color)?;
        }
        if let Some(m) = s.marker {
            for p in s.points.iter().filter_map(|p| map.px(*p)).filter(|p| map.inside(*p)) {
                draw_marker(area, pass, m, (p.0.round() as i32, p.1.round() as i32), color)?;
            }
        }
    }

    // Frame and ticks (inward, all four sides).
    let frame = ShapeStyle {
        color: BLACK.to_rgba(),
        filled: false,
        stroke_width: pass.px(FRAME_WIDTH).max(1) as u32,
    };
    area.draw(&Rectangle::new([(rect.0, rect.1), (rect.2, rect.3)], frame)).map_err(e)?;
    let xt = ticks(xr, c.x.scale, 6);
    let yt = ticks(yr, c.y.scale, 5);
    for t in &xt {
        let (x, _) = map.at((t.value, if map.ylog { yr.0 } else { 0.0 }));
        let x = x.round() as i32;
        if x < rect.0 - 1 || x > rect.2 + 1 {
            continue;
        }
        let len = pass.px(if t.major { TICK_LENGTH } else { MINOR_TICK_LENGTH });
        area.draw(&PathElement::new(vec![(x, rect.3), (x, rect.3 - len)], frame)).map_err(e)?;
        area.draw(&PathElement::new(vec![(x, rect.1), (x, rect.1 + len)], frame)).map_err(e)?;
        if let Some(l) = &t.label {
            put_label(area, pass, l, (x, rect.3 + pass.px(4.0)), HPos::Center, VPos::Top)?;
        }
    }
    for t in &yt {
        let (_, y) = map.at((if map.xlog { xr.0 } else { 0.0 }, t.value));
        let y = y.round() as i32;
        if y < rect.1 - 1 || y > rect.3 + 1 {
            continue;
        }
        let len = pass.px(if t.major { TICK_LENGTH } else { MINOR_TICK_LENGTH });
        area.draw(&PathElement::new(vec![(rect.0, y), (rect.0 + len, y)], frame)).map_err(e)?;
        area.draw(&PathElement::new(vec![(rect.2, y), (rect.2 - len, y)], frame)).map_err(e)?;
        if let Some(l) = &t.label {
            put_label(area, pass, l, (rect.0 - pass.px(4.0), y), HPos::Right, VPos::Center)?;
        }
    }
    // Axis labels.
    put_text(
        area,
        pass,
        &c.x.label,
        LABEL_FONT,
        ((rect.0 + rect.2) / 2, h - pass.px(5.0)),
        HPos::Center,
        VPos::Bottom,
        false,
    )?;
    put_text(
        area,
        pass,
        &c.y.label,
        LABEL_FONT,
        (pass.px(5.0), (rect.1 + rect.3) / 2),
        HPos::Center,
        VPos::Top,
        true,
    )?;
    if let Some(tag) = tag {
        put_text(area, pass, tag, LABEL_FONT, (pass.px(3.0), pass.px(2.0)), HPos::Left, VPos::Top, false)?;
    }
    draw_legend(area, pass, c, rect)
}

/// Width and height of the legend box, pixels (0 without named series).
fn legend_size<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, pass: Pass, c: &Chart) -> (i32, i32) {
    let named: Vec<&Series> = c.series.iter().filter(|s| !s.name.is_empty()).collect();
    if named.is_empty() || c.legend == LegendPosition::Hidden {
        return (0, 0);
    }
    let line = (LEGEND_FONT * 1.45 * pass.k) as i32;
    let pad = pass.px(4.0);
    let text_w = named.iter().map(|s| text_width(area, pass, &s.name, LEGEND_FONT)).max().unwrap_or(0);
    (pad + pass.px(16.0) + pass.px(4.0) + text_w + pad, pad + line * named.len() as i32 + pad / 2)
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    pass: Pass,
    c: &Chart,
    rect: (i32, i32, i32, i32),
) -> Result<(), Err>
where
    DB::ErrorType: 'static,
{
    let named: Vec<&Series> = c.series.iter().filter(|s| !s.name.is_empty()).collect();
    if named.is_empty() || c.legend == LegendPosition::Hidden {
        return Ok(());
    }
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("plotting: {e}");
    let line = (LEGEND_FONT * 1.45 * pass.k) as i32;
    let sample = pass.px(16.0);
    let pad = pass.px(4.0);
    let (bw, bh) = legend_size(area, pass, c);
    let inset = pass.px(6.0);
    let (x0, y0) = match c.legend {
        LegendPosition::UpperLeft => (rect.0 + inset, rect.1 + inset),
        LegendPosition::UpperRight => (rect.2 - inset - bw, rect.1 + inset),
        LegendPosition::LowerLeft => (rect.0 + inset, rect.3 - inset - bh),
        LegendPosition::LowerRight => (rect.2 - inset - bw, rect.3 - inset - bh),
        LegendPosition::LowerMiddle => ((rect.0 + rect.2 - bw) / 2, rect.3 - inset - bh),
        LegendPosition::MiddleRight => (rect.2 - inset - bw, (rect.1 + rect.3 - bh) / 2),
        LegendPosition::OutsideRight => (rect.2 + pass.px(8.0), rect.1),
        LegendPosition::Hidden => return Ok(()),
    };
    area.draw(&Rectangle::new([(x0, y0), (x0 + bw, y0 + bh)], WHITE.mix(0.92).filled())).map_err(e)?;
    let border = ShapeStyle {
        color: RGBColor(160, 160, 160).to_rgba(),
        filled: false,
        stroke_width: pass.px(0.4).max(1) as u32,
    };
    area.draw(&Rectangle::new([(x0, y0), (x0 + bw, y0 + bh)], border)).map_err(e)?;
    for (i, s) in named.iter().enumerate() {
        let cy = y0 + pad + line * i as i32 + line / 2;
        legend_sample(area, pass, s, (x0 + pad, cy), sample)?;
        put_text(
            area,
            pass,
            &s.name,
            LEGEND_FONT,
            (x0 + pad + sample + pass.px(4.0), cy),
            HPos::Left,
            VPos::Center,
            false,
        )?;
    }
    Ok(())
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, pass: Pass, fig: &Figure) -> Result<(), Err>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("plotting: {e}"))?;
    let cols = fig.columns.clamp(1, fig.panels.len().max(1));
    let rows = fig.panels.len().div_ceil(cols).max(1);
    let areas = root.split_evenly((rows, cols));
    let many = fig.panels.len() > 1;
    for (i, (panel, area)) in fig.panels.iter().zip(areas.iter()).enumerate() {
        let tag = many.then(|| format!("({})", (b'a' + (i % 26) as u8) as char));
        draw_panel(area, pass, panel, tag.as_deref())?;
    }
    root.present().map_err(|e| anyhow::anyhow!("plotting: {e}"))?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Files.

/// Temporary sibling of `path`.
fn temp_of(path: &Path) -> anyhow::Result<PathBuf> {
    let name = path
        .file_name()
        .ok_or_else(|| UserError(format!("output path {} has no file name", path.display())))?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    Ok(dir.join(format!(".{}.{}.tmp", name.to_string_lossy(), std::process::id())))
}

/// The figure as SVG text.
pub fn svg(fig: &Figure) -> anyhow::Result<String> {
    register_font();
    let (w, h) = fig.pixels();
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, (w, h)).into_drawing_area();
        draw(root, Pass { k: DPI / 72.0, text_dy: -0.09 }, fig)?;
    }
    Ok(text)
}

/// The figure as RGB pixels (antialiased: drawn at [`SUPERSAMPLE`] times the size, averaged).
pub fn rgb_pixels(fig: &Figure) -> anyhow::Result<(u32, u32, Vec<u8>)> {
    register_font();
    let (w, h) = fig.pixels();
    let s = SUPERSAMPLE;
    let (bw, bh) = (w * s, h * s);
    let mut big = vec![255u8; (bw * bh * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut big, (bw, bh)).into_drawing_area();
        draw(root, Pass { k: DPI / 72.0 * s as f64, text_dy: 0.0 }, fig)?;
    }
    let mut out = vec![0u8; (w * h * 3) as usize];
    let n = s * s;
    for y in 0..h {
        for x in 0..w {
            for ch in 0..3 {
                let mut sum = 0u32;
                for dy in 0..s {
                    let row = ((y * s + dy) * bw + x * s) as usize * 3;
                    for dx in 0..s as usize {
                        sum += u32::from(big[row + dx * 3 + ch as usize]);
                    }
                }
                out[((y * w + x) * 3 + ch) as usize] = ((sum + n / 2) / n) as u8;
            }
        }
    }
    Ok((w, h, out))
}

/// PNG bytes of RGB pixels, with the [`DPI`] in the pHYs chunk.
pub fn png_bytes(w: u32, h: u32, rgb: &[u8]) -> anyhow::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut bytes, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let ppm = (DPI / 0.0254).round() as u32;
        enc.set_pixel_dims(Some(png::PixelDimensions { xppu: ppm, yppu: ppm, unit: png::Unit::Meter }));
        let mut writer = enc.write_header().context("png header")?;
        writer.write_image_data(rgb).context("png data")?;
    }
    Ok(bytes)
}

/// Write `fig` as SVG to `svg_path` and as PNG to `png_path`, each through a temporary file and
/// a rename (via [`write_atomic`]).
pub fn write_figure(fig: &Figure, svg_path: &Path, png_path: &Path) -> anyhow::Result<()> {
    anyhow::ensure!(!fig.panels.is_empty(), "internal error: a figure without panels");
    let text = svg(fig).with_context(|| format!("drawing {}", svg_path.display()))?;
    write_atomic(svg_path, text.as_bytes())?;
    let (w, h, px) = rgb_pixels(fig).with_context(|| format!("drawing {}", png_path.display()))?;
    let bytes = png_bytes(w, h, &px)?;
    let _ = temp_of(png_path)?;
    write_atomic(png_path, &bytes)
}

/// Write one chart as a single-panel figure of the default size.
pub fn line_chart(chart: &Chart, svg_path: &Path, png_path: &Path) -> anyhow::Result<()> {
    write_figure(&Figure::single(chart.clone()), svg_path, png_path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_have_no_spurious_decimals() {
        let labels = |r, n| -> Vec<String> {
            ticks(r, Scale::Linear, n).into_iter().filter_map(|t| t.label.map(|l| l.0)).collect()
        };
        assert_eq!(labels((0.0, 20.0), 4), ["0", "5", "10", "15", "20"]);
        assert_eq!(labels((0.0, 1.0), 4), ["0.00", "0.25", "0.50", "0.75", "1.00"]);
        assert_eq!(labels((-1.0, 1.0), 4), ["\u{2212}1.0", "\u{2212}0.5", "0.0", "0.5", "1.0"]);
        assert_eq!(labels((0.0, 1.6), 4), ["0.0", "0.5", "1.0", "1.5"]);
        assert_eq!(labels((2.0, 9.0), 4), ["2", "4", "6", "8"]);
        let log: Vec<(String, Option<String>)> =
            ticks((1e-9, 1e-6), Scale::Log, 5).into_iter().filter_map(|t| t.label).collect();
        assert_eq!(log[0], ("10".into(), Some("\u{2212}9".into())));
        assert_eq!(log.len(), 4);
        let few: Vec<String> =
            ticks((4.0, 45.0), Scale::Log, 5).into_iter().filter_map(|t| t.label.map(|l| l.0)).collect();
        assert_eq!(few, ["5", "10", "20"]);
    }

    #[test]
    fn fitted_ranges_cover_the_data_and_start_at_zero() {
        assert_eq!(fit_range([0.1, 10.0], Scale::Linear).0, 0.0);
        let (a, b) = fit_range([2.0, 3.0], Scale::Linear);
        assert!(a < 2.0 && a > 1.9 && b > 3.0 && b < 3.1);
        let (a, b) = fit_range([1e-8, 1e-6, -1.0], Scale::Log);
        assert!(a < 1e-8 && a > 5e-9 && b > 1e-6 && b < 2e-6);
    }

    #[test]
    fn clipping_keeps_the_inside_part() {
        let r = (0, 0, 10, 10);
        assert_eq!(clip((-5.0, 5.0), (5.0, 5.0), r), Some(((0.0, 5.0), (5.0, 5.0))));
        assert_eq!(clip((-5.0, -5.0), (-1.0, 20.0), r), None);
    }

    #[test]
    fn the_font_parses_and_the_png_is_300_dpi_antialiased() {
        let chart = Chart::new(
            Axis::linear("x (1)"),
            Axis::log("y (1)"),
            vec![
                Series::line(
                    "solid",
                    (1..50).map(|k| (k as f64, (k as f64).powi(2))).collect(),
                    LineStyle::Solid,
                    PALETTE[0],
                ),
                Series::line(
                    "dashed",
                    (1..50).map(|k| (k as f64, k as f64 * 3.0)).collect(),
                    LineStyle::Dashed,
                    PALETTE[1],
                )
                .with_marker(Marker::Square),
            ],
        );
        let fig = Figure::single(chart);
        let (w, h, px) = rgb_pixels(&fig).unwrap();
        assert_eq!((w, h), (1800, 1350));
        // Antialiasing leaves grey levels between black and white.
        let greys = px.chunks(3).filter(|p| p[0] == p[1] && p[1] == p[2] && p[0] > 40 && p[0] < 215).count();
        assert!(greys > 500, "{greys} grey pixels: no antialiasing?");
        let png = png_bytes(w, h, &px).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        assert!(png.windows(4).any(|x| x == b"pHYs"));
        let s = svg(&fig).unwrap();
        assert!(s.starts_with("<svg") && s.contains("x (1)") && s.contains("<text"));
    }
}
