//! Plain comma-separated tables of numbers, for spreadsheets, pandas and gnuplot.
//!
//! Column names carry their units (`axial_strain`, `axial_stress_pa`) because a CSV has nowhere
//! else to put them. Values use Rust's shortest round-trip formatting, so reading the file back
//! gives exactly the same f64.

use crate::error::{Error, Result};
use std::io::{BufWriter, Write};
use std::path::Path;

/// Writes a header line and one line per row; every row must have one value per column.
///
/// Non-finite values are written as `NaN`, `inf` and `-inf`, which pandas and numpy read back.
/// On a row of the wrong length the file is left incomplete and an error names the row.
pub fn write_csv(
    path: &Path,
    header: &[&str],
    rows: impl IntoIterator<Item = Vec<f64>>,
) -> Result<()> {
    for name in header {
        if name.is_empty() || name.contains([',', '"', '\n', '\r']) {
            return Err(Error::invalid(
                "CSV column name",
                format!("{name:?}"),
                "a non-empty name without commas, quotes or line breaks",
            ));
        }
    }
    let file = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
    let mut out = BufWriter::new(file);
    let io = |e| Error::io(path, e);
    writeln!(out, "{}", header.join(",")).map_err(io)?;
    let mut line = String::new();
    for (k, row) in rows.into_iter().enumerate() {
        if row.len() != header.len() {
            return Err(Error::invalid(
                &format!("CSV row {k} of {}", path.display()),
                format!("{} values", row.len()),
                &format!("{} values, one per column", header.len()),
            ));
        }
        line.clear();
        for (c, v) in row.iter().enumerate() {
            if c > 0 {
                line.push(',');
            }
            line.push_str(&v.to_string());
        }
        line.push('\n');
        out.write_all(line.as_bytes()).map_err(io)?;
    }
    out.flush().map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_full_precision() {
        let dir = std::env::temp_dir().join(format!("rockcut-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("curve.csv");
        let rows = vec![
            vec![0.0, 0.0],
            vec![1.0 / 3.0, 1.234_567_890_123_456_7e8],
            vec![2.5e-7, -0.1],
        ];
        write_csv(&path, &["axial_strain", "axial_stress_pa"], rows.clone()).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("axial_strain,axial_stress_pa"));
        let back: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(back, rows);

        let err = write_csv(&path, &["a_m", "b_m"], [vec![1.0]]).unwrap_err();
        assert!(err.to_string().contains("row 0"), "{err}");
        assert!(write_csv(&path, &["a,b"], [vec![1.0]]).is_err());
        if std::env::var_os("ROCKCUT_KEEP_TEST_OUTPUT").is_none() {
            std::fs::remove_dir_all(&dir).unwrap();
        }
    }
}
