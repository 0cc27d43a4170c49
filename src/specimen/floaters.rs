//! Floaters: particles with too few contacts to be held once the packing is bonded. PFC's
//! material genesis (Potyondy & Cundall 2004) grows a floater in place, with its neighbours held,
//! until it has three contacts carrying small forces, rather than deleting it. Here the end of
//! that growth is found directly: the smallest disk, at least the floater's size, that touches
//! three neighbours without overlapping any and still covers the floater's centre (so it stays
//! in its own void). It touches at zero overlap, so it adds no force and the packing's stress is
//! kept.

use crate::dem::math::{Real, Vec2};
use crate::dem::sim::Simulation;
use crate::dem::wall::Wall;

/// A floater has fewer contacts than this, walls included (PFC's `n_f` in 2D).
pub(super) const CONTACTS_HELD: u32 = 3;

/// A particle needs this many particle neighbours to be held by its bonds alone: one bond
/// leaves a rolling mode that stores no energy.
pub(super) const BONDS_HELD: u32 = 2;

/// A floater grows at most to this factor of its radius; one that cannot be held within it is
/// left as it is (and removed if it has fewer than `BONDS_HELD` neighbours).
pub(super) const MAX_GROWTH: Real = 1.5;

/// Numbers of neighbours within `gap_m` of every particle: particles only, and walls included.
pub(super) fn neighbours_within(sim: &Simulation, gap_m: Real) -> (Vec<u32>, Vec<u32>) {
    let p = &sim.particles;
    let mut particles = vec![0u32; p.len()];
    for c in sim.contacts() {
        let (i, j) = (c.i as usize, c.j as usize);
        if p.radius[i] + p.radius[j] - (p.pos[j] - p.pos[i]).norm() > -gap_m {
            particles[i] += 1;
            particles[j] += 1;
        }
    }
    (particles, sim.coordination_within(gap_m))
}

/// Grows, one after another in index order, the particles with fewer than `CONTACTS_HELD`
/// neighbours within `gap_m` or fewer than `BONDS_HELD` particle neighbours. A grown floater
/// is a neighbour like any other for the ones after it; no growth overlaps anything, so no
/// particle loses a contact.
pub(super) fn grow_floaters(sim: &mut Simulation, gap_m: Real) {
    let (particles, total) = neighbours_within(sim, gap_m);
    let floaters: Vec<usize> = (0..sim.particles.len())
        .filter(|&k| total[k] < CONTACTS_HELD || particles[k] < BONDS_HELD)
        .collect();
    let reach = 2.0 * MAX_GROWTH * sim.particles.radius.iter().cloned().fold(0.0, Real::max);
    let mut by_x: Vec<usize> = (0..sim.particles.len()).collect();
    by_x.sort_by(|&a, &b| sim.particles.pos[a].x.total_cmp(&sim.particles.pos[b].x));
    for k in floaters {
        let (c, r) = (sim.particles.pos[k], sim.particles.radius[k]);
        // Every disk the grown floater could reach (its centre stays inside it).
        let lo = by_x.partition_point(|&j| sim.particles.pos[j].x < c.x - 2.0 * reach);
        let hi = by_x.partition_point(|&j| sim.particles.pos[j].x <= c.x + 2.0 * reach);
        let near: Vec<(Vec2, Real)> = by_x[lo..hi]
            .iter()
            .filter(|&&j| j != k)
            .map(|&j| (sim.particles.pos[j] - c, sim.particles.radius[j]))
            .filter(|&(d, rj)| d.norm() - rj < 2.0 * MAX_GROWTH * r)
            .collect();
        // A floater no disk can hold stays as it is (and goes if it has fewer than two
        // neighbours).
        if let Some((centre, radius)) = smallest_holding_disk(&near, &sim.walls, c, r) {
            sim.particles.pos[k] = c + centre;
            sim.particles.radius[k] = radius;
        }
    }
}

