//! Random case files, valid and perturbed, through parse -> problem -> solve -> report.
//!
//! Valid ones (random geometry of either hand, fractional turns or a length, stiffnesses, every
//! load kind, RFT / user coefficients / small-N SBT, every quantity in a random unit) must solve
//! to finite numbers that obey the solver's own identities at the case-file level:
//! * linearity: twice the load (twice chi_a for a field) gives twice dz and the same f; twice the
//!   field gives four times dz;
//! * dz ~ 1/A at fixed C/A: doubling both stiffnesses halves dz;
//! * mirror parity (as in crates/flexhelix/tests/random_problems.rs): pitch -> -pitch and
//!   direction (x, y, z) -> (x, -y, z) keep dz for every load but rotation, whose dz flips;
//! * the same case written in other units gives the same dz.
//!
//! Perturbed ones (a deleted line, a value replaced by garbage, an unknown key) must give either
//! a clean error naming the key or the value, or finite results. Fixed seed, 256 cases each.

use flexhelix_case::report::SolveReport;
use flexhelix_case::{Case, Error, parse_case};
use flexhelix_cli::solve;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use std::f64::consts::PI;
use std::path::Path;

fn config() -> Config {
    Config {
        cases: 256,
        failure_persistence: None,
        rng_seed: RngSeed::Fixed(0x5eed_f1e7),
        ..Config::default()
    }
}

/// (symbol, SI value of one unit); "" = a bare SI number.
type Units = &'static [(&'static str, f64)];
const LENGTH: Units = &[("m", 1.0), ("mm", 1e-3), ("um", 1e-6), ("\u{b5}m", 1e-6), ("nm", 1e-9), ("", 1.0)];
const VELOCITY: Units = &[("m/s", 1.0), ("um/s", 1e-6), ("mm/s", 1e-3), ("", 1.0)];
const ANGULAR: Units =
    &[("rad/s", 1.0), ("Hz", 2.0 * PI), ("rpm", 2.0 * PI / 60.0), ("kHz", 2e3 * PI), ("", 1.0)];
const FORCE_PER_LENGTH: Units = &[("N/m", 1.0), ("pN/um", 1e-6), ("nN/mm", 1e-6), ("", 1.0)];
const FORCE: Units = &[("N", 1.0), ("pN", 1e-12), ("fN", 1e-15), ("", 1.0)];
const STIFFNESS: Units = &[("N m^2", 1.0), ("pN um^2", 1e-24), ("N*m^2", 1.0), ("", 1.0)];
const VISCOSITY: Units = &[("Pa s", 1.0), ("mPa s", 1e-3), ("cP", 1e-3), ("P", 0.1), ("", 1.0)];
const E_FIELD: Units = &[("V/m", 1.0), ("kV/m", 1e3), ("V/um", 1e6)];
const B_FIELD: Units = &[("T", 1.0), ("mT", 1e-3), ("G", 1e-4)];
const E_CHI: Units = &[("C m/V", 1.0), ("pC um/V", 1e-18)];
const B_CHI: Units = &[("A m/T", 1.0), ("nA m/T", 1e-9)];

