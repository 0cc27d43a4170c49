//! The `rockcut` command line: cut a block with two disc-cutter passes (`cut`), sweep the
//! spacing for the s/p of minimum specific energy (`sweep`, the main job), re-count a finished
//! cut's chips (`chips`); calibrate and check synthetic rocks, generate specimens.

use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use rockcut::calibrate::{
    CalibrationRound, CheckSetup, MacroProperties, MacroTargets, MacroValues, Measurement,
    Progress, SeedSpread, Tolerances, Verdict, calibrate, measure, measure_dcb,
};
use rockcut::chips::Debris;
use rockcut::output::{csv::write_csv, picture, vtk};
use rockcut::rig::CuttingRig;
use rockcut::scene::cutter::Profile;
use rockcut::scene::dcb::DcbParams;
use rockcut::scene::lcm::{
    Chipping, ForcePoint, LcmEvent, LcmParams, LcmResult, continue_lcm, picture_groups,
};
use rockcut::sim::{SimConfig, Simulation};
use rockcut::specimen::{GenerationParams, Shape, Specimen};
use rockcut::sweep::{CaseObserver, run_sweep};
use rockcut::{Error, Material};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::{Duration, Instant};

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

#[derive(Args)]
struct ChipsArgs {
    /// Output folder of `rockcut cut` (holds cut.json and final_state.bin).
    #[arg(long, default_value = "results/cut")]
    cut_dir: PathBuf,
    /// Damage thresholds to try, comma-separated (fractions of its bonds a particle has lost
    /// above which it no longer connects a chip to the base); "none" is the strict criterion.
    #[arg(long, value_delimiter = ',', default_value = "none,0.75,0.5,0.3")]
    damage_thresholds: Vec<String>,
    /// Largest necks to try, comma-separated (intact bonds): the ridge between the grooves
    /// counts as a hinged slab if a cut of at most this many bonds frees it from the base.
    #[arg(long, value_delimiter = ',', default_value = "0,2,4,8,16")]
    neck_bonds: Vec<usize>,
    /// Smallest cluster (particles) that counts as the main chip.
    #[arg(long, default_value_t = 10)]
    main_chip_min_particles: usize,
    /// Smallest main chip as a fraction of p·s, the ridge between the grooves (0 to 1).
    #[arg(long, default_value_t = 0.1)]
    main_chip_min_ridge_fraction: f64,
}

#[derive(Args)]
struct LcmArgs {
    /// Material: a built-in name (idaho-basalt) or a material file (.toml or .json).
    #[arg(long, default_value = "idaho-basalt")]
    material: String,
    /// Penetration p of each pass (mm).
    #[arg(long, default_value_t = 4.0)]
    penetration_mm: f64,
    /// Cutter tip width t (mm).
    #[arg(long, default_value_t = 8.4)]
    tip_width_mm: f64,
    /// Disc cutter radius Rc (mm) of the Eq. 5–6 depth profile.
    #[arg(long, default_value_t = 63.5)]
    cutter_radius_mm: f64,
    /// Translational speed of the disc (m/s) of the Eq. 5–6 depth profile.
    #[arg(long, default_value_t = 0.254)]
    translational_speed_m_per_s: f64,
    /// Use a constant-speed depth profile at this speed (m/s) instead of the disc kinematics.
    #[arg(long)]
    constant_speed_m_per_s: Option<f64>,
    /// Flank inclination of the cutter's section from the vertical (degrees, 0 to 80).
    #[arg(long, default_value_t = LcmParams::default().flank_angle_deg)]
    flank_angle_deg: f64,
    /// Radius of the edges where the tip meets the flanks (mm; 0: sharp, the paper's cutter;
    /// at most 5.998 mm for the 8.4 mm tip at 20°).
    #[arg(long, default_value_t = LcmParams::default().edge_radius_m * 1e3)]
    edge_radius_mm: f64,
    /// Friction coefficient between the cutter and the rock (0 to 10).
    #[arg(long, default_value_t = LcmParams::default().tool_friction)]
    tool_friction: f64,
    /// PFC local damping coefficient α during the cut, in [0, 1) (0.7 as in the calibration
    /// tests; its effect on the cut is in docs/reproduction.md).
    #[arg(long, default_value_t = LcmParams::default().sim.damping)]
    damping: f64,
    /// Loading-rate scaling: each pass runs this many times faster than the real disc (≥ 1;
    /// 1 is the real speed). It costs accuracy: at the default the work is about 3× the
    /// unscaled cut's (docs/lcm.md).
    #[arg(long, default_value_t = 25.0)]
    rate_scale: f64,
    /// Block width (mm).
    #[arg(long, default_value_t = 200.0)]
    block_width_mm: f64,
    /// Block height (mm).
    #[arg(long, default_value_t = 70.0)]
    block_height_mm: f64,
    /// Grain-size factor (the resolution knob): radii × F and bond strengths × F, so σc and σt
    /// stay. 1 is the paper's resolution (~23,500 disks in the 20 × 7 cm block); the default 2
    /// has ~4× fewer disks and runs ~8× faster.
    #[arg(long, default_value_t = 2.0)]
    grain_scale: f64,
    /// Smallest main chip as a fraction of p·s, the ridge between the grooves (0 to 1).
    #[arg(long, default_value_t = 0.1)]
    main_chip_min_ridge_fraction: f64,
    /// The ridge between the grooves counts as a chip (a hinged slab) when a cut of at most
    /// this many intact bonds frees it from the block (0 to 1000; 0: loose clusters only).
    #[arg(long, default_value_t = 2)]
    chip_max_neck_bonds: usize,
    /// Frozen far field (a speed knob; its accuracy cost is in docs/performance.md): hold in
    /// place the particles more than this far (mm) sideways outside the passes.
    #[arg(long)]
    freeze_beyond_mm: Option<f64>,
    /// Frozen far field: hold in place the particles more than this deep (mm) below the top.
    #[arg(long)]
    freeze_below_mm: Option<f64>,
    #[command(flatten)]
    run: RunArgs,
}

impl LcmArgs {
    fn threads(&self) -> usize {
        self.run.threads()
    }

    /// The material at the chosen grain size.
    fn material(&self) -> Result<Material, Error> {
        let m = Material::load(&self.material)?;
        if !(self.grain_scale.is_finite() && (0.2..=10.0).contains(&self.grain_scale)) {
            return Err(Error::invalid(
                "--grain-scale",
                self.grain_scale,
                "0.2 to 10",
            ));
        }
        Ok(m.at_grain_scale(self.grain_scale))
    }

    fn params(&self, spacing_m: f64) -> LcmParams {
        let mut p = LcmParams {
            penetration_m: self.penetration_mm * 1e-3,
            spacing_m,
            tip_width_m: self.tip_width_mm * 1e-3,
            profile: match self.constant_speed_m_per_s {
                Some(v) => Profile::ConstantSpeed { speed_m_per_s: v },
                None => Profile::Disc {
                    cutter_radius_m: self.cutter_radius_mm * 1e-3,
                    translational_speed_m_per_s: self.translational_speed_m_per_s,
                },
            },
            flank_angle_deg: self.flank_angle_deg,
            edge_radius_m: self.edge_radius_mm * 1e-3,
            tool_friction: self.tool_friction,
            rate_scale: self.rate_scale,
            main_chip_min_ridge_fraction: self.main_chip_min_ridge_fraction,
            chip_max_neck_bonds: self.chip_max_neck_bonds,
            freeze_beyond_m: self.freeze_beyond_mm.map(|d| d * 1e-3),
            freeze_below_m: self.freeze_below_mm.map(|d| d * 1e-3),
            ..LcmParams::default()
        };
        p.sim.threads = self.threads();
        p.sim.damping = self.damping;
        p
    }

    /// The block's width and height (mm).
    fn block_mm(&self) -> (f64, f64) {
        (self.block_width_mm, self.block_height_mm)
    }

    /// The block specimen, generated or read from the cache.
    fn block(&self, material: &Material) -> Result<Specimen, Error> {
        self.block_of_seed(material, self.run.seed)
    }

    fn block_of_seed(&self, material: &Material, seed: u64) -> Result<Specimen, Error> {
        let params = GenerationParams {
            threads: self.threads(),
            ..GenerationParams::new(
                Shape::Rectangle {
                    width_m: self.block_width_mm * 1e-3,
                    height_m: self.block_height_mm * 1e-3,
                },
                seed,
            )
        };
        with_spinner("generating the block", || {
            Specimen::load_or_generate(material, &params, Some(&self.run.specimen_cache))
        })
    }
}

