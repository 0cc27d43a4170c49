//! Energy balance of a complete UCS test: the work done by the platens must be accounted for by
//! strain, kinetic energy, damping, friction and bond breakage, up to the integrator's error.

use rockcut::math::Vec2;
use rockcut::scene::ucs::{UcsParams, UcsResult, run_ucs};
use rockcut::specimen::{GenerationParams, Shape, Specimen};
use rockcut::wall::Wall;
use rockcut::{Material, SimConfig, Simulation};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The specimen, the run's result and the two wall-clock times, computed once for all tests.
struct Run {
    specimen: Specimen,
    result: UcsResult,
    broken_in_sim: usize,
    ledger_matches_sim: bool,
    points_seen: usize,
    t_generate: Duration,
    t_run: Duration,
}

fn ucs_run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let material = Material::load("idaho-basalt").unwrap();
        let t0 = Instant::now();
        let shape = Shape::Rectangle {
            width_m: 0.012,
            height_m: 0.024,
        };
        let specimen = Specimen::generate(&material, &GenerationParams::new(shape, 1)).unwrap();
        let t_generate = t0.elapsed();

        // Default settings (safety factor 0.8). The ledger books slip and damping exactly for
        // the discrete scheme, so what remains is the integrator's error where contacts open or
        // close within a step.
        let params = UcsParams::default();
        let t1 = Instant::now();
        let mut points_seen = 0;
        let (result, sim) =
            run_ucs(&material, &specimen, &params, &mut |_| points_seen += 1).unwrap();
        let t_run = t1.elapsed();

        let peak_index = peak_index(&result);
        let worst_pre_peak = result.curve[..=peak_index]
            .iter()
            .map(|q| q.energy_balance_error)
            .fold(0.0, f64::max);
        let e = &result.run.energy;
        println!(
            "specimen: {} particles, {} bonds, porosity {:.4}, generated in {:.2?}",
            specimen.len(),
            specimen.bonds.len(),
            specimen.porosity,
            t_generate
        );
        println!(
            "UCS: {} steps of {:.3e} s in {:.2?}, {} curve points (peak at #{peak_index})",
            result.run.steps, result.timestep_s, t_run, points_seen
        );
        println!(
            "σc {:.3} MPa at strain {:.4e}, E {:.3} GPa, ν {:.3}, broken bonds {} \
             ({} tension, {} shear)",
            result.peak_stress_pa / 1e6,
            result.peak_strain,
            result.youngs_modulus_pa / 1e9,
            result.poisson_ratio,
            result.broken_tension + result.broken_shear,
            result.broken_tension,
            result.broken_shear
        );
        println!(
            "ledger (J/m): initial {:.4e}, boundary work {:.4e}, strain {:.4e}, kinetic {:.4e}, \
             damping {:.4e}, friction {:.4e}, bond break {:.4e}",
            e.initial, e.boundary_work, e.strain, e.kinetic, e.damping, e.friction, e.bond_break
        );
        println!(
            "energy balance error: end {:.4e}, worst up to the peak {worst_pre_peak:.4e}",
            result.run.energy_balance_error
        );
        Run {
            broken_in_sim: sim.breaks.len(),
            ledger_matches_sim: result.run.energy == sim.ledger,
            specimen,
            result,
            points_seen,
            t_generate,
            t_run,
        }
    })
}

fn peak_index(result: &UcsResult) -> usize {
    result
        .curve
        .iter()
        .position(|q| q.axial_stress_pa == result.peak_stress_pa)
        .expect("the peak is a curve point")
}

