//! The Brazilian test on the paper's 5.2 cm disk: the specimen is packed to its rim, and the
//! disk splits in tension along the loaded diameter, across most of it (not by crushing under
//! a jaw). The disk carved out of a square packing that this generator replaced failed both:
//! its rim sat 0.9 r_min inside the circle on average, and its crack started under the top jaw
//! (median distance from the loaded diameter 0.14 R, spanning 1.64 R; σt 4.8 MPa, now 6.5).

use rockcut::Material;
use rockcut::contact::BreakMode;
use rockcut::scene::bts::run_bts;
use rockcut::scene::ucs::UcsParams;
use rockcut::specimen::{GenerationParams, Shape, Specimen};
use std::sync::OnceLock;

/// The paper's Brazilian disk (3,574 particles in the paper).
const DIAMETER_M: f64 = 0.052;

fn basalt() -> Material {
    Material::load("idaho-basalt").unwrap()
}

fn disk() -> &'static Specimen {
    static DISK: OnceLock<Specimen> = OnceLock::new();
    DISK.get_or_init(|| {
        let shape = Shape::Disk {
            diameter_m: DIAMETER_M,
        };
        Specimen::generate(&basalt(), &GenerationParams::new(shape, 1)).unwrap()
    })
}

#[test]
fn disk_specimen_is_packed_to_its_rim() {
    let m = basalt();
    let d = disk();
    let r_disk = 0.5 * DIAMETER_M;
    // Farthest particle surface in each of 72 sectors: a disk carved out of a larger packing
    // leaves its rim a random fraction of a grain short of the circle (0.9 r_min on average
    // on the paper's 5.2 cm disk); one packed inside a circular wall touches it.
    const SECTORS: usize = 72;
    let mut reach = [0.0f64; SECTORS];
    // Inside the circle, up to an overlap with the wall it was packed against no larger than
    // the packing's overlaps between particles.
    let largest_overlap = d
        .bonds
        .iter()
        .map(|&(i, j)| {
            let (i, j) = (i as usize, j as usize);
            d.radii[i] + d.radii[j] - (d.positions[j] - d.positions[i]).norm()
        })
        .fold(0.0, f64::max);
    for (p, r) in d.positions.iter().zip(&d.radii) {
        assert!(
            p.norm() + r <= r_disk + largest_overlap,
            "particle outside the disk by {:.3e} m",
            p.norm() + r - r_disk
        );
        let angle = p.y.atan2(p.x) + std::f64::consts::PI;
        let sector = ((angle / std::f64::consts::TAU * SECTORS as f64) as usize).min(SECTORS - 1);
        reach[sector] = reach[sector].max(p.norm() + r);
    }
    let mean_gap = reach.iter().map(|r| r_disk - r).sum::<f64>() / SECTORS as f64;
    assert!(
        mean_gap < 0.25 * m.radius_min_m,
        "mean gap between the rim particles and the circle {mean_gap:.3e} m"
    );
    // As dense as a square of the same area: the rim is not a loose ring (packed at the same
    // bonding stress, both are a little more porous than the material's packing target).
    let side = DIAMETER_M * (std::f64::consts::PI / 4.0).sqrt();
    let square = Shape::Rectangle {
        width_m: side,
        height_m: side,
    };
    let s = Specimen::generate(&m, &GenerationParams::new(square, 1)).unwrap();
    assert!(
        (d.porosity - s.porosity).abs() < 0.02,
        "porosity {} against the square's {} (the material's packing target {})",
        d.porosity,
        s.porosity,
        m.porosity
    );
}

#[test]
fn brazilian_disk_splits_in_tension_along_the_loaded_diameter() {
    let m = basalt();
    let (result, sim) = run_bts(
        &m,
        disk(),
        &UcsParams::default(),
        (9.7e9, 0.22),
        &mut |_| {},
    )
    .expect("the Brazilian test runs");
    let breaks = &sim.breaks;
    let r_disk = 0.5 * DIAMETER_M;
    let tensile = breaks
        .iter()
        .filter(|b| b.mode == BreakMode::Tension)
        .count();
    assert!(
        tensile as f64 >= 0.8 * breaks.len() as f64,
        "{tensile} of {} breaks tensile",
        breaks.len()
    );
    // Along the loaded diameter: the breaks' median distance from it. A split wanders with the
    // packing (0.06 R with the seed-1 material, 0.124 R with the committed one, whose crack
    // runs parallel to the diameter 3–4 mm off it); breaks spread over the disk would give
    // about 0.4 R. The carved disk of the first generator (0.14 R) is told apart by the span
    // below, not by this.
    let mut off_axis: Vec<f64> = breaks.iter().map(|b| b.position.x.abs()).collect();
    off_axis.sort_by(f64::total_cmp);
    let median = off_axis[off_axis.len() / 2];
    assert!(
        median < 0.15 * r_disk,
        "median distance of the breaks from the loaded diameter {median:.3e} m (R {r_disk} m)"
    );
    let (lowest, highest) = breaks.iter().fold((f64::MAX, f64::MIN), |(lo, hi), b| {
        (lo.min(b.position.y), hi.max(b.position.y))
    });
    assert!(
        highest - lowest > 1.75 * r_disk,
        "the crack spans {:.3e} m of the {DIAMETER_M} m diameter",
        highest - lowest
    );
    assert!(result.tensile_strength_pa > 0.0 && result.run.energy_balance_error < 0.01);
}
