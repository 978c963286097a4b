//! Sec. III C-D: the stiffness estimates (Berg's bound, Hoshikawa-Kamiya, the field estimate).

use super::*;

/// The rotating E. coli filament of Sec. III C at bending stiffness `a_ref`.
pub fn berg_problem(lambda: RftLambda, omega: f64, spec: HelixSpec) -> anyhow::Result<Problem> {
    hydro_problem(spec, LoadCase::Rotation { angular_velocity: omega }, lambda)
}

/// Smallest A with |dz(L)| <= 0.2 um: A_min = A_ref |dz(A_ref)| / 0.2 um (dz scales as 1/A at fixed C/A).
pub fn bound_from(problem: &Problem, dz_at_ref: f64) -> f64 {
    problem.rod.bending_stiffness() * dz_at_ref.abs() / BERG_DZ
}

/// One reading of the inputs of the Berg bound, and the bound it gives.
#[derive(Debug, Clone, Serialize)]
pub struct BergReading {
    pub description: String,
    pub bound: f64,
}

/// The bound under the stated inputs and under readings that could explain the printed 1.0e-24:
/// omega = 2 pi 100 rad/s or 100 rad/s; lambda = 2 pi R/sin(alpha), R/sin(alpha) or L (Eq. 10's
/// "rod's length"); a = 0.01 um, 0.005 um (0.01 um taken as the diameter) or 0.02 um (the text's
/// "a is the filament diameter" with the figures' radius 0.01 um).
///
/// In RFT, K is proportional to zeta_par at fixed zeta_perp/zeta_par = 2, so dz is proportional to
/// omega / ln(lambda/a): every reading is the exact solve (turn, 0.01 um, 2 pi 100 rad/s) rescaled.
pub fn berg_readings() -> anyhow::Result<Vec<BergReading>> {
    let p = berg_problem(RftLambda::Turn, BERG_OMEGA, NORMAL)?;
    let base = bound_from(&p, p.solve()?.extension.dz);
    let h = &p.helix;
    let log_base = (Rft::lambda(h, RftLambda::Turn) / h.filament_radius()).ln();
    let a = NORMAL.filament_radius;
    let mut out = Vec::new();
    for (oname, omega) in
        [("omega = 2 pi 100 rad/s", BERG_OMEGA), ("omega = 100 rad/s (the 2 pi of Hz dropped)", 100.0)]
    {
        for (lname, lambda) in [
            ("lambda = 2 pi R/sin(alpha) (turn)", Rft::lambda(h, RftLambda::Turn)),
            ("lambda = R/sin(alpha) (radian, as printed)", Rft::lambda(h, RftLambda::Radian)),
            ("lambda = L (the filament length)", h.length()),
        ] {
            for (aname, a_log) in [
                ("a = 0.01 um", a),
                ("a = 0.005 um (0.01 um taken as the diameter)", 0.5 * a),
                ("a = 0.02 um (the diameter in the logarithm)", 2.0 * a),
            ] {
                out.push(BergReading {
                    description: format!("{oname}, {lname}, {aname}"),
                    bound: base * (omega / BERG_OMEGA) * log_base / (lambda / a_log).ln(),
                });
            }
        }
    }
    Ok(out)
}

/// Every stiffness-type number of Secs. I and III C-D: printed and ours.
#[derive(Debug, Clone, Serialize)]
pub struct StiffnessRow {
    pub quantity: String,
    pub printed: Option<f64>,
    pub ours: Option<f64>,
    pub note: String,
    /// errata.md anchor when ours and the printed value differ.
    #[serde(skip)]
    pub anchor: Option<&'static str>,
    /// Relative tolerance implied by the printed digits.
    #[serde(skip)]
    pub tolerance: f64,
}

impl StiffnessRow {
    pub fn relative_difference(&self) -> Option<f64> {
        match (self.printed, self.ours) {
            (Some(p), Some(o)) if p != 0.0 => Some((o - p) / p),
            _ => None,
        }
    }
}

