//! The numerical linear cutting machine: a rock block with fixed side and bottom walls, cut by
//! two sequential passes of a disc cutter's section (at `x1`, then at `x1 + s`), each loading to
//! the penetration and unloading with the disc kinematics. Measures normal force, work, broken
//! bonds, the chips and the specific energy.

use super::cutter::{Pass, Profile, outline};
use super::toughness::count_modes;
use crate::chips::{Debris, find_debris};
use crate::contact::BondState;
use crate::energy::EnergyLedger;
use crate::error::{Error, Result, check_range};
use crate::material::Material;
use crate::math::{Real, Vec2};
use crate::sim::{SimConfig, Simulation};
use crate::specimen::{Shape, Specimen};
use crate::wall::Wall;
use serde::{Deserialize, Serialize};

/// The cutting test. Defaults: the paper's 20 × 7 cm block, 8.4 mm tip, Rc 63.5 mm at
/// 0.254 m/s, p = 4 mm, s = 4 cm, passes centred on the block.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LcmParams {
    pub penetration_m: Real,
    pub spacing_m: Real,
    /// Lateral position of the first pass (m from the block's left side); default: the two
    /// passes centred on the block.
    pub first_pass_x_m: Option<Real>,
    pub tip_width_m: Real,
    /// Flank inclination from the vertical (degrees).
    pub flank_angle_deg: Real,
    pub profile: Profile,
    /// Loading-rate scaling: each pass runs this many times faster than the real disc (≥ 1).
    pub rate_scale: Real,
    /// Friction between cutter and rock.
    pub tool_friction: Real,
    /// A force–penetration point every this many steps.
    pub record_every_steps: u64,
    /// Smallest detached cluster (particles) that counts as the main chip between the grooves.
    pub main_chip_min_particles: usize,
    pub sim: SimConfig,
}

impl Default for LcmParams {
    fn default() -> Self {
        LcmParams {
            penetration_m: 0.004,
            spacing_m: 0.04,
            first_pass_x_m: None,
            tip_width_m: 0.0084,
            flank_angle_deg: 20.0,
            profile: Profile::paper_disc(),
            rate_scale: 25.0,
            tool_friction: 0.0,
            record_every_steps: 100,
            main_chip_min_particles: 10,
            sim: SimConfig::default(),
        }
    }
}

impl LcmParams {
    /// Positions of the two passes (m).
    pub fn pass_positions(&self, block_width_m: Real) -> (Real, Real) {
        let x1 = self
            .first_pass_x_m
            .unwrap_or(0.5 * (block_width_m - self.spacing_m));
        (x1, x1 + self.spacing_m)
    }

    /// Checks the scene against the block before anything runs.
    pub fn validate(&self, block_width_m: Real, block_height_m: Real) -> Result<()> {
        self.pass().validate()?;
        if !(self.penetration_m.is_finite() && self.penetration_m > 0.0) {
            return Err(Error::invalid(
                "penetration_m",
                self.penetration_m,
                "a depth > 0 m",
            ));
        }
        if self.penetration_m > 0.5 * block_height_m {
            return Err(Error::invalid(
                "penetration_m",
                self.penetration_m,
                &format!(
                    "at most half the block height ({:.4} m)",
                    0.5 * block_height_m
                ),
            ));
        }
        check_range("tip_width_m", self.tip_width_m, 1e-4, 1.0, "0.1 mm to 1 m")?;
        check_range(
            "flank_angle_deg",
            self.flank_angle_deg,
            0.0,
            80.0,
            "0 to 80 degrees from the vertical",
        )?;
        if !(self.spacing_m.is_finite() && self.spacing_m >= self.tip_width_m) {
            return Err(Error::invalid(
                "spacing_m",
                self.spacing_m,
                &format!("at least the tip width ({:.4} m)", self.tip_width_m),
            ));
        }
        let (x1, x2) = self.pass_positions(block_width_m);
        let half = 0.5 * self.tip_width_m + self.tool_height_m() * self.flank_angle().tan();
        if !(x1 - half >= 0.0 && x2 + half <= block_width_m) {
            return Err(Error::invalid(
                "first_pass_x_m / spacing_m",
                format!(
                    "passes at {x1:.4} m and {x2:.4} m, cutter {:.4} m wide",
                    2.0 * half
                ),
                &format!("both cutters inside the block, 0 to {block_width_m} m"),
            ));
        }
        check_range("tool_friction", self.tool_friction, 0.0, 10.0, "0 to 10")?;
        if self.record_every_steps == 0 {
            return Err(Error::invalid("record_every_steps", 0, "≥ 1"));
        }
        self.sim.validate()
    }

    fn pass(&self) -> Pass {
        Pass {
            penetration_m: self.penetration_m,
            profile: self.profile,
            rate_scale: self.rate_scale,
        }
    }

