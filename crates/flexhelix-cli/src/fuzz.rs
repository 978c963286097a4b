//! Fuzzing entry points: the cargo-fuzz targets in `fuzz/` call these, and normal tests run them
//! on the shipped cases and on mutated texts so that the same code is exercised in CI.
//!
//! Each function panics if and only if an invariant is broken (a library panic, an error with an
//! empty message, or a non-finite number in a report); that is what the fuzzer looks for.
//!
//! Cost rule (keeps one iteration well under 100 ms): a slender-body run whose segment count N
//! (given, or the automatic choice) is in the stable range and larger than
//! [`MAX_FUZZ_SEGMENTS`] is not solved; an N outside the stable range is still passed on,
//! because the library refuses it before assembling anything. A helix longer than
//! [`MAX_FUZZ_LENGTH_OVER_RADIUS`] radii (and inside the library's own limit) is not solved
//! either: the rod solve takes about 5 ms per 1e4 radii, 100 ms for a field load across the axis
//! (loads that vary along s need quadrature). Everything else is solved.

use crate::{resistance, solve};
use flexhelix::geometry::{CurveDiscretisation, Shape};
use flexhelix::hydro::sbt::{auto_segments, stable_segment_range};
use flexhelix::units::{self, Dimension};
use flexhelix_case::report::{ResistanceReport, SolveReport};
use flexhelix_case::{Case, Filament};
use std::path::Path;

/// Largest slender-body segment count solved by [`case_and_solve`].
pub const MAX_FUZZ_SEGMENTS: usize = 120;

/// Longest helix, in radii, solved by [`case_and_solve`].
pub const MAX_FUZZ_LENGTH_OVER_RADIUS: f64 = 1e4;

/// Samples of the profile CSV written by [`case_and_solve`].
pub const FUZZ_PROFILE_SAMPLES: usize = 16;

/// What [`case_and_solve`] did with an input.
#[derive(Debug)]
pub enum Outcome {
    /// A clean error (its message, non-empty).
    Rejected(String),
    /// Valid, but over the cost rule (the reason).
    Skipped(String),
    /// Solved; every number finite.
    Solved(Box<SolveReport>),
    /// A non-helix shape: its resistance matrix, finite.
    Resistance(Box<ResistanceReport>),
}

fn rejected(message: String) -> Outcome {
    assert!(!message.trim().is_empty(), "an error with an empty message");
    Outcome::Rejected(message)
}

/// Splits a fuzz input into the case text and the polyline file served for any `points` path:
/// the bytes before the first NUL are the case, the bytes after it the CSV. Without a NUL the
/// polyline file does not exist.
pub fn split_input(data: &[u8]) -> (String, Option<String>) {
    match data.iter().position(|b| *b == 0) {
        Some(i) => (
            String::from_utf8_lossy(&data[..i]).into_owned(),
            Some(String::from_utf8_lossy(&data[i + 1..]).into_owned()),
        ),
        None => (String::from_utf8_lossy(data).into_owned(), None),
    }
}