#[derive(Args)]
struct CutArgs {
    #[command(flatten)]
    lcm: LcmArgs,
    /// Spacing s between the two passes (mm).
    #[arg(long, default_value_t = 40.0)]
    spacing_mm: f64,
    /// Output folder.
    #[arg(long, default_value = "results/cut")]
    out: PathBuf,
    /// Save the whole cut to OUT/checkpoint.bin about every this many minutes of wall time
    /// (0: never), so a long cut stopped part-way can go on with --resume. It is removed when
    /// the cut finishes.
    #[arg(long, default_value_t = 10.0)]
    checkpoint_every_min: f64,
    /// Go on from OUT/checkpoint.bin instead of starting over: run the same command again with
    /// --resume. The numbers are those of a cut run in one go, to the bit; a checkpoint of
    /// another scene (material, seed, block, any cut setting) is refused.
    #[arg(long)]
    resume: bool,
}

#[derive(Args)]
struct SweepArgs {
    #[command(flatten)]
    lcm: LcmArgs,
    /// Spacings to run (mm), comma-separated. Default: the paper's Table 2 for p = 4 mm.
    #[arg(long, value_delimiter = ',', default_value = "30,40,50,63.5")]
    spacings_mm: Vec<f64>,
    /// Run the sweep on the blocks of several seeds (comma-separated, at most 32; replaces
    /// --seed) and take the optimum of the mean specific energy per spacing (`seeds.json`).
    #[arg(long, value_delimiter = ',', conflicts_with = "seed")]
    seeds: Vec<u64>,
    /// Output folder.
    #[arg(long, default_value = "results/sweep")]
    out: PathBuf,
}

#[derive(Args)]
struct TestArgs {
    /// Material: a built-in name (idaho-basalt) or a material file (.toml or .json).
    #[arg(long, default_value = "idaho-basalt")]
    material: String,
    /// UCS specimen width (mm).
    #[arg(long, default_value_t = 52.0)]
    ucs_width_mm: f64,
    /// UCS specimen height (mm).
    #[arg(long, default_value_t = 104.0)]
    ucs_height_mm: f64,
    /// Brazilian disk diameter (mm).
    #[arg(long, default_value_t = 52.0)]
    bts_diameter_mm: f64,
    /// Half-size specimens (UCS 26 × 52 mm, BTS 26 mm, DCB 12 × 6 cm): about 4× faster, see
    /// docs/calibration.md for what it changes. Overrides the sizes above.
    #[arg(long)]
    quick: bool,
    /// Speed of each platen or jaw (m/s).
    #[arg(long, default_value_t = 0.05)]
    platen_speed_m_per_s: f64,
    /// Local damping coefficient α in [0, 1).
    #[arg(long, default_value_t = SimConfig::default().damping)]
    damping: f64,
    /// Seeds to test, comma-separated (e.g. 1,2,3; at most 32): each seed's specimens are
    /// measured and the targets are judged on the mean, as one specimen's σc is good to only
    /// about ±10 %. Replaces --seed.
    #[arg(long, value_delimiter = ',', conflicts_with = "seed")]
    seeds: Vec<u64>,
    #[command(flatten)]
    run: RunArgs,
}

/// A `--seeds` list, checked (one to 32 seeds, each once).
fn checked_seeds(seeds: &[u64]) -> Result<Vec<u64>, Error> {
    rockcut::calibrate::validate_seeds(seeds).map_err(|e| match e {
        Error::InvalidInput { value, allowed, .. } => Error::InvalidInput {
            field: "--seeds".into(),
            value,
            allowed,
        },
        other => other,
    })?;
    Ok(seeds.to_vec())
}

/// Settings every simulating command shares.
#[derive(Args)]
struct RunArgs {
    /// Seed of the specimen generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Worker threads (results do not depend on it). Default: all cores.
    #[arg(long)]
    threads: Option<usize>,
    /// Folder where generated specimens are kept and reused.
    #[arg(long, default_value = "specimens")]
    specimen_cache: PathBuf,
}

impl RunArgs {
    fn threads(&self) -> usize {
        self.threads.unwrap_or_else(all_cores)
    }
}

impl TestArgs {
    /// The seeds to test: `--seeds`, or else `--seed`.
    fn seeds(&self) -> Result<Vec<u64>, Error> {
        if self.seeds.is_empty() {
            return Ok(vec![self.run.seed]);
        }
        checked_seeds(&self.seeds)
    }

    fn setup(&self, seed: u64) -> CheckSetup {
        let mut setup = CheckSetup {
            ucs_width_m: self.ucs_width_mm * 1e-3,
            ucs_height_m: self.ucs_height_mm * 1e-3,
            bts_diameter_m: self.bts_diameter_mm * 1e-3,
            seed,
            ..CheckSetup::default()
        };
        if self.quick {
            setup.ucs_width_m = 0.026;
            setup.ucs_height_m = 0.052;
            setup.bts_diameter_m = 0.026;
            setup.dcb_width_m = 0.12;
            setup.dcb_height_m = 0.06;
            setup.dcb.notch_length_m = 0.03;
            setup.dcb.max_crack_advance_m = Some(0.03);
        }
        setup.test.platen_speed_m_per_s = self.platen_speed_m_per_s;
        setup.test.sim.damping = self.damping;
        setup.test.sim.threads = self.run.threads();
        setup
    }
}

#[derive(Args)]
struct CheckArgs {
    #[command(flatten)]
    test: TestArgs,
    /// Test that gives K_IC by the energy balance (Eq. 1–4): the Brazilian disk's split
    /// (seconds; unstable, so it also counts the energy the split releases) or a wedge-opened
    /// double cantilever beam, 24 × 12 cm with a 6 cm notch, compressed along its length,
    /// whose crack grows stably (about 47,700 disks and 230,000 steps: some 20 minutes on 2
    /// cores; docs/calibration.md).
    #[arg(long, value_enum, default_value = "bts")]
    kic_test: KicTest,
    /// Compression along the DCB's length (MPa), brought on before the slot opens and held by
    /// a servo-controlled end wall: it keeps the crack on the midplane (docs/calibration.md).
    /// 0 for none.
    #[arg(long, default_value_t = DcbParams::default().end_compression_pa / 1e6)]
    dcb_compression_mpa: f64,
    /// Speed of each of the DCB's loading walls (m/s); the slot opens at twice this.
    #[arg(long, default_value_t = DcbParams::default().opening_speed_m_per_s)]
    dcb_opening_speed_m_per_s: f64,
    /// Output folder for JSON, CSV, pictures and VTK files.
    #[arg(long, default_value = "results/check")]
    out: PathBuf,
}

#[derive(Clone, Copy, PartialEq, clap::ValueEnum)]
enum KicTest {
    Bts,
    Dcb,
}

#[derive(Args)]
struct CalibrateArgs {
    #[command(flatten)]
    test: TestArgs,
    /// Where to write the calibrated material (TOML). An existing file is never overwritten.
    #[arg(long)]
    output: PathBuf,
    /// Name of the calibrated material (default: the output file's stem).
    #[arg(long)]
    name: Option<String>,
    /// Maximum search rounds (each runs one UCS and one BTS test).
    #[arg(long, default_value_t = 8)]
    rounds: usize,
    /// Target uniaxial compressive strength σc (MPa). Default: Table 1, 28.4.
    #[arg(long, default_value_t = 28.4)]
    ucs_mpa: f64,
    /// Target Brazilian tensile strength σt (MPa). Default: Table 1, 6.6.
    #[arg(long, default_value_t = 6.6)]
    tensile_mpa: f64,
    /// Target Young's modulus E (GPa). Default: Table 1, 9.66.
    #[arg(long, default_value_t = 9.66)]
    youngs_gpa: f64,
    /// Target Poisson's ratio ν. Default: Table 1, 0.21.
    #[arg(long, default_value_t = 0.21)]
    poisson: f64,
    /// Fracture toughness K_IC to report against (MPa·√m); checked, not searched.
    #[arg(long, default_value_t = 0.81)]
    kic_mpa_sqrt_m: f64,
}

