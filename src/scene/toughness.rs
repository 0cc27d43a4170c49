//! Fracture toughness by the energy balance of the paper's Eq. 1–4: crack energy
//! `Uc = Ut − Us` (boundary work minus contact strain energy), crack area `Ac = Nc · D̄ · L`,
//! `G_IC = dUc/dAc`, `K_IC = sqrt(G_IC · E')` with the plane-strain `E' = E / (1 − ν²)`.

use super::slope;
use crate::contact::BreakMode;
use crate::math::{DEPTH_M, Real};
use crate::sim::Simulation;
use serde::{Deserialize, Serialize};

/// The energy state at one curve point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergySample {
    pub boundary_work: Real,
    pub strain: Real,
    pub broken_bonds: usize,
}

impl EnergySample {
    pub fn of(sim: &Simulation) -> Self {
        EnergySample {
            boundary_work: sim.ledger.boundary_work,
            strain: sim.ledger.strain,
            broken_bonds: sim.breaks.len(),
        }
    }
}

/// `G_IC` and `K_IC` from the energy balance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Toughness {
    /// Critical strain energy release rate (J/m²).
    pub g_ic_j_per_m2: Real,
    /// Mode-I fracture toughness (Pa·√m).
    pub k_ic_pa_sqrt_m: Real,
    /// Curve points in the fit (cracking part: from 10 % of the bonds broken at peak to the peak).
    pub fit_points: usize,
}

/// Fits `dUc/dAc` over the cracking part of the loading: the points from the one where a tenth
/// of the bonds broken at peak had broken, to the peak. `None` if there are too few points.
pub fn fracture_toughness(
    samples: &[EnergySample],
    peak_index: usize,
    mean_diameter_m: Real,
    youngs_modulus_pa: Real,
    poisson_ratio: Real,
) -> Option<Toughness> {
    let peak = samples.get(peak_index)?;
    let start = (peak.broken_bonds / 10).max(1);
    let points: Vec<(Real, Real)> = samples[..=peak_index]
        .iter()
        .filter(|s| s.broken_bonds >= start)
        .map(|s| {
            (
                s.broken_bonds as Real * mean_diameter_m * DEPTH_M,
                s.boundary_work - s.strain,
            )
        })
        .collect();
    if points.len() < 3 {
        return None;
    }
    let g = slope(&points)?;
    let e_plane_strain = youngs_modulus_pa / (1.0 - poisson_ratio * poisson_ratio);
    Some(Toughness {
        g_ic_j_per_m2: g,
        k_ic_pa_sqrt_m: (g.max(0.0) * e_plane_strain).sqrt(),
        fit_points: points.len(),
    })
}

/// Broken bonds by mode: (tension, shear).
pub fn count_modes(sim: &Simulation) -> (usize, usize) {
    let tension = sim
        .breaks
        .iter()
        .filter(|b| b.mode == BreakMode::Tension)
        .count();
    (tension, sim.breaks.len() - tension)
}
