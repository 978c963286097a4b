//! The dz plot of a sweep.

use crate::plot::{Axis, Chart, LegendPosition, LineStyle, Marker, PALETTE, Series};
use flexhelix::units::{self, Dimension};
use flexhelix_case::sweep::{Row, si_unit};
use flexhelix_case::{CASE_KEYS, ValueKind};

/// Power-of-ten scale of values up to `max_abs` and its SI prefix: (factor, prefix).
pub fn prefix_scale(max_abs: f64) -> (f64, &'static str) {
    const P: [(i32, &str); 9] =
        [(-18, "a"), (-15, "f"), (-12, "p"), (-9, "n"), (-6, "u"), (-3, "m"), (0, ""), (3, "k"), (6, "M")];
    if !(max_abs.is_finite() && max_abs > 0.0) {
        return (1.0, "");
    }
    let e = ((max_abs.log10() / 3.0).floor() as i32 * 3).clamp(-18, 6);
    let p = P.iter().find(|(x, _)| *x == e).map_or("", |(_, p)| p);
    (10f64.powi(e), p)
}

/// SI values of a key's cells if they are all numbers of one dimension.
fn numeric_cells(key: &str, cells: &[&str]) -> Option<(Vec<f64>, Option<Dimension>)> {
    let ck = CASE_KEYS.iter().find(|k| k.key == key)?;
    let mut dim: Option<Dimension> = None;
    let mut xs = Vec::with_capacity(cells.len());
    for c in cells {
        let q = units::parse_quantity(c).ok()?;
        let d = match ck.value {
            ValueKind::Quantity(dims) if units::is_bare_number(c) => (dims.len() == 1).then(|| dims[0])?,
            ValueKind::Quantity(_) => q.dim,
            ValueKind::Number | ValueKind::Integer if units::is_bare_number(c) => Dimension::DIMENSIONLESS,
            _ => return None,
        };
        if dim.is_some_and(|x| x != d) {
            return None;
        }
        dim = Some(d);
        xs.push(q.value);
    }
    Some((xs, dim.filter(|d| *d != Dimension::DIMENSIONLESS)))
}

/// True if the values (of one sign, at least 3 distinct) are evenly spaced in log: a `log = true`
/// range, whose plot gets a log axis.
pub fn log_spaced(xs: &[f64]) -> bool {
    let mut v: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
    if v.is_empty() || !(v.iter().all(|x| *x > 0.0) || v.iter().all(|x| *x < 0.0)) {
        return false;
    }
    let mut v: Vec<f64> = v.drain(..).map(f64::abs).collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    if v.len() < 3 {
        return false;
    }
    let r = v[1] / v[0];
    let linear = (v[2] - v[1] - (v[1] - v[0])).abs() <= 1e-9 * v[2];
    !linear && r > 1.0 + 1e-9 && v.windows(2).all(|w| ((w[1] / w[0]) / r - 1.0).abs() < 1e-6)
}

