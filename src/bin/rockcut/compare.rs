//! The `compare` command: a candidate ensemble against a reference ensemble of the same cases
//! (`ensemble.json` of `cut` or `sweep` ensembles), quantity by quantity, by the equivalence
//! test of `docs/ensembles.md`.

use crate::report::{to_json, write_file};
use clap::Args;
use rockcut::Error;
use rockcut::ensemble::{CaseEnsemble, QuantityDifference, compare_cases};
use rockcut::stats::Equivalence;
use std::path::{Path, PathBuf};

#[derive(Args)]
pub(crate) struct CompareArgs {
    /// The reference ensemble: its `ensemble.json` (a `cut` or `sweep` ensemble).
    #[arg(long)]
    reference: PathBuf,
    /// The ensemble judged against it, of the same kind and cases.
    #[arg(long)]
    candidate: PathBuf,
    /// The band (%): a quantity is "within ±band" only when the whole 95 % interval of the
    /// difference of the means lies inside it.
    #[arg(long, default_value_t = 10.0)]
    band_percent: f64,
    /// Also write the comparison here (JSON). An existing file is never overwritten.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// The cases of an ensemble file: one for a cut ensemble, one per spacing for a sweep's.
fn cases(path: &Path) -> Result<(String, Vec<CaseEnsemble>), Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let parse = |detail: String| Error::Parse {
        what: format!("ensemble file {}", path.display()),
        detail,
    };
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| parse(e.to_string()))?;
    let kind = json["kind"].as_str().unwrap_or_default().to_string();
    let cases = match kind.as_str() {
        "cut" => {
            vec![serde_json::from_value(json["case"].clone()).map_err(|e| parse(e.to_string()))?]
        }
        "sweep" => {
            serde_json::from_value(json["cases"].clone()).map_err(|e| parse(e.to_string()))?
        }
        _ => {
            return Err(parse(
                "no \"kind\" of \"cut\" or \"sweep\": not an ensemble.json".into(),
            ));
        }
    };
    Ok((kind, cases))
}

pub(crate) fn run_compare(args: &CompareArgs) -> Result<(), Error> {
    if let Some(out) = &args.out
        && out.exists()
    {
        return Err(Error::invalid(
            "out",
            out.display(),
            "a file that does not exist yet (nothing is overwritten)",
        ));
    }
    let (kind, reference) = cases(&args.reference)?;
    let (other_kind, candidate) = cases(&args.candidate)?;
    if kind != other_kind || reference.len() != candidate.len() {
        return Err(Error::invalid(
            "candidate",
            format!("a {other_kind} ensemble of {} cases", candidate.len()),
            &format!(
                "a {kind} ensemble of the reference's {} cases",
                reference.len()
            ),
        ));
    }
    let band = args.band_percent / 100.0;
    let mut all = Vec::new();
    for (r, c) in reference.iter().zip(&candidate) {
        let differences = compare_cases(r, c, band)?;
        println!(
            "s/p {:.2} (s {:.1} mm): candidate − reference, 95 % interval, against ±{} %",
            r.s_over_p,
            1e3 * r.spacing_m,
            args.band_percent
        );
        for d in &differences {
            println!("  {}", line(d));
        }
        all.push(serde_json::json!({
            "spacing_m": r.spacing_m,
            "s_over_p": r.s_over_p,
            "differences": differences,
        }));
    }
    if let Some(out) = &args.out {
        let json = serde_json::json!({
            "reference": args.reference,
            "candidate": args.candidate,
            "band": band,
            "cases": all,
        });
        write_file(out, &to_json(&json))?;
    }
    Ok(())
}

fn line(d: &QuantityDifference) -> String {
    let verdict = match d.verdict {
        Equivalence::Equivalent => "equivalent",
        Equivalence::Different => "different",
        Equivalence::Undecided => "undecided",
    };
    format!(
        "{:<36} {:+7.1} % [{:+7.1}, {:+7.1}] (n {} / {}): {verdict}",
        d.quantity,
        100.0 * d.relative_difference,
        100.0 * d.relative_interval.low,
        100.0 * d.relative_interval.high,
        d.reference_members,
        d.candidate_members
    )
}
