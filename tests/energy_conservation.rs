//! Energy conservation of the undamped leapfrog integrator on an elastic bonded cluster.
//!
//! A hexagonal patch of equal disks, every neighbour pair bonded (stress-free) with strengths
//! so high that nothing breaks, no walls, no damping, small random velocities and spins. The
//! total energy `E = kinetic (synchronised velocities) + strain` must show no secular drift, and
//! its oscillation must be the O((ω Δt)²) error of a second-order symplectic scheme: bounded by
//! `(ω_max Δt)²` and, in RMS, four times smaller when Δt is halved. Above the critical step the run must
//! report `Error::Diverged`, never return non-finite numbers.

mod common;
use common::Lcg;

use rockcut::math::Vec2;
use rockcut::{Error, Material, SimConfig, Simulation};

const R: f64 = 0.4e-3;
const COLS: usize = 9;
const ROWS: usize = 9;

fn unbreakable_material() -> Material {
    let mut m = Material::load("idaho-basalt").unwrap();
    m.bond_normal_strength_n_per_m = 1e15;
    m.bond_shear_strength_n_per_m = 1e15;
    m.validate().unwrap();
    m
}

/// The bonded hexagonal patch with random velocities and spins (zero net momentum), and the
/// maximum coordination number of its bond network.
fn cluster(config: SimConfig) -> (Simulation, u32) {
    // Centres slightly closer than 2R so every neighbour pair overlaps and is bonded with a
    // positive rest overlap (stress-free).
    let d = 2.0 * R * (1.0 - 1e-4);
    let mut pos = Vec::new();
    for row in 0..ROWS {
        for col in 0..COLS {
            let x = col as f64 * d + if row % 2 == 1 { 0.5 * d } else { 0.0 };
            let y = row as f64 * d * 3f64.sqrt() / 2.0;
            pos.push(Vec2::new(x, y));
        }
    }
    let n = pos.len();
    let mut bonds = Vec::new();
    let mut coordination = vec![0u32; n];
    for i in 0..n {
        for j in i + 1..n {
            if (pos[j] - pos[i]).norm() < 1.01 * d {
                bonds.push((i as u32, j as u32));
                coordination[i] += 1;
                coordination[j] += 1;
            }
        }
    }
    let z_max = *coordination.iter().max().unwrap();
    let material = unbreakable_material();
    let mut sim = Simulation::new(&material, pos, vec![R; n], &bonds, vec![], config).unwrap();
    assert_eq!(sim.intact_bonds(), bonds.len());

    let mut rng = Lcg(0x5eed_1234_abcd_0001);
    let v0 = 1e-3;
    for k in 0..n {
        sim.particles.vel[k] = Vec2::new(v0 * rng.next(), v0 * rng.next());
        sim.particles.spin[k] = v0 / R * rng.next();
    }
    // Equal masses: removing the mean velocity removes the net momentum, whose (exactly
    // conserved) kinetic energy would only dilute the relative oscillation.
    let mean = sim.particles.vel.iter().sum::<Vec2>() / n as f64;
    for v in &mut sim.particles.vel {
        *v -= mean;
    }
    (sim, z_max)
}

fn undamped() -> SimConfig {
    SimConfig {
        damping: 0.0,
        ..SimConfig::default()
    }
}

