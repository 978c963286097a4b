//! `flexhelix continuation`: the equilibrium branch of a case in its load's magnitude, written as
//! branch.csv, branch.json and the plot branch.svg/.png (dz against the load, nonlinear beside
//! linear).

use crate::output::{case_error, prepare_dir, read_case, si, write_atomic};
use crate::plot;
use anyhow::Context;
use flexhelix_case::continuation::{self, BranchReport};
use std::path::PathBuf;
use std::time::Duration;

#[derive(Debug)]
pub struct ContinuationArgs {
    pub case: PathBuf,
    pub to: String,
    pub steps: usize,
    pub out: PathBuf,
    pub json: bool,
    pub quiet: bool,
    pub force: bool,
}

pub fn run(a: &ContinuationArgs) -> anyhow::Result<()> {
    let c = read_case(&a.case)?;
    let to = continuation::parse_target(&c, &a.to).map_err(|e| case_error(&a.case, e))?;
    prepare_dir(&a.out, a.force)?;
    let spinner = crate::output::spinner(a.quiet, "following the branch");
    spinner.enable_steady_tick(Duration::from_millis(120));
    let started = std::time::Instant::now();
    let report = continuation::continuation(&c, to, a.steps).map_err(|e| case_error(&a.case, e));
    spinner.finish_and_clear();
    let report = report?;
    let csv = continuation::branch_csv(&report).context("branch.csv")?;
    write_atomic(&a.out.join("branch.csv"), &csv)?;
    let json = serde_json::to_string_pretty(&report)?;
    write_atomic(&a.out.join("branch.json"), format!("{json}\n").as_bytes())?;
    plot::line_chart(&branch_chart(&report), &a.out.join("branch.svg"), &a.out.join("branch.png"))?;
    if a.json {
        println!("{json}");
    } else {
        print!("{}", summary(&report, started.elapsed().as_secs_f64()));
    }
    Ok(())
}

fn summary(r: &BranchReport, seconds: f64) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let last = r.points.last();
    let _ = writeln!(
        s,
        "branch     {} points in {} ({} Newton iterations, {}), {} to {}",
        r.points.len(),
        si(seconds, "s"),
        r.newton_iterations,
        if r.reached_target { "target reached" } else { "turned back before the target" },
        r.load_key,
        last.map_or("-".into(), |p| si(p.load, r.load_unit))
    );
    if let Some(p) = last {
        let lin = p.linear_dz.map_or(String::new(), |l| format!(" (linear theory {})", si(l, "m")));
        let _ = writeln!(
            s,
            "last       dz(L) = {}{lin}, tip rotated by {}",
            si(p.dz, "m"),
            si(p.tip_rotation_angle, "rad")
        );
    }
    for (what, list) in [("fold", &r.folds), ("bifurcation", &r.bifurcations)] {
        for c in list.iter() {
            let _ = writeln!(
                s,
                "{what:<12}at {} = {}, dz(L) = {}{}",
                r.load_key,
                si(c.load, r.load_unit),
                si(c.dz, "m"),
                if c.multiplicity > 1 {
                    format!(" (multiplicity {})", c.multiplicity)
                } else {
                    String::new()
                }
            );
        }
    }
    if !r.conservative {
        let _ = writeln!(
            s,
            "note       the loads are not conservative: `stable` is the exchange-of-stability index, not an energy test"
        );
    }
    let _ = writeln!(s, "wrote      branch.csv, branch.json, branch.svg, branch.png");
    for w in &r.warnings {
        let _ = writeln!(s, "WARNING: {w}");
    }
    s
}

/// dz(L) against the load: the nonlinear branch (stable part solid, unstable points marked), the
/// linear theory dashed, folds and bifurcations as diamonds.
pub fn branch_chart(r: &BranchReport) -> plot::Chart {
    use crate::plot::{Axis, Chart, LegendPosition, LineStyle, Marker, PALETTE, Series};
    use crate::sweep::chart::prefix_scale;
    let big = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0f64, |m, x| m.max(x.abs()));
    let (xf, xp) = prefix_scale(big(&mut r.points.iter().map(|p| p.load)));
    let (yf, yp) = prefix_scale(big(&mut r.points.iter().flat_map(|p| [p.dz, p.linear_dz.unwrap_or(0.0)])));
    let pt = |load: f64, dz: f64| (load / xf, dz / yf);
    let stable: Vec<(f64, f64)> =
        r.points.iter().map(|p| if p.stable { pt(p.load, p.dz) } else { (f64::NAN, f64::NAN) }).collect();
    let unstable: Vec<(f64, f64)> = r.points.iter().filter(|p| !p.stable).map(|p| pt(p.load, p.dz)).collect();
    let mut series = vec![Series::line("nonlinear", stable, LineStyle::Solid, PALETTE[0])];
    if !unstable.is_empty() {
        series.push(
            Series::line("nonlinear, unstable", unstable, LineStyle::None, PALETTE[2])
                .with_marker(Marker::Circle),
        );
    }
    let lin: Vec<(f64, f64)> = r.points.iter().filter_map(|p| p.linear_dz.map(|l| pt(p.load, l))).collect();
    if !lin.is_empty() {
        series.push(Series::line("linear theory", lin, LineStyle::Dashed, PALETTE[1]));
    }
    let critical: Vec<(f64, f64)> = r.folds.iter().chain(&r.bifurcations).map(|c| pt(c.load, c.dz)).collect();
    if !critical.is_empty() {
        series.push(
            Series::line("fold / bifurcation", critical, LineStyle::None, PALETTE[3])
                .with_marker(Marker::Diamond),
        );
    }
    let unit = r.load_unit;
    let mut chart = Chart::new(
        Axis::linear(format!("{} ({xp}{unit})", r.load_key)),
        Axis::linear(format!("dz(L) ({yp}m)")),
        series,
    );
    chart.legend = LegendPosition::UpperLeft;
    chart.caption = format!("dz(L) against {} along the equilibrium branch", r.load_key);
    chart
}
