//! Brazilian test (BTS): a disk between two frictionless platens; `σt = 2F / (π D L)` at peak.
//! The energy-balance fracture toughness is taken from this test (splitting is mode I).

use super::toughness::{EnergySample, Toughness, count_modes, fracture_toughness};
use super::ucs::UcsParams;
use super::{add_platens, failing, drive_platens, platen_force, platen_gap};
use crate::energy::EnergyLedger;
use crate::error::{Error, Result};
use crate::material::Material;
use crate::math::{DEPTH_M, Real};
use crate::sim::Simulation;
use crate::specimen::{Shape, Specimen};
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
    let platens = add_platens(&mut sim, material, 0.25 * diameter_m)?;
    sim.refresh_contacts();
    sim.recompute_timestep();
    let gap0 = platen_gap(&sim, platens);
    let mut curve = Vec::new();
    let mut energy = Vec::new();
    let (mut peak, mut peak_index) = (0.0, 0);
    loop {
        let mut force = 0.0;
        for _ in 0..params.record_every_steps {
            drive_platens(&mut sim, platens, params.platen_speed_m_per_s, params.ramp_steps);
            sim.step()?;
            force += platen_force(&sim, platens);
        }
        let force = force / params.record_every_steps as Real;
        let point = BtsPoint {
            displacement_m: gap0 - platen_gap(&sim, platens),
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
        if failing(&sim, peak, force, params.stop_fraction_of_peak) {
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
