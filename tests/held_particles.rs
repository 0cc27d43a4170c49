//! Particles held at rest (the frozen far field): they stay where they are, and the forces
//! between two of them, which cannot change, are reused from the step before — exactly: a run
//! that reuses them equals, to the bit, one restored from bytes every 100 steps (a restored
//! simulation recomputes every contact), while new contacts keep shifting the contact list.

mod common;
use common::Lcg;

use rockcut::math::Vec2;
use rockcut::{Material, SimConfig, Simulation};

/// A 12 × 12 grid of overlapping disks at rest that pushes itself apart, its top quarter (the
/// largest ids, so contacts formed below shift their place in the contact list) held at rest,
/// after one step.
fn assembly_with_held_quarter() -> Simulation {
    let material = Material::load("idaho-basalt").unwrap();
    let mut rng = Lcg(7);
    let pitch = 0.9e-3;
    let (mut pos, mut radius) = (Vec::new(), Vec::new());
    for row in 0..12 {
        for col in 0..12 {
            pos.push(Vec2::new(col as f64 * pitch, row as f64 * pitch));
            radius.push(0.455e-3 + 0.01e-3 * rng.next());
        }
    }
    let config = SimConfig {
        damping: 0.0,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(&material, pos, radius, &[], vec![], config).unwrap();
    hold(&mut sim, 108..144);
    sim.step().unwrap();
    sim
}

fn hold(sim: &mut Simulation, ids: std::ops::Range<usize>) {
    let p = &mut sim.particles;
    for k in ids {
        p.fixed[k] = true;
        p.vel[k] = Vec2::zeros();
        p.spin[k] = 0.0;
    }
}

#[test]
fn held_particles_stay_put_and_their_reused_forces_are_exact() {
    let mut reused = assembly_with_held_quarter();
    let mut restored = Simulation::from_bytes(&assembly_with_held_quarter().to_bytes(), 1).unwrap();
    // The quarter below joins the held ones, still overlapping: its pairs' last forces were
    // computed in motion, so they must be computed again, not reused.
    hold(&mut reused, 72..108);
    hold(&mut restored, 72..108);
    let held_at = reused.particles.pos[72..].to_vec();
    let strain_held = reused.ledger.strain;
    let ledger_bits = |s: &Simulation| {
        let l = &s.ledger;
        [l.strain, l.kinetic, l.friction, l.boundary_work].map(f64::to_bits)
    };
    for step in 0..3000 {
        reused.step().unwrap();
        restored.step().unwrap();
        assert_eq!(ledger_bits(&reused), ledger_bits(&restored), "step {step}");
        if step % 100 == 99 {
            restored = Simulation::from_bytes(&restored.to_bytes(), 1).unwrap();
        }
    }
    assert_eq!(
        &reused.particles.pos[72..],
        held_at.as_slice(),
        "a held particle moved"
    );
    let positions = |s: &Simulation| -> Vec<(u64, u64)> {
        s.particles
            .pos
            .iter()
            .map(|p| (p.x.to_bits(), p.y.to_bits()))
            .collect()
    };
    assert!(
        positions(&reused) == positions(&restored),
        "positions differ"
    );
    println!(
        "strain when held {strain_held:.3e} J/m, at the end {:.3e} J/m, kinetic {:.3e} J/m",
        reused.ledger.strain, reused.ledger.kinetic
    );
    assert!(strain_held > 0.0 && reused.ledger.kinetic > 0.0);
}
