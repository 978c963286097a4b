//! A validated case written back as a table of the case-file keys: SI numbers, the names of
//! the choices, defaults filled in. Parsing the table again gives the same case, bit for bit.

use crate::case::{Case, FieldKind, Filament, HelixExtent, Load};
use flexhelix::hydro::keller_rubinow::Ends;
use std::path::Path;
use toml::{Table, Value};

fn float(x: f64) -> Value {
    Value::Float(x)
}

fn string(s: &str) -> Value {
    Value::String(s.to_string())
}

/// The table of `case`. `raw` is the table the case was parsed from and `base_dir` the directory
/// its relative paths refer to: a polyline's `points` stays a file path (made absolute), and
/// `load.direction` is kept as written (the case holds it normalised).
pub fn case_table(case: &Case, raw: &Table, base_dir: &Path) -> Table {
    let raw_key = |table: &str, key: &str| raw.get(table).and_then(|t| t.get(key)).cloned();
    let mut filament = Table::new();
    filament.insert("shape".into(), string(case.filament.shape_name()));
    match &case.filament {
        Filament::Helix { radius, pitch, extent, .. } => {
            filament.insert("radius".into(), float(*radius));
            filament.insert("pitch".into(), float(*pitch));
            match extent {
                HelixExtent::Turns(n) => filament.insert("turns".into(), float(*n)),
                HelixExtent::Length(l) => filament.insert("length".into(), float(*l)),
            };
        }
        Filament::Straight { length, .. } => {
            filament.insert("length".into(), float(*length));
        }
        Filament::Ring { radius, .. } => {
            filament.insert("radius".into(), float(*radius));
        }
        Filament::Polyline { closed, .. } => {
            if let Some(Value::String(p)) = raw_key("filament", "points") {
                let path = base_dir.join(p);
                let path = std::path::absolute(&path).unwrap_or(path);
                filament.insert("points".into(), Value::String(path.to_string_lossy().into_owned()));
            }
            filament.insert("closed".into(), Value::Boolean(*closed));
        }
    }
    filament.insert("filament_radius".into(), float(case.filament.filament_radius()));

    let mut elasticity = Table::new();
    elasticity.insert("bending_stiffness".into(), float(case.elasticity.bending_stiffness));
    elasticity.insert("twist_stiffness".into(), float(case.elasticity.twist_stiffness));
    elasticity.insert("theory".into(), string(case.elasticity.theory.name()));

    let mut load = Table::new();
    load.insert("kind".into(), string(case.load.kind_name()));
    let direction = |load: &mut Table| {
        let d = match raw_key("load", "direction") {
            Some(Value::Array(items)) => Value::Array(
                items
                    .into_iter()
                    .map(|v| match v {
                        Value::Integer(i) => Value::Float(i as f64),
                        v => v,
                    })
                    .collect(),
            ),
            _ => Value::Array(vec![float(0.0), float(0.0), float(1.0)]),
        };
        load.insert("direction".into(), d);
    };
    match case.load {
        Load::AxialFlow { speed } => {
            load.insert("speed".into(), float(speed));
        }
        Load::Rotation { angular_velocity } => {
            load.insert("angular_velocity".into(), float(angular_velocity));
        }
        Load::Weight { force_per_length, .. } => {
            load.insert("force_per_length".into(), float(force_per_length));
            direction(&mut load);
        }
        Load::Field { field, susceptibility_anisotropy, kind, .. } => {
            // The unit decides the kind of field; V/m and T have factor 1, and `{:e}` reads back
            // to the same f64.
            let unit = match kind {
                FieldKind::Electric => "V/m",
                FieldKind::Magnetic => "T",
            };
            load.insert("field".into(), Value::String(format!("{field:e} {unit}")));
            load.insert("susceptibility_anisotropy".into(), float(susceptibility_anisotropy));
            direction(&mut load);
        }
        Load::EndForce { force, line_of_action, moment, .. } => {
            load.insert("force".into(), float(force));
            let vector = |v: [f64; 3]| Value::Array(v.iter().map(|x| float(*x)).collect());
            let loa = match line_of_action {
                flexhelix::LineOfAction::Point(p) => vector(p),
                other => string(other.name()),
            };
            load.insert("line_of_action".into(), loa);
            if moment != [0.0; 3] {
                load.insert("moment".into(), vector(moment));
            }
            direction(&mut load);
        }
    }

    let h = &case.hydrodynamics;
    let mut hydro = Table::new();
    hydro.insert("model".into(), string(h.model.name()));
    hydro.insert("rft_lambda".into(), string(h.rft_lambda.name()));
    if let Some(n) = h.segments {
        hydro.insert("segments".into(), Value::Integer(i64::try_from(n).unwrap_or(i64::MAX)));
    }
    hydro.insert("collocation".into(), string(h.collocation.name()));
    if let Some((perp, par)) = h.rft_coefficients {
        hydro.insert("zeta_perp".into(), float(perp));
        hydro.insert("zeta_par".into(), float(par));
    }
    // Keller-Rubinow; no `cap_length` when the case has the default caps (5 a).
    match h.ends {
        Some(Ends::Spheroid) => hydro.insert("ends".into(), string("spheroid")),
        Some(Ends::Cap { length }) => {
            hydro.insert("cap_length".into(), float(length));
            hydro.insert("ends".into(), string("cap"))
        }
        None => hydro.insert("ends".into(), string("cap")),
    };
    for (key, n) in [("panels", h.panels), ("order", h.order)] {
        if let Some(n) = n {
            hydro.insert(key.into(), Value::Integer(i64::try_from(n).unwrap_or(i64::MAX)));
        }
    }
    hydro.insert("tolerance".into(), float(h.tolerance));

    let mut t = Table::new();
    t.insert("filament".into(), Value::Table(filament));
    t.insert("elasticity".into(), Value::Table(elasticity));
    if let Some(eta) = case.viscosity {
        let mut fluid = Table::new();
        fluid.insert("viscosity".into(), float(eta));
        t.insert("fluid".into(), Value::Table(fluid));
    }
    t.insert("load".into(), Value::Table(load));
    t.insert("hydrodynamics".into(), Value::Table(hydro));
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse_case_table;

    #[test]
    fn shipped_cases_round_trip_bit_for_bit() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "toml") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            let raw: Table = toml::from_str(&text).unwrap();
            let case = crate::parse_case(&text, &dir).unwrap();
            let table = case_table(&case, &raw, &dir);
            let again = parse_case_table(&table, Path::new("/nonexistent")).unwrap();
            assert_eq!(again, case, "{}", path.display());
            n += 1;
        }
        assert!(n >= 10);
    }

    #[test]
    fn keller_rubinow_keys_round_trip() {
        let base = "[filament]\nshape = \"helix\"\nradius = \"0.2 um\"\npitch = \"2 um\"\nturns = 3\n\
                    filament_radius = \"10 nm\"\n[elasticity]\nbending_stiffness = 1e-24\n[fluid]\n\
                    viscosity = \"1 mPa s\"\n[load]\nkind = \"rotation\"\nangular_velocity = \"100 rad/s\"\n\
                    [hydrodynamics]\nmodel = \"keller-rubinow\"\n";
        for extra in [
            "",
            "ends = \"spheroid\"\n",
            "cap_length = \"30 nm\"\npanels = 12\norder = 10\ntolerance = 1e-6\n",
        ] {
            let text = format!("{base}{extra}");
            let raw: Table = toml::from_str(&text).unwrap();
            let case = crate::parse_case(&text, Path::new(".")).unwrap();
            let table = case_table(&case, &raw, Path::new("."));
            let again = parse_case_table(&table, Path::new("/nonexistent")).unwrap();
            assert_eq!(again, case, "{extra}");
        }
    }

    #[test]
    fn polyline_points_stay_a_path() {
        let dir = std::env::temp_dir().join(format!("flexhelix-table-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("p.csv"), "x,y,z\n0,0,0\n1e-6,0,0\n1e-6,1e-6,0\n").unwrap();
        let text = "[filament]\nshape = \"polyline\"\npoints = \"p.csv\"\nfilament_radius = \"10 nm\"\n\
                    [elasticity]\nbending_stiffness = 1e-24\n[load]\nkind = \"weight\"\n\
                    force_per_length = \"1 pN/um\"\ndirection = [1, 1, 0]\n";
        let raw: Table = toml::from_str(text).unwrap();
        let case = crate::parse_case(text, &dir).unwrap();
        let table = case_table(&case, &raw, &dir);
        assert_eq!(table["load"]["direction"], Value::Array(vec![float(1.0), float(1.0), float(0.0)]));
        let again = parse_case_table(&table, Path::new("/nonexistent")).unwrap();
        assert_eq!(again, case);
        std::fs::remove_dir_all(&dir).ok();
    }
}
