//! Scenes: builders that create only what a test needs (specimen, platens, tools) and run it to
//! the numbers it exists for.

pub mod bts;
pub mod toughness;
pub mod ucs;

use crate::material::Material;
use crate::math::{Real, Vec2};
use crate::sim::Simulation;
use crate::wall::Wall;

/// Adds a frictionless platen below and one above the specimen, touching its extreme particles,
/// each `overhang` wider than the specimen on both sides. Returns (bottom, top) wall indices.
pub(crate) fn add_platens(
    sim: &mut Simulation,
    material: &Material,
    overhang: Real,
) -> crate::Result<(usize, usize)> {
    let p = &sim.particles;
    let mut lo = Vec2::repeat(Real::INFINITY);
    let mut hi = Vec2::repeat(Real::NEG_INFINITY);
    for (c, r) in p.pos.iter().zip(&p.radius) {
        lo = lo.inf(&(c - Vec2::repeat(*r)));
        hi = hi.sup(&(c + Vec2::repeat(*r)));
    }
    let (x0, x1) = (lo.x - overhang, hi.x + overhang);
    let (kn, ks) = (material.kn(), material.ks());
    let bottom = sim.add_wall(Wall::new(
        "bottom platen",
        Vec2::new(x0, lo.y),
        Vec2::new(x1, lo.y),
        kn,
        ks,
        0.0,
    ))?;
    let top = sim.add_wall(Wall::new(
        "top platen",
        Vec2::new(x1, hi.y),
        Vec2::new(x0, hi.y),
        kn,
        ks,
        0.0,
    ))?;
    Ok((bottom, top))
}

/// Sets the platens to close at `speed` each (m/s), ramped up linearly over the first
/// `ramp_steps` steps so the specimen is not shocked.
pub(crate) fn drive_platens(
    sim: &mut Simulation,
    platens: (usize, usize),
    speed: Real,
    ramp_steps: u64,
) {
    let ramp = ((sim.step_count() + 1) as Real / ramp_steps.max(1) as Real).min(1.0);
    sim.walls[platens.0].velocity = Vec2::new(0.0, speed * ramp);
    sim.walls[platens.1].velocity = Vec2::new(0.0, -speed * ramp);
}

/// Vertical gap between the two platens (m).
pub(crate) fn platen_gap(sim: &Simulation, platens: (usize, usize)) -> Real {
    sim.walls[platens.1].a.y - sim.walls[platens.0].a.y
}

/// Mean vertical force of the two platens on the specimen (N per m depth).
pub(crate) fn platen_force(sim: &Simulation, platens: (usize, usize)) -> Real {
    0.5 * (sim.walls[platens.0].force.y.abs() + sim.walls[platens.1].force.y.abs())
}

/// Least-squares slope of y against x.
pub(crate) fn slope(points: &[(Real, Real)]) -> Option<Real> {
    let n = points.len() as Real;
    if points.len() < 2 {
        return None;
    }
    let mx = points.iter().map(|p| p.0).sum::<Real>() / n;
    let my = points.iter().map(|p| p.1).sum::<Real>() / n;
    let sxx: Real = points.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: Real = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// True once the load has fallen below `fraction` of its peak after at least `min_broken`
/// bonds have broken (about one crack across the specimen), so that local crushing at the
/// first platen contacts is not taken for the peak.
pub(crate) fn failing(
    sim: &Simulation,
    peak: Real,
    load: Real,
    fraction: Real,
    min_broken: usize,
) -> bool {
    peak > 0.0 && load < fraction * peak && sim.breaks.len() >= min_broken.max(10)
}
