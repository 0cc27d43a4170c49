//! The packing's locked-in stress before bonding. PFC's material genesis brings the packing to a
//! small isotropic stress before it installs the bonds (Potyondy & Cundall 2004, "install
//! specified isotropic stress"): every radius is scaled by one common factor and the packing
//! cycled to rest, until its mean stress is within a tolerance of the target. Bonds then start
//! from small overlaps, so a contact that forms later, at zero overlap, pushes like the old ones.

use crate::dem::math::Real;
use crate::dem::sim::Simulation;
use crate::error::{Error, Result};

/// Relative tolerance on the mean stress (a choice: PFC's own default was not found).
const TOLERANCE: Real = 0.02;

/// Radius scalings tried before giving up.
const MAX_ROUNDS: usize = 60;

/// Mean in-plane stress of the unbonded packing in an outline of area `area` (Pa, compression
/// positive), `½ tr σ` with `σ = (1/A) Σ f ⊗ l` over the touching particle pairs (`l` the
/// branch vector), and its derivative with respect to a common radius factor `1 + α` at the
/// current positions (Pa per unit α). The pairs' normal force is `kn · overlap`.
fn mean_stress(sim: &Simulation, kn: Real, area: Real) -> (Real, Real) {
    let p = &sim.particles;
    let (mut stress, mut slope) = (0.0, 0.0);
    for c in sim.contacts() {
        let (i, j) = (c.i as usize, c.j as usize);
        let reach = p.radius[i] + p.radius[j];
        let d = (p.pos[j] - p.pos[i]).norm();
        if reach > d {
            stress += kn * (reach - d) * d;
            slope += kn * reach * d;
        }
    }
    (stress / (2.0 * area), slope / (2.0 * area))
}

/// Scales every radius by common factors, relaxing to rest with `relax` after each, until the
/// mean stress is within the tolerance of `target_pa`; returns the stress reached.
///
/// The first factors are Newton steps at fixed positions. The packing at rest is softer than
/// that (its grains rearrange as it relaxes), so once the target is bracketed the factor is
/// found by false position between the brackets, kept inside them. A small packing's stress
/// jumps as its grains rearrange; where the bracket closes over such a jump the side above the
/// target is taken.
pub(super) fn install_isotropic_stress(
    sim: &mut Simulation,
    kn: Real,
    area: Real,
    target_pa: Real,
    relax: impl Fn(&mut Simulation) -> Result<()>,
) -> Result<Real> {
    // The radii's common factor so far, and the factors with their stresses that bracket the
    // target from below and from above.
    let mut scale: Real = 1.0;
    let mut below: Option<(Real, Real)> = None;
    let mut above: Option<(Real, Real)> = None;
    for _ in 0..MAX_ROUNDS {
        let (stress, slope) = mean_stress(sim, kn, area);
        if (stress - target_pa).abs() <= TOLERANCE * target_pa {
            return Ok(stress);
        }
        if stress < target_pa {
            below = Some((scale, stress));
        } else {
            above = Some((scale, stress));
        }
        let next = match (below, above) {
            (Some((s0, f0)), Some((s1, f1))) => {
                if (s1 - s0).abs() <= 1e-12 * s1 {
                    set_scale(sim, scale, s1, &relax)?;
                    return Ok(mean_stress(sim, kn, area).0);
                }
                let t = ((target_pa - f0) / (f1 - f0)).clamp(0.1, 0.9);
                s0 + t * (s1 - s0)
            }
            _ if slope > 0.0 => scale + (target_pa - stress) / slope,
            // No pair touches: grow the packing back into contact.
            _ => scale * 1.001,
        };
        set_scale(sim, scale, next, &relax)?;
        scale = next;
    }
    let (stress, _) = mean_stress(sim, kn, area);
    Err(Error::NoResult(format!(
        "the packing's mean stress did not settle within {} % of the bonding stress {target_pa:e} \
         Pa in {MAX_ROUNDS} radius scalings (it is {stress:e} Pa)",
        100.0 * TOLERANCE
    )))
}

/// Scales the radii from the common factor `from` to `to` and relaxes the packing to rest.
fn set_scale(
    sim: &mut Simulation,
    from: Real,
    to: Real,
    relax: &impl Fn(&mut Simulation) -> Result<()>,
) -> Result<()> {
    let factor = to / from;
    let scaled = sim.particles.radius.iter().map(|r| r * factor).collect();
    sim.set_radii(scaled)?;
    sim.refresh_contacts();
    relax(sim)
}