/// dz(L) against the first swept key, one line per combination of the other keys (crossed), or
/// a single line (zip or one key); past 8 lines they share one legend entry. Every case is a
/// marker; a log-spaced first key gets a log axis (|x| for negative values).
pub fn dz_chart(keys: &[String], zip: bool, rows: &[Row]) -> Chart {
    let first = keys.first().map_or("case", String::as_str);
    let cells: Vec<&str> = rows.iter().map(|r| r.values.first().map_or("", String::as_str)).collect();
    let (xs, x_label) = match numeric_cells(first, &cells) {
        Some((xs, dim)) => {
            let unit = dim.and_then(si_unit);
            let (f, p) = if unit.is_some() {
                prefix_scale(xs.iter().fold(0.0f64, |m, x| m.max(x.abs())))
            } else {
                (1.0, "")
            };
            let label = match unit {
                Some(u) => format!("{first} ({p}{u})"),
                None => first.to_string(),
            };
            (xs.iter().map(|x| x / f).collect::<Vec<_>>(), label)
        }
        None => {
            (rows.iter().map(|r| r.case as f64).collect(), format!("case index ({first} is not numeric)"))
        }
    };
    let dz: Vec<f64> = rows
        .iter()
        .map(|r| {
            r.report
                .iter()
                .find(|(k, _)| k == "extension.dz")
                .and_then(|(_, v)| v.parse::<f64>().ok())
                .unwrap_or(f64::NAN)
        })
        .collect();
    let (yf, yp) = prefix_scale(dz.iter().filter(|v| v.is_finite()).fold(0.0f64, |m, x| m.max(x.abs())));

    // Group by the values of the other keys that vary, in order of first appearance.
    let varying: Vec<usize> = (1..keys.len())
        .filter(|&j| {
            !zip && rows.iter().any(|r| rows.first().is_some_and(|r0| r0.values.get(j) != r.values.get(j)))
        })
        .collect();
    let mut groups: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        let name = if varying.is_empty() {
            "dz(L)".to_string()
        } else {
            varying.iter().map(|&j| format!("{} = {}", keys[j], r.values[j])).collect::<Vec<_>>().join(", ")
        };
        let p = (xs[i], dz[i] / yf);
        match groups.iter_mut().find(|g| g.0 == name) {
            Some(g) => g.1.push(p),
            None => groups.push((name, vec![p])),
        }
    }
    for g in &mut groups {
        g.1.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let log = log_spaced(&xs);
    let negative = log && xs.iter().any(|x| *x < 0.0);
    if negative {
        for g in &mut groups {
            for p in &mut g.1 {
                p.0 = -p.0;
            }
        }
    }
    let styles = [LineStyle::Solid, LineStyle::Dashed];
    let series: Vec<Series> = if groups.len() <= 8 {
        groups
            .into_iter()
            .enumerate()
            .map(|(i, (name, mut points))| {
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                Series {
                    name,
                    points,
                    style: styles[(i / PALETTE.len()) % styles.len()],
                    color: PALETTE[i % PALETTE.len()],
                    marker: Some(Marker::ALL[i % Marker::ALL.len()]),
                }
            })
            .collect()
    } else {
        let n = groups.len();
        let mut points = Vec::new();
        for (_, g) in groups {
            points.extend(g);
            points.push((f64::NAN, f64::NAN));
        }
        vec![Series {
            name: format!(
                "dz(L), one line per value of {} ({n} lines)",
                varying.iter().map(|&j| keys[j].as_str()).collect::<Vec<_>>().join(", ")
            ),
            points,
            style: LineStyle::Solid,
            color: PALETTE[1],
            marker: Some(Marker::Circle),
        }]
    };
    // The legend goes to the upper corner the curves leave free.
    let rising = series.iter().any(|s| {
        let fin: Vec<f64> = s.points.iter().map(|p| p.1).filter(|y| y.is_finite()).collect();
        fin.len() >= 2 && fin[fin.len() - 1] > fin[0]
    });
    let x_label = if negative { format!("\u{2212}{x_label}") } else { x_label };
    let mut chart = Chart::new(
        if log { Axis::log(x_label) } else { Axis::linear(x_label) },
        Axis::linear(format!("dz(L) ({yp}m)")),
        series,
    );
    chart.legend = if rising { LegendPosition::UpperLeft } else { LegendPosition::UpperRight };
    chart.caption = format!("dz(L) against {first}, one marker per case");
    chart
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::Scale;

    fn rows(values: &[&str]) -> Vec<Row> {
        values
            .iter()
            .enumerate()
            .map(|(i, v)| Row {
                case: i,
                values: vec![v.to_string()],
                report: vec![("extension.dz".into(), format!("{}", 1e-7 * (i as f64 + 1.0)))],
                error: String::new(),
            })
            .collect()
    }

    /// Issue 12, item 7: a log sweep's dz plot gets a log axis (also over negative values), and
    /// every case is a marker.
    #[test]
    fn a_log_sweep_gets_a_log_axis_and_markers() {
        let keys = vec!["filament.filament_radius".to_string()];
        let log = dz_chart(&keys, false, &rows(&["1e-9 m", "1e-8 m", "1e-7 m", "1e-6 m"]));
        assert_eq!(log.x.scale, Scale::Log);
        assert!(log.series.iter().all(|s| s.marker.is_some()));
        let pitch = vec!["filament.pitch".to_string()];
        let neg = dz_chart(&pitch, false, &rows(&["-5e-7 m", "-1e-6 m", "-2e-6 m", "-4e-6 m"]));
        assert_eq!(neg.x.scale, Scale::Log);
        assert!(neg.series[0].points.iter().all(|p| p.0 > 0.0), "drawn as |x| on the log axis");
        assert!(neg.x.label.starts_with('\u{2212}'), "{}", neg.x.label);
        let lin = dz_chart(&pitch, false, &rows(&["1e-6 m", "2e-6 m", "3e-6 m"]));
        assert_eq!(lin.x.scale, Scale::Linear);
        assert!(lin.series.iter().all(|s| s.marker.is_some()));
    }
}
