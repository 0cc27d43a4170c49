//! Specimens: bonded disk packings made by radius expansion (Potyondy et al. 1996), saved to and
//! loaded from files so a scene never regenerates one it already has.
//!
//! Generation: random non-overlapping centres at reduced radii inside a walled box, radii grown
//! in stages to the target porosity with frictionless cycling, brought to a small isotropic
//! stress, floaters (fewer than 3 contacts) removed, a disk carved out if asked for, and a
//! contact bond installed at every contact.

use crate::error::{Error, Result, check_positive, check_range};
use crate::material::{Material, RadiusDistribution};
use crate::math::{Real, Vec2};
use crate::sim::{SimConfig, Simulation};
use crate::wall::Wall;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Format version written into specimen files.
const SPECIMEN_VERSION: u32 = 1;

/// The outline of a specimen. Rectangles span `x ∈ [0, width]`, `y ∈ [−height, 0]` (top
/// surface at y = 0); disks are centred on the origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Shape {
    Rectangle { width_m: Real, height_m: Real },
    Disk { diameter_m: Real },
}

impl Shape {
    pub fn validate(&self, material: &Material) -> Result<()> {
        let smallest = 6.0 * material.radius_max_m;
        let allowed = format!("{smallest:.3e} m (6 largest radii) to 10 m");
        match *self {
            Shape::Rectangle { width_m, height_m } => {
                check_range("width_m", width_m, smallest, 10.0, &allowed)?;
                check_range("height_m", height_m, smallest, 10.0, &allowed)
            }
            Shape::Disk { diameter_m } => {
                check_range("diameter_m", diameter_m, smallest, 10.0, &allowed)
            }
        }
    }

    /// Box the packing is made in: (lower-left, upper-right).
    fn packing_box(&self) -> (Vec2, Vec2) {
        match *self {
            Shape::Rectangle { width_m, height_m } => {
                (Vec2::new(0.0, -height_m), Vec2::new(width_m, 0.0))
            }
            Shape::Disk { diameter_m } => {
                let r = 0.5 * diameter_m;
                (Vec2::new(-r, -r), Vec2::new(r, r))
            }
        }
    }
}

/// How to make a specimen besides its material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GenerationParams {
    pub shape: Shape,
    pub seed: u64,
    /// Isotropic stress the packing is brought to before bonding (Pa); PFC practice ~0.1 MPa.
    pub isotropic_stress_pa: Real,
    pub threads: usize,
}

impl GenerationParams {
    pub fn new(shape: Shape, seed: u64) -> Self {
        GenerationParams {
            shape,
            seed,
            isotropic_stress_pa: 0.1e6,
            threads: 1,
        }
    }
}

/// A bonded packing: particle centres and radii, and the bonded pairs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Specimen {
    pub format_version: u32,
    /// Name of the material whose radii and porosity made it.
    pub material: String,
    pub shape: Shape,
    pub seed: u64,
    /// Porosity reached (void area / outline area).
    pub porosity: Real,
    pub positions: Vec<Vec2>,
    pub radii: Vec<Real>,
    pub bonds: Vec<(u32, u32)>,
}