#[derive(Debug, Clone, Copy, PartialEq)]
enum Load {
    AxialFlow(f64),
    Rotation(f64),
    Weight(f64, [f64; 3]),
    Field { magnetic: bool, field: f64, chi: f64, direction: [f64; 3] },
    EndForce { force: f64, tip: bool, direction: [f64; 3] },
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Hydro {
    Rft { radian: bool },
    Coefficients(f64, f64),
    Sbt { segments: usize, averaged: bool },
}

#[derive(Debug, Clone, PartialEq)]
struct Gen {
    radius: f64,
    pitch: f64,
    turns: f64,
    /// Give `length` instead of `turns`.
    by_length: bool,
    filament_radius: f64,
    bending: f64,
    twist: Option<f64>,
    viscosity: f64,
    load: Load,
    hydro: Hydro,
    /// Unit choice per quantity (index modulo the list's length).
    units: [usize; 8],
}

fn q(value: f64, units: Units, pick: usize) -> String {
    let (sym, scale) = units[pick % units.len()];
    if sym.is_empty() { format!("{value:e}") } else { format!("\"{:e} {sym}\"", value / scale) }
}

fn vec3(d: [f64; 3]) -> String {
    format!("[{:e}, {:e}, {:e}]", d[0], d[1], d[2])
}

impl Gen {
    fn toml(&self) -> String {
        let u = self.units;
        let mut s = String::from("[filament]\nshape = \"helix\"\n");
        s += &format!("radius = {}\npitch = {}\n", q(self.radius, LENGTH, u[0]), q(self.pitch, LENGTH, u[1]));
        if self.by_length {
            let length = self.turns * (2.0 * PI * self.radius).hypot(self.pitch);
            s += &format!("length = {}\n", q(length, LENGTH, u[2]));
        } else {
            s += &format!("turns = {:e}\n", self.turns);
        }
        s += &format!("filament_radius = {}\n", q(self.filament_radius, LENGTH, u[3]));
        s += &format!("\n[elasticity]\nbending_stiffness = {}\n", q(self.bending, STIFFNESS, u[4]));
        if let Some(c) = self.twist {
            s += &format!("twist_stiffness = {}\n", q(c, STIFFNESS, u[4] + 1));
        }
        s += &format!("\n[fluid]\nviscosity = {}\n", q(self.viscosity, VISCOSITY, u[5]));
        s += "\n[load]\n";
        s += &match self.load {
            Load::AxialFlow(v) => format!("kind = \"axial-flow\"\nspeed = {}\n", q(v, VELOCITY, u[6])),
            Load::Rotation(w) => format!("kind = \"rotation\"\nangular_velocity = {}\n", q(w, ANGULAR, u[6])),
            Load::Weight(w, d) => format!(
                "kind = \"weight\"\nforce_per_length = {}\ndirection = {}\n",
                q(w, FORCE_PER_LENGTH, u[6]),
                vec3(d)
            ),
            Load::Field { magnetic, field, chi, direction } => {
                let (fu, cu) = if magnetic { (B_FIELD, B_CHI) } else { (E_FIELD, E_CHI) };
                format!(
                    "kind = \"field\"\nfield = {}\nsusceptibility_anisotropy = {}\ndirection = {}\n",
                    q(field, fu, u[6]),
                    q(chi, cu, u[7]),
                    vec3(direction)
                )
            }
            Load::EndForce { force, tip, direction } => format!(
                "kind = \"end-force\"\nforce = {}\nline_of_action = \"{}\"\ndirection = {}\n",
                q(force, FORCE, u[6]),
                if tip { "tip" } else { "axis" },
                vec3(direction)
            ),
        };
        s += "\n[hydrodynamics]\n";
        s += &match self.hydro {
            Hydro::Rft { radian } => {
                format!("model = \"rft\"\nrft_lambda = \"{}\"\n", if radian { "radian" } else { "turn" })
            }
            Hydro::Coefficients(p, r) => format!(
                "model = \"rft\"\nzeta_perp = {}\nzeta_par = {}\n",
                q(p, VISCOSITY, u[5] + 1),
                q(r, VISCOSITY, u[5] + 2)
            ),
            Hydro::Sbt { segments, averaged } => format!(
                "model = \"sbt\"\nsegments = {segments}\ncollocation = \"{}\"\n",
                if averaged { "averaged" } else { "point" }
            ),
        };
        s
    }

    fn scaled_load(&self, k: f64) -> Gen {
        let load = match self.load {
            Load::AxialFlow(v) => Load::AxialFlow(k * v),
            Load::Rotation(w) => Load::Rotation(k * w),
            Load::Weight(w, d) => Load::Weight(k * w, d),
            Load::Field { magnetic, field, chi, direction } => {
                Load::Field { magnetic, field, chi: k * chi, direction }
            }
            Load::EndForce { force, tip, direction } => Load::EndForce { force: k * force, tip, direction },
        };
        Gen { load, ..self.clone() }
    }

    fn mirror(&self) -> Gen {
        let m = |d: [f64; 3]| [d[0], -d[1], d[2]];
        let load = match self.load {
            Load::Weight(w, d) => Load::Weight(w, m(d)),
            Load::Field { magnetic, field, chi, direction } => {
                Load::Field { magnetic, field, chi, direction: m(direction) }
            }
            Load::EndForce { force, tip, direction } => {
                Load::EndForce { force, tip, direction: m(direction) }
            }
            other => other,
        };
        Gen { pitch: -self.pitch, load, ..self.clone() }
    }
}

fn pow10(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo..hi).prop_map(|e| 10f64.powf(e))
}

fn signed(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (pow10(lo, hi), any::<bool>()).prop_map(|(v, neg)| if neg { -v } else { v })
}

fn direction() -> impl Strategy<Value = [f64; 3]> {
    // Three decimals, so the text is short; never the zero vector.
    [-1000i32..=1000, -1000i32..=1000, 1i32..=1000].prop_map(|c| c.map(|x| x as f64 / 1000.0))
}

