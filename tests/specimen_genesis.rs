//! Specimen genesis at a low locked-in stress (PFC's "install specified isotropic stress"): the
//! bonds start from overlaps that are a small fraction of the bond-breaking strain, no disk is
//! held by fewer than two bonds, and a contact that forms again after a break pushes like the
//! contacts that were bonded.

use rockcut::math::Vec2;
use rockcut::specimen::{GenerationParams, Shape, Specimen};
use rockcut::{Material, SimConfig, Simulation};

/// The largest `kn · rest_overlap / Tn` a generated block may have (docs/model.md, "Bonded at a
/// low stress"): its overlaps are under a twentieth of the overlap at which a bond breaks in
/// tension.
const REST_OVERLAP_BOUND: f64 = 0.05;

/// Every bond's rest overlap, in size (the pair's overlap as generated; a bond across a gap
/// rests at minus the gap).
fn rest_overlaps(s: &Specimen) -> Vec<f64> {
    let mut rest: Vec<f64> = s
        .bonds
        .iter()
        .map(|&(i, j)| {
            let (i, j) = (i as usize, j as usize);
            (s.radii[i] + s.radii[j] - (s.positions[j] - s.positions[i]).norm()).abs()
        })
        .collect();
    rest.sort_by(f64::total_cmp);
    rest
}

/// A 3 × 3 cm block at the committed material's grain size and at 2.5× it (strengths scaled,
/// as the coarse test blocks are).
fn blocks() -> Vec<(Material, Specimen)> {
    let shape = Shape::Rectangle {
        width_m: 0.03,
        height_m: 0.03,
    };
    [1.0, 2.5]
        .into_iter()
        .map(|scale| {
            let material = Material::load("idaho-basalt")
                .unwrap()
                .at_grain_scale(scale);
            let specimen = Specimen::generate(&material, &GenerationParams::new(shape, 1)).unwrap();
            (material, specimen)
        })
        .collect()
}

#[test]
fn bonds_start_far_below_their_breaking_overlap_and_every_disk_has_two() {
    for (material, s) in blocks() {
        let report = s.bonding_report(&material);
        println!(
            "radii {:.2}-{:.2} mm: {report}",
            1e3 * material.radius_min_m,
            1e3 * material.radius_max_m
        );
        // The report's largest ratio is that of the largest rest overlap.
        let largest = *rest_overlaps(&s).last().unwrap();
        let ratio = material.kn() * largest / material.bond_normal_strength_n_per_m;
        assert_eq!(report.rest_ratio_max, ratio);
        assert!(
            ratio < REST_OVERLAP_BOUND,
            "largest kn·rest/Tn {ratio} over the bound {REST_OVERLAP_BOUND}"
        );
        assert_eq!(
            report.disks_with_bonds[0] + report.disks_with_bonds[1],
            0,
            "a disk on fewer than two bonds"
        );
        // Bonding at a low stress raises the porosity a little from the packing's target; it
        // is what a frictionless packing of these radii has when it just carries load.
        assert!(
            s.porosity > material.porosity && s.porosity < material.porosity + 0.05,
            "porosity {}",
            s.porosity
        );
    }
}

/// Overlap, and force on disk 1 along +x (away from disk 0) at that overlap, read from the
/// velocity one undamped step gives it from rest, disk 0 held (that step moves it too, by
/// about a nanometre).
fn push_on_second(sim: &mut Simulation) -> (f64, f64) {
    let at = overlap(sim);
    sim.particles.fixed = vec![true, false];
    sim.particles.vel = vec![Vec2::zeros(), Vec2::zeros()];
    let dt = sim.dt();
    sim.step().unwrap();
    (at, sim.particles.mass[1] * sim.particles.vel[1].x / dt)
}

fn overlap(sim: &Simulation) -> f64 {
    let p = &sim.particles;
    p.radius[0] + p.radius[1] - (p.pos[1] - p.pos[0]).norm()
}

/// Moves disk 1 along x at `v` for `steps` steps, disk 0 held.
fn drive(sim: &mut Simulation, v: f64, steps: usize) {
    sim.particles.fixed = vec![true, true];
    sim.particles.vel = vec![Vec2::zeros(), Vec2::new(v, 0.0)];
    for _ in 0..steps {
        sim.step().unwrap();
    }
}

#[test]
fn a_pair_that_breaks_and_touches_again_pushes_from_its_overlap_alone() {
    let (material, block) = blocks().swap_remove(0);
    let rest = *rest_overlaps(&block).last().unwrap();
    let kn = material.kn();
    let r = material.mean_radius_m();
    // Two disks bonded at the generated block's largest rest overlap.
    let pos = vec![Vec2::zeros(), Vec2::new(2.0 * r - rest, 0.0)];
    let config = SimConfig {
        damping: 0.0,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(&material, pos, vec![r, r], &[(0, 1)], vec![], config).unwrap();
    let (v, steps) = (-1e-4, 200);

    // Pressed a little further while bonded.
    drive(&mut sim, v, steps);
    let (bonded_overlap, bonded_force) = push_on_second(&mut sim);
    assert!(bonded_overlap > rest);
    let expected = kn * (bonded_overlap - rest);
    assert!((bonded_force - expected).abs() <= 1e-6 * expected);

    // Pulled apart until the bond breaks, past the neighbour skin (0.2 mean radii), then back
    // (slowly: the divergence guard counts a driven disk's kinetic energy).
    let pull = 1e-3;
    let away = (0.6 * r / (pull * sim.dt())) as usize;
    drive(&mut sim, pull, away);
    assert_eq!(sim.breaks.len(), 1, "the bond broke once");
    assert!(sim.contacts().is_empty(), "the contact was dropped");
    drive(&mut sim, -pull, away);
    let (again_overlap, again_force) = push_on_second(&mut sim);
    assert!(again_overlap > 0.0);
    let expected = kn * again_overlap;
    assert!((again_force - expected).abs() <= 1e-6 * expected);

    // At the same overlap the two forces differ by the rest overlap's force alone, within
    // the bound that genesis keeps.
    let difference = again_force - bonded_force - kn * (again_overlap - bonded_overlap);
    println!(
        "rest {rest:e} m; bonded {bonded_force:.3} N/m, touching again {again_force:.3} N/m, \
         difference {difference:.3} N/m = {:.4} Tn",
        difference / material.bond_normal_strength_n_per_m
    );
    assert!(difference.abs() <= REST_OVERLAP_BOUND * material.bond_normal_strength_n_per_m);
}
