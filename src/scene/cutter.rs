//! The disc cutter seen in the 2D section: how deep it is at each moment of a pass (the paper's
//! Eq. 5–6, or a constant speed), and its outline (a flat tip with inclined flanks).

use crate::error::{Error, Result, check_range};
use crate::math::{Real, Vec2};
use serde::{Deserialize, Serialize};

/// How the cutter's depth below the surface follows time during one pass.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Profile {
    /// The section sees the rim of a disc of radius `cutter_radius_m` that rolls at
    /// `translational_speed_m_per_s` (paper Eq. 5–6): the contact point moves along the rim at
    /// `v_a = v_t θ / sin θ`, the depth is `Rc (cos δ − cos θ)` with `δ = θ − v_a τ / Rc`, so the
    /// cutter slows to rest at full depth and then leaves as the disc rolls on.
    Disc {
        cutter_radius_m: Real,
        translational_speed_m_per_s: Real,
    },
    /// In at a constant speed to full depth, and out at the same speed.
    ConstantSpeed { speed_m_per_s: Real },
}

impl Profile {
    /// The paper's mini disc cutter: Rc = 63.5 mm rolling at 0.254 m/s.
    pub fn paper_disc() -> Self {
        Profile::Disc {
            cutter_radius_m: 0.0635,
            translational_speed_m_per_s: 0.254,
        }
    }

    pub fn validate(&self, penetration_m: Real) -> Result<()> {
        match *self {
            Profile::Disc {
                cutter_radius_m,
                translational_speed_m_per_s,
            } => {
                check_range(
                    "cutter_radius_m",
                    cutter_radius_m,
                    1e-3,
                    10.0,
                    "1 mm to 10 m",
                )?;
                if penetration_m >= cutter_radius_m {
                    return Err(Error::invalid(
                        "penetration_m",
                        penetration_m,
                        "less than the cutter radius",
                    ));
                }
                check_range(
                    "translational_speed_m_per_s",
                    translational_speed_m_per_s,
                    1e-4,
                    100.0,
                    "1e-4 to 100 m/s",
                )
            }
            Profile::ConstantSpeed { speed_m_per_s } => check_range(
                "speed_m_per_s",
                speed_m_per_s,
                1e-4,
                100.0,
                "1e-4 to 100 m/s",
            ),
        }
    }
}

/// One pass of the cutter: in to `penetration_m` and out again, with time compressed by
/// `rate_scale` (≥ 1; the loading-rate speed knob: 100 runs the pass 100× faster).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pass {
    pub penetration_m: Real,
    pub profile: Profile,
    pub rate_scale: Real,
}

impl Pass {
    pub fn validate(&self) -> Result<()> {
        check_range(
            "penetration_m",
            self.penetration_m,
            1e-5,
            1.0,
            "10 µm to 1 m",
        )?;
        check_range("rate_scale", self.rate_scale, 1.0, 1e6, "1 to 1e6")?;
        self.profile.validate(self.penetration_m)
    }

    /// Time to full depth (s, simulated, after rate scaling).
    pub fn loading_time_s(&self) -> Real {
        let unscaled = match self.profile {
            Profile::Disc {
                cutter_radius_m,
                translational_speed_m_per_s,
            } => cutter_radius_m * self.contact_angle().sin() / translational_speed_m_per_s,
            Profile::ConstantSpeed { speed_m_per_s } => self.penetration_m / speed_m_per_s,
        };
        unscaled / self.rate_scale
    }

    /// Time for the whole pass, in and out (s, simulated).
    pub fn duration_s(&self) -> Real {
        2.0 * self.loading_time_s()
    }

    /// Contact angle θ at full penetration (rad); zero for the constant-speed profile.
    pub fn contact_angle(&self) -> Real {
        match self.profile {
            Profile::Disc {
                cutter_radius_m, ..
            } => ((cutter_radius_m - self.penetration_m) / cutter_radius_m).acos(),
            Profile::ConstantSpeed { .. } => 0.0,
        }
    }

    /// Depth below the surface (m) at time `t` since the pass began; zero before and after.
    pub fn depth_at(&self, t: Real) -> Real {
        let t_load = self.loading_time_s();
        if !(0.0..=2.0 * t_load).contains(&t) {
            return 0.0;
        }
        match self.profile {
            Profile::Disc {
                cutter_radius_m, ..
            } => {
                let theta = self.contact_angle();
                // δ runs from θ to −θ at a constant rate over the pass.
                let delta = theta * (1.0 - t / t_load);
                (cutter_radius_m * (delta.cos() - theta.cos())).max(0.0)
            }
            Profile::ConstantSpeed { .. } => self.penetration_m * (1.0 - (t / t_load - 1.0).abs()),
        }
    }
}

