//! Brazilian test (BTS): a disk loaded across a diameter by two curved jaws (ISRM suggested
//! method: jaws that conform to the disk over a small arc, so the load is not carried by the
//! one or two grains a flat platen would touch); `σt = 2F / (π D L)` at peak.

use super::failing;
use super::toughness::{EnergySample, Toughness, count_modes, fracture_toughness};
use super::ucs::UcsParams;
use crate::energy::EnergyLedger;
use crate::error::{Error, Result};
use crate::material::Material;
use crate::math::Vec2;
use crate::math::{DEPTH_M, Real};
use crate::sim::Simulation;
use crate::specimen::{Shape, Specimen};
use crate::wall::Wall;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One point of the force–displacement curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BtsPoint {
    /// Platen approach (m).
    pub displacement_m: Real,
    /// Mean platen force (N per m depth).
    pub force_n_per_m: Real,
    /// `2F / (π D L)` (Pa).
    pub indirect_tensile_stress_pa: Real,
    pub broken_bonds: usize,
}

/// What a BTS run measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BtsResult {
    /// Brazilian tensile strength σt (Pa).
    pub tensile_strength_pa: Real,
    pub peak_force_n_per_m: Real,
    pub broken_tension: usize,
    pub broken_shear: usize,
    /// From the energy balance, with E and ν supplied by the caller (from a UCS run).
    pub toughness: Option<Toughness>,
    pub energy: EnergyLedger,
    pub energy_balance_error: Real,
    pub particles: usize,
    pub steps: u64,
    pub curve: Vec<BtsPoint>,
}

/// Runs the test on a disk specimen. Uses the loading settings of [`UcsParams`]; `elastic`
/// (E in Pa, ν) converts G_IC to K_IC.
pub fn run_bts(
    material: &Material,
    specimen: &Specimen,
    params: &UcsParams,
    elastic: (Real, Real),
    on_point: &mut dyn FnMut(&BtsPoint),
) -> Result<(BtsResult, Simulation)> {
    params.validate()?;
    let Shape::Disk { diameter_m } = specimen.shape else {
        return Err(Error::invalid(
            "specimen.shape",
            "rectangle",
            "a disk specimen for BTS",
        ));
    };
    let mut sim = specimen.simulation(material, vec![], params.sim.clone())?;
    let jaws = add_curved_jaws(&mut sim, material, 0.5 * diameter_m)?;
    sim.refresh_contacts();
    sim.recompute_timestep();
    let gap0 = jaw_gap(&sim, &jaws);
    // Broken bonds in one crack along the loaded diameter.
    let crack_across = (diameter_m / specimen.mean_diameter()) as usize;
    let mut curve = Vec::new();
    let mut energy = Vec::new();
    let (mut peak, mut peak_index) = (0.0, 0);
    loop {
        let mut force = 0.0;
        for _ in 0..params.record_every_steps {
            drive_jaws(
                &mut sim,
                &jaws,
                params.platen_speed_m_per_s,
                params.ramp_steps,
            );
            sim.step()?;
            force += jaw_force(&sim, &jaws);
        }
        let force = force / params.record_every_steps as Real;
        let point = BtsPoint {
            displacement_m: gap0 - jaw_gap(&sim, &jaws),
            force_n_per_m: force,
            indirect_tensile_stress_pa: 2.0 * force / (PI * diameter_m * DEPTH_M),
            broken_bonds: sim.breaks.len(),
        };
        on_point(&point);
        energy.push(EnergySample::of(&sim));
        curve.push(point);
        if force > peak {
            peak = force;
            peak_index = curve.len() - 1;
        }
        if failing(
            &sim,
            peak,
            force,
            params.stop_fraction_of_peak,
            crack_across,
        ) {
            break;
        }
        if point.displacement_m > params.max_axial_strain * diameter_m {
            return Err(Error::NoResult(format!(
                "BTS: no peak before a platen approach of {} × D",
                params.max_axial_strain
            )));
        }
    }
    let toughness = fracture_toughness(
        &energy,
        peak_index,
        specimen.mean_diameter(),
        elastic.0,
        elastic.1,
    );
    let (tension, shear) = count_modes(&sim);
    let result = BtsResult {
        tensile_strength_pa: 2.0 * peak / (PI * diameter_m * DEPTH_M),
        peak_force_n_per_m: peak,
        broken_tension: tension,
        broken_shear: shear,
        toughness,
        energy: sim.ledger,
        energy_balance_error: sim.ledger.relative_balance_error(),
        particles: sim.particles.len(),
        steps: sim.step_count(),
        curve,
    };
    Ok((result, sim))
}