#[derive(Args)]
struct GenerateArgs {
    /// Material whose radii and porosity shape the packing.
    #[arg(long, default_value = "idaho-basalt")]
    material: String,
    /// Rectangle width (mm); give with --height-mm.
    #[arg(long, requires = "height_mm", conflicts_with = "diameter_mm")]
    width_mm: Option<f64>,
    /// Rectangle height (mm).
    #[arg(long, requires = "width_mm")]
    height_mm: Option<f64>,
    /// Disk diameter (mm), instead of a rectangle.
    #[arg(long)]
    diameter_mm: Option<f64>,
    /// Seed of the generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Worker threads. Default: all cores.
    #[arg(long)]
    threads: Option<usize>,
    /// Output file (JSON). An existing file is never overwritten.
    #[arg(long)]
    output: PathBuf,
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

fn run_check(args: &CheckArgs) -> Result<(), Error> {
    let material = Material::load(&args.test.material)?;
    let seeds = args.test.seeds()?;
    let targets = MacroTargets::idaho_basalt();
    let started = Instant::now();
    std::fs::create_dir_all(&args.out).map_err(|e| Error::io(&args.out, e))?;
    let mut measured = Vec::new();
    for &seed in &seeds {
        let out = if seeds.len() == 1 {
            args.out.clone()
        } else {
            println!("seed {seed}:");
            args.out.join(format!("seed-{seed}"))
        };
        measured.push(check_seed(args, &material, seed, &targets, &out)?);
    }
    if seeds.len() > 1 {
        let values: Vec<MacroValues> = measured.iter().map(|m| m.values).collect();
        let spread = SeedSpread::of(&seeds, &values)?;
        // A seed whose DCB gave no fit keeps its BTS K_IC: say so rather than hide the mix.
        let from_dcb: Vec<bool> = measured.iter().map(kic_from_dcb).collect();
        let kic_source = match (from_dcb.iter().all(|&d| d), from_dcb.iter().any(|&d| d)) {
            (true, _) => "stable crack growth in a double cantilever beam, every seed",
            (false, true) => "MIXED: the DCB on some seeds, the Brazilian split on the others",
            (false, false) => "the Brazilian split, every seed",
        };
        print_spread(&material.name, &spread, &targets, kic_source);
        let verdict = Verdict::of(&spread.mean, &targets, &Tolerances::default());
        let summary = serde_json::json!({
            "material": material,
            "targets": targets,
            "seeds": spread,
            "k_ic_from_dcb": from_dcb,
            "verdict_of_mean": verdict,
        });
        write_file(&args.out.join("seeds.json"), &to_json(&summary))?;
    }
    println!();
    print_written(&args.out, started);
    Ok(())
}

/// One seed's check: UCS, BTS and, if asked, the DCB, with the outputs written to `out`.
fn check_seed(
    args: &CheckArgs,
    material: &Material,
    seed: u64,
    targets: &MacroTargets,
    out: &Path,
) -> Result<MacroProperties, Error> {
    let mut setup = args.test.setup(seed);
    setup.dcb.end_compression_pa = args.dcb_compression_mpa * 1e6;
    setup.dcb.opening_speed_m_per_s = args.dcb_opening_speed_m_per_s;
    if args.kic_test == KicTest::Dcb {
        // Before the minutes of UCS and BTS, not after.
        setup.dcb.validate(setup.dcb_width_m, setup.dcb_height_m)?;
    }
    let specimens = with_spinner("generating specimens", || {
        setup.specimens(material, Some(&args.test.run.specimen_cache))
    })?;
    let mut measurement = measure_with_progress(material, &specimens, &setup)?;
    let mut dcb_sim = None;
    if args.kic_test == KicTest::Dcb {
        let specimen = with_spinner("generating the DCB specimen", || {
            setup.dcb_specimen(material, Some(&args.test.run.specimen_cache))
        })?;
        let m = &measurement.properties.values;
        let bar = spinner("DCB");
        let (dcb, sim) = measure_dcb(
            material,
            &specimen,
            &setup,
            (m.youngs_modulus_pa, m.poisson_ratio),
            &mut |q| {
                bar.set_message(format!(
                    "DCB: opening {:.3} mm, load {:.1} kN/m, crack {:.1} mm, {} bonds broken",
                    1e3 * q.opening_m,
                    q.force_n_per_m / 1e3,
                    1e3 * q.crack_advance_m,
                    q.broken_bonds
                ))
            },
        )?;
        bar.finish_and_clear();
        if dcb.toughness.is_none() {
            eprintln!(
                "warning: the DCB broke too few bonds for a G_IC fit; K_IC stays the Brazilian \
                 split's"
            );
        }
        measurement.properties = measurement.properties.with_dcb(dcb);
        dcb_sim = Some(sim);
    }
    print_table(&material.name, &measurement.properties, targets);
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    write_check_outputs(
        out,
        material,
        &setup,
        &measurement,
        dcb_sim.as_ref(),
        targets,
    )?;
    Ok(measurement.properties)
}

fn run_calibrate(args: &CalibrateArgs) -> Result<(), Error> {
    refuse_overwrite(&args.output)?;
    let start = Material::load(&args.test.material)?;
    let seeds = args.test.seeds()?;
    let targets = MacroTargets {
        ucs_pa: args.ucs_mpa * 1e6,
        tensile_strength_pa: args.tensile_mpa * 1e6,
        youngs_modulus_pa: args.youngs_gpa * 1e9,
        poisson_ratio: args.poisson,
        k_ic_pa_sqrt_m: args.kic_mpa_sqrt_m * 1e6,
    };
    targets.validate()?;
    let specimens = with_spinner("generating specimens", || {
        seeds
            .iter()
            .map(|&seed| {
                args.test
                    .setup(seed)
                    .specimens(&start, Some(&args.test.run.specimen_cache))
            })
            .collect::<Result<Vec<_>, Error>>()
    })?;
    let spinner = spinner("calibrating: round 1");
    let rounds = calibrate(
        &start,
        &targets,
        &specimens,
        &args.test.setup(seeds[0]).test,
        args.rounds,
        &mut |r: &CalibrationRound| {
            spinner.suspend(|| println!("{}", round_line(r)));
            spinner.set_message(format!("calibrating: round {}", r.round + 1));
        },
    )?;
    spinner.finish_and_clear();
    let best = rounds.last().expect("at least one round");
    let name = args.name.clone().unwrap_or_else(|| {
        args.output
            .file_stem()
            .map_or("calibrated".into(), |s| s.to_string_lossy().into_owned())
    });
    let material = rockcut::Material {
        name,
        ..best.material.clone()
    };
    let mean = &best.spread.mean;
    let header = format!(
        "# Calibrated by `rockcut calibrate` in {} rounds; last round measured (mean of seeds \
         {}):\n# σc {:.2} MPa, σt {:.2} MPa, E {:.2} GPa, ν {:.3}, K_IC {:.3} MPa√m\n",
        rounds.len(),
        seed_list(&seeds),
        mean.ucs_pa / 1e6,
        mean.tensile_strength_pa / 1e6,
        mean.youngs_modulus_pa / 1e9,
        mean.poisson_ratio,
        mean.k_ic_pa_sqrt_m / 1e6
    );
    write_new(&args.output, &(header + &material.to_toml()))?;
    let log = args.output.with_extension("rounds.json");
    if !log.exists() {
        write_new(&log, &to_json(&without_curves(&rounds)))?;
    }
    println!("wrote {}", args.output.display());
    if !best.verdict.searched_met() {
        return Err(Error::NoResult(format!(
            "calibration did not meet all targets in {} rounds (see {})",
            rounds.len(),
            log.display()
        )));
    }
    Ok(())
}

fn run_generate(args: &GenerateArgs) -> Result<(), Error> {
    refuse_overwrite(&args.output)?;
    let material = Material::load(&args.material)?;
    let shape = match (args.width_mm, args.height_mm, args.diameter_mm) {
        (Some(w), Some(h), None) => Shape::Rectangle {
            width_m: w * 1e-3,
            height_m: h * 1e-3,
        },
        (None, None, Some(d)) => Shape::Disk {
            diameter_m: d * 1e-3,
        },
        _ => {
            return Err(Error::invalid(
                "shape",
                "neither or both",
                "--width-mm with --height-mm, or --diameter-mm",
            ));
        }
    };
    let params = GenerationParams {
        threads: args.threads.unwrap_or_else(all_cores),
        ..GenerationParams::new(shape, args.seed)
    };
    let specimen = with_spinner("generating specimen", || {
        Specimen::generate(&material, &params)
    })?;
    specimen.save(&args.output)?;
    println!(
        "wrote {}: {} particles, {} bonds, porosity {:.4}",
        args.output.display(),
        specimen.len(),
        specimen.bonds.len(),
        specimen.porosity
    );
    Ok(())
}

/// Steps between the points at which a cut may be checkpointed (a few seconds of wall time at
/// paper resolution).
const CHECKPOINT_STEPS: u64 = 10_000;

fn run_cut(args: &CutArgs) -> Result<(), Error> {
    let material = args.lcm.material()?;
    let params = args.lcm.params(args.spacing_mm * 1e-3);
    params.validate(
        args.lcm.block_width_mm * 1e-3,
        args.lcm.block_height_mm * 1e-3,
    )?;
    if !(args.checkpoint_every_min.is_finite()
        && (0.0..=MAX_CHECKPOINT_MIN).contains(&args.checkpoint_every_min))
    {
        return Err(Error::invalid(
            "--checkpoint-every-min",
            args.checkpoint_every_min,
            &format!("0 (never) to {MAX_CHECKPOINT_MIN} minutes"),
        ));
    }
    let scene = cut_scene(&material, &params, args.lcm.run.seed, args.lcm.block_mm());
    let checkpoint = Checkpoint::new(&args.out, scene.clone());
    let rig = if args.resume {
        let rig = checkpoint.load(params.sim.threads)?;
        let at = rig.outputs();
        eprintln!(
            "resuming {}: pass {} of 2, {} steps done, simulated time {:.6} s",
            checkpoint.state.display(),
            at.passes.max(1),
            at.steps,
            at.time_s
        );
        rig
    } else {
        checkpoint.refuse_to_overwrite()?;
        let block = args.lcm.block(&material)?;
        CuttingRig::new(&material, &block, &params)?
    };
    std::fs::create_dir_all(&args.out).map_err(|e| Error::io(&args.out, e))?;
    let started = Instant::now();
    let every = Duration::from_secs_f64(60.0 * args.checkpoint_every_min);
    let mut last_saved = Instant::now();
    let bar = spinner("cutting");
    let mut progress =
        CutProgress::new(2.0 * params.pass().duration_s(), rig.simulation().time_s());
    let mut picture_error = None;
    let run = continue_lcm(rig, &params, CHECKPOINT_STEPS, &mut |event| match event {
        LcmEvent::Point(k, q) => progress.report(&bar, k, q),
        LcmEvent::PassDone(k, sim, debris) => {
            if let Err(e) = write_pass_pictures(&args.out, k, sim, debris) {
                picture_error.get_or_insert(e);
            }
        }
        LcmEvent::Checkpoint(rig) => {
            if !every.is_zero() && last_saved.elapsed() >= every {
                // A checkpoint that cannot be written costs only the ability to resume.
                if let Err(e) = checkpoint.save(rig) {
                    bar.suspend(|| eprintln!("warning: no checkpoint saved: {e}"));
                }
                last_saved = Instant::now();
            }
        }
    });
    bar.finish_and_clear();
    let (result, rig) = run?;
    if let Some(e) = picture_error {
        return Err(e);
    }
    print_cut(&result);
    write_cut_files(&args.out, &result, &rig, started.elapsed(), &scene)?;
    // Last: until every result is written the checkpoint can still finish the cut.
    checkpoint.remove()?;
    print_written(&args.out, started);
    Ok(())
}

/// How far a cut has come, on the spinner and, when stderr is not a terminal (a cut of hours
/// run under nohup or a batch system), as a line in the log every few minutes.
struct CutProgress {
    /// Simulated time of both passes (s).
    planned_s: f64,
    /// Simulated time when this run started (s; more than 0 for a resumed cut).
    resumed_at_s: f64,
    started: Instant,
    last_line: Option<Instant>,
}

impl CutProgress {
    /// Wall time between two log lines.
    const LINE_EVERY: Duration = Duration::from_secs(300);

