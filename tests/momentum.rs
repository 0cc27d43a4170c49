//! Linear momentum of a free assembly: with no walls and no local damping, every force is a
//! pair force applied equal and opposite, so the total momentum is constant up to round-off.
//! (Local damping is an external force and does not conserve momentum; it is not tested.)

mod common;
use common::Lcg;

use rockcut::contact::BondState;
use rockcut::math::Vec2;
use rockcut::{Material, SimConfig, Simulation};

/// A 10 × 10 jittered grid of disks of random radii (0.3–0.49 mm), 0.05 mm apart on average,
/// moving at random velocities (~1 m/s; a collision overlap is then ~1e-7 m) and spins, with a net drift so the momentum is not
/// zero. `bond_every` > 0 bonds every that-many horizontal neighbour pairs, pushed into contact.
fn assembly(bond_every: usize) -> Simulation {
    let material = Material::load("idaho-basalt").unwrap();
    let mut rng = Lcg(42);
    let pitch = 2.0 * 0.49e-3 + 0.05e-3;
    let (mut pos, mut radius) = (Vec::new(), Vec::new());
    for row in 0..10 {
        for col in 0..10 {
            let r = 0.395e-3 + 0.095e-3 * rng.next();
            let jitter = 0.5 * (0.49e-3 - r);
            pos.push(Vec2::new(
                col as f64 * pitch + jitter * rng.next(),
                row as f64 * pitch + jitter * rng.next(),
            ));
            radius.push(r);
        }
    }
    let mut bonds = Vec::new();
    if bond_every > 0 {
        for k in (0..100).step_by(bond_every) {
            if k % 10 == 9 {
                continue;
            }
            // Move the right neighbour into contact so the pair is bonded.
            let (i, j) = (k, k + 1);
            let reach = 0.999 * (radius[i] + radius[j]);
            pos[j] = pos[i] + Vec2::new(reach, 0.0);
            bonds.push((i as u32, j as u32));
        }
    }
    let config = SimConfig {
        damping: 0.0,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(&material, pos, radius, &bonds, vec![], config).unwrap();
    let drift = Vec2::new(0.3, -0.2);
    for k in 0..sim.particles.len() {
        sim.particles.vel[k] = drift + Vec2::new(rng.next(), rng.next());
        sim.particles.spin[k] = 2000.0 * rng.next();
    }
    sim
}

/// Runs 10,000 steps and checks that the momentum never strays from its initial value by more
/// than 1e-12 of the momentum scale Σ m|v|; returns (max relative error, steps with contacts,
/// energy lost to friction).
fn check_momentum(mut sim: Simulation) -> (f64, usize, f64) {
    let p0 = sim.particles.momentum();
    let scale: f64 = sim
        .particles
        .vel
        .iter()
        .zip(&sim.particles.mass)
        .map(|(v, m)| m * v.norm())
        .sum();
    let mut worst: f64 = 0.0;
    let mut touching_steps = 0;
    for _ in 0..10_000 {
        sim.step().unwrap();
        let error = (sim.particles.momentum() - p0).norm() / scale;
        worst = worst.max(error);
        let touching = sim.contacts().iter().any(|c| {
            c.bond == BondState::Unbonded
                && sim.overlap(c.i as usize, c.j as usize) > c.rest_overlap
        });
        touching_steps += touching as usize;
    }
    let p = sim.particles.momentum();
    println!(
        "momentum start ({:.6e}, {:.6e}), end ({:.6e}, {:.6e}), scale Σm|v| {scale:.4e}, worst relative \
         error {worst:.3e}, steps with unbonded contacts {touching_steps}, friction loss {:.3e} \
         J/m, broken bonds {}",
        p0.x,
        p0.y,
        p.x,
        p.y,
        sim.ledger.friction,
        sim.breaks.len()
    );
    assert!(
        worst < 1e-12,
        "momentum changed by {worst:.3e} of Σ m|v| (allowed 1e-12)"
    );
    (worst, touching_steps, sim.ledger.friction)
}

#[test]
fn unbonded_colliding_assembly_conserves_momentum() {
    let (_, touching, friction) = check_momentum(assembly(0));
    // A collision lasts ~5 steps: hundreds of contact steps are dozens of collisions.
    assert!(
        touching > 200 && friction > 0.0,
        "the test is void unless particles collide (steps with contacts: {touching})"
    );
}

#[test]
fn partly_bonded_colliding_assembly_conserves_momentum() {
    let sim = assembly(3);
    assert!(sim.intact_bonds() > 20);
    let (_, touching, friction) = check_momentum(sim);
    assert!(
        touching > 200 && friction > 0.0,
        "steps with contacts: {touching}"
    );
}
