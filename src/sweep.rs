//! Spacing sweeps: one material and penetration, a set of spacings run in parallel (one case per
//! worker), the specific energy against s/p, and the optimum s/p.

use crate::dem::math::Real;
use crate::dem::pool::WorkerPool;
use crate::error::{Error, Result};
use crate::material::Material;
use crate::rig::CuttingRig;
use crate::scene::lcm::{Chipping, LcmEvent, LcmParams, LcmResult, run_lcm};
use crate::specimen::Specimen;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// Where the minimum specific energy lies and how it was found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Optimum {
    /// The case with the lowest specific energy.
    pub best_s_over_p: Real,
    pub best_specific_energy_j_per_m3: Real,
    /// Vertex of the parabola through the best case and its two neighbours, when they have
    /// main chips, the parabola opens upwards and its vertex lies between them.
    pub parabola_s_over_p: Option<Real>,
    /// How `s_over_p` below was located: "parabola" or "best case".
    pub method: String,
    /// The optimum s/p reported.
    pub s_over_p: Real,
}

/// A sweep's cases (in the order of the spacings given) and its optimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepResult {
    pub penetration_m: Real,
    pub cases: Vec<LcmResult>,
    /// `None` when no case formed a main chip.
    pub optimum: Option<Optimum>,
}

/// What a sweep's caller sees of each case while it runs, on the case's worker thread: its
/// events (for pictures after each pass) and its end (to save its files or show progress).
/// `case` is the index of the case's spacing. `()` observes nothing.
pub trait CaseObserver: Sync {
    /// An event of the running case.
    fn event(&self, _case: usize, _event: LcmEvent) {}
    /// The case has finished after `wall_time` (building its rig included): its result and
    /// the rig in its final state.
    fn finished(&self, _case: usize, _result: &LcmResult, _rig: &CuttingRig, _wall_time: Duration) {
    }
}

impl CaseObserver for () {}

/// Runs every spacing on the same specimen with `base`'s other settings, `workers` cases at a
/// time (each case single-threaded, so results do not depend on `workers`).
pub fn run_sweep(
    material: &Material,
    specimen: &Specimen,
    base: &LcmParams,
    spacings_m: &[Real],
    workers: usize,
    observer: &dyn CaseObserver,
) -> Result<SweepResult> {
    if !(1..=256).contains(&workers) {
        return Err(Error::invalid("workers", workers, "1 to 256"));
    }
    let crate::specimen::Shape::Rectangle { width_m, height_m } = specimen.shape else {
        return Err(Error::invalid(
            "specimen.shape",
            "disk",
            "a rectangular block for the LCM",
        ));
    };
    let cases = sweep_cases(base, spacings_m, width_m, height_m)?;
    run_sweep_cases(material, specimen, &cases, workers, observer)
}

/// Runs a sweep's cases (from [`sweep_cases`], each then changed as the caller needs, e.g.
/// shifted sideways: `LcmParams::shifted`), `workers` at a time, each on one thread.
pub fn run_sweep_cases(
    material: &Material,
    specimen: &Specimen,
    cases: &[LcmParams],
    workers: usize,
    observer: &dyn CaseObserver,
) -> Result<SweepResult> {
    if !(1..=256).contains(&workers) {
        return Err(Error::invalid("workers", workers, "1 to 256"));
    }
    let Some(first) = cases.first() else {
        return Err(Error::invalid("spacings", "none", "at least one spacing"));
    };
    let crate::specimen::Shape::Rectangle { width_m, height_m } = specimen.shape else {
        return Err(Error::invalid(
            "specimen.shape",
            "disk",
            "a rectangular block for the LCM",
        ));
    };
    for c in cases {
        if c.sim.threads != 1 {
            return Err(Error::invalid(
                "case threads",
                c.sim.threads,
                "1 (a sweep runs its cases side by side, one thread each)",
            ));
        }
        c.validate(width_m, height_m)?;
    }
    let penetration_m = first.penetration_m;
    let pool = WorkerPool::new(workers, "rockcut-sweep")?;
    let results: Vec<Result<LcmResult>> = pool.install(|| {
        cases
            .par_iter()
            .enumerate()
            .map(|(case, c)| {
                let started = Instant::now();
                let (r, rig) = run_lcm(material, specimen, c, &mut |e| observer.event(case, e))?;
                observer.finished(case, &r, &rig, started.elapsed());
                Ok(r)
            })
            .collect()
    });
    let cases = results.into_iter().collect::<Result<Vec<_>>>()?;
    Ok(SweepResult {
        penetration_m,
        optimum: optimum(&cases),
        cases,
    })
}