    fn new(planned_s: f64, resumed_at_s: f64) -> Self {
        Self {
            planned_s,
            resumed_at_s,
            started: Instant::now(),
            last_line: None,
        }
    }

    /// Shows where the cut is: on the spinner at every point, in a log every `LINE_EVERY`
    /// (a point between two lines is not even formatted).
    fn report(&mut self, bar: &ProgressBar, pass: usize, point: &ForcePoint) {
        if !bar.is_hidden() {
            bar.set_message(self.line(pass, point));
        } else if self
            .last_line
            .is_none_or(|at| at.elapsed() >= Self::LINE_EVERY)
        {
            let elapsed = wall_time(self.started.elapsed().as_secs_f64());
            eprintln!("[{elapsed}] {}", self.line(pass, point));
            self.last_line = Some(Instant::now());
        }
    }

    fn line(&self, pass: usize, point: &ForcePoint) -> String {
        let done = (point.time_s / self.planned_s).clamp(0.0, 1.0);
        let rate = (point.time_s - self.resumed_at_s) / self.started.elapsed().as_secs_f64();
        let left = if rate > 0.0 {
            format!(
                ", about {} left",
                wall_time((self.planned_s - point.time_s).max(0.0) / rate)
            )
        } else {
            String::new()
        };
        format!(
            "pass {}: penetration {:.2} mm, normal force {:.1} kN/m; {:.1} % of the cut{left}",
            pass + 1,
            1e3 * point.penetration_m,
            point.normal_force_n_per_m / 1e3,
            100.0 * done
        )
    }
}

/// A wall time for people: `42 s`, `17 min`, `2 h 05 min`.
fn wall_time(seconds: f64) -> String {
    let minutes = (seconds / 60.0).round() as u64;
    if seconds < 60.0 {
        format!("{seconds:.0} s")
    } else if minutes < 60 {
        format!("{minutes} min")
    } else {
        format!("{} h {:02} min", minutes / 60, minutes % 60)
    }
}

/// The pictures of the block after pass `k` (chips coloured, broken bonds marked).
fn write_pass_pictures(
    dir: &Path,
    k: usize,
    sim: &Simulation,
    debris: &Debris,
) -> Result<(), Error> {
    let groups = picture_groups(sim.particles.len(), debris);
    let mut first_error = None;
    for ext in ["png", "svg"] {
        let path = dir.join(format!("after_pass_{}.{ext}", k + 1));
        if let Err(e) = picture::render_specimen(&path, sim, Some(&groups)) {
            first_error.get_or_insert(e);
        }
    }
    first_error.map_or(Ok(()), Err)
}

/// What `rockcut cut` writes of a finished cut besides the pictures after each pass: the
/// force curves, the particles for ParaView, the final state (for `chips`) and, last, so that
/// its presence means the rest is there, the result.
fn write_cut_files(
    dir: &Path,
    result: &LcmResult,
    rig: &CuttingRig,
    wall_time: Duration,
    scene: &serde_json::Value,
) -> Result<(), Error> {
    for (k, pass) in result.passes.iter().enumerate() {
        write_csv(
            &dir.join(format!("force_pass_{}.csv", k + 1)),
            &["time_s", "penetration_m", "normal_force_n_per_m"],
            pass.curve
                .iter()
                .map(|q| vec![q.time_s, q.penetration_m, q.normal_force_n_per_m]),
        )?;
    }
    let curves: Vec<Vec<(f64, f64)>> = result
        .passes
        .iter()
        .map(|p| {
            p.curve
                .iter()
                .map(|q| (1e3 * q.penetration_m, q.normal_force_n_per_m / 1e3))
                .collect()
        })
        .collect();
    for ext in ["svg", "png"] {
        picture::plot_curves(
            &dir.join(format!("force_penetration.{ext}")),
            "Normal force vs penetration",
            "penetration (mm)",
            "normal force (kN per m depth)",
            &[("pass 1", &curves[0]), ("pass 2", &curves[1])],
        )?;
    }
    vtk::write_vtp(&dir.join("particles.vtp"), rig.simulation())?;
    vtk::write_breaks_vtp(&dir.join("breaks.vtp"), rig.simulation())?;
    let state = dir.join("final_state.bin");
    std::fs::write(&state, rig.to_bytes()).map_err(|e| Error::io(&state, e))?;
    let mut summary = cut_summary(result);
    summary["wall_time_s"] = wall_time.as_secs_f64().into();
    summary["scene"] = scene.clone();
    write_file(&dir.join("cut.json"), &to_json(&summary))
}

/// The longest checkpoint interval accepted (minutes): a week.
const MAX_CHECKPOINT_MIN: f64 = 10_080.0;

/// Everything that decides a cut's numbers (material at its grain scale, every cut setting,
/// seed, block), the thread count set to 0 as it changes none. `cut.json` carries it, and a
/// checkpoint is resumed only under the same scene.
fn cut_scene(
    material: &Material,
    params: &LcmParams,
    seed: u64,
    (block_width_mm, block_height_mm): (f64, f64),
) -> serde_json::Value {
    let mut params = params.clone();
    params.sim.threads = 0;
    serde_json::json!({
        "material": material,
        "lcm": params,
        "seed": seed,
        "block_width_mm": block_width_mm,
        "block_height_mm": block_height_mm,
    })
}

/// The dotted paths of the fields in which `saved` differs from `ours` (a leaf, or a field
/// missing from one side).
fn differing_fields(
    prefix: &str,
    ours: &serde_json::Value,
    saved: &serde_json::Value,
    out: &mut Vec<String>,
) {
    match (ours.as_object(), saved.as_object()) {
        (Some(a), Some(b)) => {
            for key in a.keys().chain(b.keys().filter(|k| !a.contains_key(*k))) {
                let path = if prefix.is_empty() {
                    key.clone()
                } else {
                    format!("{prefix}.{key}")
                };
                match (a.get(key), b.get(key)) {
                    (Some(x), Some(y)) => differing_fields(&path, x, y, out),
                    _ => out.push(path),
                }
            }
        }
        _ if ours != saved => out.push(prefix.to_string()),
        _ => {}
    }
}

/// A cut's saved state (`checkpoint.bin`, the rig's bytes) and what it was a cut of
/// (`checkpoint.json`).
struct Checkpoint {
    state: PathBuf,
    identity_path: PathBuf,
    identity: serde_json::Value,
}

impl Checkpoint {
    fn new(out: &Path, identity: serde_json::Value) -> Self {
        Checkpoint {
            state: out.join("checkpoint.bin"),
            identity_path: out.join("checkpoint.json"),
            identity,
        }
    }

