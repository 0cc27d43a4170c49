//! The cutting rig driven step by step, as the C ABI and the FMU drive it: it follows the
//! commanded penetration, its state round-trips through bytes bit-identically, it does not
//! depend on the thread count, and it refuses commands it cannot carry out.

use rockcut::rig::CuttingRig;
use rockcut::scene::lcm::LcmParams;

mod common;
use common::{coarse_basalt, coarse_block, coarse_lcm, elastic_phase_s};

fn params(threads: usize) -> LcmParams {
    coarse_lcm(threads)
}

fn rig(threads: usize) -> CuttingRig {
    CuttingRig::new(&coarse_basalt(), coarse_block(), &params(threads)).unwrap()
}

/// The elastic start of pass 1, driven along the exact disc profile and along its samples every
/// `h` seconds joined by straight lines (as an FMU master does), from one segment to 128. The
/// tip paths differ by at most `h²/8 · max|d''|`; the work, an integral of the force along the
/// path, must stay within 0.1 % of the exact profile's at every h, the accuracy a machine
/// model needs from the cutting work. (On this scene it stays within 1–5e-4 but does not
/// shrink further with h: below that the block's contact network answers the paths' tiny
/// differences chaotically. `tests/fmu.rs` holds the FMU to the tolerance derived from the
/// path difference, which shrinks with h, on its scene.)
#[test]
fn sampled_driving_does_not_bias_the_work_before_the_first_break() {
    // Slow enough that the cutter does not break bonds on impact.
    let slow = LcmParams {
        rate_scale: 5.0,
        ..params(1)
    };
    let rig = || CuttingRig::new(&coarse_basalt(), coarse_block(), &slow).unwrap();
    let pass = slow.pass();
    let x = 0.03;
    let t_elastic = elastic_phase_s(rig(), &pass, x);

    let mut exact = rig();
    exact.set_lateral_position(x).unwrap();
    exact
        .advance_along(t_elastic, &|t| pass.depth_at(t))
        .unwrap();
    let reference = exact.outputs();
    assert!(reference.work_j > 0.0, "{reference:?}");

    for divisions in [1, 8, 128] {
        let h = t_elastic / divisions as f64;
        let mut sampled = rig();
        sampled.set_lateral_position(x).unwrap();
        for k in 1..=divisions {
            sampled.advance(h, pass.depth_at(k as f64 * h)).unwrap();
        }
        let out = sampled.outputs();
        assert_eq!(out.broken_bonds, reference.broken_bonds);
        assert!((out.time_s - reference.time_s).abs() < 1e-15);
        let error = (out.work_j - reference.work_j).abs() / reference.work_j;
        println!(
            "h = {h:.3e} s: work {:.6e} J vs {:.6e} J exact (relative {error:.1e}), force \
             {:.6e} N vs {:.6e} N",
            out.work_j, reference.work_j, out.normal_force_n, reference.normal_force_n
        );
        assert!(error < 1e-3, "h = {h:.3e} s: work error {error:.1e}");
    }
}

/// The block starts unstressed: its fixed walls touch the outermost disks without pressing on
/// them (the packing's box, which the disks overlap, would load the block before the cutter
/// does and break bonds along the walls), so with no cutter nothing moves and no bond breaks;
/// the walls still hold a base along the bottom and both sides.
#[test]
fn the_block_starts_at_rest_against_its_walls() {
    let rig = rig(1);
    let anchored = rig.anchored().to_vec();
    let mut sim = rig.into_simulation();
    for _ in 0..2000 {
        sim.step().unwrap();
    }
    assert!(sim.breaks.is_empty(), "{} bonds broke", sim.breaks.len());
    let (strain, kinetic) = (sim.ledger.strain, sim.ledger.kinetic);
    assert!(
        strain.abs() < 1e-9 && kinetic < 1e-9,
        "{strain:e} J, {kinetic:e} J"
    );
    for w in &sim.walls {
        assert!(w.force.norm() < 1e-6, "{}: {} N", w.name, w.force.norm());
    }
    let p = &sim.particles;
    let (width, depth) = (0.08, 0.035);
    // Each wall holds disks spread along it (not a few in one corner): the block bonded at a
    // low stress touches its walls only where its boundary disks carried the packing's load
    // (7 of some 17 along a side of this block), so the test asks for a spread, not a count.
    let reach = 3.0 * p.radius.iter().copied().fold(0.0, f64::max);
    let spread = |along: &dyn Fn(usize) -> f64, near: &dyn Fn(f64, f64) -> bool| {
        let at: Vec<f64> = (0..p.len())
            .filter(|&i| anchored[i] && near(p.pos[i].x, p.pos[i].y))
            .map(along)
            .collect();
        let extent = at.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - at.iter().copied().fold(f64::INFINITY, f64::min);
        (at.len(), extent)
    };
    for (side, length, (count, extent)) in [
        (
            "bottom",
            width,
            spread(&|i| p.pos[i].x, &|_, y| y < -depth + reach),
        ),
        ("left", depth, spread(&|i| p.pos[i].y, &|x, _| x < reach)),
        (
            "right",
            depth,
            spread(&|i| p.pos[i].y, &|x, _| x > width - reach),
        ),
    ] {
        println!("{side}: {count} particles held over {extent:.4} m of {length} m");
        assert!(
            count >= 3 && extent > 0.5 * length,
            "{count} particles held by the {side} wall, over {extent:.4} m of its {length} m"
        );
    }
}

