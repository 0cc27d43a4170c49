//! The `rockcut` command line: cut a block with two disc-cutter passes (`cut`), sweep the
//! spacing for the s/p of minimum specific energy (`sweep`, the main job), re-count a finished
//! cut's chips (`chips`); calibrate and check synthetic rocks, generate specimens.

mod args;
mod calibrate;
mod chips;
mod cut;
mod report;
mod sweep;

use calibrate::{CalibrateArgs, CheckArgs, GenerateArgs, run_calibrate, run_check, run_generate};
use chips::{ChipsArgs, run_chips};
use clap::{Parser, Subcommand};
use cut::{CutArgs, run_cut};
use std::process::ExitCode;
use sweep::{SweepArgs, run_sweep_command};

#[derive(Parser)]
#[command(
    name = "rockcut",
    version,
    about = "2D bonded-particle DEM of hard-rock cutting by TBM disc cutters",
    long_about = "2D bonded-particle DEM (PFC2D contact-bond model) of hard rock: calibrate a \
                  synthetic rock with UCS, Brazilian and energy-balance fracture-toughness tests. \
                  Lengths on the command line are in mm, stresses in MPa, moduli in GPa, speeds \
                  in m/s; results are written in SI units with the unit in every field name."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Measure a material's macro properties (UCS: σc, E, ν; BTS: σt; energy-balance K_IC)
    /// at the paper's specimen sizes and compare them with Table 1 of the paper.
    Check(CheckArgs),
    /// Search micro properties (Ec, kn/ks, Tn, Ts) for target macro properties and write the
    /// calibrated material file.
    Calibrate(CalibrateArgs),
    /// Generate a bonded specimen by radius expansion and save it (JSON).
    Generate(GenerateArgs),
    /// Cut a rock block with two sequential disc-cutter passes at one spacing (the numerical
    /// linear cutting machine): forces, work, chips, specific energy, pictures.
    Cut(CutArgs),
    /// Run the cut at several spacings in parallel and find the s/p of minimum specific energy.
    Sweep(SweepArgs),
    /// Re-count the chips of a finished cut (a `cut` output folder) under other chip criteria,
    /// from its saved final state, without cutting again.
    Chips(ChipsArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Check(args) => run_check(&args),
        Command::Calibrate(args) => run_calibrate(&args),
        Command::Generate(args) => run_generate(&args),
        Command::Cut(args) => run_cut(&args),
        Command::Sweep(args) => run_sweep_command(&args),
        Command::Chips(args) => run_chips(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