/// Parse a case (no file-system access: the polyline file comes from the input, see
/// [`split_input`]), build the problem, solve, build the report, summary and profile, and check
/// that every number is finite. For shapes other than a helix, the resistance matrix instead.
pub fn case_and_solve(data: &[u8]) -> Outcome {
    let (text, polyline) = split_input(data);
    let read = |p: &Path| -> std::io::Result<String> {
        polyline.clone().ok_or_else(|| {
            std::io::Error::new(std::io::ErrorKind::NotFound, format!("no file {}", p.display()))
        })
    };
    let c = match flexhelix_case::parse_case_with(&text, Path::new("."), &read) {
        Ok(c) => c,
        Err(e) => return rejected(e.to_string()),
    };
    if c.elasticity.theory == flexhelix::Theory::Nonlinear {
        // Continuation solves take seconds each: the nonlinear rod has its own tests.
        return Outcome::Skipped("the nonlinear theory is not fuzzed (cost)".into());
    }
    if matches!(c.filament, Filament::Straight { .. }) && c.viscosity.is_none() {
        // The straight rod's linear theory (the nonlinear rod's linearisation).
        return match flexhelix_case::run::solve(&c) {
            Ok(s) => Outcome::Solved(Box::new(s.report)),
            Err(e @ flexhelix_case::Error::Internal(_)) => panic!("{e}"),
            Err(e) => rejected(e.to_string()),
        };
    }
    if !matches!(c.filament, Filament::Helix { .. }) {
        // The rod solver refuses it with a message; the resistance matrix is defined.
        match flexhelix_case::problem(&c) {
            Ok(_) => panic!("the rod solver accepted a {} filament", c.filament.shape_name()),
            Err(e) => assert!(!e.is_empty()),
        }
        return resistance_of(&c);
    }
    let problem = match flexhelix_case::problem(&c) {
        Ok(p) => p,
        Err(e) => return rejected(e),
    };
    let length_over_radius = problem.helix.length() / problem.helix.radius();
    if length_over_radius > MAX_FUZZ_LENGTH_OVER_RADIUS
        && length_over_radius <= flexhelix::problem::MAX_LENGTH_OVER_RADIUS
    {
        return Outcome::Skipped(format!("L/R = {length_over_radius:e} > {MAX_FUZZ_LENGTH_OVER_RADIUS:e}"));
    }
    if flexhelix_case::run::uses_sbt(&c) {
        let shape = Shape::Helix { helix: problem.helix, discretisation: CurveDiscretisation::Tangent };
        if let Some(reason) = too_costly(&shape, problem.helix.filament_radius(), c.hydrodynamics.segments) {
            return Outcome::Skipped(reason);
        }
    }
    let solved = match flexhelix_case::run::solve(&c) {
        Ok(s) => s,
        Err(e @ flexhelix_case::Error::Internal(_)) => panic!("{e}"),
        Err(e) => return rejected(e.to_string()),
    };
    let report = solved.report;
    let human = solve::summary(&c, &report);
    assert!(human.contains("dz(L) ="));
    let json = serde_json::to_string(&report).expect("the report serialises");
    let back: serde_json::Value = serde_json::from_str(&json).expect("the JSON reads back");
    // serde_json's default float parser may be one ulp off.
    let dz = back["extension"]["dz"].as_f64().expect("dz is a number in the JSON");
    assert!((dz - report.extension.dz).abs() <= 1e-15 * report.extension.dz.abs());
    let csv = solve::profile_csv(&solved.solution, FUZZ_PROFILE_SAMPLES).expect("the profile CSV");
    let csv = String::from_utf8(csv).expect("the profile CSV is UTF-8");
    for cell in csv.lines().skip(1).flat_map(|l| l.split(',')) {
        let v: f64 = cell.parse().unwrap_or_else(|_| panic!("profile cell `{cell}` is not a number"));
        assert!(v.is_finite(), "profile cell `{cell}` is not finite");
    }
    Outcome::Solved(Box::new(report))
}

/// Why a slender-body run over `shape` is over the cost rule, if it is.
fn too_costly(shape: &Shape, filament_radius: f64, segments: Option<usize>) -> Option<String> {
    let n = match segments {
        Some(n) => match stable_segment_range(shape, filament_radius) {
            Ok(range) if range.contains(&n) => n,
            // Refused before any assembly.
            _ => return None,
        },
        None => auto_segments(shape, filament_radius).ok()?,
    };
    (n > MAX_FUZZ_SEGMENTS).then(|| format!("{n} slender-body segments > {MAX_FUZZ_SEGMENTS}"))
}

fn resistance_of(c: &Case) -> Outcome {
    if c.viscosity.is_some() {
        let (shape, a) = match flexhelix_case::shape(c) {
            Ok(s) => s,
            Err(e) => return rejected(e),
        };
        if let Some(reason) = too_costly(&shape, a, c.hydrodynamics.segments) {
            return Outcome::Skipped(reason);
        }
    }
    match flexhelix_case::run::resistance(c) {
        Ok(r) => {
            assert!(resistance::summary(&r).contains("resistance matrix"));
            Outcome::Resistance(Box::new(r))
        }
        Err(e @ flexhelix_case::Error::Internal(_)) => panic!("{e}"),
        Err(e) => rejected(e.to_string()),
    }
}

/// Dimensions [`units_parse`] checks `parse_as` against (chosen by the first input byte).
pub const FUZZ_DIMENSIONS: [Dimension; 8] = [
    Dimension::DIMENSIONLESS,
    Dimension::LENGTH,
    Dimension::VELOCITY,
    Dimension::ANGULAR_VELOCITY,
    Dimension::VISCOSITY,
    Dimension::BENDING_STIFFNESS,
    Dimension::ELECTRIC_SUSCEPTIBILITY_PER_LENGTH,
    Dimension::MAGNETIC_FIELD,
];

