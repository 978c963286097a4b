//! The `flexhelix` command line.

use anyhow::Context;
use clap::{Parser, Subcommand};
use flexhelix_cli::output::{UserError, case_error, read_case, write_atomic};
use flexhelix_cli::shipped::{SHIPPED_CASES, summary_line};
use flexhelix_cli::{continuation, reproduce, resistance, solve, stiffness, sweep};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "flexhelix",
    version,
    about = "Deformation of a flexible helical filament by flow and fields (Kim & Powers 2005)"
)]
struct Cli {
    /// Treat every warning (a bare number read as SI, a value outside the physical range, a
    /// result outside linear theory) as an error: exit code 2.
    #[arg(long, global = true)]
    strict: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Solve a case file: the extension dz(L) of the clamped-free helix and the loads on it.
    #[command(
        after_help = "Example:\n  flexhelix solve cases/open-coil-rotation.toml --json --profile profile.csv"
    )]
    Solve {
        /// Case file (TOML); see docs/case-file.md.
        case: PathBuf,
        /// Print the JSON document instead of the summary.
        #[arg(long)]
        json: bool,
        /// Also write a CSV of s, K, N, F, M, theta and dr along the filament.
        #[arg(long, value_name = "FILE.csv")]
        profile: Option<PathBuf>,
        /// Also draw the rest and deformed centrelines (side and end on, um) to FILE.png or FILE.svg.
        #[arg(long, value_name = "FILE.png|FILE.svg")]
        plot: Option<PathBuf>,
        /// Number of intervals in the profile.
        #[arg(long, default_value_t = 400, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
        samples: u32,
    },
    /// Simulate the motion of the case's rod in time (its [dynamics] table): implicit, overdamped.
    #[command(
        after_help = "Writes DIR/trajectory.csv (t, tip_x, tip_y, tip_z, dz, tip_rotation_angle, elastic_energy, \
dissipation_rate; SI, units in summary.json), DIR/summary.json, DIR/tip.svg/.png and, with --vtk, \
DIR/frames/frame_NNNNN.vtp with DIR/frames.pvd for ParaView. Ctrl-C stops at the next output time and \
leaves a valid, truncated trajectory (exit code 130).\nExamples:\n  flexhelix run cases/relaxation.toml --out relax\n  \
flexhelix run cases/whirling.toml --out whirl --vtk --json"
    )]
    Run {
        /// Case file (TOML) with a [dynamics] table; see docs/case-file.md and docs/dynamics.md.
        case: PathBuf,
        /// Output directory (created if missing; must be empty unless --force).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Print summary.json on stdout instead of the summary.
        #[arg(long)]
        json: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Also write the centreline at every output time as VTK PolyData (frames/, frames.pvd).
        #[arg(long)]
        vtk: bool,
        /// Write into a non-empty directory, replacing files of the same names.
        #[arg(long)]
        force: bool,
    },
    /// Follow the equilibrium branch of the geometrically exact rod from zero load to --to
    /// (pseudo-arclength: passes folds; folds and bifurcations located).
    #[command(
        after_help = "Writes DIR/branch.csv (load, dz, tip_x, tip_y, tip_z, tip_rotation_angle, linear_dz, stable), \
DIR/branch.json and DIR/branch.svg/.png.\nExamples:\n  flexhelix continuation cases/close-coil-pulled-nonlinear.toml --to \"2 pN\" --out branch\n  \
flexhelix continuation cases/euler-column.toml --to \"2 pN\" --steps 40 --out euler --json"
    )]
    Continuation {
        /// Case file (TOML); its load kind and direction set the load that grows.
        case: PathBuf,
        /// Final magnitude of the case's load (its main key), with units, e.g. "5 pN", "50 um/s".
        #[arg(long, value_name = "VALUE", allow_hyphen_values = true)]
        to: String,
        /// Steps the branch would take if it were straight (the first arclength step is 1/steps).
        #[arg(long, default_value_t = 100, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=100_000))]
        steps: u32,
        /// Output directory.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Print branch.json instead of the summary.
        #[arg(long)]
        json: bool,
        /// No progress spinner.
        #[arg(long)]
        quiet: bool,
        /// Write into a non-empty directory, replacing files of the same names.
        #[arg(long)]
        force: bool,
    },
    /// The 6 x 6 slender-body resistance matrix of the case's filament (any shape).
    #[command(after_help = "Example:\n  flexhelix resistance cases/open-coil-rotation-sbt.toml --json\n\n\
        (F, T) = -R (U, Omega) for the filament moving through fluid at rest, torque about the origin.")]
    Resistance {
        /// Case file (TOML); [elasticity] and [load] are read but not used.
        case: PathBuf,
        /// Print the JSON document instead of the table.
        #[arg(long)]
        json: bool,
    },
    /// List the shipped example cases, or print one of them.
    #[command(
        after_help = "Examples:\n  flexhelix cases\n  flexhelix cases open-coil-rotation > my-case.toml"
    )]
    Cases {
        /// Name of a case (with or without .toml) to print.
        name: Option<String>,
    },
    /// Print the case-file reference (Markdown), generated from the parser's key table.
    #[command(after_help = "Example:\n  flexhelix case-reference > docs/case-file.md")]
    CaseReference,
    /// Recompute the paper's figures, Table I and stiffness estimates into a directory.
    #[command(
        after_help = "Example:\n  flexhelix reproduce --out repro\n  flexhelix reproduce --out repro --force --json"
    )]
    Reproduce {
        /// Output directory (created if missing; must be empty unless --force).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Print summary.json on stdout instead of the summary.
        #[arg(long)]
        json: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Write into a non-empty directory, replacing files of the same names.
        #[arg(long)]
        force: bool,
    },
    /// Bending stiffness A for which a case's |dz(L)| equals an observed extension (C/A kept).
    #[command(group(clap::ArgGroup::new("observation").required(true).multiple(false).args(["extension", "slope"])))]
    #[command(after_help = "Units of --slope: s (m per m/s) for axial-flow, m s or um/Hz for rotation, \