    fn flank_angle(&self) -> Real {
        self.flank_angle_deg.to_radians()
    }

    /// Flank height above the tip: deeper than the cut, so the rock never reaches its top.
    fn tool_height_m(&self) -> Real {
        2.0 * self.penetration_m + self.tip_width_m
    }
}

/// One point of a pass's force–penetration curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForcePoint {
    pub time_s: Real,
    /// Depth of the tip below the surface it started from (m).
    pub penetration_m: Real,
    /// Vertical force of the rock on the cutter (N per m depth), averaged over the record.
    pub normal_force_n_per_m: Real,
}

/// What one pass measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PassResult {
    pub x_m: Real,
    pub peak_normal_force_n_per_m: Real,
    /// Work done by the cutter on the rock (J per m depth).
    pub work_j_per_m: Real,
    pub broken_tension: usize,
    pub broken_shear: usize,
    pub curve: Vec<ForcePoint>,
}

/// How the rock between the grooves broke.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Chipping {
    /// A main chip formed between the two grooves.
    MainChip,
    /// No main chip: each cutter left its own groove (the paper's "minor isolated chipping").
    IsolatedChippingGroove,
}

/// What a two-pass cut measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LcmResult {
    pub penetration_m: Real,
    pub spacing_m: Real,
    pub s_over_p: Real,
    pub passes: Vec<PassResult>,
    /// Work of both passes (J per m depth; the paper's "total energy, Nm").
    pub total_work_j_per_m: Real,
    pub chipping: Chipping,
    /// Area of all detached bonded clusters (m² per m depth).
    pub chip_area_m2: Real,
    /// Area of the main chip between the grooves, if one formed (m²).
    pub main_chip_area_m2: Option<Real>,
    /// Total work / chip area (J/m³), only when a main chip formed.
    pub specific_energy_j_per_m3: Option<Real>,
    pub fines: usize,
    pub fines_area_m2: Real,
    pub debris: Debris,
    pub energy: EnergyLedger,
    pub energy_balance_error: Real,
    pub particles: usize,
    pub steps: u64,
    pub timestep_s: Real,
}

/// What a running cut reports as it goes.
pub enum LcmEvent<'a> {
    /// A force point of pass `0` or `1`.
    Point(usize, &'a ForcePoint),
    /// Pass `0` or `1` has ended (its cutter removed); the state and what has come loose so far.
    PassDone(usize, &'a Simulation, &'a Debris),
}

/// Runs both passes on a rectangular block specimen (top surface at y = 0, x from 0 to its
/// width). `on_event` sees every force point and the end of each pass (for progress display
/// and pictures).
pub fn run_lcm(
    material: &Material,
    specimen: &Specimen,
    params: &LcmParams,
    on_event: &mut dyn FnMut(LcmEvent),
) -> Result<(LcmResult, Simulation)> {
    let Shape::Rectangle { width_m, height_m } = specimen.shape else {
        return Err(Error::invalid(
            "specimen.shape",
            "disk",
            "a rectangular block for the LCM",
        ));
    };
    params.validate(width_m, height_m)?;
    let (kn, ks) = (material.kn(), material.ks());
    let (lo, hi) = (Vec2::new(0.0, -height_m), Vec2::new(width_m, 0.0));
    let fixed = vec![
        Wall::new(
            "bottom",
            lo,
            Vec2::new(hi.x, lo.y),
            kn,
            ks,
            material.friction,
        ),
        Wall::new(
            "right",
            Vec2::new(hi.x, lo.y),
            hi,
            kn,
            ks,
            material.friction,
        ),
        Wall::new("left", Vec2::new(lo.x, hi.y), lo, kn, ks, material.friction),
    ];
    let fixed_walls = fixed.len();
    let mut sim = specimen.simulation(material, fixed, params.sim.clone())?;
    let anchored = anchored_particles(&sim, material);

    let (x1, x2) = params.pass_positions(width_m);
    let mut passes = Vec::new();
    for (k, x) in [x1, x2].into_iter().enumerate() {
        let broken_before = count_modes(&sim);
        let pass = run_pass(&mut sim, material, params, x, &mut |p| {
            on_event(LcmEvent::Point(k, p))
        })?;
        let broken_after = count_modes(&sim);
        passes.push(PassResult {
            broken_tension: broken_after.0 - broken_before.0,
            broken_shear: broken_after.1 - broken_before.1,
            ..pass
        });
        sim.truncate_walls(fixed_walls);
        on_event(LcmEvent::PassDone(k, &sim, &debris_of(&sim, &anchored)));
    }

    let debris = debris_of(&sim, &anchored);
    let main_chip = debris.chips.iter().find(|c| {
        c.particles.len() >= params.main_chip_min_particles
            && c.centroid.x > x1
            && c.centroid.x < x2
    });
    let total_work: Real = passes.iter().map(|p| p.work_j_per_m).sum();
    let chip_area = debris.chip_area_m2();
    let result = LcmResult {
        penetration_m: params.penetration_m,
        spacing_m: params.spacing_m,
        s_over_p: params.spacing_m / params.penetration_m,
        total_work_j_per_m: total_work,
        chipping: if main_chip.is_some() {
            Chipping::MainChip
        } else {
            Chipping::IsolatedChippingGroove
        },
        chip_area_m2: chip_area,
        main_chip_area_m2: main_chip.map(|c| c.area_m2),
        specific_energy_j_per_m3: main_chip.map(|_| total_work / chip_area),
        fines: debris.fines,
        fines_area_m2: debris.fines_area_m2,
        debris,
        energy: sim.ledger,
        energy_balance_error: sim.ledger.relative_balance_error(),
        particles: sim.particles.len(),
        steps: sim.step_count(),
        timestep_s: sim.dt(),
        passes,
    };
    Ok((result, sim))
}