/// The outline of the cutter's section as segments, tip centred at `x` and at height `y_tip`:
/// a flat tip of width `tip_width_m`, and flanks rising outwards at `flank_angle_rad` from the
/// vertical up to `height_m` above the tip.
pub fn outline(
    x: Real,
    y_tip: Real,
    tip_width_m: Real,
    flank_angle_rad: Real,
    height_m: Real,
) -> Vec<(Vec2, Vec2)> {
    let half = 0.5 * tip_width_m;
    let spread = height_m * flank_angle_rad.tan();
    let left_top = Vec2::new(x - half - spread, y_tip + height_m);
    let left_tip = Vec2::new(x - half, y_tip);
    let right_tip = Vec2::new(x + half, y_tip);
    let right_top = Vec2::new(x + half + spread, y_tip + height_m);
    vec![
        (left_top, left_tip),
        (left_tip, right_tip),
        (right_tip, right_top),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_pass() -> Pass {
        Pass {
            penetration_m: 0.004,
            profile: Profile::paper_disc(),
            rate_scale: 1.0,
        }
    }

    #[test]
    fn disc_profile_reaches_p_slowing_to_rest_and_unloads() {
        let pass = paper_pass();
        // Eq. 5–6 with Rc 63.5 mm, p 4 mm: θ = 0.357 rad, full depth after Rc sin θ / v_t.
        assert!((pass.contact_angle() - 0.3571).abs() < 1e-3);
        let t_load = pass.loading_time_s();
        assert!((t_load - 0.0635 * 0.3571_f64.sin() / 0.254).abs() < 1e-4);
        assert!((pass.depth_at(t_load) - 0.004).abs() < 1e-12);
        assert_eq!(pass.depth_at(0.0), 0.0);
        assert!(pass.depth_at(2.0 * t_load).abs() < 1e-12);
        // Speed decreasing to zero at full depth: Eq. 6, v = v_a sin δ.
        let n = 1000;
        let dt = t_load / n as f64;
        let mut last_speed = f64::INFINITY;
        for k in 0..n {
            let speed = (pass.depth_at((k + 1) as f64 * dt) - pass.depth_at(k as f64 * dt)) / dt;
            assert!(
                speed > 0.0 && speed <= last_speed + 1e-9,
                "step {k}: {speed}"
            );
            last_speed = speed;
        }
        assert!(last_speed < 1e-3 * 0.254);
        // Initial vertical speed v_a sin θ = v_t θ.
        let v0 = pass.depth_at(dt) / dt;
        assert!((v0 - 0.254 * pass.contact_angle()).abs() < 1e-3 * v0);
        // Symmetric unloading.
        for k in 0..=10 {
            let t = k as f64 * 0.1 * t_load;
            assert!((pass.depth_at(t) - pass.depth_at(2.0 * t_load - t)).abs() < 1e-12);
        }
    }

    #[test]
    fn rate_scale_compresses_time_only() {
        let slow = paper_pass();
        let fast = Pass {
            rate_scale: 50.0,
            ..slow
        };
        assert!((fast.duration_s() * 50.0 - slow.duration_s()).abs() < 1e-12);
        assert_eq!(
            fast.depth_at(0.3 * fast.duration_s()),
            slow.depth_at(0.3 * slow.duration_s())
        );
    }

    #[test]
    fn constant_speed_profile_is_a_triangle() {
        let pass = Pass {
            penetration_m: 0.004,
            profile: Profile::ConstantSpeed { speed_m_per_s: 0.1 },
            rate_scale: 1.0,
        };
        assert!((pass.loading_time_s() - 0.04).abs() < 1e-12);
        assert!((pass.depth_at(0.02) - 0.002).abs() < 1e-12);
        assert!((pass.depth_at(0.06) - 0.002).abs() < 1e-12);
    }

    #[test]
    fn bad_passes_are_rejected() {
        let bad = |pass: Pass, field: &str| {
            let e = pass.validate().unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        };
        bad(
            Pass {
                penetration_m: 0.0,
                ..paper_pass()
            },
            "penetration_m",
        );
        bad(
            Pass {
                penetration_m: f64::NAN,
                ..paper_pass()
            },
            "penetration_m",
        );
        bad(
            Pass {
                rate_scale: 0.5,
                ..paper_pass()
            },
            "rate_scale",
        );
        bad(
            Pass {
                penetration_m: 0.07,
                ..paper_pass()
            },
            "penetration_m",
        );
    }

    #[test]
    fn outline_is_a_flat_tip_with_flanks() {
        let segments = outline(0.1, -0.001, 0.0084, 0.35, 0.01);
        assert_eq!(segments.len(), 3);
        let tip = segments[1];
        assert!(((tip.1.x - tip.0.x) - 0.0084).abs() < 1e-12);
        assert_eq!(tip.0.y, -0.001);
        assert!(segments[0].0.x < tip.0.x && segments[2].1.x > tip.1.x);
    }
}
