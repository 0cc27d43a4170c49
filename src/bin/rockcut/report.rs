//! What several commands print and write: cut lines and summaries, JSON, files, spinners.

use indicatif::{ProgressBar, ProgressStyle};
use rockcut::Error;
use rockcut::ensemble::CutNumbers;
use rockcut::output::picture::{self, Series};
use rockcut::scene::lcm::LcmResult;
use std::path::Path;
use std::time::{Duration, Instant};

/// Plots `series` into `dir` twice, as `{stem}.svg` and `{stem}.png`, both with their words.
pub(crate) fn plot_svg_and_png(
    dir: &Path,
    stem: &str,
    title: &str,
    (x_label, y_label): (&str, &str),
    series: &[Series],
) -> Result<(), Error> {
    for ext in ["svg", "png"] {
        let path = dir.join(format!("{stem}.{ext}"));
        picture::plot_curves(&path, title, x_label, y_label, series)?;
    }
    Ok(())
}

/// "1 bond", "3 bonds".
pub(crate) fn bonds(n: usize) -> String {
    format!("{n} bond{}", if n == 1 { "" } else { "s" })
}

/// One case's line: its works, peak forces, chip areas and specific energy.
pub(crate) fn print_cut(r: &CutNumbers) {
    let se = match (r.specific_energy_j_per_m3, r.main_chip_neck_bonds) {
        (Some(e), Some(neck)) if neck > 0 => {
            format!(
                "specific energy {e:.3e} J/m³ (main chip hinged by {})",
                bonds(neck)
            )
        }
        (Some(e), _) => format!("specific energy {e:.3e} J/m³"),
        (None, _) => "isolated chipping (groove)".to_string(),
    };
    println!(
        "  s {:5.1} mm (s/p {:5.2}): work {:7.1} + {:7.1} J/m, peak force {:6.1} / {:6.1} kN/m, \
         chip area {:.3e} m² (outline {:.3e} m²), {se}",
        1e3 * r.spacing_m,
        r.s_over_p,
        r.passes[0].work_j_per_m,
        r.passes[1].work_j_per_m,
        r.passes[0].peak_normal_force_n_per_m / 1e3,
        r.passes[1].peak_normal_force_n_per_m / 1e3,
        r.chip_area_m2,
        r.chip_outline_area_m2
    );
}

/// A cut's result without its long lists (curves go to CSV, chip particle lists are dropped).
pub(crate) fn cut_summary(r: &LcmResult) -> serde_json::Value {
    let mut v = without_curves(r);
    if let Some(obj) = v.as_object_mut() {
        // Each pass's mean force, which an ensemble summarises (a method, so not serialised).
        if let Some(passes) = obj.get_mut("passes").and_then(|p| p.as_array_mut()) {
            for (pass, r) in passes.iter_mut().zip(&r.passes) {
                if let Some(pass) = pass.as_object_mut() {
                    let mean = r.mean_normal_force_n_per_m();
                    pass.insert("mean_normal_force_n_per_m".into(), mean.into());
                }
            }
        }
        obj.remove("debris");
        // Each chip's outline goes with the chip below.
        obj.remove("chip_outline_areas_m2");
        obj.insert(
            "chips".into(),
            serde_json::json!(
                r.debris
                    .chips
                    .iter()
                    .enumerate()
                    .map(|(k, c)| serde_json::json!({
                        "particles": c.particles.len(),
                        "area_m2": c.area_m2,
                        "outline_area_m2": r.chip_outline_areas_m2.get(k),
                        "centroid_m": [c.centroid.x, c.centroid.y],
                        "neck_bonds": c.neck_bonds,
                    }))
                    .collect::<Vec<_>>()
            ),
        );
    }
    v
}

pub(crate) fn print_written(out: &Path, started: Instant) {
    println!(
        "wrote {} ({:.0} s)",
        out.display(),
        started.elapsed().as_secs_f64()
    );
}

/// JSON without any curve, at any depth: the curves go to CSV, and a calibration log keeps the
/// numbers, not the runs.
pub(crate) fn without_curves<T: serde::Serialize>(value: &T) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(obj) => {
                obj.remove("curve");
                obj.values_mut().for_each(strip);
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let mut v = serde_json::to_value(value).expect("results serialize");
    strip(&mut v);
    v
}

pub(crate) fn to_json<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string_pretty(value).expect("results serialize")
}

pub(crate) fn write_file(path: &Path, text: &str) -> Result<(), Error> {
    std::fs::write(path, text).map_err(|e| Error::io(path, e))
}

/// Writes a file that must not exist yet (user files are never overwritten).
pub(crate) fn write_new(path: &Path, text: &str) -> Result<(), Error> {
    refuse_overwrite(path)?;
    write_file(path, text)
}

pub(crate) fn refuse_overwrite(path: &Path) -> Result<(), Error> {
    if path.exists() {
        return Err(Error::invalid(
            "output",
            path.display(),
            "a path that does not exist yet (rockcut never overwrites a file you have)",
        ));
    }
    Ok(())
}

pub(crate) fn spinner(message: &str) -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {msg}")
            .expect("valid template"),
    );
    bar.set_message(message.to_string());
    bar.enable_steady_tick(Duration::from_millis(200));
    bar
}

pub(crate) fn with_spinner<T>(
    message: &str,
    f: impl FnOnce() -> Result<T, Error>,
) -> Result<T, Error> {
    let bar = spinner(message);
    let result = f();
    bar.finish_and_clear();
    result
}
