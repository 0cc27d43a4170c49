//! Determinism: specimens depend only on material, shape and seed; runs are bit-identical for
//! any thread count; a saved state resumes bit-identically; corrupt states are rejected.
//!
//! Parallel work is split in fixed chunks of 1024 items, so the specimen here has more than
//! 1024 particles (and contacts): with two threads both chunks really run on different threads.

use rockcut::energy::EnergyLedger;
use rockcut::math::Vec2;
use rockcut::scene::ucs::{UcsParams, run_ucs};
use rockcut::specimen::{GenerationParams, Shape, Specimen};
use rockcut::wall::Wall;
use rockcut::{Error, Material, SimConfig, Simulation};
use std::sync::OnceLock;
use std::time::Instant;

const SHAPE: Shape = Shape::Rectangle {
    width_m: 0.026,
    height_m: 0.026,
};

fn material() -> Material {
    Material::load("idaho-basalt").unwrap()
}

/// The seed-1 specimen, generated once with one thread.
fn specimen() -> &'static Specimen {
    static SPECIMEN: OnceLock<Specimen> = OnceLock::new();
    SPECIMEN.get_or_init(|| {
        let t = Instant::now();
        let s = Specimen::generate(&material(), &GenerationParams::new(SHAPE, 1)).unwrap();
        println!(
            "generated {} particles, {} bonds in {:.2?}",
            s.len(),
            s.bonds.len(),
            t.elapsed()
        );
        assert!(s.len() > 1024, "the specimen must span two particle chunks");
        s
    })
}

fn ledger_bits(l: &EnergyLedger) -> [u64; 7] {
    [
        l.initial,
        l.boundary_work,
        l.strain,
        l.kinetic,
        l.damping,
        l.friction,
        l.bond_break,
    ]
    .map(f64::to_bits)
}

fn vec_bits(v: &[Vec2]) -> Vec<(u64, u64)> {
    v.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect()
}

fn scalar_bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Every particle, ledger, break and contact bit of two simulations is the same.
fn assert_bit_identical(a: &Simulation, b: &Simulation) {
    assert_eq!(a.step_count(), b.step_count());
    assert_eq!(a.time_s().to_bits(), b.time_s().to_bits());
    assert_eq!(a.dt().to_bits(), b.dt().to_bits());
    let (p, q) = (&a.particles, &b.particles);
    assert!(vec_bits(&p.pos) == vec_bits(&q.pos), "positions differ");
    assert!(vec_bits(&p.vel) == vec_bits(&q.vel), "velocities differ");
    assert!(scalar_bits(&p.spin) == scalar_bits(&q.spin), "spins differ");
    assert!(
        scalar_bits(&p.angle) == scalar_bits(&q.angle),
        "angles differ"
    );
    assert_eq!(
        ledger_bits(&a.ledger),
        ledger_bits(&b.ledger),
        "ledgers differ"
    );
    assert_eq!(a.breaks, b.breaks, "bond breaks differ");
    assert_eq!(a.contacts(), b.contacts(), "contacts differ");
    assert_eq!(a.walls, b.walls, "walls differ");
}

#[test]
fn specimen_depends_only_on_material_shape_and_seed() {
    let m = material();
    let reference = specimen();
    let again = Specimen::generate(&m, &GenerationParams::new(SHAPE, 1)).unwrap();
    assert_eq!(&again, reference, "same seed, same thread count");
    let two_threads = Specimen::generate(
        &m,
        &GenerationParams {
            threads: 2,
            ..GenerationParams::new(SHAPE, 1)
        },
    )
    .unwrap();
    assert_eq!(&two_threads, reference, "1 vs 2 threads");
    // Exact: equal as structs, and as files (floats round-trip).
    assert!(scalar_bits(&two_threads.radii) == scalar_bits(&reference.radii));
    assert!(vec_bits(&two_threads.positions) == vec_bits(&reference.positions));

    let other = Specimen::generate(&m, &GenerationParams::new(SHAPE, 2)).unwrap();
    println!(
        "seed 1: {} particles, porosity {:.5}; seed 2: {} particles, porosity {:.5}",
        reference.len(),
        reference.porosity,
        other.len(),
        other.porosity
    );
    assert_ne!(
        &other, reference,
        "a different seed must give a different specimen"
    );
    assert!(other.positions != reference.positions);
}

#[test]
fn ucs_run_is_bit_identical_for_one_and_two_threads() {
    let m = material();
    let run = |threads: usize| {
        let params = UcsParams {
            // Fast and dynamic on purpose: determinism, not rock properties, is under test.
            platen_speed_m_per_s: 0.25,
            ramp_steps: 500,
            sim: SimConfig {
                threads,
                ..SimConfig::default()
            },
            ..UcsParams::default()
        };
        let t = Instant::now();
        let (result, sim) = run_ucs(&m, specimen(), &params, &mut |_| {}).unwrap();
        println!(
            "threads {threads}: {} steps in {:.2?}, σc {:.3} MPa, {} bonds broken",
            result.run.steps,
            t.elapsed(),
            result.peak_stress_pa / 1e6,
            sim.breaks.len()
        );
        (result, sim)
    };
    let (r1, s1) = run(1);
    let (r2, s2) = run(2);
    assert!(!s1.breaks.is_empty());
    assert_bit_identical(&s1, &s2);
    // Debug prints floats exactly (shortest round-trip form), NaN included.
    assert_eq!(format!("{r1:?}"), format!("{r2:?}"), "UCS results differ");
}