#[test]
fn ucs_run_gives_plausible_properties_and_a_sound_ledger() {
    let run = ucs_run();
    let (result, e) = (&run.result, &run.result.run.energy);
    println!(
        "{} particles; generation {:.2?}, UCS run {:.2?}",
        run.specimen.len(),
        run.t_generate,
        run.t_run
    );
    assert_eq!(run.points_seen, result.curve.len());
    assert!(run.ledger_matches_sim);
    for (name, v) in [
        ("initial", e.initial),
        ("boundary_work", e.boundary_work),
        ("strain", e.strain),
        ("kinetic", e.kinetic),
        ("damping", e.damping),
        ("friction", e.friction),
        ("bond_break", e.bond_break),
    ] {
        assert!(v.is_finite(), "ledger term {name} is {v}");
    }
    assert!(e.strain >= 0.0 && e.kinetic >= 0.0);
    assert!(e.damping >= 0.0, "damping {}", e.damping);
    assert!(e.friction >= 0.0, "friction {}", e.friction);
    assert!(e.bond_break >= 0.0, "bond break {}", e.bond_break);
    assert!(e.boundary_work > 0.0, "boundary work {}", e.boundary_work);
    assert!(
        (5e6..100e6).contains(&result.peak_stress_pa),
        "peak stress {:.3e} Pa",
        result.peak_stress_pa
    );
    assert!(
        (2e9..60e9).contains(&result.youngs_modulus_pa),
        "Young's modulus {:.3e} Pa",
        result.youngs_modulus_pa
    );
    let broken = result.broken_tension + result.broken_shear;
    assert!(broken > 0);
    assert_eq!(broken, run.broken_in_sim);
}

#[test]
fn ucs_run_balances_its_energy() {
    let result = &ucs_run().result;
    assert!(
        result.run.energy_balance_error < 0.01,
        "energy balance error {:.4e} at the end (allowed 0.01)",
        result.run.energy_balance_error
    );
    for (k, q) in result.curve[..=peak_index(result)].iter().enumerate() {
        assert!(
            q.energy_balance_error < 0.002,
            "curve point {k} (strain {:.4e}, before the peak): balance error {:.4e} (allowed 0.002)",
            q.axial_strain,
            q.energy_balance_error
        );
    }
}

/// Minimal reproduction of the slip-energy over-count: a disk squeezed between two frictionless
/// walls (equal overlaps, so it stays put vertically) slides along them at 0.1 m/s, undamped.
/// Nothing dissipates: kinetic and strain energy are constant and no wall does work, so the
/// friction term must stay zero and the balance must hold to round-off.
#[test]
fn frictionless_sliding_dissipates_nothing() {
    let material = Material::load("idaho-basalt").unwrap();
    let (kn, ks) = (material.kn(), material.ks());
    let r = 0.4e-3;
    let overlap = 1e-6;
    let walls = vec![
        Wall::new(
            "bottom",
            Vec2::new(-1.0, 0.0),
            Vec2::new(1.0, 0.0),
            kn,
            ks,
            0.0,
        ),
        Wall::new(
            "top",
            Vec2::new(1.0, 2.0 * r - 2.0 * overlap),
            Vec2::new(-1.0, 2.0 * r - 2.0 * overlap),
            kn,
            ks,
            0.0,
        ),
    ];
    let config = SimConfig {
        damping: 0.0,
        ..SimConfig::default()
    };
    let pos = vec![Vec2::new(0.0, r - overlap)];
    let mut sim = Simulation::new(&material, pos, vec![r], &[], walls, config).unwrap();
    sim.particles.vel[0] = Vec2::new(0.1, 0.0);
    for _ in 0..10_000 {
        sim.step().unwrap();
    }
    let l = sim.ledger;
    let per_step = 2.0 * 0.5 * ks * (0.1 * sim.dt()).powi(2);
    println!(
        "after 10,000 steps: kinetic {:.6e} J/m, strain {:.6e} J/m, friction {:.6e} J/m \
         (2 walls × ½ ks (v Δt)² × steps = {:.6e}), relative balance error {:.3e}",
        l.kinetic,
        l.strain,
        l.friction,
        per_step * 10_000.0,
        l.relative_balance_error()
    );
    assert!(
        l.friction.abs() <= 1e-9 * l.strain,
        "frictionless contacts booked {:.3e} J/m of friction loss",
        l.friction
    );
    assert!(l.relative_balance_error() < 1e-9);
}