/// Total energy (kinetic + strain) after each of `steps` steps.
fn energy_history(sim: &mut Simulation, steps: usize) -> Vec<f64> {
    let mut e = Vec::with_capacity(steps);
    for _ in 0..steps {
        sim.step().unwrap();
        let l = &sim.ledger;
        assert!(l.kinetic.is_finite() && l.strain.is_finite());
        e.push(l.kinetic + l.strain);
    }
    assert_eq!(sim.breaks.len(), 0, "no bond may break");
    e
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// (max − min) / mean of the energy over the whole run.
fn relative_amplitude(e: &[f64]) -> f64 {
    let max = e.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let min = e.iter().cloned().fold(f64::INFINITY, f64::min);
    (max - min) / mean(e)
}

#[test]
fn undamped_bonded_cluster_conserves_energy_to_second_order() {
    let (mut sim, z_max) = cluster(undamped());
    let dt = sim.dt();
    let m = sim.particles.mass[0];
    let kn = sim.material.kn();
    let omega_dt = (2.0 * z_max as f64 * kn / m).sqrt() * dt;

    let steps = 100_000;
    let e = energy_history(&mut sim, steps);
    let e_initial = e[0];
    let first = mean(&e[..1000]);
    let last = mean(&e[steps - 1000..]);
    let drift = (last - first).abs() / e_initial;
    let amplitude = relative_amplitude(&e);
    println!(
        "particles {}, bonds {}, z_max {z_max}, dt {dt:.4e} s, ω_max Δt {omega_dt:.4}, \
         (ω_max Δt)² {:.4}",
        sim.particles.len(),
        sim.intact_bonds(),
        omega_dt * omega_dt
    );
    println!(
        "E_initial {e_initial:.6e} J/m, mean first 1000 {first:.9e}, mean last 1000 {last:.9e}, \
         |drift|/E_initial {drift:.3e}, relative amplitude (max−min)/mean {amplitude:.4e}"
    );
    assert!(e_initial > 0.0);
    assert!(
        drift < 1e-4,
        "secular energy drift {drift:.3e} of E_initial (allowed 1e-4)"
    );
    assert!(
        amplitude < omega_dt * omega_dt,
        "energy oscillation {amplitude:.4e} exceeds (ω_max Δt)² = {:.4e}",
        omega_dt * omega_dt
    );
}

/// Root-mean-square deviation of the energy from its mean, relative to the mean: the size of
/// the scheme's O((ω Δt)²) oscillation. (Its extremes, max − min, are a bound but a noisy
/// measure of the order: over these runs their ratio moved between 2.5 and 3.6 per halving of
/// Δt where the RMS ratio is 4.06 and 4.00.)
fn relative_rms(e: &[f64]) -> f64 {
    let m = mean(e);
    (e.iter().map(|x| (x - m).powi(2)).sum::<f64>() / e.len() as f64).sqrt() / m
}

#[test]
fn halving_the_time_step_quarters_the_energy_oscillation() {
    let (mut full, _) = cluster(undamped());
    let dt = full.dt();
    let (mut half, _) = cluster(SimConfig {
        timestep_s: Some(0.5 * dt),
        ..undamped()
    });
    assert_eq!(half.dt(), 0.5 * dt);
    // Same physical duration for both.
    let a_full = relative_rms(&energy_history(&mut full, 100_000));
    let a_half = relative_rms(&energy_history(&mut half, 200_000));
    let ratio = a_full / a_half;
    println!(
        "dt {dt:.4e} s: RMS oscillation {a_full:.4e}; dt/2: {a_half:.4e}; ratio {ratio:.3} \
         (second order: ≈ 4)"
    );
    assert!(
        (3.0..5.5).contains(&ratio),
        "halving Δt changed the energy oscillation by a factor {ratio:.3}, expected 3–5.5 \
         (second order: 4; first order: 2)"
    );
}

#[test]
fn time_step_above_critical_reports_divergence() {
    let (probe, _) = cluster(undamped());
    let dt = 3.0 * probe.dt();
    let (mut sim, _) = cluster(SimConfig {
        timestep_s: Some(dt),
        ..undamped()
    });
    assert_eq!(sim.dt(), dt);
    let mut diverged = None;
    for _ in 0..2000 {
        match sim.step() {
            Ok(()) => {
                let p = &sim.particles;
                let finite = p
                    .pos
                    .iter()
                    .chain(&p.vel)
                    .all(|v| v.x.is_finite() && v.y.is_finite())
                    && p.spin.iter().all(|w| w.is_finite())
                    && sim.ledger.kinetic.is_finite()
                    && sim.ledger.strain.is_finite();
                assert!(
                    finite,
                    "step {} returned Ok with non-finite state",
                    sim.step_count()
                );
            }
            Err(e) => {
                diverged = Some(e);
                break;
            }
        }
    }
    let err = diverged.expect("a time step 3× the stable one must diverge within 2,000 steps");
    let message = err.to_string();
    println!("diverged after {} steps: {message}", sim.step_count());
    match err {
        Error::Diverged { step, time_s, .. } => {
            assert!(step < 2000);
            assert!(time_s.is_finite() && time_s >= 0.0);
            assert!(
                message.contains(&format!("step {step}")),
                "message does not name the step: {message}"
            );
        }
        other => panic!("expected Error::Diverged, got {other:?}"),
    }
    assert!(
        message.contains("time step"),
        "message does not mention the time step: {message}"
    );
    // Once diverged, every later step fails too.
    assert!(matches!(sim.step(), Err(Error::Diverged { .. })));
}

/// Largest relative balance error over a fixed physical time of a damped 3-disk chain (one end
/// disk held fixed) run at `fraction` of the default time step.
fn damped_chain_balance_error(fraction: f64) -> f64 {
    let material = unbreakable_material();
    let pos: Vec<Vec2> = (0..3).map(|k| Vec2::new(k as f64 * 2.0 * R, 0.0)).collect();
    let bonds = [(0, 1), (1, 2)];
    let config = SimConfig::default(); // local damping 0.7
    let probe = Simulation::new(
        &material,
        pos.clone(),
        vec![R; 3],
        &bonds,
        vec![],
        config.clone(),
    )
    .unwrap();
    let dt = fraction * probe.dt();
    let config = SimConfig {
        timestep_s: Some(dt),
        ..config
    };
    let mut sim = Simulation::new(&material, pos, vec![R; 3], &bonds, vec![], config).unwrap();
    sim.particles.fixed[0] = true;
    sim.particles.vel[1] = Vec2::new(0.01, 0.003);
    sim.particles.vel[2] = Vec2::new(-0.004, 0.01);
    let mut worst: f64 = 0.0;
    for _ in 0..(2000.0 / fraction) as usize {
        sim.step().unwrap();
        worst = worst.max(sim.ledger.relative_balance_error());
    }
    println!(
        "damped chain at {fraction} × dt ({dt:.3e} s): worst relative balance error {worst:.4e}, \
         damping {:.4e} J/m, kinetic left {:.3e} J/m",
        sim.ledger.damping, sim.ledger.kinetic
    );
    worst
}

/// The ledger documents its balance as holding "up to the integrator's O(Δt²) error"; with
/// local damping that must hold too: halving Δt quarters the balance error.
#[test]
fn damped_balance_error_is_second_order() {
    let coarse = damped_chain_balance_error(1.0);
    let fine = damped_chain_balance_error(0.5);
    let ratio = coarse / fine;
    println!("balance error ratio for Δt → Δt/2: {ratio:.3} (second order: ≈ 4)");
    assert!(
        (2.5..6.0).contains(&ratio),
        "halving Δt changed the damped balance error by {ratio:.3}, expected 2.5–6"
    );
}
