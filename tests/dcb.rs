//! The double-cantilever-beam toughness test on a small coarse specimen: the crack starts at
//! the notch tip and the energy balance closes. Stable growth and
//! the toughness it gives need a specimen several characteristic lengths in size (some 47,000
//! disks): that run is in docs/calibration.md, not here.

mod common;

use common::coarse_basalt;
use rockcut::scene::dcb::{DcbParams, run_dcb};
use rockcut::specimen::{GenerationParams, Shape, Specimen};

/// E and ν of idaho-basalt (docs/calibration.md), for the K_IC conversion only.
const ELASTIC: (f64, f64) = (9.7e9, 0.22);

fn dcb_specimen() -> Specimen {
    let shape = Shape::Rectangle {
        width_m: 0.08,
        height_m: 0.04,
    };
    Specimen::generate(&coarse_basalt(), &GenerationParams::new(shape, 1)).unwrap()
}

fn params() -> DcbParams {
    DcbParams {
        notch_length_m: 0.02,
        max_crack_advance_m: Some(0.001),
        ..DcbParams::default()
    }
}

#[test]
fn the_crack_starts_at_the_notch_tip_and_the_energy_balance_closes() {
    let material = coarse_basalt();
    let specimen = dcb_specimen();
    let diameter = specimen.mean_diameter();
    let (r, sim) = run_dcb(&material, &specimen, &params(), ELASTIC, &mut |_| {}).unwrap();
    println!(
        "DCB: {} particles, {} steps, {} bonds broken, advance {:.1} mm, {:?} bonds per grain, \
         balance error {:.1e}",
        r.run.particles,
        r.run.steps,
        sim.breaks.len(),
        1e3 * r.crack_advance_m,
        r.bonds_per_grain_of_advance,
        r.run.energy_balance_error
    );
    // The first bond to break is at the notch tip: within three grains of its end on the
    // midplane (the slot's end is as ragged as the grains are large).
    let first = sim.breaks.first().expect("a break");
    let mid = 0.5
        * (sim
            .particles
            .pos
            .iter()
            .map(|c| c.y)
            .fold(f64::INFINITY, f64::min)
            + sim
                .particles
                .pos
                .iter()
                .map(|c| c.y)
                .fold(f64::NEG_INFINITY, f64::max));
    let tip = sim
        .particles
        .pos
        .iter()
        .map(|c| c.x)
        .fold(f64::INFINITY, f64::min)
        + params().notch_length_m;
    assert!(
        (first.position.x - tip).abs() < 3.0 * diameter
            && (first.position.y - mid).abs() < 3.0 * diameter,
        "first break at {:?}, notch tip at ({tip}, {mid})",
        first.position
    );
    // The path's record: the farthest break from the midplane, none farther.
    let farthest = sim
        .breaks
        .iter()
        .map(|b| (b.position.y - mid).abs())
        .fold(0.0, f64::max);
    assert!(
        (r.crack_max_offset_m - farthest).abs() < 0.5 * diameter,
        "{} m recorded, {farthest} m found",
        r.crack_max_offset_m
    );
    // Up to it the arms were loaded elastically: the load peaks at the first break.
    let before: Vec<_> = r.curve.iter().take_while(|p| p.broken_bonds == 0).collect();
    assert!(
        before.len() > 10,
        "{} records before the first break",
        before.len()
    );
    let last = before.last().unwrap().force_n_per_m;
    assert!(
        before.iter().all(|p| p.force_n_per_m <= last),
        "the load fell before any bond broke"
    );
    assert!(
        r.run.energy_balance_error < 0.01,
        "{}",
        r.run.energy_balance_error
    );
}

#[test]
fn the_end_wall_holds_its_compression_while_the_slot_opens() {
    let material = coarse_basalt();
    let specimen = dcb_specimen();
    let compression = 3e6;
    let p = DcbParams {
        end_compression_pa: compression,
        ..params()
    };
    let (r, sim) = run_dcb(&material, &specimen, &p, ELASTIC, &mut |_| {}).unwrap();
    let end = sim
        .walls
        .iter()
        .find(|w| w.name == "end wall")
        .expect("an end wall");
    // The disks' extent across the specimen: the height the compression acts on.
    let extent = |sign: f64| {
        (specimen.positions.iter().zip(&specimen.radii))
            .map(|(c, r)| sign * c.y + r)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let target = compression * (extent(1.0) + extent(-1.0));
    let left = (specimen.positions.iter().zip(&specimen.radii))
        .map(|(c, r)| c.x - r)
        .fold(f64::INFINITY, f64::min);
    println!(
        "end wall moved {:.2} µm, did {:.3} J/m; force {:.0}..{:.0} N/m against {target:.0}; \
         {} bonds broken while compressing, {} in all",
        1e6 * (end.a.x - left),
        end.work,
        r.curve
            .iter()
            .map(|q| q.end_force_n_per_m)
            .fold(f64::INFINITY, f64::min),
        r.curve
            .iter()
            .map(|q| q.end_force_n_per_m)
            .fold(0.0, f64::max),
        r.preload_broken_bonds,
        sim.breaks.len()
    );
    // A compression well below σc breaks nothing on its own.
    assert_eq!(r.preload_broken_bonds, 0);
    // The servo holds the force at σ·h while the arms bend open and the crack grows (it lags
    // by up to 1.5 % as the opening starts).
    for q in &r.curve {
        assert!(
            (q.end_force_n_per_m - target).abs() < 0.02 * target,
            "end force {} N/m at opening {} m, target {target}",
            q.end_force_n_per_m,
            q.opening_m
        );
    }
    assert!(end.a.x > left, "the end wall did not move in");
    assert!(
        r.run.energy_balance_error < 0.01,
        "{}",
        r.run.energy_balance_error
    );
    assert!(
        sim.breaks.len() > r.preload_broken_bonds,
        "the crack did not start"
    );
}

#[test]
fn bad_dcb_values_are_rejected_before_running() {
    let material = coarse_basalt();
    let specimen = dcb_specimen();
    for (p, field) in [
        (
            DcbParams {
                notch_length_m: 0.05,
                ..params()
            },
            "notch_length_m",
        ),
        (
            DcbParams {
                opening_speed_m_per_s: f64::NAN,
                ..params()
            },
            "opening_speed_m_per_s",
        ),
        (
            DcbParams {
                slot_height_m: -1e-3,
                ..params()
            },
            "slot_height_m",
        ),
        (
            DcbParams {
                end_compression_pa: -1e6,
                ..params()
            },
            "end_compression_pa",
        ),
        (
            DcbParams {
                end_wall_speed_m_per_s: f64::NAN,
                ..params()
            },
            "end_wall_speed_m_per_s",
        ),
    ] {
        let e = run_dcb(&material, &specimen, &p, ELASTIC, &mut |_| {})
            .err()
            .unwrap_or_else(|| panic!("{field}: accepted"))
            .to_string();
        assert!(e.contains(field) && e.contains("allowed"), "{e}");
    }
    let e = run_dcb(&material, &specimen, &params(), (0.0, 0.2), &mut |_| {})
        .err()
        .expect("E = 0 accepted")
        .to_string();
    assert!(e.contains("youngs_modulus_pa"), "{e}");
    let disk = Specimen::generate(
        &material,
        &GenerationParams::new(Shape::Disk { diameter_m: 0.05 }, 1),
    )
    .unwrap();
    let e = run_dcb(&material, &disk, &params(), ELASTIC, &mut |_| {})
        .err()
        .expect("a disk accepted")
        .to_string();
    assert!(e.contains("specimen.shape"), "{e}");
}