/// The units parser on arbitrary text (the first byte picks an expected dimension): either an
/// error with a message or a finite value, and `parse_quantity`, `parse_as` and
/// `is_bare_number` agree with each other. Returns the parsed quantity.
pub fn units_parse(data: &[u8]) -> Option<units::Quantity> {
    let (expected, rest) = match data.split_first() {
        Some((b, rest)) => (FUZZ_DIMENSIONS[*b as usize % FUZZ_DIMENSIONS.len()], rest),
        None => (Dimension::LENGTH, data),
    };
    let text = String::from_utf8_lossy(rest);
    let q = units::parse_quantity(&text);
    let as_expected = units::parse_as(&text, expected);
    let bare = units::is_bare_number(&text);
    match &q {
        Err(e) => {
            assert!(!e.to_string().trim().is_empty());
            assert!(!bare, "`{text}`: bare number but parse_quantity failed");
            assert_eq!(as_expected.as_ref().err(), Some(e), "`{text}`: parse_as and parse_quantity disagree");
        }
        Ok(q) => {
            assert!(q.value.is_finite(), "`{text}` gave {}", q.value);
            assert!(!units::dimension_name(q.dim).is_empty());
            match &as_expected {
                Ok(v) => {
                    assert_eq!(*v, q.value, "`{text}`");
                    assert!(bare || q.dim == expected, "`{text}`: accepted with the wrong dimension");
                }
                Err(e) => {
                    assert!(!bare && q.dim != expected, "`{text}`: refused: {e}");
                    assert!(matches!(e, units::UnitError::WrongDimension { .. }), "`{text}`: {e}");
                    assert!(!e.to_string().is_empty());
                }
            }
            // The value as SI with its dimension's exponent form parses back to itself.
            if q.dim == Dimension::DIMENSIONLESS || bare {
                let again = units::parse_quantity(&format!("{:e}", q.value)).expect("round trip");
                assert_eq!(again.value, q.value, "`{text}`");
            }
        }
    }
    q.ok()
}

/// A polyline case with its CSV after the NUL byte (the fuzz seed of `fuzz/run.sh`).
pub const POLYLINE_SEED: &str = "[filament]\nshape = \"polyline\"\npoints = \"p.csv\"\nfilament_radius = \"0.01 um\"\n\
[elasticity]\nbending_stiffness = \"1e-24 N m^2\"\n[fluid]\nviscosity = \"1 mPa s\"\n\
[load]\nkind = \"rotation\"\nangular_velocity = \"100 Hz\"\n[hydrodynamics]\nsegments = 12\n\
\0x_um,y_um,z_um\n0,0,0\n1,0,0\n1,1,0\n1,1,1\n";

/// Deterministic mutations of a case text: every line deleted, every value replaced by each of
/// [`GARBAGE`], and truncations.
pub fn mutations(text: &str) -> Vec<String> {
    let lines: Vec<&str> = text.split('\n').collect();
    let mut out = Vec::new();
    for i in 0..lines.len() {
        let mut l = lines.clone();
        l.remove(i);
        out.push(l.join("\n"));
        if let Some((key, _)) = lines[i].split_once(" = ") {
            for g in GARBAGE {
                let mut l = lines.clone();
                let line = format!("{key} = {g}");
                l[i] = &line;
                out.push(l.join("\n"));
            }
        }
    }
    for k in 1..8 {
        let cut = text.floor_char_boundary(text.len() * k / 8);
        out.push(text[..cut].to_string());
    }
    out
}