/// Half-angle of the arc over which each jaw touches the disk (ISRM: contact arc about 10–15°).
const JAW_HALF_ARC_RAD: Real = 7.5 * PI / 180.0;
/// Straight segments per jaw.
const JAW_SEGMENTS: usize = 8;

/// The segments of the lower and upper jaw.
struct Jaws {
    bottom: Vec<usize>,
    top: Vec<usize>,
}

/// Two frictionless jaws that fit the disk of `radius` (centred on the specimen's centroid of
/// particles) over ±`JAW_HALF_ARC_RAD` around the vertical axis, just touching its outermost
/// particles.
fn add_curved_jaws(sim: &mut Simulation, material: &Material, radius: Real) -> Result<Jaws> {
    let p = &sim.particles;
    let centre = p.pos.iter().fold(Vec2::zeros(), |a, c| a + c) / p.len().max(1) as Real;
    // Jaw arc radius: the farthest particle surface from the centre, so the jaws start in contact.
    let reach = p
        .pos
        .iter()
        .zip(&p.radius)
        .map(|(c, r)| (c - centre).norm() + r)
        .fold(0.0, Real::max)
        .max(0.5 * radius);
    let (kn, ks) = (material.kn(), material.ks());
    let mut jaws = Jaws {
        bottom: Vec::new(),
        top: Vec::new(),
    };
    for (sign, name) in [(-1.0, "bottom jaw"), (1.0, "top jaw")] {
        for k in 0..JAW_SEGMENTS {
            let angle = |k: usize| {
                -JAW_HALF_ARC_RAD + 2.0 * JAW_HALF_ARC_RAD * k as Real / JAW_SEGMENTS as Real
            };
            let point = |a: Real| centre + Vec2::new(reach * a.sin(), sign * reach * a.cos());
            let wall = Wall::new(name, point(angle(k)), point(angle(k + 1)), kn, ks, 0.0);
            let id = sim.add_wall(wall)?;
            if sign < 0.0 {
                jaws.bottom.push(id);
            } else {
                jaws.top.push(id);
            }
        }
    }
    Ok(jaws)
}

/// Closes the jaws at `speed` each (m/s), ramped up over `ramp_steps`.
fn drive_jaws(sim: &mut Simulation, jaws: &Jaws, speed: Real, ramp_steps: u64) {
    let ramp = ((sim.step_count() + 1) as Real / ramp_steps.max(1) as Real).min(1.0);
    for &w in &jaws.bottom {
        sim.walls[w].velocity = Vec2::new(0.0, speed * ramp);
    }
    for &w in &jaws.top {
        sim.walls[w].velocity = Vec2::new(0.0, -speed * ramp);
    }
}

/// Mean vertical force of the two jaws (N per m depth).
fn jaw_force(sim: &Simulation, jaws: &Jaws) -> Real {
    let sum = |ids: &[usize]| {
        ids.iter()
            .map(|&w| sim.walls[w].force.y)
            .sum::<Real>()
            .abs()
    };
    0.5 * (sum(&jaws.bottom) + sum(&jaws.top))
}

/// Vertical distance between the jaws' first segments (m).
fn jaw_gap(sim: &Simulation, jaws: &Jaws) -> Real {
    sim.walls[jaws.top[0]].a.y - sim.walls[jaws.bottom[0]].a.y
}