impl Specimen {
    /// Generates a specimen; deterministic for a given material, shape and seed, whatever the
    /// thread count.
    pub fn generate(material: &Material, params: &GenerationParams) -> Result<Specimen> {
        material.validate()?;
        params.shape.validate(material)?;
        check_positive("isotropic_stress_pa", params.isotropic_stress_pa)?;
        let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
        let (lo, hi) = params.shape.packing_box();
        let box_area = (hi.x - lo.x) * (hi.y - lo.y);
        let radii = sample_radii(material, (1.0 - material.porosity) * box_area, &mut rng)?;
        const START_SCALE: Real = 0.6;
        let small: Vec<Real> = radii.iter().map(|r| r * START_SCALE).collect();
        let pos = place_without_overlap(&small, lo, hi, &mut rng)?;

        // Frictionless, unbonded packing inside four walls.
        let packing_material = Material {
            friction: 0.0,
            ..material.clone()
        };
        let config = SimConfig {
            threads: params.threads,
            ..SimConfig::default()
        };
        let (kn, ks) = (material.kn(), material.ks());
        let walls = vec![
            Wall::new("bottom", lo, Vec2::new(hi.x, lo.y), kn, ks, 0.0),
            Wall::new("right", Vec2::new(hi.x, lo.y), hi, kn, ks, 0.0),
            Wall::new("top", hi, Vec2::new(lo.x, hi.y), kn, ks, 0.0),
            Wall::new("left", Vec2::new(lo.x, hi.y), lo, kn, ks, 0.0),
        ];
        let mut sim = Simulation::new(&packing_material, pos, small, &[], walls, config)?;

        grow_to_isotropic_stress(
            &mut sim,
            &radii,
            START_SCALE,
            params.isotropic_stress_pa,
            lo,
            hi,
        )?;
        eliminate_floaters(&mut sim)?;

        if let Shape::Disk { diameter_m } = params.shape {
            let r_disk = 0.5 * diameter_m;
            let keep: Vec<bool> = sim
                .particles
                .pos
                .iter()
                .zip(&sim.particles.radius)
                .map(|(p, r)| p.norm() + r <= r_disk)
                .collect();
            sim.remove_walls();
            sim.retain_particles(&keep);
            eliminate_floaters(&mut sim)?;
        }
        sim.bond_contacts(0.0);
        let bonds = sim
            .contacts()
            .iter()
            .filter(|c| c.bond == crate::contact::BondState::Intact)
            .map(|c| (c.i, c.j))
            .collect();
        let outline = match params.shape {
            Shape::Rectangle { width_m, height_m } => width_m * height_m,
            Shape::Disk { diameter_m } => std::f64::consts::PI * 0.25 * diameter_m * diameter_m,
        };
        Ok(Specimen {
            format_version: SPECIMEN_VERSION,
            material: material.name.clone(),
            shape: params.shape,
            seed: params.seed,
            porosity: 1.0 - sim.particles.solid_area() / outline,
            positions: sim.particles.pos.clone(),
            radii: sim.particles.radius.clone(),
            bonds,
        })
    }

    pub fn len(&self) -> usize {
        self.radii.len()
    }

    pub fn is_empty(&self) -> bool {
        self.radii.is_empty()
    }

    /// Mean particle diameter D̄ (m).
    pub fn mean_diameter(&self) -> Real {
        2.0 * self.radii.iter().sum::<Real>() / self.len().max(1) as Real
    }

    /// Saves as JSON (exact: floats round-trip).
    pub fn save(&self, path: &Path) -> Result<()> {
        let text = serde_json::to_string(self).expect("a specimen always serializes");
        std::fs::write(path, text).map_err(|e| Error::io(path, e))
    }

    pub fn load(path: &Path) -> Result<Specimen> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let s: Specimen = serde_json::from_str(&text).map_err(|e| Error::Parse {
            what: format!("specimen file {}", path.display()),
            detail: e.to_string(),
        })?;
        s.validate()?;
        Ok(s)
    }

    /// Checks what a hand-edited or foreign file could get wrong.
    pub fn validate(&self) -> Result<()> {
        if self.format_version != SPECIMEN_VERSION {
            return Err(Error::invalid(
                "format_version",
                self.format_version,
                &SPECIMEN_VERSION.to_string(),
            ));
        }
        if self.positions.len() != self.radii.len() {
            return Err(Error::invalid(
                "radii",
                format!("{} radii for {} positions", self.radii.len(), self.positions.len()),
                "one radius per position",
            ));
        }
        for (k, r) in self.radii.iter().enumerate() {
            check_positive(&format!("radii[{k}]"), *r)?;
        }
        let n = self.len() as u32;
        if let Some(&(i, j)) = self.bonds.iter().find(|&&(i, j)| i >= n || j >= n || i == j) {
            return Err(Error::invalid(
                "bonds",
                format!("({i}, {j})"),
                &format!("pairs of different particle indices below {n}"),
            ));
        }
        Ok(())
    }

    /// A simulation of this specimen with the given material, walls and settings.
    pub fn simulation(
        &self,
        material: &Material,
        walls: Vec<Wall>,
        config: SimConfig,
    ) -> Result<Simulation> {
        Simulation::new(
            material,
            self.positions.clone(),
            self.radii.clone(),
            &self.bonds,
            walls,
            config,
        )
    }
}