    /// Writes the state, then its identity, each through a temporary name; the old identity
    /// goes first, so a stop while saving leaves either the last complete pair or a state
    /// without identity, which `--resume` refuses.
    fn save(&self, rig: &rockcut::rig::CuttingRig) -> Result<(), Error> {
        if self.identity_path.exists() {
            std::fs::remove_file(&self.identity_path)
                .map_err(|e| Error::io(&self.identity_path, e))?;
        }
        for (path, bytes) in [
            (&self.state, rig.to_bytes()),
            (&self.identity_path, to_json(&self.identity).into_bytes()),
        ] {
            let mut partial = path.clone().into_os_string();
            partial.push(".partial");
            let partial = PathBuf::from(partial);
            std::fs::write(&partial, bytes).map_err(|e| Error::io(&partial, e))?;
            std::fs::rename(&partial, path).map_err(|e| Error::io(path, e))?;
        }
        Ok(())
    }

    /// A new cut must not overwrite, and at its end delete, a stopped cut's checkpoint.
    fn refuse_to_overwrite(&self) -> Result<(), Error> {
        if self.state.exists() {
            return Err(Error::invalid(
                "--out",
                self.state.display(),
                "a folder without a stopped cut's checkpoint: add --resume to go on with it, \
                 or choose another --out (or delete checkpoint.bin) to start over",
            ));
        }
        Ok(())
    }

    fn load(&self, threads: usize) -> Result<rockcut::rig::CuttingRig, Error> {
        if !(self.state.exists() && self.identity_path.exists()) {
            return Err(Error::invalid(
                "--resume",
                self.state.display(),
                "an --out folder holding checkpoint.bin and checkpoint.json of a cut stopped \
                 part-way (none there: a finished cut removes them)",
            ));
        }
        let read = |path: &Path| std::fs::read(path).map_err(|e| Error::io(path, e));
        let saved: serde_json::Value = serde_json::from_slice(&read(&self.identity_path)?)
            .map_err(|e| Error::Parse {
                what: self.identity_path.display().to_string(),
                detail: e.to_string(),
            })?;
        let mut differing = Vec::new();
        differing_fields("", &self.identity, &saved, &mut differing);
        if !differing.is_empty() {
            return Err(Error::invalid(
                "--resume",
                self.state.display(),
                &format!(
                    "a checkpoint of this cut; it was made with another {} (see {})",
                    differing.join(", "),
                    self.identity_path.display()
                ),
            ));
        }
        rockcut::rig::CuttingRig::from_bytes(&read(&self.state)?, threads)
    }