m^2/N for weight, m/N for end-force.\nExamples:\n  flexhelix stiffness cases/open-coil-rotation.toml --extension 0.2um\n  \
flexhelix stiffness cases/close-coil-axial-flow.toml --slope 0.05s --json")]
    Stiffness {
        /// Case file (TOML); its bending stiffness only sets C/A.
        case: PathBuf,
        /// Observed |dz(L)| (a length, e.g. 0.2um).
        #[arg(long, value_name = "LEN", group = "observation", allow_hyphen_values = true)]
        extension: Option<String>,
        /// Observed extension per unit load (e.g. 0.05s per m/s of flow).
        #[arg(long, value_name = "VALUE", group = "observation", allow_hyphen_values = true)]
        slope: Option<String>,
        /// Print the JSON document instead of the summary.
        #[arg(long)]
        json: bool,
    },
    /// Solve a case over a grid of parameter values (in parallel, optionally in shards).
    #[command(
        after_help = "Writes DIR/results.csv (one row per case: case, the swept values, the flattened \
solve --json report, error), DIR/sweep.json and DIR/dz.svg, DIR/dz.png. See docs/sweep.md.\n\n\
Example:\n  flexhelix sweep sweeps/pitch-rotation.toml --out pitch\n\n\
Example, in three shards (e.g. on three machines), then joined:\n  \
flexhelix sweep sweeps/pitch-rotation.toml --out part1 --shard 1/3\n  \
flexhelix sweep sweeps/pitch-rotation.toml --out part2 --shard 2/3\n  \
flexhelix sweep sweeps/pitch-rotation.toml --out part3 --shard 3/3\n  \
flexhelix sweep --merge part1 part2 part3 --out pitch\n\n\
A sweep file:\n  base = \"../cases/open-coil-rotation.toml\"   # relative to the sweep file\n  \
[sweep]\n  \"filament.pitch\" = { from = \"0.5 um\", to = \"5 um\", steps = 50 }\n  \
\"hydrodynamics.model\" = [\"rft\", \"sbt\"]   # crossed (first key outermost) unless zip = true"
    )]
    Sweep {
        /// Sweep file (TOML); see docs/sweep.md.
        #[arg(required_unless_present = "merge", conflicts_with = "merge", value_name = "SWEEP.toml")]
        sweep: Option<PathBuf>,
        /// Join the --out directories of shard runs (results.csv + sweep.json) instead of running.
        #[arg(long, value_name = "DIR", num_args = 1.., conflicts_with = "shard")]
        merge: Vec<PathBuf>,
        /// Output directory (created if missing; must be empty unless --force).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Run only shard K of N: the cases with index % N == K - 1 (1 <= K <= N).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Write into a non-empty directory, replacing files of the same names.
        #[arg(long)]
        force: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
}

