//! The one error type of the crate; the C ABI and FMI layers map it to their own codes.

use std::fmt;

/// Everything that can go wrong, with enough context to act on.
#[derive(Debug)]
pub enum Error {
    /// A user-supplied value is outside its allowed range (or not finite).
    InvalidInput {
        field: String,
        value: String,
        allowed: String,
    },
    /// The explicit integration became unstable; `step` is the step at which it was detected.
    Diverged {
        step: u64,
        time_s: f64,
        cause: String,
    },
    /// A material name that is not built in and is not a readable file.
    UnknownMaterial { name: String, known: Vec<String> },
    /// A file that could not be parsed; `what` says which kind of file.
    Parse { what: String, detail: String },
    Io {
        path: String,
        source: std::io::Error,
    },
    /// A run ended without the result it exists for (e.g. no peak before the strain limit).
    NoResult(String),
}

pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    pub fn invalid(field: &str, value: impl fmt::Display, allowed: &str) -> Self {
        Error::InvalidInput {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }

    pub fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        Error::Io {
            path: path.display().to_string(),
            source,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::InvalidInput {
                field,
                value,
                allowed,
            } => write!(
                f,
                "invalid value for `{field}`: {value} (allowed: {allowed})"
            ),
            Error::Diverged {
                step,
                time_s,
                cause,
            } => write!(
                f,
                "simulation diverged at step {step} (t = {time_s:.6e} s): {cause}"
            ),
            Error::UnknownMaterial { name, known } => write!(
                f,
                "unknown material `{name}`: not a built-in material ({}) and not a readable material file",
                known.join(", ")
            ),
            Error::Parse { what, detail } => write!(f, "malformed {what}: {detail}"),
            Error::Io { path, source } => write!(f, "{path}: {source}"),
            Error::NoResult(msg) => write!(f, "{msg}"),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// The allowed range of a setting, inclusive at both ends. One constant serves the setting's
/// validator and the FMU's declared min/max, so the two cannot drift apart.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    pub min: f64,
    pub max: f64,
    /// The range as the error message states it, in the field's units.
    pub allowed: &'static str,
}

impl Bounds {
    pub const fn new(min: f64, max: f64, allowed: &'static str) -> Bounds {
        Bounds { min, max, allowed }
    }

    /// Checks that `value` of `field` is finite and inside the bounds.
    pub fn check(&self, field: &str, value: f64) -> Result<()> {
        check_range(field, value, self.min, self.max, self.allowed)
    }
}

/// Checks that `value` is finite and inside `[lo, hi]`, both bounds inclusive; `allowed` states
/// the range for the message.
pub fn check_range(field: &str, value: f64, lo: f64, hi: f64, allowed: &str) -> Result<()> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(Error::invalid(field, value, allowed))
    }
}

/// Checks that `value` is finite and strictly positive. Subnormal values are refused: their
/// reciprocals (a stiffness's compliance, a radius's curvature) overflow to infinity.
pub fn check_positive(field: &str, value: f64) -> Result<()> {
    if value.is_normal() && value > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            value,
            "a finite number >= 2.2250738585072014e-308 (the smallest normal f64)",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_positive_refuses_values_whose_reciprocal_overflows() {
        assert!(check_positive("k", f64::MIN_POSITIVE).is_ok());
        for bad in [
            0.0,
            -1.0,
            f64::MIN_POSITIVE / 2.0,
            5e-324,
            f64::INFINITY,
            f64::NAN,
        ] {
            let message = check_positive("wall.kn", bad).unwrap_err().to_string();
            assert!(message.contains("`wall.kn`"), "{message}");
            assert!(message.contains("smallest normal"), "{message}");
        }
    }
}
