use rockcut::Material;
use rockcut::math::Vec2;
use rockcut::wall::Wall;
use rockcut::SimConfig;
use rockcut::specimen::{GenerationParams, Shape, Specimen};
#[test]
fn dbg() {
    let material = Material::load("idaho-basalt").unwrap();
    let shape = Shape::Rectangle { width_m: 0.012, height_m: 0.024 };
    let specimen = Specimen::generate(&material, &GenerationParams::new(shape, 1)).unwrap();
    let config = SimConfig { safety_factor: 0.25, ..SimConfig::default() };
    let mut sim = specimen.simulation(&material, vec![], config).unwrap();
    let p = &sim.particles;
    let mut lo = Vec2::repeat(f64::INFINITY);
    let mut hi = Vec2::repeat(f64::NEG_INFINITY);
    for (c, r) in p.pos.iter().zip(&p.radius) { lo = lo.inf(&(c - Vec2::repeat(*r))); hi = hi.sup(&(c + Vec2::repeat(*r))); }
    let ov = 0.006;
    let (x0, x1) = (lo.x - ov, hi.x + ov);
    let (kn, ks) = (material.kn(), material.ks());
    let b = sim.add_wall(Wall::new("b", Vec2::new(x0, lo.y), Vec2::new(x1, lo.y), kn, ks, 0.0)).unwrap();
    let t = sim.add_wall(Wall::new("t", Vec2::new(x1, hi.y), Vec2::new(x0, hi.y), kn, ks, 0.0)).unwrap();
    sim.refresh_contacts();
    sim.recompute_timestep();
    let mut prev_err = 0.0;
    let mut nb = 0;
    for s in 0..30000u64 {
        let ramp = ((s + 1) as f64 / 1000.0).min(1.0);
        sim.walls[b].velocity = Vec2::new(0.0, 0.05 * ramp);
        sim.walls[t].velocity = Vec2::new(0.0, -0.05 * ramp);
        let bb = sim.ledger.bond_break;
        let fr = sim.ledger.friction;
        sim.step().unwrap();
        let l = sim.ledger;
        let err = l.balance_error();
        if sim.breaks.len() > nb || (s > 0 && (err - prev_err).abs() > 1e-4) {
            println!("step {s} breaks {} (+{}) d_err {:.3e} err {:.3e} input {:.3e} d_bb {:.3e} d_fr {:.3e} kin {:.3e} mode {:?}", sim.breaks.len(), sim.breaks.len()-nb, err - prev_err, err, l.input(), l.bond_break - bb, l.friction - fr, l.kinetic, sim.breaks.last().map(|b| b.mode));
            nb = sim.breaks.len();
            if nb > 12 { break; }
        }
        prev_err = err;
    }
}
