//! The cut's parameters and what each of its passes records: the cutting rig, which runs a
//! pass, and the LCM scene, which runs the two passes of a cut (and imports the rig), both use
//! them, as does the scene description.

use super::check_steps;
use super::cutter::{Pass, Profile, Section};
use crate::chips::MainChipRule;
use crate::dem::math::Real;
use crate::dem::sim::SimConfig;
use crate::error::{Bounds, Error, Result, check_range};
use serde::{Deserialize, Serialize};

/// Width and height of the rock block (m).
pub const BLOCK_SIZE_M: Bounds = Bounds::new(1e-3, 10.0, "1 mm to 10 m");
/// Width of the cutter's flat tip (m).
pub const TIP_WIDTH_M: Bounds = Bounds::new(1e-4, 1.0, "0.1 mm to 1 m");
/// Inclination of the cutter's flanks from the vertical (degrees).
pub const FLANK_ANGLE_DEG: Bounds = Bounds::new(0.0, 80.0, "0 to 80 degrees from the vertical");
/// Friction coefficient between the cutter and the rock.
pub const TOOL_FRICTION: Bounds = Bounds::new(0.0, 10.0, "0 to 10");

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
    /// Radius of the two edges where the tip meets the flanks (m); 0: sharp, as the paper's.
    /// The tip width stays the width between the flank lines at the tip's level.
    pub edge_radius_m: Real,
    pub profile: Profile,
    /// Loading-rate scaling: each pass runs this many times faster than the real disc (≥ 1).
    pub rate_scale: Real,
    /// Friction between cutter and rock.
    pub tool_friction: Real,
    /// A force–penetration point every this many steps.
    pub record_every_steps: u64,
    /// Smallest detached cluster (particles) that counts as the main chip between the grooves.
    pub main_chip_min_particles: usize,
    /// Smallest main chip as a fraction of p·s, the ridge between the grooves (see
    /// `chips::MainChipRule`). 0.1: the paper's chips are 0.35–0.76 of p·s, the fragments
    /// that spall off a groove's rim in these runs 0.03–0.05.
    pub main_chip_min_ridge_fraction: Real,
    /// Chip criterion. None: a chip is a bonded cluster not connected to the base. Some(f):
    /// bonds touching a particle that lost more than the fraction f of its bonds (crushed zone,
    /// crack faces) do not connect, so a slab hanging on crushed material counts as detached.
    pub chip_damage_threshold: Option<Real>,
    /// Chip criterion for hinged slabs: the ridge between the grooves counts as a chip when a
    /// cut of at most this many intact bonds frees it from the base (`chips::hinged_slab`),
    /// as a slab whose cracks have run all round it but for a ligament of a grain or so stays
    /// attached otherwise. 0: only loose clusters count.
    pub chip_max_neck_bonds: usize,
    /// Frozen far field, a speed knob (its cost: docs/performance.md): particles whose centre
    /// lies farther than this sideways from the nearer pass are held in place (m). None: none.
    pub freeze_beyond_m: Option<Real>,
    /// Likewise the particles whose centre lies deeper than this below the top (m).
    pub freeze_below_m: Option<Real>,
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
            edge_radius_m: 0.0,
            profile: Profile::paper_disc(),
            rate_scale: 25.0,
            tool_friction: 0.0,
            record_every_steps: 100,
            main_chip_min_particles: 10,
            main_chip_min_ridge_fraction: 0.1,
            chip_damage_threshold: None,
            chip_max_neck_bonds: 2,
            freeze_beyond_m: None,
            freeze_below_m: None,
            sim: SimConfig::default(),
        }
    }
}

impl LcmParams {
    /// What counts as the main chip.
    pub fn main_chip_rule(&self) -> MainChipRule {
        MainChipRule {
            min_particles: self.main_chip_min_particles,
            min_ridge_fraction: self.main_chip_min_ridge_fraction,
        }
    }

    /// Positions of the two passes (m).
    pub fn pass_positions(&self, block_width_m: Real) -> (Real, Real) {
        let x1 = self
            .first_pass_x_m
            .unwrap_or(0.5 * (block_width_m - self.spacing_m));
        (x1, x1 + self.spacing_m)
    }

    /// The same cut with both passes moved sideways by `shift_m` from where they are now on
    /// a block `block_width_m` wide: an ensemble's perturbation of one packing by less than a
    /// grain. A shift of 0 leaves the settings as they are, to the bit.
    pub fn shifted(&self, shift_m: Real, block_width_m: Real) -> LcmParams {
        let mut p = self.clone();
        if shift_m != 0.0 {
            p.first_pass_x_m = Some(self.pass_positions(block_width_m).0 + shift_m);
        }
        p
    }