#[test]
fn the_rig_state_round_trips_bit_identically_and_threads_do_not_matter() {
    let pass = params(1).pass();
    let h = pass.duration_s() / 40.0;
    let mut a = rig(1);
    a.set_lateral_position(0.03).unwrap();
    for k in 1..=10 {
        a.advance(h, pass.depth_at(k as f64 * h)).unwrap();
    }
    let saved = a.to_bytes();
    let mut b = CuttingRig::from_bytes(&saved, 2).unwrap();
    for rig in [&mut a, &mut b] {
        for k in 11..=30 {
            rig.advance(h, pass.depth_at(k as f64 * h)).unwrap();
        }
    }
    let (oa, ob) = (a.outputs(), b.outputs());
    assert!(oa.broken_bonds > 0, "the cut broke bonds: {oa:?}");
    assert_eq!(oa, ob);
    let b_as_one_thread = CuttingRig::from_bytes(&b.to_bytes(), 1).unwrap();
    assert!(
        a.to_bytes() == b_as_one_thread.to_bytes(),
        "the whole states agree"
    );

    let mut c = rig(2);
    c.set_lateral_position(0.03).unwrap();
    for k in 1..=30 {
        c.advance(h, pass.depth_at(k as f64 * h)).unwrap();
    }
    assert_eq!(c.outputs(), oa, "2 threads from the start");

    let mut corrupt = saved.clone();
    corrupt.truncate(saved.len() / 2);
    assert!(CuttingRig::from_bytes(&corrupt, 1).is_err());
    assert!(CuttingRig::from_bytes(b"not a state at all", 1).is_err());
}

#[test]
fn the_rig_refuses_what_it_cannot_do() {
    let mut r = rig(1);
    let message = |e: rockcut::Error| e.to_string();
    let e = message(r.advance(1e-4, 0.001).unwrap_err());
    assert!(e.contains("penetration_m"), "{e}");
    let e = message(r.set_lateral_position(0.0).unwrap_err());
    assert!(e.contains("lateral_position_m"), "{e}");
    let e = message(r.set_lateral_position(f64::NAN).unwrap_err());
    assert!(e.contains("lateral_position_m"), "{e}");
    r.set_lateral_position(0.03).unwrap();
    for bad in [f64::NAN, 0.0, -1.0, f64::INFINITY] {
        let e = message(r.advance(bad, 0.0).unwrap_err());
        assert!(e.contains("interval_s"), "{bad}: {e}");
    }
    // In range, but more than 10⁹ steps: refused before a step runs (an FMU's doStep cannot
    // be cancelled).
    let steps = r.outputs().steps;
    let e = message(r.advance(999.0, 0.0).unwrap_err());
    assert!(e.contains("interval_s") && e.contains("steps"), "{e}");
    assert_eq!(r.outputs().steps, steps);
    let e = message(r.advance(1e-4, 0.009).unwrap_err());
    assert!(
        e.contains("penetration_m"),
        "deeper than the flanks reach: {e}"
    );
    r.advance(2e-4, 0.001).unwrap();
    let e = message(r.set_lateral_position(0.05).unwrap_err());
    assert!(e.contains("lift it out first"), "{e}");
    r.advance(2e-4, 0.0).unwrap();
    r.set_lateral_position(0.05).unwrap();
    assert_eq!(r.outputs().passes, 2);
    assert!(r.outputs().stable);
}

/// The block with one loose disk (no bonds) of radius `r` centred at `centre`.
fn block_with_loose_disk(centre: rockcut::math::Vec2, r: f64) -> rockcut::specimen::Specimen {
    let mut block = coarse_block().clone();
    block.positions.push(centre);
    block.radii.push(r);
    block
}