/// Replacement values tried by [`mutations`].
pub const GARBAGE: &[&str] = &[
    "0",
    "-1",
    "nan",
    "-inf",
    "1e308",
    "1e-320",
    "\"1e400 m\"",
    "\"-0 um\"",
    "\"\"",
    "\"1 Pa\"",
    "\"x\"",
    "[]",
    "[0, 0, 0]",
    "true",
    "{}",
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shipped::SHIPPED_CASES;

    #[test]
    fn shipped_cases_solve_through_the_fuzz_entry() {
        for (name, text) in SHIPPED_CASES {
            match case_and_solve(text.as_bytes()) {
                Outcome::Solved(r) => assert!(r.extension.dz.is_finite(), "{name}"),
                Outcome::Resistance(r) => assert!(r.resistance_matrix[0][0] > 0.0, "{name}"),
                Outcome::Skipped(why) => {
                    assert!(
                        text.contains("\"sbt\"") || text.contains("\"nonlinear\""),
                        "{name} skipped: {why}"
                    )
                }
                Outcome::Rejected(e) => panic!("{name}: {e}"),
            }
        }
        assert!(matches!(case_and_solve(POLYLINE_SEED.as_bytes()), Outcome::Resistance(_)));
    }

    #[test]
    fn mutated_cases_give_clean_errors_or_finite_results() {
        let mut counts = [0usize; 4];
        let mut inputs: Vec<String> = Vec::new();
        for (_, text) in SHIPPED_CASES {
            inputs.extend(mutations(text));
        }
        let (case, csv) = POLYLINE_SEED.split_once('\0').unwrap();
        for m in mutations(case) {
            inputs.push(format!("{m}\0{csv}"));
        }
        for m in mutations(csv) {
            inputs.push(format!("{case}\0{m}"));
        }
        for input in &inputs {
            let i = match case_and_solve(input.as_bytes()) {
                Outcome::Rejected(_) => 0,
                Outcome::Skipped(_) => 1,
                Outcome::Solved(_) => 2,
                Outcome::Resistance(_) => 3,
            };
            counts[i] += 1;
        }
        // Both sides are exercised.
        assert!(counts[0] > 1000 && counts[2] > 150 && counts[3] > 10, "{counts:?} of {}", inputs.len());
    }

    #[test]
    fn fuzz_findings_are_clean_errors() {
        // 1. chi_a E^2 = 5e97 N on A = 1e-240 N m^2: dz was NaN (now ProblemError::NonFiniteResult).
        let field = "[filament]\nradius = \"0.52 um\"\npitch = \"2.4 um\"\nturns = 4\nfilament_radius = \"0.01 um\"\n\
            [elasticity]\nbending_stiffness = \"1e-240N m^2\"\n[load]\nkind = \"field\"\nfield = \"1e61 V/m\"\n\
            susceptibility_anisotropy = \"5e-25 C m/V\"\n";
        let Outcome::Rejected(e) = case_and_solve(field.as_bytes()) else { panic!("accepted") };
        assert!(e.contains("not finite") && e.contains("increase the stiffness"), "{e}");
        // 2. A self-crossing polyline put a collocation point on a segment (debug-assertion panic).
        let cross = POLYLINE_SEED.replace("1,0,0\n1,1,0\n1,1,1\n", "1,0,0\n0.5,0.5,0\n0.5,-0.5,0\n");
        let Outcome::Rejected(e) = case_and_solve(cross.as_bytes()) else { panic!("accepted") };
        assert!(e.contains("pass through itself"), "{e}");
        // 3. turns = 1e7 made the rod solve allocate gigabytes.
        let long = SHIPPED_CASES.iter().find(|(n, _)| *n == "weight.toml").unwrap().1;
        let long =
            long.lines().map(|l| if l.starts_with("turns") { "turns = 1e7" } else { l }).collect::<Vec<_>>();
        let Outcome::Rejected(e) = case_and_solve(long.join("\n").as_bytes()) else { panic!("accepted") };
        assert!(e.contains("reduce turns or length"), "{e}");
    }

    #[test]
    fn units_entry_accepts_and_refuses() {
        // First byte 1 = LENGTH.
        let q = units_parse(b"\x010.22 um").unwrap();
        assert_eq!(q.dim, Dimension::LENGTH);
        assert!((q.value - 2.2e-7).abs() < 1e-22);
        for bad in ["\x01", "\x01nan", "\x011e400 m", "\x011 m/s/s", "\x01 m^999", "\x01 1 m^127 m"] {
            assert!(units_parse(bad.as_bytes()).is_none(), "{bad:?}");
        }
        // Wrong dimension for the expected one is still a parsed quantity.
        assert!(units_parse(b"\x021 Pa").is_some());
        for seed in ["-2.4um", "1e-24 N m^2", "100 Hz", "5e-25 C m/V", "1 \u{b5}m", ".5 cP", "7 G"] {
            for b in 0..8u8 {
                let mut input = vec![b];
                input.extend_from_slice(seed.as_bytes());
                assert!(units_parse(&input).is_some(), "{seed}");
                for cut in 1..input.len() {
                    let _ = units_parse(&input[..cut]);
                }
            }
        }
    }
}