    /// Checks the scene against the block before anything runs.
    pub fn validate(&self, block_width_m: Real, block_height_m: Real) -> Result<()> {
        BLOCK_SIZE_M.check("block_width_m", block_width_m)?;
        BLOCK_SIZE_M.check("block_height_m", block_height_m)?;
        self.pass().validate()?; // the penetration (10 µm to 1 m), rate and profile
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
        TIP_WIDTH_M.check("tip_width_m", self.tip_width_m)?;
        FLANK_ANGLE_DEG.check("flank_angle_deg", self.flank_angle_deg)?;
        let section = self.section();
        // Shown rounded down, so that the bound as printed is allowed.
        let max_edge = (section.max_edge_radius_m() * 1e6).floor() * 1e-6;
        check_range(
            "edge_radius_m",
            self.edge_radius_m,
            0.0,
            max_edge,
            &format!("0 to {max_edge:.6} m (the two roundings meet in the middle of the tip)"),
        )?;
        if !(self.spacing_m.is_finite() && self.spacing_m >= self.tip_width_m) {
            return Err(Error::invalid(
                "spacing_m",
                self.spacing_m,
                &format!("at least the tip width ({:.4} m)", self.tip_width_m),
            ));
        }
        let (x1, x2) = self.pass_positions(block_width_m);
        let half = section.half_reach_m();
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
        TOOL_FRICTION.check("tool_friction", self.tool_friction)?;
        self.main_chip_rule().validate()?;
        if let Some(f) = self.chip_damage_threshold {
            check_range("chip_damage_threshold", f, 0.0, 1.0, "0 to 1")?;
        }
        if self.chip_max_neck_bonds > 1000 {
            return Err(Error::invalid(
                "chip_max_neck_bonds",
                self.chip_max_neck_bonds,
                "0 to 1000",
            ));
        }
        check_steps("record_every_steps", self.record_every_steps, 1)?;
        if let Some(d) = self.freeze_beyond_m {
            // A tip width beyond the cutter's reach: no held grain can touch it.
            let near = half + self.tip_width_m;
            check_range(
                "freeze_beyond_m",
                d,
                near,
                block_width_m,
                &format!(
                    "{near:.4} m (the cutter's half width and a tip width) to the block width \
                     {block_width_m} m"
                ),
            )?;
        }
        if let Some(d) = self.freeze_below_m {
            let reach = self.tool_height_m();
            check_range(
                "freeze_below_m",
                d,
                reach,
                block_height_m,
                &format!(
                    "{reach:.4} m (the cutter's flank height, 2p + t) to the block height \
                     {block_height_m} m"
                ),
            )?;
        }
        self.sim.validate()
    }

    /// Whether a particle centred at `(x, y)` (y ≤ 0 in the block) is in the frozen far field:
    /// outside the passes by more than `freeze_beyond_m`, or deeper than `freeze_below_m`.
    pub fn frozen(&self, x: Real, y: Real, block_width_m: Real) -> bool {
        let (x1, x2) = self.pass_positions(block_width_m);
        let sideways = (x1 - x).max(x - x2).max(0.0);
        self.freeze_beyond_m.is_some_and(|d| sideways > d)
            || self.freeze_below_m.is_some_and(|d| -y > d)
    }

    /// The depth profile of one pass.
    pub fn pass(&self) -> Pass {
        Pass {
            penetration_m: self.penetration_m,
            profile: self.profile,
            rate_scale: self.rate_scale,
        }
    }

    /// The cutter's section.
    pub fn section(&self) -> Section {
        Section {
            tip_width_m: self.tip_width_m,
            flank_angle_rad: self.flank_angle_deg.to_radians(),
            edge_radius_m: self.edge_radius_m,
            height_m: self.tool_height_m(),
        }
    }

    /// Flank height above the tip: deeper than the cut, so the rock never reaches its top.
    pub(crate) fn tool_height_m(&self) -> Real {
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

impl PassResult {
    /// The mean normal force over the pass (N per m depth): the mean of its points, each the
    /// mean of the same number of steps, so the mean over the recorded steps; 0 for a pass
    /// without points. A method, not a field, so saved rigs keep their layout.
    pub fn mean_normal_force_n_per_m(&self) -> Real {
        if self.curve.is_empty() {
            return 0.0;
        }
        let sum: Real = self.curve.iter().map(|q| q.normal_force_n_per_m).sum();
        sum / self.curve.len() as Real
    }
}