/// Radii drawn from the material's distribution until their disks cover `solid_area`.
fn sample_radii(material: &Material, solid_area: Real, rng: &mut ChaCha8Rng) -> Result<Vec<Real>> {
    let (lo, hi) = (material.radius_min_m, material.radius_max_m);
    let mean = 0.5 * (lo + hi);
    let expected = solid_area / (std::f64::consts::PI * mean * mean);
    if expected > 5.0e6 {
        return Err(Error::invalid(
            "specimen size",
            format!("about {expected:.0} particles"),
            "at most 5 million particles",
        ));
    }
    let normal = Normal::new(mean, 0.25 * (hi - lo)).map_err(|e| Error::Parse {
        what: "radius distribution".into(),
        detail: e.to_string(),
    })?;
    let mut radii = Vec::with_capacity(expected as usize + 16);
    let mut area = 0.0;
    while area < solid_area {
        let r = match material.radius_distribution {
            RadiusDistribution::Uniform if hi > lo => rng.gen_range(lo..=hi),
            RadiusDistribution::Normal if hi > lo => loop {
                let r: Real = normal.sample(rng);
                if (lo..=hi).contains(&r) {
                    break r;
                }
            },
            _ => lo,
        };
        area += std::f64::consts::PI * r * r;
        radii.push(r);
    }
    // Largest first: they are the hardest to place.
    radii.sort_by(|a, b| b.total_cmp(a));
    Ok(radii)
}

