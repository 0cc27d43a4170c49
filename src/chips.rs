//! Chips: bonded clusters that no longer connect to the fixed base, found by union–find over
//! the intact bonds. Single loose particles are crushed fines, counted apart.

use crate::error::{Result, check_range};
use crate::math::{Real, Vec2};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A detached bonded cluster.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Chip {
    /// Its particles, in increasing index order.
    pub particles: Vec<u32>,
    /// Area of its disks (m² per m depth).
    pub area_m2: Real,
    /// Area-weighted centre (m).
    pub centroid: Vec2,
}

/// Which chip is the main chip between two grooves: the largest chip whose centroid lies
/// between the outermost passes, with at least `min_particles` particles and an area of at
/// least `min_ridge_fraction · p · s` — a share of the ridge's cross-section between grooves
/// of depth p at spacing s, so that a fragment spalled off a groove's rim does not count.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MainChipRule {
    pub min_particles: usize,
    pub min_ridge_fraction: Real,
}

impl MainChipRule {
    pub fn validate(&self) -> Result<()> {
        check_range(
            "main_chip_min_ridge_fraction",
            self.min_ridge_fraction,
            0.0,
            1.0,
            "0 to 1",
        )
    }

    /// The main chip among `chips` (largest first) for passes spanning `pass_x_m` at design
    /// penetration `penetration_m`, if one formed.
    pub fn find<'a>(
        &self,
        chips: &'a [Chip],
        pass_x_m: impl Iterator<Item = Real> + Clone,
        penetration_m: Real,
    ) -> Option<&'a Chip> {
        let lo = pass_x_m.clone().fold(Real::INFINITY, Real::min);
        let hi = pass_x_m.fold(Real::NEG_INFINITY, Real::max);
        let min_area = self.min_ridge_fraction * penetration_m * (hi - lo);
        chips.iter().find(|c| {
            c.particles.len() >= self.min_particles
                && c.area_m2 >= min_area
                && c.centroid.x > lo
                && c.centroid.x < hi
        })
    }
}

/// Everything that came loose.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Debris {
    /// Largest first.
    pub chips: Vec<Chip>,
    pub fines: usize,
    pub fines_area_m2: Real,
}

impl Debris {
    /// Area of all chips, fines excluded (m²).
    pub fn chip_area_m2(&self) -> Real {
        // A fold from +0: an empty sum of floats is −0.
        self.chips.iter().fold(0.0, |a, c| a + c.area_m2)
    }
}

/// Disjoint sets with union by size and path halving.
struct DisjointSets {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl DisjointSets {
    fn new(n: usize) -> Self {
        DisjointSets {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
        }
    }

    fn find(&mut self, mut a: u32) -> u32 {
        while self.parent[a as usize] != a {
            let grand = self.parent[self.parent[a as usize] as usize];
            self.parent[a as usize] = grand;
            a = grand;
        }
        a
    }

    fn union(&mut self, a: u32, b: u32) {
        let (mut ra, mut rb) = (self.find(a), self.find(b));
        if ra == rb {
            return;
        }
        if self.size[ra as usize] < self.size[rb as usize] {
            std::mem::swap(&mut ra, &mut rb);
        }
        self.parent[rb as usize] = ra;
        self.size[ra as usize] += self.size[rb as usize];
    }
}

/// Whether each particle is joined by `intact_bonds` to an `anchored` one (still part of the
/// block rather than debris).
pub fn attached_particles(
    n: usize,
    intact_bonds: impl Iterator<Item = (u32, u32)>,
    anchored: &[bool],
) -> Vec<bool> {
    let (mut sets, root_anchored) = bonded_clusters(n, intact_bonds, anchored);
    (0..n as u32)
        .map(|k| root_anchored[sets.find(k) as usize])
        .collect()
}

/// The clusters `intact_bonds` join, and for each cluster root whether it holds an
/// `anchored` particle.
fn bonded_clusters(
    n: usize,
    intact_bonds: impl Iterator<Item = (u32, u32)>,
    anchored: &[bool],
) -> (DisjointSets, Vec<bool>) {
    let mut sets = DisjointSets::new(n);
    for (i, j) in intact_bonds {
        sets.union(i, j);
    }
    let mut root_anchored = vec![false; n];
    for (k, _) in anchored.iter().enumerate().filter(|(_, a)| **a) {
        let r = sets.find(k as u32);
        root_anchored[r as usize] = true;
    }
    (sets, root_anchored)
}

/// Clusters of particles joined by `intact_bonds` that contain no `anchored` particle (the
/// particles held by the fixed base). Deterministic: chips are ordered by area, then by their
/// first particle.
pub fn find_debris(
    positions: &[Vec2],
    radii: &[Real],
    intact_bonds: impl Iterator<Item = (u32, u32)>,
    anchored: &[bool],
) -> Debris {
    let n = positions.len();
    let (mut sets, root_anchored) = bonded_clusters(n, intact_bonds, anchored);
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); n];
    for k in 0..n as u32 {
        let r = sets.find(k);
        if !root_anchored[r as usize] {
            members[r as usize].push(k);
        }
    }
    let area = |k: u32| PI * radii[k as usize] * radii[k as usize];
    let mut debris = Debris {
        chips: Vec::new(),
        fines: 0,
        fines_area_m2: 0.0,
    };
    for group in members.into_iter().filter(|g| !g.is_empty()) {
        if group.len() == 1 {
            debris.fines += 1;
            debris.fines_area_m2 += area(group[0]);
            continue;
        }
        let area_m2: Real = group.iter().map(|&k| area(k)).sum();
        let centroid = group.iter().fold(Vec2::zeros(), |acc, &k| {
            acc + positions[k as usize] * area(k)
        }) / area_m2;
        debris.chips.push(Chip {
            particles: group,
            area_m2,
            centroid,
        });
    }
    debris.chips.sort_by(|a, b| {
        b.area_m2
            .total_cmp(&a.area_m2)
            .then(a.particles[0].cmp(&b.particles[0]))
    });
    debris
}

