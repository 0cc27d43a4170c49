//! The LCM scene on a small coarse block: it runs in seconds, closes its energy balance, is
//! deterministic across thread counts, and rejects bad scene values before running.

use rockcut::scene::lcm::{LcmParams, LcmResult, run_lcm};

mod common;
use common::{coarse_basalt, coarse_block, coarse_lcm};

fn params(threads: usize) -> LcmParams {
    coarse_lcm(threads)
}

fn run(threads: usize) -> LcmResult {
    run_lcm(
        &coarse_basalt(),
        coarse_block(),
        &params(threads),
        &mut |_| {},
    )
    .unwrap()
    .0
}

#[test]
fn small_cut_runs_balances_energy_and_is_deterministic() {
    let t = std::time::Instant::now();
    let one = run(1);
    println!(
        "{} disks, {} steps in {:.2?}: work {:.1} + {:.1} J/m, peaks {:.3e} / {:.3e} N/m, \
         chips {:.3e} m², {:?}, balance error {:.2e}",
        one.particles,
        one.steps,
        t.elapsed(),
        one.passes[0].work_j_per_m,
        one.passes[1].work_j_per_m,
        one.passes[0].peak_normal_force_n_per_m,
        one.passes[1].peak_normal_force_n_per_m,
        one.chip_area_m2,
        one.chipping,
        one.energy_balance_error
    );
    assert_eq!(one.passes.len(), 2);
    for pass in &one.passes {
        assert!(pass.work_j_per_m > 0.0);
        assert!(pass.peak_normal_force_n_per_m > 0.0);
        let deepest = pass
            .curve
            .iter()
            .map(|q| q.penetration_m)
            .fold(0.0, f64::max);
        assert!((deepest - 0.004).abs() < 2e-4, "deepest {deepest}");
    }
    assert!(
        one.energy_balance_error < 0.01,
        "{}",
        one.energy_balance_error
    );
    assert!(
        (one.total_work_j_per_m - one.energy.boundary_work).abs()
            < 1e-9 * one.total_work_j_per_m.abs().max(1.0)
    );
    let two = run(2);
    assert_eq!(one, two, "1 and 2 threads must give identical results");
}

#[test]
fn bad_scene_values_are_rejected_before_running() {
    let material = coarse_basalt();
    let check = |p: LcmParams, field: &str| {
        let e = match run_lcm(&material, coarse_block(), &p, &mut |_| {}) {
            Ok(_) => panic!("{field}: accepted"),
            Err(e) => e.to_string(),
        };
        assert!(e.contains(field) && e.contains("allowed"), "{e}");
    };
    check(
        LcmParams {
            penetration_m: 0.0,
            ..params(1)
        },
        "penetration_m",
    );
    check(
        LcmParams {
            penetration_m: -0.001,
            ..params(1)
        },
        "penetration_m",
    );
    check(
        LcmParams {
            penetration_m: 0.03,
            ..params(1)
        },
        "penetration_m",
    );
    check(
        LcmParams {
            spacing_m: 0.005,
            ..params(1)
        },
        "spacing_m",
    );
    check(
        LcmParams {
            first_pass_x_m: Some(0.001),
            ..params(1)
        },
        "first_pass_x_m",
    );
    check(
        LcmParams {
            spacing_m: 0.2,
            ..params(1)
        },
        "first_pass_x_m",
    );
    check(
        LcmParams {
            rate_scale: 0.0,
            ..params(1)
        },
        "rate_scale",
    );
}