    fn remove(&self) -> Result<(), Error> {
        for path in [&self.state, &self.identity_path] {
            if path.exists() {
                std::fs::remove_file(path).map_err(|e| Error::io(path, e))?;
            }
        }
        Ok(())
    }
}

fn run_chips(args: &ChipsArgs) -> Result<(), Error> {
    let read = |name: &str| {
        let path = args.cut_dir.join(name);
        std::fs::read(&path).map_err(|e| Error::io(&path, e))
    };
    let cut: serde_json::Value =
        serde_json::from_slice(&read("cut.json")?).map_err(|e| Error::Parse {
            what: "cut.json".into(),
            detail: e.to_string(),
        })?;
    let (sim, anchored) = rockcut::rig::saved_cut_state(&read("final_state.bin")?)?;
    let xs: Vec<f64> = cut["passes"]
        .as_array()
        .map(|p| p.iter().filter_map(|q| q["x_m"].as_f64()).collect())
        .unwrap_or_default();
    let work = cut["total_work_j_per_m"].as_f64().unwrap_or(f64::NAN);
    let penetration = cut["penetration_m"].as_f64().ok_or_else(|| Error::Parse {
        what: "cut.json".into(),
        detail: "no penetration_m".into(),
    })?;
    let rule = rockcut::chips::MainChipRule {
        min_particles: args.main_chip_min_particles,
        min_ridge_fraction: args.main_chip_min_ridge_fraction,
    };
    rule.validate()?;
    println!(
        "{}: work {work:.1} J/m, passes at {:?} m",
        args.cut_dir.display(),
        xs
    );
    for t in &args.damage_thresholds {
        let threshold = match t.as_str() {
            "none" => None,
            x => Some(
                x.parse::<f64>()
                    .ok()
                    .filter(|f| (0.0..=1.0).contains(f))
                    .ok_or_else(|| {
                        Error::invalid("--damage-thresholds", x, "\"none\" or fractions 0 to 1")
                    })?,
            ),
        };
        let debris = rockcut::rig::debris_of(&sim, &anchored, threshold, &xs, 0);
        let main = rule.find(&debris.chips, xs.iter().copied(), penetration);
        let area = debris.chip_area_m2();
        println!(
            "  damage threshold {:>5}: chips {area:.3e} m² ({} clusters, {} fines), main chip {}, \
             specific energy {}",
            t,
            debris.chips.len(),
            debris.fines,
            main.map_or("none".into(), |c| format!("{:.3e} m²", c.area_m2)),
            main.map_or("— (groove)".into(), |_| format!(
                "{:.3e} J/m³",
                work / area
            )),
        );
    }
    if let Some(&k) = args.neck_bonds.iter().find(|&&k| k > 1000) {
        return Err(Error::invalid("--neck-bonds", k, "0 to 1000"));
    }
    for &k in &args.neck_bonds {
        let debris = rockcut::rig::debris_of(&sim, &anchored, None, &xs, k);
        let main = rule.find(&debris.chips, xs.iter().copied(), penetration);
        let area = debris.chip_area_m2();
        println!(
            "  neck of at most {k:>3} bonds: chips {area:.3e} m², main chip {}, specific energy {}",
            main.map_or("none".into(), |c| format!(
                "{:.3e} m² (held by {})",
                c.area_m2,
                bonds(c.neck_bonds)
            )),
            main.map_or("— (groove)".into(), |_| format!(
                "{:.3e} J/m³",
                work / area
            )),
        );
    }
    Ok(())
}

/// A sweep's cases, every one checked before a block is built (which can take a while).
struct SweepPlan {
    /// The scene of the first spacing; each case is it at its own spacing, on one thread
    /// (`sweep_cases`).
    base: LcmParams,
    spacings: Vec<f64>,
    cases: Vec<LcmParams>,
    /// Each case's results folder, named by its spacing.
    folders: Vec<String>,
}

impl SweepPlan {
    fn new(args: &SweepArgs) -> Result<Self, Error> {
        let folders = case_folders(&args.spacings_mm)?;
        let spacings: Vec<f64> = args.spacings_mm.iter().map(|s| s * 1e-3).collect();
        let base = args.lcm.params(spacings.first().copied().unwrap_or(0.04));
        base.sim.validate()?; // the worker count; sweep_cases checks each case's own
        let cases = rockcut::sweep::sweep_cases(
            &base,
            &spacings,
            args.lcm.block_width_mm * 1e-3,
            args.lcm.block_height_mm * 1e-3,
        )?;
        Ok(SweepPlan {
            base,
            spacings,
            cases,
            folders,
        })
    }
}

/// `sweep --seeds`: the sweep on each seed's block, then the mean specific energy per spacing.
fn run_seeded_sweeps(args: &SweepArgs, seeds: &[u64], plan: &SweepPlan) -> Result<(), Error> {
    let material = args.lcm.material()?;
    std::fs::create_dir_all(&args.out).map_err(|e| Error::io(&args.out, e))?;
    let started = Instant::now();
    let mut sweeps = Vec::new();
    let mut case_files = Vec::new();
    for &seed in seeds {
        let block = args.lcm.block_of_seed(&material, seed)?;
        let files = CaseFiles::new(
            &args.out.join(format!("seed-{seed}")),
            plan.folders.clone(),
            case_scenes(&material, &plan.cases, seed, args.lcm.block_mm()),
            None,
        )?;
        let sweep = with_spinner(&format!("seed {seed}: cutting"), || {
            run_sweep(
                &material,
                &block,
                &plan.base,
                &plan.spacings,
                args.lcm.threads(),
                &files,
            )
        })?;
        case_files.push(files);
        println!("seed {seed} ({} disks):", block.len());
        for r in &sweep.cases {
            print_cut(r);
        }
        sweeps.push(sweep);
    }
    let means = rockcut::sweep::mean_over_seeds(&sweeps);
    println!("mean over {} seeds:", args.seeds.len());
    for m in &means {
        println!(
            "  s/p {:5.2}: {} ({} of {} seeds formed a main chip)",
            m.s_over_p,
            m.mean_specific_energy_j_per_m3
                .map_or("no main chip".into(), |e| format!("{e:.3e} J/m³")),
            m.chipped,
            m.seeds
        );
    }
    let optimum = rockcut::sweep::optimum_of_means(&means);
    match &optimum {
        Some(o) => println!("optimum s/p of the means {:.2} ({})", o.s_over_p, o.method),
        None => println!("no case formed a main chip: no optimum"),
    }
    let summary = serde_json::json!({
        "seeds": args.seeds,
        "mean": means,
        "optimum": optimum,
        "per_seed": sweeps.iter().map(|s| s.cases.iter().map(cut_summary).collect::<Vec<_>>())
            .collect::<Vec<_>>(),
    });
    write_file(&args.out.join("seeds.json"), &to_json(&summary))?;
    print_written(&args.out, started);
    case_files.into_iter().try_for_each(CaseFiles::all_written)
}

fn run_sweep_command(args: &SweepArgs) -> Result<(), Error> {
    let plan = SweepPlan::new(args)?;
    if !args.seeds.is_empty() {
        let seeds = checked_seeds(&args.seeds)?;
        return run_seeded_sweeps(args, &seeds, &plan);
    }
    let SweepPlan {
        base,
        spacings,
        cases,
        folders,
    } = plan;
    let material = args.lcm.material()?;
    let block = args.lcm.block(&material)?;
    let started = Instant::now();
    let bar = ProgressBar::new(spacings.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} {pos}/{len} cases [{elapsed_precise}] {msg}")
            .expect("valid template"),
    );
    bar.enable_steady_tick(Duration::from_millis(200));
    let scenes = case_scenes(&material, &cases, args.lcm.run.seed, args.lcm.block_mm());
    let files = CaseFiles::new(&args.out, folders, scenes, Some(&bar))?;
    let sweep = run_sweep(
        &material,
        &block,
        &base,
        &spacings,
        args.lcm.threads(),
        &files,
    );
    bar.finish_and_clear();
    let sweep = sweep?;
    println!(
        "p = {:.1} mm, {} disks, loading-rate scale {}",
        1e3 * sweep.penetration_m,
        block.len(),
        args.lcm.rate_scale
    );
    for r in &sweep.cases {
        print_cut(r);
    }
    match &sweep.optimum {
        Some(o) => println!(
            "optimum s/p {:.2} ({}; best case s/p {:.2} at {:.3e} J/m³)",
            o.s_over_p, o.method, o.best_s_over_p, o.best_specific_energy_j_per_m3
        ),
        None => println!("no case formed a main chip: no optimum"),
    }
    let summary = serde_json::json!({
        "material": material,
        "penetration_m": sweep.penetration_m,
        "optimum": sweep.optimum,
        "cases": sweep.cases.iter().map(cut_summary).collect::<Vec<_>>(),
    });
    write_file(&args.out.join("sweep.json"), &to_json(&summary))?;
    write_csv(
        &args.out.join("sweep.csv"),
        &[
            "spacing_m",
            "s_over_p",
            "total_work_j_per_m",
            "chip_area_m2",
            "specific_energy_j_per_m3",
            "main_chip",
        ],
        sweep.cases.iter().map(|r| {
            vec![
                r.spacing_m,
                r.s_over_p,
                r.total_work_j_per_m,
                r.chip_area_m2,
                r.specific_energy_j_per_m3.unwrap_or(f64::NAN),
                f64::from(u8::from(r.chipping == Chipping::MainChip)),
            ]
        }),
    )?;
    let points: Vec<(f64, f64)> = sweep
        .cases
        .iter()
        .filter_map(|r| r.specific_energy_j_per_m3.map(|e| (r.s_over_p, e / 1e6)))
        .collect();
    for ext in ["svg", "png"] {
        picture::plot_curves(
            &args.out.join(format!("specific_energy.{ext}")),
            "Specific energy vs s/p",
            "s/p",
            "specific energy (MJ/m³)",
            &[("cases with a main chip", &points)],
        )?;
    }
    print_written(&args.out, started);
    files.all_written()
}

/// A sweep's files: each case writes what `rockcut cut` writes into its own folder (`s40mm/`
/// under the sweep's), so `rockcut chips --cut-dir` can count any case again. A case whose
/// files cannot be written does not stop the others or the sweep's summary: its error is
/// kept and reported after the summary is written.
struct CaseFiles<'a> {
    dirs: Vec<PathBuf>,
    /// Each case's `cut_scene`, for its `cut.json`.
    scenes: Vec<serde_json::Value>,
    bar: Option<&'a ProgressBar>,
    errors: Mutex<Vec<(usize, Error)>>,
}

impl<'a> CaseFiles<'a> {
    /// Creates the case folders under `out` (`folders`: their names, from `case_folders`),
    /// each without the `cut.json` of an earlier run (that file, written last, marks a
    /// complete folder).
    fn new(
        out: &Path,
        folders: Vec<String>,
        scenes: Vec<serde_json::Value>,
        bar: Option<&'a ProgressBar>,
    ) -> Result<Self, Error> {
        let dirs: Vec<PathBuf> = folders.into_iter().map(|f| out.join(f)).collect();
        for dir in &dirs {
            std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
            let stale = dir.join("cut.json");
            if let Err(e) = std::fs::remove_file(&stale) {
                if e.kind() != std::io::ErrorKind::NotFound {
                    return Err(Error::io(&stale, e));
                }
            }
        }
        Ok(Self {
            dirs,
            scenes,
            bar,
            errors: Mutex::new(Vec::new()),
        })
    }

    fn keep(&self, case: usize, e: Error) {
        let mut errors = self.errors.lock().unwrap_or_else(|e| e.into_inner());
        errors.push((case, e));
    }

    /// Every case's files were written, or an error naming each folder that is incomplete.
    fn all_written(self) -> Result<(), Error> {
        let mut errors = self.errors.into_inner().unwrap_or_else(|e| e.into_inner());
        if errors.is_empty() {
            return Ok(());
        }
        errors.sort_by_key(|(case, _)| *case);
        let list: Vec<String> = errors
            .iter()
            .map(|(case, e)| format!("{}: {e}", self.dirs[*case].display()))
            .collect();
        Err(Error::NoResult(format!(
            "the sweep ran, but some case files could not be written:\n  {}",
            list.join("\n  ")
        )))
    }
}

/// The `cut_scene` of each of a sweep's cases on the block of `seed`.
fn case_scenes(
    material: &Material,
    cases: &[LcmParams],
    seed: u64,
    block_mm: (f64, f64),
) -> Vec<serde_json::Value> {
    cases
        .iter()
        .map(|c| cut_scene(material, c, seed, block_mm))
        .collect()
}