/// Particles that have lost more than `fraction` of their bonds: the crushed zone under a
/// cutter and the faces of cracks. A chip criterion that ignores bonds touching them treats a
/// slab held only through crushed material as detached (`docs/reproduction.md`).
pub fn damaged_particles(
    particles: usize,
    intact_bonds: &[(u32, u32)],
    broken_bonds: impl Iterator<Item = (u32, u32)>,
    fraction: Real,
) -> Vec<bool> {
    let (mut intact, mut broken) = (vec![0u32; particles], vec![0u32; particles]);
    for &(i, j) in intact_bonds {
        intact[i as usize] += 1;
        intact[j as usize] += 1;
    }
    for (i, j) in broken_bonds {
        broken[i as usize] += 1;
        broken[j as usize] += 1;
    }
    intact
        .iter()
        .zip(&broken)
        .map(|(&a, &b)| a + b > 0 && b as Real > fraction * (a + b) as Real)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detached_attached_and_loose_clusters() {
        // 0–1–2 anchored through 0; 3–4–5 detached (a chip); 6 alone (a fine); 7–8 detached.
        let positions: Vec<Vec2> = (0..9).map(|k| Vec2::new(k as f64, 0.0)).collect();
        let radii = vec![1.0; 9];
        let bonds = [(0, 1), (1, 2), (3, 4), (4, 5), (7, 8)];
        let mut anchored = vec![false; 9];
        anchored[0] = true;
        let d = find_debris(&positions, &radii, bonds.iter().copied(), &anchored);
        assert_eq!(d.chips.len(), 2);
        assert_eq!(d.chips[0].particles, vec![3, 4, 5]);
        assert_eq!(d.chips[1].particles, vec![7, 8]);
        assert!((d.chips[0].area_m2 - 3.0 * PI).abs() < 1e-12);
        assert!((d.chips[0].centroid - Vec2::new(4.0, 0.0)).norm() < 1e-12);
        assert_eq!(d.fines, 1);
        assert!((d.fines_area_m2 - PI).abs() < 1e-12);
        assert!((d.chip_area_m2() - 5.0 * PI).abs() < 1e-12);
    }

    #[test]
    fn the_main_chip_lies_between_the_passes_and_is_a_share_of_the_ridge() {
        let chip = |n: usize, area_m2: Real, x: Real| Chip {
            particles: (0..n as u32).collect(),
            area_m2,
            centroid: Vec2::new(x, 0.0),
        };
        let rule = MainChipRule {
            min_particles: 10,
            min_ridge_fraction: 0.1,
        };
        // Passes at 0.08 and 0.12 m, p = 4 mm: the ridge is 1.6e-4 m², the smallest main chip
        // 1.6e-5 m².
        let passes = [0.08, 0.12];
        let find = |chips: &[Chip]| {
            rule.find(chips, passes.iter().copied(), 0.004)
                .map(|c| c.area_m2)
        };
        let outside = chip(50, 4e-5, 0.13);
        let fragment = chip(12, 1.5e-5, 0.10);
        let main = chip(40, 1.7e-5, 0.10);
        let few_grains = chip(9, 3e-5, 0.10);
        assert_eq!(find(&[outside.clone(), fragment.clone()]), None);
        assert_eq!(find(&[few_grains]), None);
        assert_eq!(find(&[outside, main, fragment]), Some(1.7e-5));
    }

    #[test]
    fn a_slab_held_only_through_crushed_particles_comes_loose_when_they_are_ignored() {
        // Slab 0–1–2 hangs on the base (anchored 4) through particle 3, which lost 3 of 4 bonds.
        let positions: Vec<Vec2> = (0..5).map(|k| Vec2::new(k as f64, 0.0)).collect();
        let intact = [(0, 1), (1, 2), (2, 3), (3, 4)];
        let broken = [(3, 0), (3, 1), (3, 2)].into_iter();
        let mut anchored = vec![false; 5];
        anchored[4] = true;
        let damaged = damaged_particles(5, &intact, broken, 0.5);
        assert_eq!(damaged, vec![false, false, false, true, false]);
        let strict = find_debris(&positions, &[0.5; 5], intact.iter().copied(), &anchored);
        assert!(strict.chips.is_empty());
        let through_sound = intact
            .iter()
            .copied()
            .filter(|&(i, j)| !damaged[i as usize] && !damaged[j as usize]);
        let loose = find_debris(&positions, &[0.5; 5], through_sound, &anchored);
        assert_eq!(loose.chips.len(), 1);
        assert_eq!(loose.chips[0].particles, vec![0, 1, 2]);
    }

    #[test]
    fn a_cluster_anchored_anywhere_is_not_a_chip() {
        let positions: Vec<Vec2> = (0..4).map(|k| Vec2::new(k as f64, 0.0)).collect();
        let bonds = [(0, 1), (1, 2), (2, 3)];
        let mut anchored = vec![false; 4];
        anchored[3] = true;
        let d = find_debris(&positions, &[0.5; 4], bonds.iter().copied(), &anchored);
        assert!(d.chips.is_empty());
        assert_eq!(d.fines, 0);
    }
}
