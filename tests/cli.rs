//! The command line's main job on a small coarse block: `rockcut sweep` writes, besides its
//! summary, each case's folder as `rockcut cut` writes it (the same numbers), `rockcut chips`
//! counts a sweep case again from its saved state, and a spacing given twice is refused before
//! anything runs.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh scratch folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rockcut-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `rockcut <args>` on the coarse 8 × 3.5 cm block of the library tests (grains × 2.5, seed 3,
/// 200× the real disc's rate).
fn rockcut(command: &str, dir: &Path, extra: &[&str]) -> Output {
    let coarse = [
        "--grain-scale",
        "2.5",
        "--block-width-mm",
        "80",
        "--block-height-mm",
        "35",
        "--rate-scale",
        "200",
        "--seed",
        "3",
    ];
    Command::new(env!("CARGO_BIN_EXE_rockcut"))
        .arg(command)
        .args(coarse)
        .arg("--specimen-cache")
        .arg(dir.join("specimens"))
        .args(extra)
        .output()
        .unwrap()
}

fn succeeded(out: &Output) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "failed:\n{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    stdout
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// A cut.json without its wall time (the one field that differs between two runs).
fn numbers_of(path: &Path) -> serde_json::Value {
    let mut v = json(path);
    v.as_object_mut().unwrap().remove("wall_time_s");
    v
}

#[test]
fn the_sweep_writes_every_case_as_a_cut_and_chips_recounts_one() {
    let dir = scratch("sweep");
    let sweep = dir.join("sweep");
    let out = rockcut(
        "sweep",
        &dir,
        &[
            "--spacings-mm",
            "20,30",
            "--threads",
            "2",
            "--out",
            sweep.to_str().unwrap(),
        ],
    );
    succeeded(&out);
    let summary = json(&sweep.join("sweep.json"));
    for name in ["sweep.csv", "specific_energy.png", "specific_energy.svg"] {
        assert!(sweep.join(name).is_file(), "{name}");
    }
    let cases = summary["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 2);
    for (case, s) in cases.iter().zip(["s20mm", "s30mm"]) {
        let folder = sweep.join(s);
        for name in [
            "cut.json",
            "force_pass_1.csv",
            "force_pass_2.csv",
            "force_penetration.png",
            "after_pass_1.png",
            "after_pass_2.png",
            "after_pass_1.svg",
            "particles.vtp",
            "breaks.vtp",
            "final_state.bin",
        ] {
            let len = std::fs::metadata(folder.join(name)).map_or(0, |m| m.len());
            assert!(len > 0, "{s}/{name} missing or empty");
        }
        let cut = numbers_of(&folder.join("cut.json"));
        for field in [
            "total_work_j_per_m",
            "chip_area_m2",
            "spacing_m",
            "chipping",
        ] {
            assert_eq!(cut[field], case[field], "{s}: {field}");
        }
        let wall = json(&folder.join("cut.json"))["wall_time_s"]
            .as_f64()
            .unwrap();
        assert!(wall > 0.0, "{s}: wall time {wall}");
    }

    // The same case run alone by `rockcut cut` gives the sweep case's numbers, all of them.
    let alone = dir.join("cut");
    let out = rockcut(
        "cut",
        &dir,
        &[
            "--spacing-mm",
            "30",
            "--threads",
            "1",
            "--out",
            alone.to_str().unwrap(),
        ],
    );
    succeeded(&out);
    assert_eq!(
        numbers_of(&alone.join("cut.json")),
        numbers_of(&sweep.join("s30mm/cut.json"))
    );

    // `chips` reads the sweep case's saved state: at the default neck limit (2 bonds) it
    // finds the chip area the sweep reported.
    let out = Command::new(env!("CARGO_BIN_EXE_rockcut"))
        .args([
            "chips",
            "--damage-thresholds",
            "none",
            "--neck-bonds",
            "2",
            "--cut-dir",
        ])
        .arg(sweep.join("s30mm"))
        .output()
        .unwrap();
    let text = succeeded(&out);
    let area = cases[1]["chip_area_m2"].as_f64().unwrap();
    let line = text
        .lines()
        .find(|l| l.contains("neck of at most   2 bonds"))
        .unwrap_or_else(|| panic!("no neck line in:\n{text}"));
    assert!(
        line.contains(&format!("chips {area:.3e} m²")),
        "sweep chip area {area:.3e} m², chips says: {line}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_spacing_given_twice_is_refused_before_anything_runs() {
    let dir = scratch("twice");
    let sweep = dir.join("sweep");
    let out = rockcut(
        "sweep",
        &dir,
        &[
            "--spacings-mm",
            "30,20,30",
            "--out",
            sweep.to_str().unwrap(),
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("--spacings-mm") && stderr.contains("each spacing once"),
        "{stderr}"
    );
    assert!(!dir.join("specimens").exists(), "a block was generated");
    assert!(!sweep.exists(), "the sweep's folder was created");
    std::fs::remove_dir_all(&dir).unwrap();
}