/// The cases of a sweep: `base` at each spacing, single-threaded (a sweep runs cases side by
/// side), every one checked against the block. Callers that build the block first call this
/// before, so that a bad spacing is refused before anything slow runs.
pub fn sweep_cases(
    base: &LcmParams,
    spacings_m: &[Real],
    block_width_m: Real,
    block_height_m: Real,
) -> Result<Vec<LcmParams>> {
    if spacings_m.is_empty() {
        return Err(Error::invalid("spacings", "none", "at least one spacing"));
    }
    spacings_m
        .iter()
        .map(|&s| {
            let mut case = base.clone();
            case.spacing_m = s;
            case.sim.threads = 1;
            case.validate(block_width_m, block_height_m)?;
            Ok(case)
        })
        .collect()
}

/// One spacing's specific energy averaged over several seeds' blocks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeedMean {
    pub s_over_p: Real,
    /// Mean over the seeds whose case formed a main chip; `None` if none did.
    pub mean_specific_energy_j_per_m3: Option<Real>,
    /// How many seeds formed a main chip, of how many run.
    pub chipped: usize,
    pub seeds: usize,
}

/// The mean of each spacing's specific energies over the seeds (`None`: no main chip).
pub(crate) fn mean_of_points<P: AsRef<[(Real, Option<Real>)]>>(per_seed: &[P]) -> Vec<SeedMean> {
    let Some(first) = per_seed.first().map(AsRef::as_ref) else {
        return Vec::new();
    };
    (0..first.len())
        .map(|k| {
            let energies: Vec<Real> = per_seed
                .iter()
                .filter_map(|points| points.as_ref().get(k).and_then(|p| p.1))
                .collect();
            SeedMean {
                s_over_p: first[k].0,
                // `None` exactly when no seed chipped, the one case `mean` refuses.
                mean_specific_energy_j_per_m3: crate::stats::mean(
                    "specific_energy_j_per_m3",
                    &energies,
                )
                .ok(),
                chipped: energies.len(),
                seeds: per_seed.len(),
            }
        })
        .collect()
}

/// The optimum of seed means.
pub fn optimum_of_means(means: &[SeedMean]) -> Option<Optimum> {
    let points: Vec<(Real, Option<Real>)> = means
        .iter()
        .map(|m| (m.s_over_p, m.mean_specific_energy_j_per_m3))
        .collect();
    optimum_of(&points)
}

/// The lowest specific energy among the cases with a main chip, refined by a local parabola.
pub fn optimum(cases: &[LcmResult]) -> Option<Optimum> {
    let points: Vec<(Real, Option<Real>)> = cases
        .iter()
        .map(|c| {
            let chipped = c.chipping == Chipping::MainChip;
            (c.s_over_p, c.specific_energy_j_per_m3.filter(|_| chipped))
        })
        .collect();
    optimum_of(&points)
}

