//! The fields along a solved filament: the rows of `flexhelix solve --profile` (s and, in lab
//! components, K, N, F, M, theta, dr, plus K in frame components, the deformed centreline r and
//! the rest one r0). For the nonlinear theory theta is the rotation vector taking the rest frame
//! to the deformed one and K, N act on the deformed shape. The CLI writes them as CSV;
//! the Python bindings hand them out as an array.

use flexhelix::Solution;

/// Column names of the profile, in order (the CSV header).
pub fn profile_columns() -> Vec<String> {
    let mut header = vec!["s_m".to_string()];
    for (name, unit, axes) in [
        ("K", "N_per_m", ["x", "y", "z"]),
        ("K", "N_per_m", ["n", "b", "t"]),
        ("N", "N", ["x", "y", "z"]),
        ("F", "N", ["x", "y", "z"]),
        ("M", "N_m", ["x", "y", "z"]),
        ("theta", "rad", ["x", "y", "z"]),
        ("dr", "m", ["x", "y", "z"]),
        ("", "m", ["x", "y", "z"]),
        ("", "m", ["x0", "y0", "z0"]),
    ] {
        header.extend(axes.iter().map(|a| format!("{name}{a}_{unit}")));
    }
    header
}

/// The profile rows, one per point: `samples` equal intervals of s, or with slender-body loads
/// the segment midpoints (K per segment) and the two ends. Each row has
/// `profile_columns().len()` values.
pub fn profile_rows(sol: &Solution, samples: usize) -> Vec<Vec<f64>> {
    let l = sol.rod.length();
    let points: Vec<f64> = match sol.resolution.segments() {
        Some(n) => {
            std::iter::once(0.0).chain((0..n).map(|k| l * (k as f64 + 0.5) / n as f64)).chain([l]).collect()
        }
        None => (0..=samples).map(|i| l * i as f64 / samples as f64).collect(),
    };
    points
        .into_iter()
        .map(|s| {
            let st = sol.rod.state(s);
            let (k, n) = sol.load_density(s);
            let kf = st.frame.to_frame(k);
            let r0 = sol.rod.rest_position(s);
            let r = flexhelix::numerics::vec3::add(r0, st.displacement);
            let mut row = vec![s];
            for v in [k, kf, n, st.force, st.moment, st.rotation, st.displacement, r, r0] {
                row.extend(v);
            }
            row
        })
        .collect()
}

/// The `--profile` CSV (numbers as `{:e}`: shortest digits that read back to the same f64).
///
/// # Errors
/// Only if the CSV writer fails (it writes to memory).
pub fn profile_csv(sol: &Solution, samples: usize) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(profile_columns())?;
    for row in profile_rows(sol, samples) {
        w.write_record(row.iter().map(|x| format!("{x:e}")))?;
    }
    w.into_inner().map_err(|e| csv::Error::from(e.into_error()))
}
