//! A small line-chart writer on plotters: named series with a line style and colour, axis labels,
//! a title and a legend, written as SVG and PNG through temporary files and renames.

use crate::output::{UserError, write_atomic};
use anyhow::Context;
use plotters::coord::Shift;
use plotters::element::{DashedPathElement, DottedPathElement};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// How a series is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineStyle {
    Solid,
    Dashed,
    Dotted,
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
}

/// One curve: (x, y) points drawn in order; non-finite points break the line.
#[derive(Debug, Clone)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub style: LineStyle,
    /// sRGB colour.
    pub color: (u8, u8, u8),
}

/// A complete chart description.
#[derive(Debug, Clone)]
pub struct Chart {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub series: Vec<Series>,
    pub legend: LegendPosition,
    /// Pixel size of the PNG (the SVG uses the same user units).
    pub size: (u32, u32),
}

/// Colours that stay distinct in print and for common colour-vision deficiencies (Okabe-Ito).
pub const PALETTE: [(u8, u8, u8); 4] = [(0, 0, 0), (0, 114, 178), (213, 94, 0), (0, 158, 115)];

impl Chart {
    /// The y range covering every finite point of the series whose name is in `names` (all series
    /// when empty), padded by `pad` of its span on both sides.
    pub fn fit_y(series: &[Series], names: &[&str], pad: f64) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in series.iter().filter(|s| names.is_empty() || names.contains(&s.name.as_str())) {
            for &(_, y) in s.points.iter().filter(|p| p.1.is_finite()) {
                lo = lo.min(y);
                hi = hi.max(y);
            }
        }
        if !(lo.is_finite() && hi.is_finite()) {
            return (0.0, 1.0);
        }
        let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
        (lo - pad * span, hi + pad * span)
    }
}

/// Runs of consecutive points inside the plotted ranges (points outside, or not finite, split the
/// line, so nothing is drawn outside the axes).
fn runs(points: &[(f64, f64)], xr: (f64, f64), yr: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let inside = |&(x, y): &(f64, f64)| {
        x.is_finite() && y.is_finite() && x >= xr.0 && x <= xr.1 && y >= yr.0 && y <= yr.1
    };
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur = Vec::new();
    for p in points {
        if inside(p) {
            cur.push(*p);
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, chart: &Chart) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("plotting: {e}");
    root.fill(&WHITE).map_err(err)?;
    let (xr, yr) = (chart.x_range, chart.y_range);
    let mut ctx = ChartBuilder::on(&root)
        .caption(&chart.title, ("sans-serif", 22))
        .margin(18)
        .x_label_area_size(55)
        .y_label_area_size(75)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(err)?;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .axis_desc_style(("sans-serif", 20))
        .label_style(("sans-serif", 16))
        .light_line_style(RGBColor(244, 244, 244))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()
        .map_err(err)?;
    for s in &chart.series {
        let color = RGBColor(s.color.0, s.color.1, s.color.2);
        let stroke = ShapeStyle { color: color.to_rgba(), filled: false, stroke_width: 2 };
        let mut first = true;
        for run in runs(&s.points, xr, yr) {
            let ann = match s.style {
                LineStyle::Solid => ctx.draw_series(LineSeries::new(run, stroke)).map_err(err)?,
                LineStyle::Dashed => {
                    ctx.draw_series(DashedLineSeries::new(run, 10, 6, stroke)).map_err(err)?
                }
                LineStyle::Dotted => ctx
                    .draw_series(DottedLineSeries::new(run, 0, 7, move |c| Circle::new(c, 1, color.filled())))
                    .map_err(err)?,
            };
            // One legend entry per series, however many runs it has.
            if std::mem::take(&mut first) {
                let style = s.style;
                ann.label(s.name.clone()).legend(move |(x, y)| legend_glyph(x, y, style, stroke, color));
            }
        }
    }
    let pos = match chart.legend {
        LegendPosition::UpperLeft => SeriesLabelPosition::UpperLeft,
        LegendPosition::UpperRight => SeriesLabelPosition::UpperRight,
        LegendPosition::LowerLeft => SeriesLabelPosition::LowerLeft,
        LegendPosition::LowerRight => SeriesLabelPosition::LowerRight,
        LegendPosition::LowerMiddle => SeriesLabelPosition::LowerMiddle,
        LegendPosition::MiddleRight => SeriesLabelPosition::MiddleRight,
    };
    ctx.configure_series_labels()
        .position(pos)
        .legend_area_size(36)
        .label_font(("sans-serif", 17))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK.mix(0.5))
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The short sample line in the legend, in the series' own style.
fn legend_glyph<DB: DrawingBackend>(
    x: i32,
    y: i32,
    style: LineStyle,
    stroke: ShapeStyle,
    color: RGBColor,
) -> DynElement<'static, DB, (i32, i32)> {
    let pts = vec![(x, y), (x + 28, y)];
    match style {
        LineStyle::Solid => PathElement::new(pts, stroke).into_dyn(),
        LineStyle::Dashed => DashedPathElement::new(pts, 8, 5, stroke).into_dyn(),
        LineStyle::Dotted => {
            DottedPathElement::new(pts, 0, 7, move |c| Circle::new(c, 1, color.filled())).into_dyn()
        }
    }
}