/// The smallest disk of radius in `[r, MAX_GROWTH r]` that touches three of the disks `near`
/// (centres relative to the floater's `origin`), overlaps none of them nor a wall, and covers
/// the floater's centre: its centre relative to `origin`, and its radius.
fn smallest_holding_disk(
    near: &[(Vec2, Real)],
    walls: &[Wall],
    origin: Vec2,
    r: Real,
) -> Option<(Vec2, Real)> {
    // Overlaps up to this are round-off of a tangency.
    let tolerance = 1e-9 * r;
    let fits = |centre: Vec2, radius: Real| {
        radius >= r - tolerance
            && radius <= MAX_GROWTH * r
            && centre.norm() < radius
            && near
                .iter()
                .all(|&(d, rj)| (d - centre).norm() - rj - radius >= -tolerance)
            && walls
                .iter()
                .all(|w| w.distance(origin + centre) - radius >= -tolerance)
    };
    let mut best: Option<(Vec2, Real)> = None;
    for a in 0..near.len() {
        for b in a + 1..near.len() {
            for d in b + 1..near.len() {
                for (centre, radius) in tangent_disks(near[a], near[b], near[d]) {
                    if best.is_none_or(|(_, rb)| radius < rb) && fits(centre, radius) {
                        best = Some((centre, radius));
                    }
                }
            }
        }
    }
    best.map(|(centre, radius)| (centre, radius.max(r)))
}

/// The disks that touch three disks from outside (Apollonius' problem, external tangency): up
/// to two, as (centre, radius) with a positive radius.
fn tangent_disks(a: (Vec2, Real), b: (Vec2, Real), c: (Vec2, Real)) -> Vec<(Vec2, Real)> {
    // |x − p_k|² = (ρ + r_k)² for k = a, b, c. The differences against `a` are linear in x and
    // ρ: x = x0 + ρ q; then `a`'s own equation is a quadratic in ρ.
    let ((pa, ra), (pb, rb), (pc, rc)) = (a, b, c);
    let row = |p: Vec2, rk: Real| {
        let u = p - pa;
        let rhs = 0.5 * (u.norm_squared() - (rk * rk - ra * ra));
        (u, rhs, -(rk - ra))
    };
    let (u1, f1, g1) = row(pb, rb);
    let (u2, f2, g2) = row(pc, rc);
    // u_k · y = f_k + ρ g_k with y = x − p_a.
    let det = u1.x * u2.y - u1.y * u2.x;
    if det.abs() <= 1e-12 * u1.norm_squared().max(u2.norm_squared()) {
        return Vec::new();
    }
    let solve = |s1: Real, s2: Real| {
        Vec2::new((s1 * u2.y - s2 * u1.y) / det, (u1.x * s2 - u2.x * s1) / det)
    };
    let y0 = solve(f1, f2);
    let q = solve(g1, g2);
    // |y0 + ρ q|² = (ρ + r_a)².
    let qa = q.norm_squared() - 1.0;
    let qb = 2.0 * (y0.dot(&q) - ra);
    let qc = y0.norm_squared() - ra * ra;
    let roots: Vec<Real> = if qa.abs() < 1e-12 {
        if qb != 0.0 {
            vec![-qc / qb]
        } else {
            Vec::new()
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            Vec::new()
        } else {
            let s = disc.sqrt();
            vec![(-qb - s) / (2.0 * qa), (-qb + s) / (2.0 * qa)]
        }
    };
    roots
        .into_iter()
        .filter(|&rho| rho > 0.0 && rho.is_finite())
        .map(|rho| (pa + y0 + q * rho, rho))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_disk_between_three_equal_disks() {
        // Three unit disks at the corners of an equilateral triangle of side 2 touch each other;
        // the gap between them holds a disk of radius 2/√3 − 1.
        let s = 3.0_f64.sqrt();
        let disks = [
            (Vec2::new(0.0, 0.0), 1.0),
            (Vec2::new(2.0, 0.0), 1.0),
            (Vec2::new(1.0, s), 1.0),
        ];
        let found = tangent_disks(disks[0], disks[1], disks[2]);
        let inner = found
            .iter()
            .find(|(_, rho)| (rho - (2.0 / s - 1.0)).abs() < 1e-12)
            .expect("the inner tangent disk");
        assert!((inner.0 - Vec2::new(1.0, s / 3.0)).norm() < 1e-12);
        for (centre, rho) in found {
            for (p, rk) in disks {
                assert!(((centre - p).norm() - (rho + rk)).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn a_floater_grows_to_touch_three_neighbours_and_overlaps_none() {
        let s = 3.0_f64.sqrt();
        let near = [
            (Vec2::new(-1.0, -s / 3.0), 1.0),
            (Vec2::new(1.0, -s / 3.0), 1.0),
            (Vec2::new(0.0, 2.0 * s / 3.0), 1.0),
        ];
        let (centre, radius) = smallest_holding_disk(&near, &[], Vec2::zeros(), 0.12).unwrap();
        assert!((radius - (2.0 / s - 1.0)).abs() < 1e-12);
        assert!(centre.norm() < 1e-12);
        // Too small a void for the floater to fit: no disk holds it.
        assert!(smallest_holding_disk(&near, &[], Vec2::zeros(), 0.2).is_none());
    }
}