/// What has come loose: clusters of intact bonds holding no anchored particle.
fn debris_of(sim: &Simulation, anchored: &[bool]) -> Debris {
    let p = &sim.particles;
    find_debris(
        &p.pos,
        &p.radius,
        sim.contacts()
            .iter()
            .filter(|c| c.bond == BondState::Intact)
            .map(|c| (c.i, c.j)),
        anchored,
    )
}

/// Particle groups for pictures: k for the k-th largest chip (from 1), 0 for everything else.
pub fn picture_groups(particles: usize, debris: &Debris) -> Vec<u32> {
    let mut group = vec![0u32; particles];
    for (k, chip) in debris.chips.iter().enumerate() {
        for &i in &chip.particles {
            group[i as usize] = k as u32 + 1;
        }
    }
    group
}

/// Particles held by the fixed walls: within a tenth of their radius of the bottom or a side.
fn anchored_particles(sim: &Simulation, material: &Material) -> Vec<bool> {
    let p = &sim.particles;
    let margin = 0.1 * material.radius_min_m;
    p.pos
        .iter()
        .zip(&p.radius)
        .map(|(c, r)| sim.walls.iter().any(|w| w.distance(*c) < r + margin))
        .collect()
}

/// One pass of the cutter at `x`: placed touching the surface below it, driven along the
/// depth profile, then the caller removes it.
fn run_pass(
    sim: &mut Simulation,
    material: &Material,
    params: &LcmParams,
    x: Real,
    on_point: &mut dyn FnMut(&ForcePoint),
) -> Result<PassResult> {
    let pass = params.pass();
    // The surface under the tip: the highest particle top within the tip's reach.
    let p = &sim.particles;
    let half = 0.5 * params.tip_width_m;
    let surface = p
        .pos
        .iter()
        .zip(&p.radius)
        .filter(|(c, r)| (c.x - x).abs() < half + **r)
        .map(|(c, r)| c.y + r)
        .fold(Real::NEG_INFINITY, Real::max);
    if !surface.is_finite() {
        return Err(Error::NoResult(format!(
            "LCM: no rock under the cutter at x = {x} m"
        )));
    }
    let first = sim.walls.len();
    for (a, b) in outline(
        x,
        surface,
        params.tip_width_m,
        params.flank_angle(),
        params.tool_height_m(),
    ) {
        let wall = Wall::new(
            "cutter",
            a,
            b,
            material.kn(),
            material.ks(),
            params.tool_friction,
        );
        sim.add_wall(wall)?;
    }
    let tool = first..sim.walls.len();
    let start = sim.time_s();
    let mut curve = Vec::new();
    let mut peak = 0.0_f64;
    let (mut force_sum, mut n) = (0.0, 0u64);
    while sim.time_s() - start < pass.duration_s() {
        let dt = sim.dt();
        let tip = sim.walls[first + 1].a.y;
        let target = surface - pass.depth_at(sim.time_s() - start + dt);
        let velocity = Vec2::new(0.0, (target - tip) / dt);
        for w in tool.clone() {
            sim.walls[w].velocity = velocity;
        }
        sim.step()?;
        force_sum += tool.clone().map(|w| sim.walls[w].force.y).sum::<Real>();
        n += 1;
        if n == params.record_every_steps {
            let point = ForcePoint {
                time_s: sim.time_s(),
                penetration_m: surface - sim.walls[first + 1].a.y,
                normal_force_n_per_m: force_sum / n as Real,
            };
            peak = peak.max(point.normal_force_n_per_m);
            on_point(&point);
            curve.push(point);
            (force_sum, n) = (0.0, 0);
        }
    }
    Ok(PassResult {
        x_m: x,
        peak_normal_force_n_per_m: peak,
        work_j_per_m: tool.map(|w| sim.walls[w].work).sum(),
        broken_tension: 0,
        broken_shear: 0,
        curve,
    })
}
