//! The governing-equation commands: `predict` (the optimum s/p of one rock) and `fit` (the
//! coefficient over a table of cases), `s/p = c σc² t / (E G_IC)`.

use crate::report::{to_json, write_new};
use clap::Args;
use rockcut::Error;
use rockcut::error::check_positive;
use rockcut::governing::{
    GoverningFit, OptimumCase, PAPER_LAB_C, PAPER_SYNTHETIC_C, RockAndTip, cases_from_csv, fit,
    g_ic_from_k_ic,
};
use std::path::PathBuf;

#[derive(Args)]
#[command(group(clap::ArgGroup::new("toughness").required(true).args(["g_ic_n_per_m", "k_ic_mpa_sqrt_m"])))]
pub(crate) struct PredictArgs {
    /// Uniaxial compressive strength σc (MPa).
    #[arg(long)]
    sigma_c_mpa: f64,
    /// Young's modulus E (GPa).
    #[arg(long)]
    e_gpa: f64,
    /// Fracture energy G_IC (N/m).
    #[arg(long)]
    g_ic_n_per_m: Option<f64>,
    /// Fracture toughness K_IC (MPa√m), instead of G_IC: G_IC = K_IC² / E, as in the paper's
    /// Table 4.
    #[arg(long)]
    k_ic_mpa_sqrt_m: Option<f64>,
    /// Cutter tip width t (mm).
    #[arg(long, default_value_t = 8.4)]
    tip_width_mm: f64,
    /// A coefficient of your own (from `rockcut fit`), besides the paper's two.
    #[arg(long)]
    c: Option<f64>,
    /// Penetration p (mm): also give the optimum spacing s = (s/p) p.
    #[arg(long)]
    penetration_mm: Option<f64>,
}

pub(crate) fn run_predict(args: &PredictArgs) -> Result<(), Error> {
    for (field, value) in [
        ("sigma_c_mpa", Some(args.sigma_c_mpa)),
        ("e_gpa", Some(args.e_gpa)),
        ("g_ic_n_per_m", args.g_ic_n_per_m),
        ("k_ic_mpa_sqrt_m", args.k_ic_mpa_sqrt_m),
        ("tip_width_mm", Some(args.tip_width_mm)),
        ("c", args.c),
        ("penetration_mm", args.penetration_mm),
    ] {
        if let Some(v) = value {
            check_positive(field, v)?;
        }
    }
    let e_pa = args.e_gpa * 1e9;
    let g_ic = match (args.g_ic_n_per_m, args.k_ic_mpa_sqrt_m) {
        (Some(g), _) => g,
        (None, Some(k)) => g_ic_from_k_ic(k * 1e6, e_pa)?,
        (None, None) => {
            return Err(Error::invalid(
                "g_ic_n_per_m",
                "missing",
                "--g-ic-n-per-m, or --k-ic-mpa-sqrt-m to derive it",
            ));
        }
    };
    let rock = RockAndTip::new(
        "rock",
        args.sigma_c_mpa * 1e6,
        e_pa,
        g_ic,
        args.tip_width_mm * 1e-3,
    )?;
    println!(
        "σc² t / (E G_IC) = {:.4} (G_IC {g_ic:.2} N/m, t {} mm)",
        rock.brittleness_term(),
        args.tip_width_mm
    );
    let mut coefficients = vec![
        (PAPER_SYNTHETIC_C, "the paper's Eq. 10, synthetic rocks"),
        (PAPER_LAB_C, "the paper's Eq. 12, laboratory rocks"),
    ];
    if let Some(c) = args.c {
        coefficients.push((c, "yours"));
    }
    for (c, source) in coefficients {
        let s_over_p = rock.optimum_s_over_p(c)?;
        let spacing = args.penetration_mm.map_or(String::new(), |p| {
            format!(", s = {:.1} mm at p = {p} mm", s_over_p * p)
        });
        println!("  c = {c} ({source}): optimum s/p {s_over_p:.2}{spacing}");
    }
    Ok(())
}

#[derive(Args)]
pub(crate) struct FitArgs {
    /// CSV table of cases with a header row (`#` lines are comments), e.g. the paper's Table 4;
    /// the columns: rock (optional), sigma_c_MPa, E_GPa, G_IC_N_per_m or K_IC_MPa_sqrt_m,
    /// tip_width_mm (optional), optimum_s_over_p; others are ignored.
    #[arg(long)]
    cases: PathBuf,
    /// Tip width (mm) of the rows without a tip_width_mm (the paper takes 10 mm for Table 4).
    #[arg(long)]
    tip_width_mm: Option<f64>,
    /// Also write the fit and its cases as JSON to this file (never overwritten).
    #[arg(long)]
    json: Option<PathBuf>,
}

pub(crate) fn run_fit(args: &FitArgs) -> Result<(), Error> {
    if let Some(t) = args.tip_width_mm {
        check_positive("tip_width_mm", t)?;
    }
    let text = std::fs::read_to_string(&args.cases).map_err(|e| Error::io(&args.cases, e))?;
    let cases = cases_from_csv(&text, args.tip_width_mm.map(|t| t * 1e-3))?;
    let result = fit(&cases)?;
    print_fit(&cases, &result);
    if let Some(path) = &args.json {
        let summary = serde_json::json!({ "fit": result, "cases": cases });
        write_new(path, &to_json(&summary))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

fn print_fit(cases: &[OptimumCase], f: &GoverningFit) {
    println!(
        "{:<24} {:>16} {:>8} {:>12}",
        "case", "σc² t/(E G_IC)", "s/p", "c·x, c below"
    );
    for case in cases {
        let x = case.rock.brittleness_term();
        println!(
            "{:<24} {:>16.3} {:>8.3} {:>12.3}",
            case.name,
            x,
            case.optimum_s_over_p,
            f.c_through_origin * x
        );
    }
    println!(
        "{} cases. c by least squares through the origin (Σxy/Σx²): {:.4}, uncentred R² {:.3}",
        f.cases, f.c_through_origin, f.r2_uncentred
    );
    println!("c as the ratio of sums (Σy/Σx): {:.4}", f.c_ratio_of_sums);
    match &f.free_line {
        Some(line) => println!(
            "a line with an intercept: s/p = {:.4} x + {:.3}, centred R² {:.3} (correlation {:+.3})",
            line.slope, line.intercept, line.r2_centred, line.correlation
        ),
        None => println!("a line with an intercept: none (the cases have no spread)"),
    }
    println!(
        "the paper: c = {PAPER_SYNTHETIC_C} (Eq. 10, synthetic rocks, R² 0.78), \
         {PAPER_LAB_C} (Eq. 12, laboratory rocks, R² 0.68), estimator not stated"
    );
}
