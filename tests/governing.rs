//! The governing equation s/p = c σc² t / (E G_IC) over the paper's Table 4 (`tests/data/`, a
//! copy of the reference transcription): the estimators give what an independent fit of that
//! table gives (`../shared/reference/NOTES.md`: c ≈ 0.118 through the origin, uncentred
//! R² ≈ 0.69, Σy/Σx ≈ 0.155, a line with an intercept sloping down, centred R² 0.35,
//! correlation about −0.6), a table's bad rows are refused by row and column, and the `fit`
//! and `predict` commands print and write the same numbers.

use rockcut::governing::{cases_from_csv, fit};
use std::path::{Path, PathBuf};
use std::process::Command;

const TABLE_4: &str = include_str!("data/table4_lab_lcm_rocks.csv");

fn table_4_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/table4_lab_lcm_rocks.csv")
}

fn close(value: f64, expected: f64, tolerance: f64, what: &str) {
    assert!(
        (value - expected).abs() <= tolerance,
        "{what}: {value}, expected {expected} ± {tolerance}"
    );
}

#[test]
fn table_4_gives_the_independent_fit_by_every_estimator() {
    let cases = cases_from_csv(TABLE_4, Some(0.01)).unwrap();
    assert_eq!(cases.len(), 12);
    assert_eq!(cases[0].name, "Bunter sandstone");
    let f = fit(&cases).unwrap();
    close(f.c_through_origin, 0.118, 0.0005, "c through the origin");
    close(f.r2_uncentred, 0.69, 0.005, "uncentred R²");
    close(f.c_ratio_of_sums, 0.155, 0.0005, "Σy/Σx");
    let line = f.free_line.unwrap();
    assert!(
        line.slope < 0.0,
        "the free line slopes down: {}",
        line.slope
    );
    close(line.r2_centred, 0.35, 0.005, "centred R²");
    close(line.correlation, -0.6, 0.01, "correlation");
    // The paper's printed 0.14 is none of these; its R² 0.68 is near the uncentred one.
    assert!((f.c_through_origin - 0.14).abs() > 0.02);
}

#[test]
fn k_ic_stands_in_for_a_missing_g_ic() {
    // The same table without its G_IC column: G = K² / E, which Table 4's own G_IC follow to
    // 2–3 digits for 10 of 12 rocks, so c moves a little, not a lot.
    let without_g: String = TABLE_4
        .lines()
        .map(|l| {
            let cols: Vec<&str> = l.split(',').collect();
            if l.starts_with('#') || cols.len() < 8 {
                l.to_string()
            } else {
                [&cols[..7], &cols[8..]].concat().join(",")
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    let header = without_g.lines().find(|l| !l.starts_with('#')).unwrap();
    assert!(
        header.contains("K_IC") && !header.contains("G_IC"),
        "{header}"
    );
    let f = fit(&cases_from_csv(&without_g, Some(0.01)).unwrap()).unwrap();
    close(f.c_through_origin, 0.1146, 0.0005, "c from K_IC");
}

#[test]
fn bad_rows_are_refused_by_row_and_column() {
    let header = "rock,sigma_c_MPa,E_GPa,G_IC_N_per_m,optimum_s_over_p\n";
    let err = |body: &str, t: Option<f64>| {
        cases_from_csv(&format!("{header}{body}"), t)
            .unwrap_err()
            .to_string()
    };
    let e = err("granite,174,-42.6,49.56,10\n", Some(0.01));
    assert!(e.contains("granite: E_GPa") && e.contains("-42.6"), "{e}");
    let e = err("granite,174,42.6,,10\n", Some(0.01));
    assert!(
        e.contains("granite: G_IC_N_per_m") && e.contains("K_IC"),
        "{e}"
    );
    let e = err("granite,174,42.6,49.56,10\n", None);
    assert!(e.contains("granite: tip_width_mm"), "{e}");
    let e = err("granite,hard,42.6,49.56,10\n", Some(0.01));
    assert!(
        e.contains("cases table") && e.contains("sigma_c_MPa"),
        "{e}"
    );
    let e = cases_from_csv("rock,E_GPa\nx,1\n", Some(0.01))
        .unwrap_err()
        .to_string();
    assert!(e.contains("sigma_c_MPa"), "a missing column is named: {e}");
    let e = err("granite,174,42.6,1e-310,10\n", Some(0.01));
    assert!(
        e.contains("granite: G_IC_N_per_m") && e.contains("normal"),
        "a subnormal: {e}"
    );
    let e = err(",174,42.6,49.56,0\n", Some(0.01));
    assert!(e.contains("row 1: optimum_s_over_p"), "{e}");
    let one = cases_from_csv(&format!("{header}granite,174,42.6,49.56,10\n"), Some(0.01)).unwrap();
    let e = fit(&one).unwrap_err().to_string();
    assert!(e.contains("at least 2"), "{e}");
}

fn rockcut(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_rockcut"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn the_commands_print_and_write_the_fit_and_refuse_bad_values() {
    let dir = std::env::temp_dir().join(format!("rockcut-governing-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("fit.json");
    let table = table_4_path();
    let args = [
        "fit",
        "--cases",
        table.to_str().unwrap(),
        "--tip-width-mm",
        "10",
        "--json",
        json.to_str().unwrap(),
    ];
    let out = rockcut(&args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(
        stdout.contains("Busan tuff") && stdout.contains("0.1183"),
        "{stdout}"
    );
    let written: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&json).unwrap()).unwrap();
    close(
        written["fit"]["c_through_origin"].as_f64().unwrap(),
        0.118,
        0.0005,
        "c in fit.json",
    );
    assert_eq!(written["cases"].as_array().unwrap().len(), 12);
    // A second run refuses to overwrite what the first wrote.
    let again = rockcut(&args);
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("fit.json"));

    // Table 3, row 1 (the paper's Idaho basalt): Eq. 10 gives s/p 9.34, s 37.4 mm at 4 mm.
    let out = rockcut(&[
        "predict",
        "--sigma-c-mpa",
        "28.4",
        "--e-gpa",
        "8.74",
        "--g-ic-n-per-m",
        "97.1",
        "--penetration-mm",
        "4",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert!(stdout.contains("optimum s/p 9.34, s = 37.4 mm"), "{stdout}");

    let out = rockcut(&[
        "predict",
        "--sigma-c-mpa",
        "28.4",
        "--e-gpa",
        "-8.74",
        "--k-ic-mpa-sqrt-m",
        "0.81",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(stderr.contains("`e_gpa`: -8.74"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}
