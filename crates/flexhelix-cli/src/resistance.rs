//! `flexhelix resistance`: the human table of the resistance matrix.

use crate::output::sig;
use flexhelix_case::report::ResistanceReport;
use std::fmt::Write as _;

/// Human-readable table.
pub fn summary(r: &ResistanceReport) -> String {
    let mut s = String::new();
    let model = match (r.segments, &r.collocation) {
        (Some(n), Some(c)) => format!("slender-body theory (model = \"sbt\"), {n} segments, {c} collocation"),
        _ => format!(
            "resistive-force theory (model = \"rft\", Eq. 9 integrated along the centreline, rft_lambda = {})",
            r.rft_lambda
        ),
    };
    let _ = writeln!(s, "resistance matrix R, (F, T) = -R (U, Omega), torque about the origin; {model}");
    let _ = writeln!(s, "blocks: F-U in N s/m, F-Omega and T-U in N s, T-Omega in N m s\n");
    let _ = writeln!(s, "{:>6} {}", "", r.order.iter().map(|o| format!("{o:>12}")).collect::<String>());
    for (i, row) in r.resistance_matrix.iter().enumerate() {
        let name = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"][i];
        let _ =
            writeln!(s, "{name:>6} {}", row.iter().map(|v| format!("{:>12}", sig(*v))).collect::<String>());
    }
    for w in &r.warnings {
        let _ = writeln!(s, "WARNING: {w}");
    }
    s
}
