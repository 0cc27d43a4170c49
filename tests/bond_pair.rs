//! Two bonded disks loaded by prescribed motion: bonds break exactly when their force reaches
//! the strength, carry no tension afterwards, and slip obeys the Coulomb limit.

use rockcut::contact::{BondState, BreakMode};
use rockcut::math::Vec2;
use rockcut::{Material, SimConfig, Simulation};

const R: f64 = 0.4e-3;

fn material() -> Material {
    Material::load("idaho-basalt").unwrap()
}

/// Two touching disks (overlap `overlap`), bonded, both driven with opposite velocities.
fn pair(overlap: f64, v: Vec2) -> Simulation {
    let pos = vec![Vec2::new(0.0, 0.0), Vec2::new(2.0 * R - overlap, 0.0)];
    let config = SimConfig {
        damping: 0.0,
        ..SimConfig::default()
    };
    let mut sim = Simulation::new(&material(), pos, vec![R, R], &[(0, 1)], vec![], config).unwrap();
    sim.particles.fixed = vec![true, true];
    sim.particles.vel = vec![-v, v];
    sim
}

fn overlap(sim: &Simulation) -> f64 {
    let p = &sim.particles;
    p.radius[0] + p.radius[1] - (p.pos[1] - p.pos[0]).norm()
}

#[test]
fn bond_breaks_in_tension_at_the_first_step_reaching_tn() {
    let m = material();
    let v = 1e-3; // m/s each: a force increment of kn·2v·dt per step
    let mut sim = pair(0.0, Vec2::new(v, 0.0));
    let increment = m.kn() * 2.0 * v * sim.dt();
    let mut previous_tension = f64::NEG_INFINITY;
    for _ in 0..1_000_000 {
        let tension = -m.kn() * overlap(&sim); // the force this step will evaluate
        sim.step().unwrap();
        if !sim.breaks.is_empty() {
            let b = sim.breaks[0];
            assert_eq!(b.mode, BreakMode::Tension);
            assert_eq!(b.step, sim.step_count() - 1);
            assert!(tension >= m.bond_normal_strength_n_per_m);
            assert!(previous_tension < m.bond_normal_strength_n_per_m);
            assert!(tension - m.bond_normal_strength_n_per_m <= increment * (1.0 + 1e-9));
            assert_eq!(sim.contacts()[0].bond, BondState::Broken);
            break;
        }
        previous_tension = tension;
    }
    assert_eq!(sim.breaks.len(), 1, "the bond never broke");

    // Released, the disks feel nothing: no tension is carried by a broken bond.
    sim.particles.fixed = vec![false, false];
    sim.particles.vel = vec![Vec2::zeros(), Vec2::zeros()];
    for _ in 0..100 {
        sim.step().unwrap();
    }
    assert_eq!(sim.particles.vel[0], Vec2::zeros());
    assert_eq!(sim.particles.vel[1], Vec2::zeros());
}

#[test]
fn bond_breaks_in_shear_at_ts_then_slips_at_mu_fn() {
    let m = material();
    // Sheared while slowly squeezed (bonds start stress-free), so friction acts after the break.
    let v = 1e-3;
    let mut sim = pair(0.0, Vec2::new(-0.2 * v, v));
    let ks = m.ks();
    let mut previous_shear = 0.0_f64;
    let mut broke_at = None;
    for _ in 0..1_000_000 {
        let before = sim.contacts()[0].shear_force;
        sim.step().unwrap();
        if let Some(b) = sim.breaks.first() {
            assert_eq!(b.mode, BreakMode::Shear);
            // The trial force of this step reached Ts; the previous one had not. The estimate
            // takes the shear increment as ks·2v·dt, which neglects that the contact normal has
            // turned by θ ≈ 6e-3 rad when Ts is reached (the squeeze then adds 0.2 θ, about
            // 1e-3, of an increment): it is good to 1 % of one increment, not to round-off.
            let increment = ks * 2.0 * v * sim.dt();
            let trial = before.abs() + increment;
            assert!(
                trial >= m.bond_shear_strength_n_per_m - 0.01 * increment,
                "trial {trial} N/m, Ts {} N/m, increment {increment} N/m",
                m.bond_shear_strength_n_per_m
            );
            assert!(previous_shear.abs() < m.bond_shear_strength_n_per_m);
            assert!(trial - m.bond_shear_strength_n_per_m <= increment * 1.01);
            broke_at = Some(sim.step_count());
            break;
        }
        previous_shear = sim.contacts()[0].shear_force;
    }
    assert!(broke_at.is_some(), "the bond never broke in shear");
    // Sliding on: the shear force sits at the Coulomb limit μ·Fn.
    for _ in 0..1000 {
        let fn_ = m.kn() * overlap(&sim); // the normal force this step evaluates
        sim.step().unwrap();
        let fs = sim.contacts()[0].shear_force.abs();
        assert!(fn_ > 0.0);
        assert!(fs <= m.friction * fn_ * (1.0 + 1e-12));
        assert!(
            fs >= m.friction * fn_ * (1.0 - 1e-12),
            "sliding, so at the limit"
        );
    }
}