/// The stiffness numbers (RFT now, SBT when `sbt` has the open-rotation and close-axial forces).
#[derive(Debug, Clone)]
pub struct Stiffness {
    pub berg_rft_turn: f64,
    pub berg_rft_radian: f64,
    pub berg_sbt: Option<f64>,
    pub berg_readings: Vec<BergReading>,
    /// The stated inputs with Eq. (29) at leading order instead of the exact f_r.
    pub berg_leading: f64,
    /// Contour length for which the stated inputs (turn) would give 1.0e-24, and the turns it has.
    pub berg_length_for_printed: f64,
    pub berg_turns_for_printed: f64,
    /// Exact bound at `berg_length_for_printed`.
    pub berg_short_bound: f64,
    /// Extension per flow speed implied by A_RFT = 1.4e-23 N m^2, s (turn and radian readings).
    pub hk_slope_turn: f64,
    pub hk_slope_radian: f64,
    /// The same slope from Eq. (28) at leading order (what a reader of the paper would use).
    pub hk_slope_leading: f64,
    /// A that RFT (turn) gives for `hk_slope_turn`, re-derived: the round trip of the rescaling.
    pub hk_rft: f64,
    pub hk_sbt: Option<f64>,
    pub field_estimate: f64,
    pub washizu_chi: f64,
    pub small_parameter: f64,
    pub rows: Vec<StiffnessRow>,
}

