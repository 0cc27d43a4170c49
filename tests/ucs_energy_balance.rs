//! Energy balance of a complete UCS test: the work done by the platens must be accounted for by
//! strain, kinetic energy, damping, friction and bond breakage, up to the integrator's error.

use rockcut::Material;
use rockcut::scene::ucs::{UcsParams, run_ucs};
use rockcut::specimen::{GenerationParams, Shape, Specimen};
use std::time::Instant;

#[test]
fn ucs_run_balances_its_energy() {
    let material = Material::load("idaho-basalt").unwrap();
    let t0 = Instant::now();
    let shape = Shape::Rectangle {
        width_m: 0.012,
        height_m: 0.024,
    };
    let specimen = Specimen::generate(&material, &GenerationParams::new(shape, 1)).unwrap();
    let t_generate = t0.elapsed();

    // At the default safety factor 0.8 the post-peak balance error is ~1.1 % on a 2 × 4 cm
    // specimen (0.06 % up to the peak): the error is O(Δt), made where contacts start or stop
    // within a step (the linear force law switches on or off between two steps). Half the
    // critical step keeps it well inside the 1 % asserted here.
    let mut params = UcsParams::default();
    params.sim.safety_factor = 0.5;
    let t1 = Instant::now();
    let mut points = 0;
    let (result, sim) = run_ucs(&material, &specimen, &params, &mut |_| points += 1).unwrap();
    let t_run = t1.elapsed();

    let peak_index = result
        .curve
        .iter()
        .position(|q| q.axial_stress_pa == result.peak_stress_pa)
        .unwrap();
    let worst_pre_peak = result.curve[..=peak_index]
        .iter()
        .map(|q| q.energy_balance_error)
        .fold(0.0, f64::max);
    let e = &result.energy;
    let broken = result.broken_tension + result.broken_shear;
    println!(
        "specimen: {} particles, {} bonds, porosity {:.4}, generated in {:.2?}",
        specimen.len(),
        specimen.bonds.len(),
        specimen.porosity,
        t_generate
    );
    println!(
        "UCS: {} steps of {:.3e} s in {:.2?}, {} curve points (peak at #{peak_index})",
        result.steps, result.timestep_s, t_run, points
    );
    println!(
        "σc {:.3} MPa at strain {:.4e}, E {:.3} GPa, ν {:.3}, broken bonds {broken} \
         ({} tension, {} shear)",
        result.peak_stress_pa / 1e6,
        result.peak_strain,
        result.youngs_modulus_pa / 1e9,
        result.poisson_ratio,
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
        result.energy_balance_error
    );

    assert_eq!(points, result.curve.len());
    assert_eq!(result.energy, sim.ledger);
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
        result.energy_balance_error < 0.01,
        "energy balance error {:.4e} at the end (allowed 0.01)",
        result.energy_balance_error
    );
    for (k, q) in result.curve[..=peak_index].iter().enumerate() {
        assert!(
            q.energy_balance_error < 0.002,
            "curve point {k} (strain {:.4e}, before the peak): balance error {:.4e} (allowed 0.002)",
            q.axial_strain,
            q.energy_balance_error
        );
    }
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
    assert!(broken > 0);
    assert_eq!(broken, sim.breaks.len());
}