fn load() -> impl Strategy<Value = Load> {
    prop_oneof![
        signed(-7.0, -3.0).prop_map(Load::AxialFlow),
        signed(0.0, 3.0).prop_map(Load::Rotation),
        (signed(-9.0, -5.0), direction()).prop_map(|(w, d)| Load::Weight(w, d)),
        (pow10(4.0, 7.0), signed(-27.0, -23.0), direction())
            .prop_map(|(field, chi, direction)| Load::Field { magnetic: false, field, chi, direction }),
        (pow10(-3.0, 0.0), signed(-22.0, -18.0), direction())
            .prop_map(|(field, chi, direction)| Load::Field { magnetic: true, field, chi, direction }),
        (signed(-14.0, -11.0), any::<bool>(), direction())
            .prop_map(|(force, tip, direction)| Load::EndForce { force, tip, direction }),
    ]
}

prop_compose! {
    fn valid_case()(
        log_r in -7.0f64..-5.0,
        pitch_ratio in -1.0f64..1.3,
        left in any::<bool>(),
        turns in 0.1f64..8.0,
        by_length in any::<bool>(),
        log_a_over_r in -3.0f64..-0.5,
        bending in pow10(-26.0, -21.0),
        twist in proptest::option::of(-0.5f64..1.5),
        viscosity in pow10(-4.0, 0.0),
        load in load(),
        model in 0usize..4,
        radian in any::<bool>(),
        zeta in (pow10(-4.0, -2.0), 0.3f64..1.0),
        per_turn in 13.0f64..20.0,
        units in proptest::array::uniform8(0usize..12),
    ) -> Gen {
        let radius = 10f64.powf(log_r);
        let pitch = if left { -1.0 } else { 1.0 } * 10f64.powf(pitch_ratio) * 2.0 * PI * radius;
        let (hydro, turns, a_over_r) = match model {
            0 | 1 => (Hydro::Rft { radian }, turns, log_a_over_r),
            2 => (Hydro::Coefficients(zeta.0, zeta.0 * zeta.1), turns, log_a_over_r),
            // Small slender-body problems: at most 3 turns and 60 segments.
            _ => {
                let turns = turns.min(3.0);
                let segments = ((turns * per_turn).ceil() as usize).clamp(2, 60);
                (Hydro::Sbt { segments, averaged: radian }, turns, log_a_over_r.min(-1.3))
            }
        };
        Gen {
            radius,
            pitch,
            turns,
            by_length,
            filament_radius: radius * 10f64.powf(a_over_r),
            bending,
            twist: twist.map(|t| bending * 10f64.powf(t)),
            viscosity,
            load,
            hydro,
            units,
        }
    }
}

/// Parse, build, solve and report; Err is the message.
fn run(text: &str) -> Result<(Case, SolveReport), String> {
    let case = parse_case(text, Path::new(".")).map_err(|e| e.to_string())?;
    let solved = flexhelix_case::run::solve(&case).map_err(|e| match e {
        Error::Internal(e) => format!("NOT FINITE: {e}"),
        e => e.to_string(),
    })?;
    let (report, sol) = (solved.report, solved.solution);
    let csv = String::from_utf8(solve::profile_csv(&sol, 8).map_err(|e| format!("profile: {e}"))?).unwrap();
    for cell in csv.lines().skip(1).flat_map(|l| l.split(',')) {
        let v: f64 = cell.parse().map_err(|_| format!("NOT A NUMBER in the profile: {cell}"))?;
        if !v.is_finite() {
            return Err(format!("NOT FINITE in the profile: {cell}"));
        }
    }
    Ok((case, report))
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) || (a == 0.0 && b == 0.0)
}