/// Highest particle top of the unchanged block within reach of a tip centred at `x`.
fn rock_top_under(x: f64, tip_width_m: f64) -> f64 {
    let block = coarse_block();
    block
        .positions
        .iter()
        .zip(&block.radii)
        .filter(|(c, r)| (c.x - x).abs() < 0.5 * tip_width_m + **r)
        .map(|(c, r)| c.y + r)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The cutter's faces.
fn cutter_walls(rig: &CuttingRig) -> Vec<&rockcut::wall::Wall> {
    let walls = &rig.simulation().walls;
    walls.iter().filter(|w| w.name == "cutter").collect()
}

/// Height of the cutter's lowest point.
fn tip_y(rig: &CuttingRig) -> f64 {
    cutter_walls(rig)
        .iter()
        .map(|w| w.a.y.min(w.b.y))
        .fold(f64::INFINITY, f64::min)
}

/// Deepest overlap of any particle with the cutter; ≤ 0 is clear.
fn cutter_overlap(rig: &CuttingRig) -> f64 {
    let sim = rig.simulation();
    let p = &sim.particles;
    let cutter = cutter_walls(rig);
    p.pos
        .iter()
        .zip(&p.radius)
        .flat_map(|(c, r)| cutter.iter().map(move |w| r - w.distance(*c)))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// A fragment above the surface does not become the surface the cutter measures from (it once
/// made a second pass stop above the rock and do no work), and a grain lying in the cutter's
/// way lifts it clear rather than being overlapped.
#[test]
fn debris_does_not_move_the_surface_unless_it_is_in_the_cutters_way() {
    use rockcut::math::Vec2;
    let p = params(1);
    let x = 0.04;
    let r = coarse_basalt().radius_max_m;
    let top = rock_top_under(x, p.tip_width_m);

    let above = block_with_loose_disk(Vec2::new(x, top + 3e-3 + r), r);
    let mut rig = CuttingRig::new(&coarse_basalt(), &above, &p).unwrap();
    rig.set_lateral_position(x).unwrap();
    assert_eq!(
        tip_y(&rig),
        top,
        "the tip starts on the rock, not on the fragment above it"
    );
    assert!(cutter_overlap(&rig) <= 0.0);

    let lying = block_with_loose_disk(Vec2::new(x, top + 0.9 * r), r);
    let mut rig = CuttingRig::new(&coarse_basalt(), &lying, &p).unwrap();
    rig.set_lateral_position(x).unwrap();
    let tip = tip_y(&rig);
    assert!(
        cutter_overlap(&rig) <= 1e-12 * r,
        "the cutter overlaps a grain"
    );
    assert!(
        tip >= top + 1.9 * r - 1e-9 && tip < top + 2.0 * r,
        "tip {tip} m for a grain of radius {r} m lying on the rock top {top} m"
    );
}

/// A cutter with rounded edges is one convex body of a flat, two 8-facet arcs and two flanks.
/// Placed, its flat sits on the rock top; driven, the flat goes the commanded depth below it.
#[test]
fn a_rounded_cutter_is_one_body_whose_flat_follows_the_commanded_depth() {
    let p = LcmParams {
        edge_radius_m: 0.002,
        ..params(1)
    };
    let x = 0.04;
    let top = rock_top_under(x, p.tip_width_m);
    let mut rig = CuttingRig::new(&coarse_basalt(), coarse_block(), &p).unwrap();
    rig.set_lateral_position(x).unwrap();
    let faces = cutter_walls(&rig);
    assert_eq!(faces.len(), 19);
    let body = faces[0].convex_body;
    assert!(body.is_some() && faces.iter().all(|w| w.convex_body == body));
    // The flat: the one face lying at the lowest height, 8.4 − 2 · 2 tan 35° = 5.60 mm long.
    let flat = faces[9];
    assert_eq!((flat.a.y, flat.b.y), (tip_y(&rig), tip_y(&rig)));
    let flat_length = 0.0084 - 4e-3 * 35f64.to_radians().tan();
    assert!(((flat.b.x - flat.a.x) - flat_length).abs() < 1e-12);
    assert!(tip_y(&rig) >= top && cutter_overlap(&rig) <= 1e-12 * p.tip_width_m);
    let surface = tip_y(&rig);
    // The clock lands within half a step of the end and the segment continues past it, so
    // the depth is within a step's travel (1 µm at 10 m/s) of 1 mm; a facet point taken for
    // the tip would be 0.1–1.2 mm off.
    rig.advance(1e-4, 0.001).unwrap();
    let depth = surface - tip_y(&rig);
    assert!((depth - 0.001).abs() < 2e-6, "{depth}");
    // The saved rig keeps the body.
    let restored = CuttingRig::from_bytes(&rig.to_bytes(), 1).unwrap();
    assert!(
        cutter_walls(&restored)
            .iter()
            .all(|w| w.convex_body == body)
    );
}

/// A pass of more than 10⁹ steps is refused as one call, but runs in pieces (the checkpointed
/// path of `rockcut cut`, which can be stopped and resumed).
#[test]
fn a_pass_longer_than_the_step_budget_runs_only_in_pieces() {
    use rockcut::scene::cutter::{Pass, Profile};
    let mut r = rig(1);
    // A 10 m disc at 0.1 mm/s: a 0.57 m chord in about 5,700 s, over 10⁹ steps of this block.
    let crawl = Pass {
        profile: Profile::Disc {
            cutter_radius_m: 10.0,
            translational_speed_m_per_s: 1e-4,
        },
        rate_scale: 1.0,
        ..params(1).pass()
    };
    let before = r.outputs().steps;
    let e = r
        .run_pass(0.03, &crawl, &mut |_| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("pass's duration") && e.contains("steps"), "{e}");
    assert_eq!(r.outputs().steps, before, "the refused pass ran nothing");
    assert!(!r.has_cutter(), "nor placed the cutter");
    r.set_lateral_position(0.03).unwrap();
    assert!(!r.continue_pass(&crawl, 10, &mut |_| {}).unwrap());
    assert_eq!(r.outputs().steps, before + 10);
}