/// The specimen between two platens closing at 0.3 m/s each, undamped enough to be lively.
fn compression(threads: usize) -> Simulation {
    let m = material();
    let s = specimen();
    let config = SimConfig {
        threads,
        ..SimConfig::default()
    };
    let mut sim = s.simulation(&m, vec![], config).unwrap();
    let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
    for (c, r) in sim.particles.pos.iter().zip(&sim.particles.radius) {
        lo = lo.inf(&(c - Vec2::repeat(*r)));
        hi = hi.sup(&(c + Vec2::repeat(*r)));
    }
    let (x0, x1) = (lo.x - 0.01, hi.x + 0.01);
    let (kn, ks) = (m.kn(), m.ks());
    let bottom = Wall::new(
        "bottom",
        Vec2::new(x0, lo.y),
        Vec2::new(x1, lo.y),
        kn,
        ks,
        0.0,
    );
    let top = Wall::new("top", Vec2::new(x1, hi.y), Vec2::new(x0, hi.y), kn, ks, 0.0);
    let b = sim.add_wall(bottom).unwrap();
    let t = sim.add_wall(top).unwrap();
    sim.walls[b].velocity = Vec2::new(0.0, 0.3);
    sim.walls[t].velocity = Vec2::new(0.0, -0.3);
    sim.refresh_contacts();
    sim.recompute_timestep();
    sim
}

fn run_steps(sim: &mut Simulation, n: usize) {
    for _ in 0..n {
        sim.step().unwrap();
    }
}

#[test]
fn saved_state_resumes_bit_identically() {
    let mut original = compression(1);
    run_steps(&mut original, 2500);
    let bytes = original.to_bytes();
    let breaks_at_save = original.breaks.len();
    let mut restored = Simulation::from_bytes(&bytes, 2).unwrap();
    assert_eq!(restored.config.threads, 2);
    assert_bit_identical(&original, &restored);

    let t = Instant::now();
    run_steps(&mut original, 1500);
    run_steps(&mut restored, 1500);
    println!(
        "state {} bytes; {} particles; breaks {} at the save, {} after 1,500 more steps \
         (both runs in {:.2?})",
        bytes.len(),
        original.particles.len(),
        breaks_at_save,
        original.breaks.len(),
        t.elapsed()
    );
    assert!(
        original.breaks.len() > breaks_at_save,
        "bonds should break after the restart, so that break handling is resumed too"
    );
    assert_bit_identical(&original, &restored);
    // The whole serialized state agrees as well, once the (result-neutral) thread count does.
    restored.config.threads = original.config.threads;
    assert!(original.to_bytes() == restored.to_bytes(), "states differ");
}

fn expect_parse_error(bytes: &[u8], what: &str) {
    match Simulation::from_bytes(bytes, 1) {
        Err(Error::Parse { .. }) => {}
        Err(other) => panic!("{what}: expected Error::Parse, got {other:?} ({other})"),
        Ok(_) => panic!("{what}: accepted as a simulation state"),
    }
}

#[test]
fn corrupt_states_are_parse_errors() {
    // A small state (no specimen needed): a few bonded disks and a wall.
    let m = material();
    let r = 0.4e-3;
    let pos: Vec<Vec2> = (0..6).map(|k| Vec2::new(k as f64 * 2.0 * r, r)).collect();
    let bonds: Vec<(u32, u32)> = (0..5).map(|k| (k, k + 1)).collect();
    let wall = Wall::new(
        "floor",
        Vec2::new(-1e-3, 0.0),
        Vec2::new(6e-3, 0.0),
        m.kn(),
        m.ks(),
        0.5,
    );
    let mut sim = Simulation::new(
        &m,
        pos,
        vec![r; 6],
        &bonds,
        vec![wall],
        SimConfig::default(),
    )
    .unwrap();
    sim.particles.vel[0] = Vec2::new(0.0, -0.01);
    run_steps(&mut sim, 100);
    let good = sim.to_bytes();
    assert!(Simulation::from_bytes(&good, 1).is_ok());

    expect_parse_error(&[], "empty");
    let mut x: u64 = 12345;
    let garbage: Vec<u8> = (0..4096)
        .map(|_| {
            x = x
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (x >> 56) as u8
        })
        .collect();
    expect_parse_error(&garbage, "random bytes");
    let mut headed = good[..12].to_vec();
    headed.extend_from_slice(&garbage);
    expect_parse_error(&headed, "valid header, random body");
    let zeros = [good[..12].to_vec(), vec![0u8; 64]].concat();
    expect_parse_error(&zeros, "valid header, zero body");

    let mut wrong_magic = good.clone();
    wrong_magic[0] ^= 0xff;
    expect_parse_error(&wrong_magic, "wrong magic");
    let mut wrong_version = good.clone();
    wrong_version[8] = wrong_version[8].wrapping_add(1);
    expect_parse_error(&wrong_version, "wrong version");

    let mut cuts: Vec<usize> = vec![1, 7, 8, 11, 12, 13, 20, good.len() / 2, good.len() - 1];
    cuts.extend((1..64).map(|k| k * (good.len() - 1) / 64));
    for cut in cuts {
        expect_parse_error(
            &good[..cut],
            &format!("truncated to {cut} of {} bytes", good.len()),
        );
    }
    println!(
        "state of {} bytes; garbage, wrong magic/version and 72 truncations rejected",
        good.len()
    );
}