pub fn stiffness(sbt: &SbtInputs) -> anyhow::Result<Stiffness> {
    // Berg bound: the normal (left-handed) filament at 100 Hz, |dz| < 0.2 um.
    let berg = |lambda| -> anyhow::Result<(Problem, f64)> {
        let p = berg_problem(lambda, BERG_OMEGA, NORMAL)?;
        let dz = p.solve()?.extension.dz;
        Ok((p, dz))
    };
    let (p_turn, dz_turn) = berg(RftLambda::Turn)?;
    let (p_rad, dz_rad) = berg(RftLambda::Radian)?;
    let berg_rft_turn = bound_from(&p_turn, dz_turn);
    let berg_rft_radian = bound_from(&p_rad, dz_rad);
    let berg_sbt =
        sbt.rotational_open.as_ref().map(|f| f.dz(&p_turn).map(|dz| bound_from(&p_turn, dz))).transpose()?;
    let berg_readings = berg_readings()?;
    let berg_leading = {
        // Eq. (29) at leading order: |dz| = zeta_par omega R^3 L^2 cot(alpha) / A.
        let h = &p_turn.helix;
        let zeta = p_turn.solve()?.zeta_par.unwrap_or(0.0);
        let dz = zeta * BERG_OMEGA * h.radius().powi(3) * h.length().powi(2)
            / h.pitch_angle().tan().abs()
            / p_turn.rod.bending_stiffness();
        bound_from(&p_turn, dz)
    };
    // Length at which the stated inputs (turn) give the printed bound: dz ~ L^2 at leading order
    // (lambda of the turn reading does not depend on L), iterated on the exact solve.
    let bound_at = |l: f64| -> anyhow::Result<(Problem, f64)> {
        let p =
            Problem { helix: Helix::new(NORMAL.radius, NORMAL.pitch, l, NORMAL.filament_radius)?, ..p_turn };
        let b = bound_from(&p, p.solve()?.extension.dz);
        Ok((p, b))
    };
    // Leading-order step, then bisection on the exact bound between half and 1.5 times that length
    // (the smallest root above the lower end; the bound oscillates slightly with the end terms).
    let l_lead = p_turn.helix.length() * (printed::BERG_BOUND / berg_rft_turn).sqrt();
    let g = |l: f64| -> anyhow::Result<f64> { Ok(bound_at(l)?.1 - printed::BERG_BOUND) };
    let (mut lo, mut hi) = (0.5 * l_lead, 1.5 * l_lead);
    let glo = g(lo)?;
    anyhow::ensure!(glo < 0.0 && g(hi)? > 0.0, "internal error: no bracket for the Berg length");
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if g(mid)? < 0.0 { lo = mid } else { hi = mid }
    }
    let berg_length_for_printed = 0.5 * (lo + hi);
    let (short, berg_short_bound) = bound_at(berg_length_for_printed)?;
    let berg_turns_for_printed = short.helix.turns();

    // Hoshikawa-Kamiya: the close coil in axial flow. Slope s = dz/v at A = 1.4e-23 N m^2.
    let hk = |lambda| -> anyhow::Result<(Problem, f64)> {
        let p = Problem {
            rod: LinearRod::isotropic(printed::HK_RFT)?,
            load: LoadCase::AxialFlow { speed: 1.0 },
            ..hydro_problem(CLOSE, LoadCase::AxialFlow { speed: 1.0 }, lambda)?
        };
        let dz = p.solve()?.extension.dz;
        Ok((p, dz))
    };
    let (hk_turn, hk_slope_turn) = hk(RftLambda::Turn)?;
    let (hk_rad, hk_slope_radian) = hk(RftLambda::Radian)?;
    let h = &hk_turn.helix;
    let zeta = hk_turn.solve()?.zeta_par.unwrap_or(0.0);
    let hk_slope_leading = zeta * h.radius().powi(2) * h.length().powi(2) / printed::HK_RFT;
    // A for a slope: A = A_ref |dz(A_ref, v = 1)| / slope.
    let a_for_slope = |p: &Problem, dz_ref: f64| p.rod.bending_stiffness() * dz_ref.abs() / hk_slope_turn;
    let ref_turn = Problem { rod: LinearRod::isotropic(A_REF)?, ..hk_turn };
    let hk_rft = a_for_slope(&ref_turn, ref_turn.solve()?.extension.dz);
    let hk_sbt = sbt
        .axial_close
        .as_ref()
        .map(|f| {
            // The slender-body forces are for the Table I speed; rescale them to v = 1 m/s.
            let v = match table1_problem("axial", "close", RftLambda::Turn)?.load {
                LoadCase::AxialFlow { speed } => speed,
                _ => 1.0,
            };
            f.scaled(1.0 / v).dz(&ref_turn).map(|dz| a_for_slope(&ref_turn, dz))
        })
        .transpose()?;
    let _ = hk_rad;

    // Sec. III D: R^2 chi_a E^2 / A with chi_a = 5e-25 C m/V, E = 1e6 V/m, R = 0.2 um, A = 1e-24.
    let field_estimate = 0.2e-6_f64.powi(2) * 5e-25 * 1e6_f64.powi(2) / 1e-24;
    // Washizu: p = 5e-24 C m over L = 10 um at E = 1e6 V/m: chi_a = p / (L E).
    let washizu_chi = 5e-24 / (10e-6 * 1e6);
    // Introduction: eta v R^2 L / A with eta = 1e-3, v = 10 um/s, R = 0.5 um, L = 10 um, A = 1e-24.
    let small_parameter = 1e-3 * 10e-6 * 0.5e-6_f64.powi(2) * 10e-6 / 1e-24;

    let explain = berg_explanations(&berg_readings);
    let mut rows = vec![
        StiffnessRow {
            quantity: "berg_bound_rft_turn".into(),
            printed: Some(printed::BERG_BOUND),
            ours: Some(berg_rft_turn),
            note: "A_min (N m^2): normal helix at 100 Hz, |dz| < 0.2 um, RFT lambda = 2 pi R/sin(alpha)"
                .into(),
            anchor: Some("berg-bound"),
            tolerance: printed_tolerance(printed::BERG_BOUND, 2),
        },
        StiffnessRow {
            quantity: "berg_bound_rft_radian".into(),
            printed: Some(printed::BERG_BOUND),
            ours: Some(berg_rft_radian),
            note: "A_min (N m^2): as above, lambda = R/sin(alpha) as printed below Eq. (11)".into(),
            anchor: Some("berg-bound"),
            tolerance: printed_tolerance(printed::BERG_BOUND, 2),
        },
        StiffnessRow {
            quantity: "berg_bound_sbt".into(),
            printed: Some(printed::BERG_BOUND),
            ours: berg_sbt,
            note: if berg_sbt.is_some() {
                "A_min (N m^2) with slender-body forces".into()
            } else {
                "A_min (N m^2) with slender-body forces: not computed (flexhelix::sbt not in this build)"
                    .into()
            },
            anchor: Some("berg-bound"),
            tolerance: printed_tolerance(printed::BERG_BOUND, 2),
        },
    ];
    rows.push(StiffnessRow {
        quantity: "berg_bound_rft_leading".into(),
        printed: Some(printed::BERG_BOUND),
        ours: Some(berg_leading),
        note: "A_min (N m^2): stated inputs, turn, Eq. (29) at leading order instead of the exact f_r".into(),
        anchor: Some("berg-bound"),
        tolerance: printed_tolerance(printed::BERG_BOUND, 2),
    });
    rows.push(StiffnessRow {
        quantity: "berg_length_for_printed".into(),
        printed: None,
        ours: Some(berg_length_for_printed),
        note: format!(
            "contour length L (m) at which the stated inputs (turn) would give 1.0e-24: {:.2} turns; exact bound there {:.3e} N m^2",
            berg_turns_for_printed, berg_short_bound
        ),
        anchor: Some("berg-bound"),
        tolerance: 0.0,
    });
    for r in &explain {
        rows.push(StiffnessRow {
            quantity: "berg_bound_reading".into(),
            printed: Some(printed::BERG_BOUND),
            ours: Some(r.bound),
            note: format!("A_min (N m^2) under the reading: {}", r.description),
            anchor: Some("berg-bound"),
            tolerance: printed_tolerance(printed::BERG_BOUND, 2),
        });
    }
    rows.extend([
        StiffnessRow {
            quantity: "hk_slope_rft_turn".into(),
            printed: None,
            ours: Some(hk_slope_turn),
            note: "s (m of extension per m/s of flow) for which RFT (turn) gives A = 1.4e-23 N m^2: close coil R = 0.6 um, P = 0.5 um, 11.5 turns".into(),
            anchor: Some("hk-slope"),
            tolerance: 0.0,
        },
        StiffnessRow {
            quantity: "hk_slope_rft_radian".into(),
            printed: None,
            ours: Some(hk_slope_radian),
            note: "s: the same with lambda = R/sin(alpha)".into(),
            anchor: Some("hk-slope"),
            tolerance: 0.0,
        },
        StiffnessRow {
            quantity: "hk_slope_leading".into(),
            printed: None,
            ours: Some(hk_slope_leading),
            note: "s: the same from Eq. (28) at leading order, zeta_par R^2 L^2 / A (turn)".into(),
            anchor: Some("hk-slope"),
            tolerance: 0.0,
        },
        StiffnessRow {
            quantity: "hk_rft".into(),
            printed: Some(printed::HK_RFT),
            ours: Some(hk_rft),
            note: "A_RFT (N m^2) re-derived from hk_slope_rft_turn (the printed value is the input that defines the slope)".into(),
            anchor: None,
            tolerance: printed_tolerance(printed::HK_RFT, 2),
        },
        StiffnessRow {
            quantity: "hk_sbt".into(),
            printed: Some(printed::HK_SBT),
            ours: hk_sbt,
            note: if hk_sbt.is_some() {
                "A_SBT (N m^2) for the same slope".into()
            } else {
                "A_SBT (N m^2) for the same slope: not computed (flexhelix::sbt not in this build)".into()
            },
            anchor: Some("hk-slope"),
            tolerance: printed_tolerance(printed::HK_SBT, 2),
        },
        StiffnessRow {
            quantity: "field_estimate".into(),
            printed: Some(printed::FIELD_ESTIMATE),
            ours: Some(field_estimate),
            note: "R^2 chi_a E^2 / A with R = 0.2 um, chi_a = 5e-25 C m/V, E = 1e6 V/m, A = 1e-24 N m^2 (Sec. III D)".into(),
            anchor: Some("field-estimate"),
            tolerance: printed_tolerance(printed::FIELD_ESTIMATE, 1),
        },
        StiffnessRow {
            quantity: "washizu_chi_a".into(),
            printed: Some(printed::WASHIZU_CHI),
            ours: Some(washizu_chi),
            note: "chi_a = p/(L E) (C m/V) with p = 5e-24 C m, L = 10 um, E = 1e6 V/m (Sec. III D)".into(),
            anchor: Some("field-estimate"),
            tolerance: printed_tolerance(printed::WASHIZU_CHI, 1),
        },
        StiffnessRow {
            quantity: "small_parameter".into(),
            printed: Some(printed::SMALL_PARAMETER_BOUND),
            ours: Some(small_parameter),
            note: "eta v R^2 L / A with eta = 1e-3 Pa s, v = 10 um/s, R = 0.5 um, L = 10 um, A = 1e-24 N m^2; printed 'a fraction of a percent', compared with 0.01".into(),
            anchor: Some("small-parameter"),
            tolerance: 0.0,
        },
    ]);
    Ok(Stiffness {
        berg_rft_turn,
        berg_rft_radian,
        berg_sbt,
        berg_readings,
        berg_leading,
        berg_length_for_printed,
        berg_turns_for_printed,
        berg_short_bound,
        hk_slope_turn,
        hk_slope_radian,
        hk_slope_leading,
        hk_rft,
        hk_sbt,
        field_estimate,
        washizu_chi,
        small_parameter,
        rows,
    })
}

/// Readings of the Berg inputs that land within the printed precision of 1.0e-24 (two digits:
/// [0.95, 1.05) e-24), other than the stated one.
pub fn berg_explanations(readings: &[BergReading]) -> Vec<BergReading> {
    readings.iter().filter(|r| (r.bound / printed::BERG_BOUND - 1.0).abs() < 0.05).cloned().collect()
}