fn run(cli: Cli) -> anyhow::Result<()> {
    let options = flexhelix_case::Options { strict: cli.strict, ..Default::default() };
    match cli.command {
        Command::Solve { case, json, profile, plot, samples } => {
            let c = read_case(&case)?;
            let solved = flexhelix_case::run::solve_with(&c, options).map_err(|e| case_error(&case, e))?;
            let report = &solved.report;
            if let Some(path) = profile {
                let bytes = solve::profile_csv(&solved.solution, samples as usize)?;
                write_atomic(&path, &bytes).with_context(|| format!("--profile {}", path.display()))?;
            }
            if let Some(path) = plot {
                solve::write_shape_plot(&solved.solution, &path)
                    .with_context(|| format!("--plot {}", path.display()))?;
            }
            if json {
                println!("{}", serde_json::to_string_pretty(report)?);
            } else {
                print!("{}", solve::summary(&c, report));
            }
        }
        Command::Resistance { case, json } => {
            let c = read_case(&case)?;
            let report =
                flexhelix_case::run::resistance_with(&c, options).map_err(|e| case_error(&case, e))?;
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                print!("{}", resistance::summary(&report));
            }
        }
        Command::Cases { name: None } => {
            for (name, text) in SHIPPED_CASES {
                let name = name.trim_end_matches(".toml");
                // Whole first sentences, wrapped under the description column.
                for (i, line) in wrap(&summary_line(text), 72).iter().enumerate() {
                    println!("{:<28} {line}", if i == 0 { name } else { "" });
                }
            }
            println!("\nThe same files are in cases/ of the source tree; `flexhelix cases NAME` prints one.");
        }
        Command::Cases { name: Some(name) } => {
            let file = if name.ends_with(".toml") { name.clone() } else { format!("{name}.toml") };
            let (_, text) = SHIPPED_CASES.iter().find(|(n, _)| *n == file).ok_or_else(|| {
                let names: Vec<&str> =
                    SHIPPED_CASES.iter().map(|(n, _)| n.trim_end_matches(".toml")).collect();
                UserError(format!("no shipped case `{name}`; the cases are: {}", names.join(", ")))
            })?;
            print!("{text}");
        }
        Command::CaseReference => print!("{}", flexhelix_case::case_reference()),
        Command::Stiffness { case, extension, slope, json } => {
            stiffness::run(&stiffness::StiffnessArgs { case, extension, slope, json, options })?;
        }
        Command::Continuation { case, to, steps, out, json, quiet, force } => {
            continuation::run(&continuation::ContinuationArgs {
                case,
                to,
                steps: steps as usize,
                out,
                json,
                quiet,
                force,
            })?;
        }
        Command::Run { case, out, json, quiet, vtk, force } => {
            let interrupted = flexhelix_cli::run::run(&flexhelix_cli::run::RunArgs {
                case,
                out,
                json,
                quiet,
                vtk,
                force,
                options,
            })?;
            if interrupted {
                use std::io::Write as _;
                let _ = std::io::stdout().flush();
                std::process::exit(flexhelix_cli::run::INTERRUPTED_EXIT_CODE);
            }
        }
        Command::Sweep { sweep, merge, out, shard, force, quiet } => {
            sweep::run(&sweep::SweepArgs { sweep, merge, out, shard, force, quiet, options })?;
        }
        Command::Reproduce { out, json, quiet, force } => {
            reproduce::run(&reproduce::ReproduceArgs { out, json, quiet, force })?;
        }
    }
    Ok(())
}

/// `text` in lines of at most `width` characters (words longer than that stand alone).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split_whitespace() {
        let cur = lines.last_mut().expect("one line");
        if !cur.is_empty() && cur.len() + 1 + word.len() > width {
            lines.push(word.to_string());
        } else {
            if !cur.is_empty() {
                cur.push(' ');
            }
            cur.push_str(word);
        }
    }
    lines
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let user = e.chain().any(|c| c.downcast_ref::<UserError>().is_some());
            eprintln!("error: {}", e.chain().map(|c| c.to_string()).collect::<Vec<_>>().join(": "));
            ExitCode::from(if user { 2 } else { 1 })
        }
    }
}
