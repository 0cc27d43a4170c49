//! Throughput of the DEM core: a bonded UCS specimen of the paper's size (5.2 × 10.4 cm,
//! radii 0.30–0.49 mm, about 9,000 disks) compressed by platens for a fixed number of steps,
//! at 1 and 2 threads. Prints wall time and particle-steps per second, and checks that both
//! thread counts give bit-identical states. The state's hash lets a change to the core be checked
//! for an unchanged trajectory: same hash, same positions and velocities to the bit.
//!
//! `cargo bench --bench ucs_throughput [-- STEPS]`

use rockcut::math::Vec2;
use rockcut::specimen::{GenerationParams, Shape, Specimen};
use rockcut::wall::Wall;
use rockcut::{Material, SimConfig};
use std::time::Instant;

fn main() {
    let steps: u64 = std::env::args()
        .skip(1)
        .find_map(|a| a.parse().ok())
        .unwrap_or(20_000);
    let material = Material::load("idaho-basalt").expect("built-in material");
    let shape = Shape::Rectangle {
        width_m: 0.052,
        height_m: 0.104,
    };
    let cache = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("bench-ucs-specimen.json");
    let specimen = Specimen::load(&cache).unwrap_or_else(|_| {
        let mut params = GenerationParams::new(shape, 1);
        params.threads = 2;
        let t = Instant::now();
        let s = Specimen::generate(&material, &params).expect("generation");
        println!(
            "generated {} disks in {:.2} s",
            s.len(),
            t.elapsed().as_secs_f64()
        );
        s.save(&cache).expect("cache specimen");
        s
    });
    let mut states = Vec::new();
    for threads in [1, 2] {
        let config = SimConfig {
            threads,
            ..SimConfig::default()
        };
        let mut sim = specimen.simulation(&material, vec![], config).expect("sim");
        let (kn, ks) = (material.kn(), material.ks());
        let y_lo = -0.104 - 1e-3;
        let mut bottom = Wall::new(
            "bottom",
            Vec2::new(-0.03, y_lo + 1e-3 - 0.5e-3),
            Vec2::new(0.08, y_lo + 1e-3 - 0.5e-3),
            kn,
            ks,
            0.0,
        );
        let mut top = Wall::new(
            "top",
            Vec2::new(0.08, 0.5e-3),
            Vec2::new(-0.03, 0.5e-3),
            kn,
            ks,
            0.0,
        );
        bottom.velocity = Vec2::new(0.0, 0.05);
        top.velocity = Vec2::new(0.0, -0.05);
        sim.add_wall(bottom).expect("wall");
        sim.add_wall(top).expect("wall");
        let t = Instant::now();
        for _ in 0..steps {
            sim.step().expect("stable run");
        }
        let secs = t.elapsed().as_secs_f64();
        let n = sim.particles.len() as f64;
        println!(
            "threads {threads}: {} disks, {steps} steps, {:.2} s, {:.2e} particle-steps/s, {} contacts, {} bonds broken",
            sim.particles.len(),
            secs,
            n * steps as f64 / secs,
            sim.contacts().len(),
            sim.breaks.len()
        );
        let bits: Vec<u64> = sim
            .particles
            .pos
            .iter()
            .chain(&sim.particles.vel)
            .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
            .collect();
        states.push((bits, sim.ledger));
    }
    println!(
        "1 vs 2 threads bit-identical: {}; state hash {:016x}",
        if states[0] == states[1] { "yes" } else { "NO" },
        fnv1a(&states[0].0)
    );
}

/// FNV-1a over the state's bits: a fingerprint of the trajectory, not a cryptographic hash.
fn fnv1a(bits: &[u64]) -> u64 {
    bits.iter()
        .flat_map(|b| b.to_le_bytes())
        .fold(0xcbf2_9ce4_8422_2325, |h, byte| {
            (h ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3)
        })
}