/// The folder name of each sweep case (`s40mm`), refusing a spacing given twice (its folder
/// would be shared).
fn case_folders(spacings_mm: &[f64]) -> Result<Vec<String>, Error> {
    let mut folders: Vec<String> = Vec::new();
    for s in spacings_mm {
        let folder = format!("s{s}mm");
        if folders.contains(&folder) {
            return Err(Error::invalid(
                "--spacings-mm",
                format!("{s} twice"),
                "each spacing once",
            ));
        }
        folders.push(folder);
    }
    Ok(folders)
}

impl CaseObserver for CaseFiles<'_> {
    fn event(&self, case: usize, event: LcmEvent) {
        if let LcmEvent::PassDone(k, sim, debris) = event {
            if let Err(e) = write_pass_pictures(&self.dirs[case], k, sim, debris) {
                self.keep(case, e);
            }
        }
    }

    fn finished(&self, case: usize, result: &LcmResult, rig: &CuttingRig, wall_time: Duration) {
        let scene = &self.scenes[case];
        if let Err(e) = write_cut_files(&self.dirs[case], result, rig, wall_time, scene) {
            self.keep(case, e);
        }
        if let Some(bar) = self.bar {
            bar.inc(1);
            bar.set_message(format!("s/p {:.1} done", result.s_over_p));
        }
    }
}

/// "1 bond", "3 bonds".
fn bonds(n: usize) -> String {
    format!("{n} bond{}", if n == 1 { "" } else { "s" })
}

fn print_cut(r: &LcmResult) {
    let se = match (r.specific_energy_j_per_m3, r.main_chip_neck_bonds) {
        (Some(e), Some(neck)) if neck > 0 => {
            format!(
                "specific energy {e:.3e} J/m³ (main chip hinged by {})",
                bonds(neck)
            )
        }
        (Some(e), _) => format!("specific energy {e:.3e} J/m³"),
        (None, _) => "isolated chipping (groove)".to_string(),
    };
    println!(
        "  s {:5.1} mm (s/p {:5.2}): work {:7.1} + {:7.1} J/m, peak force {:6.1} / {:6.1} kN/m, \
         chip area {:.3e} m², {se}",
        1e3 * r.spacing_m,
        r.s_over_p,
        r.passes[0].work_j_per_m,
        r.passes[1].work_j_per_m,
        r.passes[0].peak_normal_force_n_per_m / 1e3,
        r.passes[1].peak_normal_force_n_per_m / 1e3,
        r.chip_area_m2
    );
}

/// A cut's result without its long lists (curves go to CSV, chip particle lists are dropped).
fn cut_summary(r: &LcmResult) -> serde_json::Value {
    let mut v = without_curves(r);
    if let Some(obj) = v.as_object_mut() {
        obj.remove("debris");
        obj.insert(
            "chips".into(),
            serde_json::json!(
                r.debris
                    .chips
                    .iter()
                    .map(|c| serde_json::json!({
                        "particles": c.particles.len(),
                        "area_m2": c.area_m2,
                        "centroid_m": [c.centroid.x, c.centroid.y],
                        "neck_bonds": c.neck_bonds,
                    }))
                    .collect::<Vec<_>>()
            ),
        );
    }
    v
}

/// Runs UCS and BTS with a live progress line.
fn measure_with_progress(
    material: &Material,
    specimens: &(Specimen, Specimen),
    setup: &CheckSetup,
) -> Result<Measurement, Error> {
    let bar = spinner("UCS");
    let result = measure(material, specimens, &setup.test, &mut |p| match p {
        Progress::Ucs(q) => bar.set_message(format!(
            "UCS: axial strain {:.3} %, stress {:.2} MPa, {} bonds broken",
            100.0 * q.axial_strain,
            q.axial_stress_pa / 1e6,
            q.broken_bonds
        )),
        Progress::Bts(q) => bar.set_message(format!(
            "BTS: approach {:.3} mm, σ {:.2} MPa, {} bonds broken",
            1e3 * q.displacement_m,
            q.indirect_tensile_stress_pa / 1e6,
            q.broken_bonds
        )),
    });
    bar.finish_and_clear();
    result
}

/// Whether K_IC came from the DCB's stable growth (else from the Brazilian split).
fn kic_from_dcb(m: &MacroProperties) -> bool {
    m.dcb.as_ref().is_some_and(|d| d.toughness.is_some())
}

fn print_table(name: &str, m: &MacroProperties, t: &MacroTargets) {
    let kic_source = if kic_from_dcb(m) {
        "stable crack growth in a double cantilever beam"
    } else {
        "Brazilian split; --kic-test dcb measures stable growth"
    };
    println!("material {name}: measured vs Table 1 (tolerance)");
    print_values(&m.values, None, t, kic_source);
    if let (Some(Some(_)), Some(bts)) = (m.dcb.as_ref().map(|d| d.toughness), &m.bts.toughness) {
        println!(
            "  K_IC by the same energy balance on the Brazilian split: {:.3} MPa√m",
            bts.k_ic_pa_sqrt_m / 1e6
        );
    }
    println!(
        "  UCS {} particles, {} steps, relative energy balance error {:.1e}; BTS {} particles, {} steps",
        m.ucs.run.particles,
        m.ucs.run.steps,
        m.ucs.run.energy_balance_error,
        m.bts.run.particles,
        m.bts.run.steps
    );
    if let Some(d) = &m.dcb {
        println!(
            "  DCB {} particles, {} steps, crack grown {:.1} mm ({} bonds per grain, at most \
             {:.1} mm off the midplane), {} bonds broken under the end compression alone, \
             relative energy balance error {:.1e}",
            d.run.particles,
            d.run.steps,
            1e3 * d.crack_advance_m,
            d.bonds_per_grain_of_advance
                .map_or("–".into(), |b| format!("{b:.2}")),
            1e3 * d.crack_max_offset_m,
            d.preload_broken_bonds,
            d.run.energy_balance_error
        );
    }
}

/// The measured-against-target lines; with `spread`, each value is a mean over seeds and
/// its standard deviation and range follow it.
fn print_values(m: &MacroValues, spread: Option<&SeedSpread>, t: &MacroTargets, kic_source: &str) {
    let v = Verdict::of(m, t, &Tolerances::default());
    let mark = |ok: bool| if ok { "ok" } else { "OUT" };
    // One line: label, unit (value / scale), decimals, target and band, verdict, the field.
    let line = |label: &str,
                unit: &str,
                scale: f64,
                digits: usize,
                (target, band): (f64, &str),
                ok: bool,
                field: fn(&MacroValues) -> f64| {
        let range = spread.map_or(String::new(), |s| {
            format!(
                "   ± {:.digits$} ({:.digits$}–{:.digits$})",
                field(&s.std_dev) / scale,
                field(&s.min) / scale,
                field(&s.max) / scale
            )
        });
        println!(
            "  {label}  {:8.digits$} {unit}  target {:6.digits$}  ({band})   {:<3}{range}",
            field(m) / scale,
            target / scale,
            mark(ok),
        );
    };
    line("σc  ", "MPa  ", 1e6, 2, (t.ucs_pa, "±10 %"), v.ucs, |m| {
        m.ucs_pa
    });
    line(
        "σt  ",
        "MPa  ",
        1e6,
        2,
        (t.tensile_strength_pa, "±10 %"),
        v.tensile_strength,
        |m| m.tensile_strength_pa,
    );
    line(
        "E   ",
        "GPa  ",
        1e9,
        2,
        (t.youngs_modulus_pa, "±10 %"),
        v.youngs_modulus,
        |m| m.youngs_modulus_pa,
    );
    line(
        "ν   ",
        "     ",
        1.0,
        3,
        (t.poisson_ratio, "±0.05"),
        v.poisson_ratio,
        |m| m.poisson_ratio,
    );
    line(
        "K_IC",
        "MPa√m",
        1e6,
        3,
        (t.k_ic_pa_sqrt_m, "±25 %"),
        v.k_ic,
        |m| m.k_ic_pa_sqrt_m,
    );
    println!("  K_IC from: {kic_source}");
    println!(
        "  all Table 1 targets met: {}",
        if v.all_met() { "yes" } else { "no" }
    );
}

/// The mean over seeds against the targets.
fn print_spread(name: &str, spread: &SeedSpread, t: &MacroTargets, kic_source: &str) {
    println!();
    println!(
        "material {name}: mean over seeds {} vs Table 1 (tolerance), ± standard deviation (range)",
        seed_list(&spread.seeds)
    );
    print_values(&spread.mean, Some(spread), t, kic_source);
}