/// |a - b| <= rel max(|a|, |b|, floor): for identities that are not exact in floating point,
/// measured against the typical size `floor` when dz nearly cancels.
fn near(a: f64, b: f64, rel: f64, floor: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()).max(floor)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn valid_random_cases_solve_and_obey_the_identities(g in valid_case(), other_units in proptest::array::uniform8(0usize..12)) {
        let text = g.toml();
        let (case, r) = match run(&text) {
            Ok(x) => x,
            Err(e) => {
                // Only the geometry checks that need the model may refuse a generated case.
                prop_assert!(!e.contains("NOT "), "{e}\n{text}");
                prop_assert!(
                    e.contains("overlap") || e.contains("hydrodynamics.segments") || e.contains("no segment count"),
                    "unexpected refusal: {e}\n{text}"
                );
                return Ok(());
            }
        };
        let dz = r.extension.dz;
        let sbt = matches!(g.hydro, Hydro::Sbt { .. });
        let tol = if sbt { 1e-8 } else { 1e-9 };
        prop_assert_eq!(r.segments.is_some(), sbt && case.load.is_hydrodynamic());

        // Linearity in the load.
        let (_, r2) = run(&g.scaled_load(2.0).toml()).map_err(TestCaseError::fail)?;
        prop_assert!(close(r2.extension.dz, 2.0 * dz, tol), "2x load: {} vs 2 x {}", r2.extension.dz, dz);
        prop_assert!(close(r2.extension.f, r.extension.f, tol), "f {} vs {}", r2.extension.f, r.extension.f);
        if let Load::Field { magnetic, field, chi, direction } = g.load {
            let g4 = Gen { load: Load::Field { magnetic, field: 2.0 * field, chi, direction }, ..g.clone() };
            let (_, r4) = run(&g4.toml()).map_err(TestCaseError::fail)?;
            prop_assert!(close(r4.extension.dz, 4.0 * dz, tol), "2x field: {} vs 4 x {}", r4.extension.dz, dz);
        }

        // dz ~ 1/A at fixed C/A.
        let stiff = Gen { bending: 2.0 * g.bending, twist: g.twist.map(|c| 2.0 * c), ..g.clone() };
        let (_, rs) = run(&stiff.toml()).map_err(TestCaseError::fail)?;
        prop_assert!(close(rs.extension.dz, 0.5 * dz, tol), "2x A: {} vs {} / 2", rs.extension.dz, dz);

        // Mirror parity.
        let (_, rm) = run(&g.mirror().toml()).map_err(TestCaseError::fail)?;
        let parity = if matches!(g.load, Load::Rotation(_)) { -1.0 } else { 1.0 };
        // dz/L = small parameter x f with f of order one (Eqs. 23-27).
        let typical = 1e-3 * r.filament.contour_length * r.small_parameter;
        prop_assert!(
            near(rm.extension.dz, parity * dz, tol, typical),
            "mirror: {} vs {} x {}", rm.extension.dz, parity, dz
        );

        // Other units, same case.
        let (_, ru) = run(&Gen { units: other_units, ..g.clone() }.toml()).map_err(TestCaseError::fail)?;
        prop_assert!(near(ru.extension.dz, dz, tol, typical), "units: {} vs {}", ru.extension.dz, dz);
    }

    #[test]
    fn perturbed_cases_give_a_clean_error_or_finite_results(
        g in valid_case(),
        action in 0usize..3,
        line_pick in any::<prop::sample::Index>(),
        garbage in prop::sample::select(GARBAGE),
    ) {
        let text = g.toml();
        let lines: Vec<&str> = text.lines().collect();
        let keyed: Vec<usize> = (0..lines.len()).filter(|i| lines[*i].contains(" = ")).collect();
        let (perturbed, key, value) = match action {
            0 => {
                let i = line_pick.index(lines.len());
                let mut l = lines.clone();
                l.remove(i);
                let key = lines[i].split(" = ").next().unwrap_or("").trim().to_string();
                (l.join("\n"), key, String::new())
            }
            1 => {
                let i = keyed[line_pick.index(keyed.len())];
                let key = lines[i].split(" = ").next().unwrap().to_string();
                let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
                l[i] = format!("{key} = {garbage}");
                (l.join("\n"), key, garbage.trim_matches('"').to_string())
            }
            _ => {
                let i = line_pick.index(lines.len());
                let mut l: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
                l.insert(i + 1, "frobnicate = 1".into());
                (l.join("\n"), "frobnicate".into(), String::new())
            }
        };
        match run(&perturbed) {
            Ok(_) => {}
            Err(e) => {
                prop_assert!(!e.contains("NOT "), "{e}\n{perturbed}");
                prop_assert!(!e.trim().is_empty());
                let table_header = key.starts_with('[');
                let named = e.contains(&key) || (!value.is_empty() && e.contains(&value));
                // Generated cases may be refused for their geometry, whatever was perturbed.
                let geometry = e.contains("overlap") || e.contains("hydrodynamics.segments") || e.contains("no segment count");
                prop_assert!(
                    named || table_header || geometry,
                    "the message names neither `{key}` nor `{value}`: {e}\n{perturbed}"
                );
            }
        }
    }
}

/// Replacement values: numbers, strings, non-finite and huge values, wrong units, other types.
const GARBAGE: &[&str] = &[
    "0",
    "-1",
    "-0.0",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "123456789012345678901234567890",
    "\"0 um\"",
    "\"-1 um\"",
    "\"nan um\"",
    "\"inf\"",
    "\"1e400 um\"",
    "\"1e-400 um\"",
    "\"1e300 um\"",
    "\"1 Pa\"",
    "\"1 V/m\"",
    "\"1 T\"",
    "\"1 Hz\"",
    "\"x um\"",
    "\"1 uum\"",
    "\"1 m/s/s\"",
    "\"\"",
    "\"helix\"",
    "\"sbt\"",
    "\"tip\"",
    "true",
    "[]",
    "[1, 2]",
    "[0, 0, 0]",
    "[1e308, 1e308, 1e308]",
    "{}",
    "2024-01-01",
];