/// The optimum of (s/p, specific energy) points; `None` energies (no main chip) are skipped.
pub fn optimum_of(points: &[(Real, Option<Real>)]) -> Option<Optimum> {
    let mut chipped: Vec<(Real, Real)> = points
        .iter()
        .filter_map(|&(x, e)| e.map(|e| (x, e)))
        .collect();
    chipped.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (k, &(best_x, best_e)) = chipped
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.1.total_cmp(&b.1.1))?;
    let parabola = (k > 0 && k + 1 < chipped.len())
        .then(|| parabola_vertex(chipped[k - 1], chipped[k], chipped[k + 1]))
        .flatten();
    Some(Optimum {
        best_s_over_p: best_x,
        best_specific_energy_j_per_m3: best_e,
        parabola_s_over_p: parabola,
        method: if parabola.is_some() {
            "parabola"
        } else {
            "best case"
        }
        .into(),
        s_over_p: parabola.unwrap_or(best_x),
    })
}

/// Vertex x of the parabola through three points, if it opens upwards and lies between the
/// outer two.
fn parabola_vertex(a: (Real, Real), b: (Real, Real), c: (Real, Real)) -> Option<Real> {
    let denom = (a.0 - b.0) * (a.0 - c.0) * (b.0 - c.0);
    if denom == 0.0 {
        return None;
    }
    let curvature = (c.0 * (b.1 - a.1) + b.0 * (a.1 - c.1) + a.0 * (c.1 - b.1)) / denom;
    let linear =
        (c.0 * c.0 * (a.1 - b.1) + b.0 * b.0 * (c.1 - a.1) + a.0 * a.0 * (b.1 - c.1)) / denom;
    if curvature <= 0.0 {
        return None;
    }
    let x = -linear / (2.0 * curvature);
    (x > a.0 && x < c.0).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn optimum_skips_grooves_and_refines_with_the_neighbours() {
        let f = |x: Real| 1e7 + 2e5 * (x - 9.5) * (x - 9.5);
        let points = [
            (7.5, Some(f(7.5))),
            (10.0, Some(f(10.0))),
            (12.5, Some(f(12.5))),
            (15.9, None),
        ];
        let o = optimum_of(&points).unwrap();
        assert_eq!(o.best_s_over_p, 10.0);
        assert_eq!(o.method, "parabola");
        assert!((o.s_over_p - 9.5).abs() < 1e-9);
        // The best case at the edge of the sweep: no parabola, the best case is reported.
        let edge = optimum_of(&[(7.5, Some(1.0)), (10.0, Some(2.0)), (12.5, None)]).unwrap();
        assert_eq!((edge.method.as_str(), edge.s_over_p), ("best case", 7.5));
        assert!(optimum_of(&[(7.5, None), (10.0, None)]).is_none());
    }

    #[test]
    fn seed_means_average_the_chipped_cases_only() {
        let per_seed = vec![
            vec![(7.5, Some(3.0e7)), (10.0, Some(2.0e7)), (12.5, None)],
            vec![(7.5, None), (10.0, Some(1.0e7)), (12.5, None)],
        ];
        let means = mean_of_points(&per_seed);
        assert_eq!(means[0].mean_specific_energy_j_per_m3, Some(3.0e7));
        assert_eq!((means[0].chipped, means[0].seeds), (1, 2));
        assert_eq!(means[1].mean_specific_energy_j_per_m3, Some(1.5e7));
        assert_eq!(means[2].mean_specific_energy_j_per_m3, None);
        let o = optimum_of_means(&means).unwrap();
        assert_eq!(o.best_s_over_p, 10.0);
        assert!(mean_of_points::<Vec<_>>(&[]).is_empty());
    }

    #[test]
    fn parabola_vertex_of_a_known_parabola() {
        let f = |x: Real| 2.0 * (x - 9.5) * (x - 9.5) + 1.0;
        let v = parabola_vertex((7.5, f(7.5)), (10.0, f(10.0)), (12.5, f(12.5))).unwrap();
        assert!((v - 9.5).abs() < 1e-12);
        // Opening downwards: no minimum.
        assert!(parabola_vertex((1.0, 0.0), (2.0, 1.0), (3.0, 0.0)).is_none());
    }
}