/// Random sequential placement of disks that do not overlap each other or leave the box.
fn place_without_overlap(
    radii: &[Real],
    lo: Vec2,
    hi: Vec2,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<Vec2>> {
    let r_max = radii.iter().cloned().fold(0.0, Real::max);
    let cell = 2.0 * r_max;
    let nx = ((hi.x - lo.x) / cell).ceil().max(1.0) as usize;
    let ny = ((hi.y - lo.y) / cell).ceil().max(1.0) as usize;
    let mut grid: Vec<Vec<u32>> = vec![Vec::new(); nx * ny];
    let cell_of = |p: Vec2| {
        let cx = (((p.x - lo.x) / cell) as usize).min(nx - 1);
        let cy = (((p.y - lo.y) / cell) as usize).min(ny - 1);
        (cx, cy)
    };
    let mut pos: Vec<Vec2> = Vec::with_capacity(radii.len());
    const ATTEMPTS: usize = 10_000;
    for (k, &r) in radii.iter().enumerate() {
        let mut placed = false;
        for _ in 0..ATTEMPTS {
            let p = Vec2::new(
                rng.gen_range(lo.x + r..hi.x - r),
                rng.gen_range(lo.y + r..hi.y - r),
            );
            let (cx, cy) = cell_of(p);
            let free = (cx.saturating_sub(1)..=(cx + 1).min(nx - 1)).all(|x| {
                (cy.saturating_sub(1)..=(cy + 1).min(ny - 1)).all(|y| {
                    grid[y * nx + x].iter().all(|&o| {
                        let o = o as usize;
                        (pos[o] - p).norm() >= radii[o] + r
                    })
                })
            });
            if free {
                grid[cy * nx + cx].push(k as u32);
                pos.push(p);
                placed = true;
                break;
            }
        }
        if !placed {
            return Err(Error::invalid(
                "porosity",
                "too low to place the particles",
                "a porosity a random packing can reach (about 0.12 or more)",
            ));
        }
    }
    Ok(pos)
}

fn run_steps(sim: &mut Simulation, n: usize) -> Result<()> {
    for _ in 0..n {
        sim.step()?;
    }
    Ok(())
}

/// Mean of the horizontal and vertical wall stresses of the packing box (Pa).
fn box_stress(sim: &Simulation, lo: Vec2, hi: Vec2) -> Real {
    let (w, h) = (hi.x - lo.x, hi.y - lo.y);
    let f = |name: &str| {
        sim.walls
            .iter()
            .find(|wall| wall.name == name)
            .map_or(0.0, |wall| wall.force.norm())
    };
    let sxx = 0.5 * (f("left") + f("right")) / (h * crate::math::DEPTH_M);
    let syy = 0.5 * (f("top") + f("bottom")) / (w * crate::math::DEPTH_M);
    0.5 * (sxx + syy)
}

/// Mean overlap of touching particle pairs, and the mean diameter (m).
fn mean_overlap(sim: &Simulation) -> (Real, Real) {
    let p = &sim.particles;
    let (mut sum, mut n) = (0.0, 0usize);
    for c in sim.contacts() {
        let (i, j) = (c.i as usize, c.j as usize);
        let overlap = p.radius[i] + p.radius[j] - (p.pos[j] - p.pos[i]).norm();
        if overlap > 0.0 {
            sum += overlap;
            n += 1;
        }
    }
    let diameter = 2.0 * p.radius.iter().sum::<Real>() / p.len().max(1) as Real;
    (sum / n.max(1) as Real, diameter)
}

/// Grows the radii in stages to the target porosity (a jammed, highly stressed packing), then
/// shrinks them together until the box stress settles within 20 % of `target`. The stress of a
/// jammed packing scales with the mean overlap, which sets each correction.
fn grow_to_isotropic_stress(
    sim: &mut Simulation,
    full_radii: &[Real],
    start_scale: Real,
    target: Real,
    lo: Vec2,
    hi: Vec2,
) -> Result<()> {
    const STAGES: usize = 10;
    for stage in 1..=STAGES {
        let s = start_scale + (1.0 - start_scale) * stage as Real / STAGES as Real;
        sim.set_radii(full_radii.iter().map(|r| r * s).collect())?;
        sim.freeze();
        run_steps(sim, 200)?;
    }
    const MAX_ROUNDS: usize = 300;
    for _ in 0..MAX_ROUNDS {
        run_steps(sim, 80)?;
        let mut stress = 0.0;
        for _ in 0..20 {
            sim.step()?;
            stress += box_stress(sim, lo, hi) / 20.0;
        }
        if (stress - target).abs() < 0.2 * target {
            return Ok(());
        }
        let (overlap, diameter) = mean_overlap(sim);
        let factor = if stress > 0.0 {
            1.0 + 0.5 * (overlap / diameter) * (target / stress - 1.0)
        } else {
            1.0 + 1e-3
        };
        let factor = factor.clamp(1.0 - 5e-3, 1.0 + 1e-3);
        let radii = sim.particles.radius.iter().map(|r| r * factor).collect();
        sim.set_radii(radii)?;
        sim.freeze();
    }
    Err(Error::NoResult(format!(
        "specimen packing did not settle at the isotropic stress {target:.3e} Pa within {MAX_ROUNDS} rounds"
    )))
}

/// Floater elimination: a particle with fewer than three contacts is grown until it touches
/// its third-nearest neighbour (or wall) if that takes at most 10 % of its radius, and removed
/// otherwise. Nothing is cycled: at the packing's tiny isotropic stress any relaxation would
/// unjam it.
fn eliminate_floaters(sim: &mut Simulation) -> Result<()> {
    for _ in 0..10 {
        let count = sim.coordination();
        if count.iter().all(|&c| c >= 3) {
            return Ok(());
        }
        let p = &sim.particles;
        let mut gaps: Vec<Vec<Real>> = vec![Vec::new(); p.len()];
        for c in sim.contacts() {
            let (i, j) = (c.i as usize, c.j as usize);
            if count[i] < 3 || count[j] < 3 {
                let gap = (p.pos[j] - p.pos[i]).norm() - p.radius[i] - p.radius[j];
                gaps[i].push(gap);
                gaps[j].push(gap);
            }
        }
        for (k, g) in gaps.iter_mut().enumerate() {
            if count[k] < 3 {
                g.extend(sim.walls.iter().map(|w| w.distance(p.pos[k]) - p.radius[k]));
                g.sort_by(|a, b| a.total_cmp(b));
            }
        }
        let mut radius = p.radius.clone();
        let mut keep = vec![true; p.len()];
        for k in 0..p.len() {
            if count[k] >= 3 {
                continue;
            }
            match gaps[k].get(2) {
                Some(&g3) if g3 <= 0.1 * radius[k] => radius[k] += g3.max(0.0) * (1.0 + 1e-9) + 1e-12,
                _ => keep[k] = false,
            }
        }
        sim.set_radii(radius)?;
        sim.retain_particles(&keep);
        // Contact lists must see the new radii before counting again.
        sim.refresh_contacts();
    }
    Err(Error::NoResult(
        "floater elimination did not converge in 10 rounds".into(),
    ))
}