/// Temporary sibling of `path` for the PNG encoder, which picks the format from the extension.
fn png_temp(path: &Path) -> anyhow::Result<PathBuf> {
    let name = path
        .file_name()
        .ok_or_else(|| UserError(format!("output path {} has no file name", path.display())))?;
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    Ok(dir.join(format!(".{}.{}.tmp.png", name.to_string_lossy(), std::process::id())))
}

/// Write `chart` as SVG to `svg` (via [`write_atomic`]) and as PNG to `png` (drawn into a temporary
/// file in the same directory, flushed, then renamed).
pub fn line_chart(chart: &Chart, svg: &Path, png: &Path) -> anyhow::Result<()> {
    anyhow::ensure!(
        chart.x_range.0 < chart.x_range.1 && chart.y_range.0 < chart.y_range.1,
        "internal error: empty plot range {:?} x {:?} for {}",
        chart.x_range,
        chart.y_range,
        chart.title
    );
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, chart.size).into_drawing_area();
        draw(root, chart).with_context(|| format!("drawing {}", svg.display()))?;
    }
    write_atomic(svg, text.as_bytes())?;

    let tmp = png_temp(png)?;
    let result = (|| -> anyhow::Result<()> {
        {
            let root = BitMapBackend::new(&tmp, chart.size).into_drawing_area();
            draw(root, chart)?;
        }
        std::fs::File::open(&tmp)?.sync_all()?;
        std::fs::rename(&tmp, png)?;
        Ok(())
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(UserError(format!("cannot write {}: {e}", png.display()))).context("writing output");
    }
    Ok(())
}

/// dz(L) against the load of a continuation branch: the nonlinear branch (markers where
/// unstable) beside the linear theory, folds and bifurcations marked.
pub fn branch_chart(
    r: &flexhelix_case::continuation::BranchReport,
    svg: &Path,
    png: &Path,
) -> anyhow::Result<()> {
    let scale = |v: f64| v * 1e6;
    let nl: Vec<(f64, f64)> = r.points.iter().map(|p| (p.load, scale(p.dz))).collect();
    let lin: Vec<(f64, f64)> =
        r.points.iter().filter_map(|p| p.linear_dz.map(|l| (p.load, scale(l)))).collect();
    let mut series =
        vec![Series { name: "nonlinear".into(), points: nl, style: LineStyle::Solid, color: PALETTE[0] }];
    if !lin.is_empty() {
        series.push(Series {
            name: "linear".into(),
            points: lin,
            style: LineStyle::Dashed,
            color: PALETTE[1],
        });
    }
    let xs = r.points.iter().map(|p| p.load);
    let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let chart = Chart {
        title: String::new(),
        x_label: format!("{} ({})", r.load_key, r.load_unit),
        y_label: "dz(L) (um)".into(),
        x_range: if hi > lo { (lo, hi) } else { (lo - 1.0, lo + 1.0) },
        y_range: Chart::fit_y(&series, &[], 0.05),
        series,
        legend: LegendPosition::UpperLeft,
        size: (1800, 1350),
    };
    line_chart(&chart, svg, png)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_split_at_range_and_nan() {
        let p = [(0.0, 0.5), (0.1, 2.0), (0.2, 0.4), (0.3, f64::NAN), (0.4, 0.1), (0.5, 0.2)];
        let r = runs(&p, (0.0, 1.0), (0.0, 1.0));
        assert_eq!(r, vec![vec![(0.0, 0.5)], vec![(0.2, 0.4)], vec![(0.4, 0.1), (0.5, 0.2)]]);
    }

    #[test]
    fn fit_y_pads_and_filters() {
        let s = vec![
            Series {
                name: "a".into(),
                points: vec![(0.0, 1.0), (1.0, 3.0)],
                style: LineStyle::Solid,
                color: PALETTE[0],
            },
            Series {
                name: "b".into(),
                points: vec![(0.0, 100.0)],
                style: LineStyle::Dotted,
                color: PALETTE[1],
            },
        ];
        assert_eq!(Chart::fit_y(&s, &["a"], 0.5), (0.0, 4.0));
        assert_eq!(Chart::fit_y(&s, &[], 0.0), (1.0, 100.0));
    }

    #[test]
    fn writes_svg_and_png() {
        let dir = std::env::temp_dir().join(format!("flexhelix-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let chart = Chart {
            title: "test".into(),
            x_label: "x (1)".into(),
            y_label: "y (1)".into(),
            x_range: (0.0, 1.0),
            y_range: (0.0, 1.0),
            series: ["solid", "dashed", "dotted"]
                .iter()
                .zip([LineStyle::Solid, LineStyle::Dashed, LineStyle::Dotted])
                .enumerate()
                .map(|(i, (n, st))| Series {
                    name: n.to_string(),
                    points: (0..50)
                        .map(|k| (k as f64 / 49.0, 0.2 + 0.3 * i as f64 * k as f64 / 49.0))
                        .collect(),
                    style: st,
                    color: PALETTE[i],
                })
                .collect(),
            legend: LegendPosition::LowerRight,
            size: (400, 300),
        };
        let (svg, png) = (dir.join("t.svg"), dir.join("t.png"));
        line_chart(&chart, &svg, &png).unwrap();
        let s = std::fs::read_to_string(&svg).unwrap();
        assert!(s.starts_with("<svg") && s.contains("dashed") && s.contains("x (1)"));
        let p = std::fs::read(&png).unwrap();
        assert_eq!(&p[1..4], b"PNG");
        // No temporary files left behind.
        let left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
            .collect();
        assert!(left.is_empty(), "{left:?}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