fn seed_list(seeds: &[u64]) -> String {
    seeds
        .iter()
        .map(u64::to_string)
        .collect::<Vec<_>>()
        .join(",")
}

fn round_line(r: &CalibrationRound) -> String {
    let m = &r.spread.mean;
    let mat = &r.material;
    format!(
        "round {}: Ec {:.2} GPa, kn/ks {:.2}, Tn {:.2} kN/m, Ts {:.2} kN/m -> σc {:.2} MPa, \
         σt {:.2} MPa, E {:.2} GPa, ν {:.3}, K_IC {:.3} MPa√m{}{}",
        r.round,
        mat.contact_modulus_pa / 1e9,
        mat.stiffness_ratio,
        mat.bond_normal_strength_n_per_m / 1e3,
        mat.bond_shear_strength_n_per_m / 1e3,
        m.ucs_pa / 1e6,
        m.tensile_strength_pa / 1e6,
        m.youngs_modulus_pa / 1e9,
        m.poisson_ratio,
        m.k_ic_pa_sqrt_m / 1e6,
        if r.spread.seeds.len() > 1 {
            format!(" (mean of seeds {})", seed_list(&r.spread.seeds))
        } else {
            String::new()
        },
        if r.verdict.searched_met() {
            "  (targets met)"
        } else {
            ""
        }
    )
}

fn write_check_outputs(
    out: &Path,
    material: &Material,
    setup: &CheckSetup,
    measurement: &Measurement,
    dcb_sim: Option<&rockcut::Simulation>,
    targets: &MacroTargets,
) -> Result<(), Error> {
    let m = &measurement.properties;
    let summary = serde_json::json!({
        "material": material,
        "setup": setup,
        "targets": targets,
        "verdict": Verdict::of(&m.values, targets, &Tolerances::default()),
        "measured": m.values,
        "ucs": without_curves(&m.ucs),
        "bts": without_curves(&m.bts),
        "dcb": m.dcb.as_ref().map(without_curves),
    });
    write_file(&out.join("check.json"), &to_json(&summary))?;
    if let (Some(dcb), Some(sim)) = (&m.dcb, dcb_sim) {
        write_dcb_outputs(out, dcb, sim)?;
    }
    write_csv(
        &out.join("ucs_curve.csv"),
        &[
            "axial_strain",
            "axial_stress_pa",
            "lateral_strain",
            "broken_bonds",
            "energy_balance_error",
        ],
        m.ucs.curve.iter().map(|q| {
            vec![
                q.axial_strain,
                q.axial_stress_pa,
                q.lateral_strain,
                q.broken_bonds as f64,
                q.energy_balance_error,
            ]
        }),
    )?;
    write_csv(
        &out.join("bts_curve.csv"),
        &[
            "displacement_m",
            "force_n_per_m",
            "indirect_tensile_stress_pa",
            "broken_bonds",
            "crack_energy_j_per_m",
            "damping_j_per_m",
        ],
        m.bts.curve.iter().map(|q| {
            vec![
                q.displacement_m,
                q.force_n_per_m,
                q.indirect_tensile_stress_pa,
                q.broken_bonds as f64,
                q.crack_energy_j_per_m,
                q.damping_j_per_m,
            ]
        }),
    )?;
    let ucs_points: Vec<(f64, f64)> = m
        .ucs
        .curve
        .iter()
        .map(|q| (100.0 * q.axial_strain, q.axial_stress_pa / 1e6))
        .collect();
    let lateral_points: Vec<(f64, f64)> = m
        .ucs
        .curve
        .iter()
        .map(|q| (-100.0 * q.lateral_strain, q.axial_stress_pa / 1e6))
        .collect();
    let bts_points: Vec<(f64, f64)> = m
        .bts
        .curve
        .iter()
        .map(|q| (1e3 * q.displacement_m, q.indirect_tensile_stress_pa / 1e6))
        .collect();
    for ext in ["svg", "png"] {
        picture::plot_curves(
            &out.join(format!("ucs_stress_strain.{ext}")),
            "UCS: axial stress vs strain",
            "strain (%) — axial right, lateral left",
            "axial stress (MPa)",
            &[("axial", &ucs_points), ("lateral", &lateral_points)],
        )?;
        picture::plot_curves(
            &out.join(format!("bts_force.{ext}")),
            "BTS: 2F/(πDL) vs jaw approach",
            "jaw approach (mm)",
            "indirect tensile stress (MPa)",
            &[("BTS", &bts_points)],
        )?;
        picture::render_specimen(
            &out.join(format!("ucs_broken.{ext}")),
            &measurement.ucs_sim,
            None,
        )?;
        picture::render_specimen(
            &out.join(format!("bts_broken.{ext}")),
            &measurement.bts_sim,
            None,
        )?;
    }
    vtk::write_vtp(&out.join("ucs_particles.vtp"), &measurement.ucs_sim)?;
    vtk::write_breaks_vtp(&out.join("ucs_breaks.vtp"), &measurement.ucs_sim)?;
    vtk::write_vtp(&out.join("bts_particles.vtp"), &measurement.bts_sim)?;
    vtk::write_breaks_vtp(&out.join("bts_breaks.vtp"), &measurement.bts_sim)?;
    Ok(())
}

/// The DCB's opening curve (CSV and plot), broken specimen and VTK files.
fn write_dcb_outputs(
    out: &Path,
    dcb: &rockcut::scene::dcb::DcbResult,
    sim: &rockcut::Simulation,
) -> Result<(), Error> {
    write_csv(
        &out.join("dcb_curve.csv"),
        &[
            "opening_m",
            "force_n_per_m",
            "broken_bonds",
            "crack_advance_m",
            "end_force_n_per_m",
            "crack_energy_j_per_m",
            "damping_j_per_m",
        ],
        dcb.curve.iter().map(|q| {
            vec![
                q.opening_m,
                q.force_n_per_m,
                q.broken_bonds as f64,
                q.crack_advance_m,
                q.end_force_n_per_m,
                q.crack_energy_j_per_m,
                q.damping_j_per_m,
            ]
        }),
    )?;
    let points: Vec<(f64, f64)> = dcb
        .curve
        .iter()
        .map(|q| (1e3 * q.opening_m, q.force_n_per_m / 1e3))
        .collect();
    for ext in ["svg", "png"] {
        picture::plot_curves(
            &out.join(format!("dcb_force.{ext}")),
            "DCB: wall force vs opening",
            "opening (mm)",
            "force (kN/m)",
            &[("DCB", &points)],
        )?;
        picture::render_specimen(&out.join(format!("dcb_broken.{ext}")), sim, None)?;
    }
    vtk::write_vtp(&out.join("dcb_particles.vtp"), sim)?;
    vtk::write_breaks_vtp(&out.join("dcb_breaks.vtp"), sim)
}

/// The default thread count: every core (the simulations accept 1–256).
fn all_cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().min(256))
}

fn print_written(out: &Path, started: Instant) {
    println!(
        "wrote {} ({:.0} s)",
        out.display(),
        started.elapsed().as_secs_f64()
    );
}

/// JSON without any curve, at any depth: the curves go to CSV, and a calibration log keeps the
/// numbers, not the runs.
fn without_curves<T: serde::Serialize>(value: &T) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(obj) => {
                obj.remove("curve");
                obj.values_mut().for_each(strip);
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let mut v = serde_json::to_value(value).expect("results serialize");
    strip(&mut v);
    v
}

fn to_json<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string_pretty(value).expect("results serialize")
}

fn write_file(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

/// Writes a file that must not exist yet (user files are never overwritten).
fn write_new(path: &Path, text: &str) -> Result<(), Error> {
    refuse_overwrite(path)?;
    write_file(path, text)
}

fn refuse_overwrite(path: &Path) -> Result<(), Error> {
    if path.exists() {
        return Err(Error::invalid(
            "output",
            path.display(),
            "a path that does not exist yet (rockcut never overwrites a file you have)",
        ));
    }
    Ok(())
}

fn spinner(message: &str) -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {msg}")
            .expect("valid template"),
    );
    bar.set_message(message.to_string());
    bar.enable_steady_tick(Duration::from_millis(200));
    bar
}

fn with_spinner<T>(message: &str, f: impl FnOnce() -> Result<T, Error>) -> Result<T, Error> {
    let bar = spinner(message);
    let result = f();
    bar.finish_and_clear();
    result
}
