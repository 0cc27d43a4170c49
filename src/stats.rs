//! Statistics of a few runs of a chaotic model: the spread of a sample (mean, sample standard
//! deviation, min, max), the Student-t interval of its mean, the Wilson score interval of a
//! proportion, and a percentile bootstrap interval of any statistic of the members.
//!
//! One cut tells nothing below its scatter (±20 % in work between seeds), so a number is
//! reported as a mean with its interval over N members (`docs/ensembles.md`). Every function
//! refuses an empty sample, a non-finite value and an interval that one value cannot give,
//! with an [`Error::InvalidInput`] naming the caller's field.

use crate::dem::math::Real;
use crate::error::{Error, Result};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, Normal, StudentsT};

/// The confidence of every interval an ensemble reports.
pub const CONFIDENCE_95: Real = 0.95;

/// A two-sided interval `[low, high]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    pub low: Real,
    pub high: Real,
}

impl Interval {
    /// Half the interval's width (the "±" of a mean ± half-width).
    pub fn half_width(&self) -> Real {
        0.5 * (self.high - self.low)
    }

    pub fn contains(&self, x: Real) -> bool {
        self.low <= x && x <= self.high
    }
}

/// Mean, sample standard deviation and range of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    pub n: usize,
    pub mean: Real,
    /// Sample standard deviation (divisor n − 1); 0 for one value.
    pub std_dev: Real,
    pub min: Real,
    pub max: Real,
}

impl Spread {
    /// The spread of `values` (at least one, all finite; `field` names them in an error).
    /// Sums run in the order given, so the numbers depend on the members' order only, never
    /// on which finished first.
    pub fn of(field: &str, values: &[Real]) -> Result<Spread> {
        let mean = mean(field, values)?;
        let squares: Real = values.iter().map(|v| (v - mean).powi(2)).sum();
        let n = values.len();
        let std_dev = if n > 1 {
            (squares / (n - 1) as Real).sqrt()
        } else {
            0.0
        };
        let (min, max) = values.iter().fold((values[0], values[0]), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        Ok(Spread {
            n,
            mean,
            std_dev,
            min,
            max,
        })
    }
}

/// The arithmetic mean of `values` (at least one, all finite).
pub fn mean(field: &str, values: &[Real]) -> Result<Real> {
    check_sample(field, values)?;
    Ok(values.iter().sum::<Real>() / values.len() as Real)
}

/// The sample standard deviation (divisor n − 1) of at least two finite values.
pub fn sample_std_dev(field: &str, values: &[Real]) -> Result<Real> {
    if values.len() == 1 {
        return Err(one_value(field, "a standard deviation"));
    }
    Ok(Spread::of(field, values)?.std_dev)
}

/// The Student-t interval of the mean: mean ± t(1 − α/2, n − 1) · s / √n, with α = 1 −
/// `confidence`. It needs two values or more: one value has no scatter to measure.
pub fn t_interval(field: &str, values: &[Real], confidence: Real) -> Result<Interval> {
    check_confidence(confidence)?;
    if values.len() == 1 {
        return Err(one_value(field, "a confidence interval"));
    }
    let s = Spread::of(field, values)?;
    let half = t_quantile(s.n - 1, 0.5 + 0.5 * confidence)? * s.std_dev / (s.n as Real).sqrt();
    Ok(Interval {
        low: s.mean - half,
        high: s.mean + half,
    })
}

/// The quantile `p` of Student's t distribution with `df` degrees of freedom.
pub fn t_quantile(df: usize, p: Real) -> Result<Real> {
    if df == 0 {
        return Err(Error::invalid("degrees of freedom", 0, "at least 1"));
    }
    if !(p > 0.0 && p < 1.0) {
        return Err(Error::invalid(
            "probability",
            p,
            "between 0 and 1, exclusive",
        ));
    }
    let t = StudentsT::new(0.0, 1.0, df as Real)
        .map_err(|e| Error::invalid("degrees of freedom", df, &e.to_string()))?;
    Ok(t.inverse_cdf(p))
}

/// The quantile `p` of the standard normal distribution.
fn z_quantile(p: Real) -> Real {
    Normal::standard().inverse_cdf(p)
}

/// A share of trials with an outcome (`successes` of `trials`) and its interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Proportion {
    pub successes: usize,
    pub trials: usize,
    /// successes / trials.
    pub share: Real,
    /// Wilson score interval at the confidence it was asked for.
    pub interval: Interval,
}

/// The Wilson score interval of a proportion k/n at `confidence`: with p̂ = k/n and
/// z = Φ⁻¹(1 − α/2), centre (p̂ + z²/2n) / (1 + z²/n) and half-width
/// z / (1 + z²/n) · √(p̂(1 − p̂)/n + z²/4n²). Unlike p̂ ± z√(p̂(1−p̂)/n) it stays inside [0, 1]
/// and is not of zero width at 0 of n or n of n, which a few members often give.
pub fn wilson_interval(
    field: &str,
    successes: usize,
    trials: usize,
    confidence: Real,
) -> Result<Proportion> {
    check_confidence(confidence)?;
    if trials == 0 {
        return Err(Error::invalid(field, "0 trials", "at least 1 trial"));
    }
    if successes > trials {
        return Err(Error::invalid(
            field,
            format!("{successes} of {trials}"),
            "at most as many successes as trials",
        ));
    }
    let n = trials as Real;
    let p = successes as Real / n;
    let z = z_quantile(0.5 + 0.5 * confidence);
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    Ok(Proportion {
        successes,
        trials,
        share: p,
        interval: Interval {
            low: (centre - half).max(0.0),
            high: (centre + half).min(1.0),
        },
    })
}

/// How a bootstrap interval is drawn: `resamples` resamples of the members (with
/// replacement, as many as there are members) from a ChaCha8 generator seeded with `seed`,
/// so the interval is the same on every machine and run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bootstrap {
    pub resamples: usize,
    pub seed: u64,
    pub confidence: Real,
}

/// The most resamples a bootstrap accepts.
pub const MAX_BOOTSTRAP_RESAMPLES: usize = 1_000_000;

impl Bootstrap {
    /// 2000 resamples (the percentile interval's ends then move by well under a tenth of its
    /// width between generators), seed 1, 95 %.
    pub const DEFAULT: Bootstrap = Bootstrap {
        resamples: 2000,
        seed: 1,
        confidence: CONFIDENCE_95,
    };
}

/// A percentile bootstrap interval and how it was drawn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BootstrapInterval {
    /// `None` when the statistic was defined on no resample.
    pub interval: Option<Interval>,
    #[serde(flatten)]
    pub settings: Bootstrap,
    /// Resamples on which the statistic was defined (e.g. a sweep's optimum needs a member
    /// with a main chip); the interval is over these.
    pub defined: usize,
}

/// The percentile bootstrap interval of `statistic` over `members`: the statistic of each
/// resample, sorted, and its quantiles α/2 and 1 − α/2 (linear between order statistics,
/// Hyndman & Fan's type 7, numpy's default). `statistic` returns `None` where it is not
/// defined on a resample; those resamples are counted out.
pub fn bootstrap_percentile<T>(
    field: &str,
    members: &[T],
    statistic: impl Fn(&[&T]) -> Option<Real>,
    settings: Bootstrap,
) -> Result<BootstrapInterval> {
    check_confidence(settings.confidence)?;
    if members.is_empty() {
        return Err(Error::invalid(field, "no members", "at least 2 members"));
    }
    if members.len() == 1 {
        return Err(one_value(field, "a bootstrap interval"));
    }
    if !(1..=MAX_BOOTSTRAP_RESAMPLES).contains(&settings.resamples) {
        return Err(Error::invalid(
            "bootstrap resamples",
            settings.resamples,
            &format!("1 to {}", MAX_BOOTSTRAP_RESAMPLES),
        ));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let n = members.len();
    let mut values = Vec::with_capacity(settings.resamples);
    let mut resample: Vec<&T> = Vec::with_capacity(n);
    for _ in 0..settings.resamples {
        resample.clear();
        // Drawn as u64, so the stream does not depend on the platform's usize.
        resample.extend((0..n).map(|_| &members[rng.gen_range(0..n as u64) as usize]));
        if let Some(v) = statistic(&resample) {
            if !v.is_finite() {
                return Err(Error::invalid(
                    field,
                    v,
                    "a statistic that is finite on every resample",
                ));
            }
            values.push(v);
        }
    }
    values.sort_by(Real::total_cmp);
    let alpha = 1.0 - settings.confidence;
    let interval = (!values.is_empty()).then(|| Interval {
        low: quantile_sorted(&values, 0.5 * alpha),
        high: quantile_sorted(&values, 1.0 - 0.5 * alpha),
    });
    Ok(BootstrapInterval {
        interval,
        settings,
        defined: values.len(),
    })
}

/// The quantile `p` of sorted values, linear between order statistics (type 7).
fn quantile_sorted(sorted: &[Real], p: Real) -> Real {
    let h = (sorted.len() - 1) as Real * p;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(sorted.len() - 1);
    sorted[lo] + (h - lo as Real) * (sorted[hi] - sorted[lo])
}

/// What a summary of one quantity over the members gives: its spread and, from two
/// members on, the t interval of its mean.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    #[serde(flatten)]
    pub spread: Spread,
    /// The 95 % Student-t interval of the mean; `None` for one value.
    pub ci95: Option<Interval>,
}

impl Summary {
    /// The spread of `values` and, if there are two or more, their 95 % interval.
    pub fn of(field: &str, values: &[Real]) -> Result<Summary> {
        let spread = Spread::of(field, values)?;
        let ci95 = if values.len() > 1 {
            Some(t_interval(field, values, CONFIDENCE_95)?)
        } else {
            None
        };
        Ok(Summary { spread, ci95 })
    }
}

fn check_sample(field: &str, values: &[Real]) -> Result<()> {
    if values.is_empty() {
        return Err(Error::invalid(field, "no values", "at least 1 value"));
    }
    if let Some((k, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::invalid(
            field,
            format!("{v} (value {})", k + 1),
            "finite numbers",
        ));
    }
    Ok(())
}

/// The interval of the difference of two means, `b.mean − a.mean`, by Welch's t (unequal
/// variances; degrees of freedom by Welch–Satterthwaite): the difference of two ensembles'
/// means, a speed knob's error against a reference. Each sample needs two values or more.
pub fn welch_interval(a: &Spread, b: &Spread, confidence: Real) -> Result<Interval> {
    check_confidence(confidence)?;
    for (field, s) in [("reference", a), ("candidate", b)] {
        if s.n < 2 {
            return Err(one_value(field, "the interval of a difference"));
        }
    }
    let (va, vb) = (
        a.std_dev.powi(2) / a.n as Real,
        b.std_dev.powi(2) / b.n as Real,
    );
    let difference = b.mean - a.mean;
    let se2 = va + vb;
    if se2 == 0.0 {
        // Two samples without scatter: the difference is known exactly.
        return Ok(Interval {
            low: difference,
            high: difference,
        });
    }
    let df = se2 * se2 / (va * va / (a.n - 1) as Real + vb * vb / (b.n - 1) as Real);
    let t = StudentsT::new(0.0, 1.0, df)
        .map_err(|e| Error::invalid("degrees of freedom", df, &e.to_string()))?
        .inverse_cdf(0.5 + 0.5 * confidence);
    let half = t * se2.sqrt();
    Ok(Interval {
        low: difference - half,
        high: difference + half,
    })
}

/// What an interval of a difference says against a band `±band` (the same units).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Equivalence {
    /// The whole interval lies inside the band: equivalent within it.
    Equivalent,
    /// The whole interval lies outside the band: different by more than it.
    Different,
    /// The interval crosses an edge of the band: more members are needed to tell.
    Undecided,
}

/// The equivalence test: "within ±band" only when the whole interval lies inside, never
/// because it contains zero.
pub fn equivalence(difference: Interval, band: Real) -> Equivalence {
    if difference.low >= -band && difference.high <= band {
        Equivalence::Equivalent
    } else if difference.high < -band || difference.low > band {
        Equivalence::Different
    } else {
        Equivalence::Undecided
    }
}

fn check_confidence(confidence: Real) -> Result<()> {
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(Error::invalid(
            "confidence",
            confidence,
            "between 0 and 1, exclusive (0.95 for 95 %)",
        ));
    }
    Ok(())
}

fn one_value(field: &str, what: &str) -> Error {
    Error::invalid(
        field,
        "1 value",
        &format!("at least 2 values for {what}: one has no scatter to measure"),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x = 2, 4, 4, 5, 10: the sum is 25, so the mean is 5; the deviations −3, −1, −1, 0, 5
    /// square to 9 + 1 + 1 + 0 + 25 = 36, so s² = 36 / 4 = 9 and s = 3. With t(0.975, 4) =
    /// 2.776445105 (tables) and s/√5 = 1.341640786, the half-width is 3.724992, the interval
    /// [1.275008, 8.724992].
    #[test]
    fn mean_sd_and_t_interval_of_a_hand_sample() {
        let x = [2.0, 4.0, 4.0, 5.0, 10.0];
        let s = Spread::of("x", &x).unwrap();
        assert_eq!(
            (s.n, s.mean, s.std_dev, s.min, s.max),
            (5, 5.0, 3.0, 2.0, 10.0)
        );
        assert_eq!(sample_std_dev("x", &x).unwrap(), 3.0);
        assert!((t_quantile(4, 0.975).unwrap() - 2.776_445_105).abs() < 1e-8);
        let ci = t_interval("x", &x, 0.95).unwrap();
        assert!((ci.low - 1.275_008_005).abs() < 1e-8, "{ci:?}");
        assert!((ci.high - 8.724_991_995).abs() < 1e-8, "{ci:?}");
        assert!((ci.half_width() - 3.724_991_995).abs() < 1e-8);
        // t(0.975, 1) = 12.706205 (tables): two values, the widest interval.
        assert!((t_quantile(1, 0.975).unwrap() - 12.706_204_736).abs() < 1e-6);
        let summary = Summary::of("x", &x).unwrap();
        assert_eq!(summary.ci95, Some(ci));
        assert_eq!(Summary::of("x", &[7.0]).unwrap().ci95, None);
    }

    /// 3 of 4: p̂ = 0.75, z = 1.959964, z² = 3.841459; the denominator 1 + z²/4 = 1.960365;
    /// the centre (0.75 + z²/8) / 1.960365 = 0.627527; the half-width
    /// z / 1.960365 · √(0.75 · 0.25 / 4 + z²/64) = 0.999796 · √0.106898 = 0.326885; so
    /// [0.300642, 0.954413].
    #[test]
    fn wilson_interval_of_three_of_four() {
        let w = wilson_interval("chips", 3, 4, 0.95).unwrap();
        assert_eq!((w.successes, w.trials, w.share), (3, 4, 0.75));
        assert!((w.interval.low - 0.300_641_843).abs() < 1e-8, "{w:?}");
        assert!((w.interval.high - 0.954_412_739).abs() < 1e-8, "{w:?}");
        // 0 of 4 and 4 of 4 are not of zero width, and stay inside [0, 1].
        let none = wilson_interval("chips", 0, 4, 0.95).unwrap().interval;
        assert_eq!(none.low, 0.0);
        assert!(none.high > 0.4 && none.high < 0.5, "{none:?}");
        let all = wilson_interval("chips", 4, 4, 0.95).unwrap().interval;
        assert_eq!(all.high, 1.0);
        assert!((all.low - (1.0 - none.high)).abs() < 1e-12);
    }

    fn mean_of(r: &[&Real]) -> Option<Real> {
        Some(r.iter().copied().sum::<Real>() / r.len() as Real)
    }

    #[test]
    fn bootstrap_is_reproducible_and_brackets_the_statistic() {
        let x = [2.0, 4.0, 4.0, 5.0, 10.0];
        let b = bootstrap_percentile("x", &x, mean_of, Bootstrap::DEFAULT).unwrap();
        let again = bootstrap_percentile("x", &x, mean_of, Bootstrap::DEFAULT).unwrap();
        assert_eq!(b, again);
        assert_eq!(b.defined, 2000);
        let ci = b.interval.unwrap();
        assert!(ci.low < 5.0 && 5.0 < ci.high, "{ci:?}");
        // A resample's mean lies within the sample's range.
        assert!(ci.low >= 2.0 && ci.high <= 10.0);
        // Another seed draws other resamples.
        let other = Bootstrap {
            seed: 2,
            ..Bootstrap::DEFAULT
        };
        assert_ne!(bootstrap_percentile("x", &x, mean_of, other).unwrap(), b);
        // Equal values: every resample's mean is that value, an interval of zero width.
        let flat = bootstrap_percentile("x", &[3.5; 4], mean_of, Bootstrap::DEFAULT).unwrap();
        assert_eq!(
            flat.interval,
            Some(Interval {
                low: 3.5,
                high: 3.5
            })
        );
        // Two values 0 and 1: resample means 0, ½, 1 with chances ¼, ½, ¼, so the 2.5 % and
        // 97.5 % quantiles of 2000 draws are 0 and 1.
        let two = bootstrap_percentile("x", &[0.0, 1.0], mean_of, Bootstrap::DEFAULT).unwrap();
        assert_eq!(
            two.interval,
            Some(Interval {
                low: 0.0,
                high: 1.0
            })
        );
        // Undefined resamples are counted out; none defined gives no interval.
        let never = bootstrap_percentile("x", &x, |_| None, Bootstrap::DEFAULT).unwrap();
        assert_eq!((never.interval, never.defined), (None, 0));
    }

    #[test]
    fn quantiles_are_linear_between_order_statistics() {
        let sorted = [1.0, 2.0, 4.0, 8.0];
        assert_eq!(quantile_sorted(&sorted, 0.0), 1.0);
        assert_eq!(quantile_sorted(&sorted, 1.0), 8.0);
        // h = 3 · 0.5 = 1.5: halfway between 2 and 4.
        assert_eq!(quantile_sorted(&sorted, 0.5), 3.0);
    }

    #[test]
    fn bad_samples_are_refused_naming_the_field() {
        let message = |e: Error| e.to_string();
        let empty = message(Spread::of("total_work_j_per_m", &[]).unwrap_err());
        assert!(empty.contains("`total_work_j_per_m`") && empty.contains("at least 1"));
        let one = message(t_interval("total_work_j_per_m", &[1.0], 0.95).unwrap_err());
        assert!(
            one.contains("`total_work_j_per_m`") && one.contains("at least 2"),
            "{one}"
        );
        assert!(sample_std_dev("w", &[1.0]).is_err());
        let nan = message(mean("w", &[1.0, f64::NAN]).unwrap_err());
        assert!(nan.contains("`w`") && nan.contains("finite"), "{nan}");
        assert!(Spread::of("w", &[1.0, f64::INFINITY]).is_err());
        assert!(t_interval("w", &[1.0, 2.0], 1.0).is_err());
        assert!(t_interval("w", &[1.0, 2.0], f64::NAN).is_err());
        assert!(wilson_interval("chips", 0, 0, 0.95).is_err());
        assert!(wilson_interval("chips", 5, 4, 0.95).is_err());
        let lone = message(
            bootstrap_percentile("optimum", &[1.0], mean_of, Bootstrap::DEFAULT).unwrap_err(),
        );
        assert!(
            lone.contains("`optimum`") && lone.contains("at least 2"),
            "{lone}"
        );
        let zero = Bootstrap {
            resamples: 0,
            ..Bootstrap::DEFAULT
        };
        assert!(bootstrap_percentile("x", &[1.0, 2.0], mean_of, zero).is_err());
        assert!(
            bootstrap_percentile("x", &[1.0, 2.0], |_| Some(f64::NAN), Bootstrap::DEFAULT).is_err()
        );
    }
    #[test]
    fn welch_interval_of_two_samples_worked_by_hand() {
        // n = 5 each, s = 2 each, means 10 and 12: se² = 4/5 + 4/5 = 1.6, df = 1.6² / (0.8²/4
        // + 0.8²/4) = 8, t(0.975, 8) = 2.306004, half-width 2.306004 · √1.6 = 2.916892.
        let a = Spread {
            n: 5,
            mean: 10.0,
            std_dev: 2.0,
            min: 7.0,
            max: 13.0,
        };
        let b = Spread {
            n: 5,
            mean: 12.0,
            std_dev: 2.0,
            min: 9.0,
            max: 15.0,
        };
        let d = welch_interval(&a, &b, 0.95).unwrap();
        assert!((d.low - (2.0 - 2.916892)).abs() < 1e-5, "{d:?}");
        assert!((d.high - (2.0 + 2.916892)).abs() < 1e-5, "{d:?}");
        // Unequal variances: n 4, s 2 against n 5, s 3: se² = 1 + 1.8 = 2.8, df = 2.8² / (1/3
        // + 1.8²/4) = 6.857; the interval is wider than with the pooled df of 7.
        let c = Spread {
            n: 5,
            mean: 12.0,
            std_dev: 3.0,
            min: 8.0,
            max: 16.0,
        };
        let a4 = Spread { n: 4, ..a };
        let w = welch_interval(&a4, &c, 0.95).unwrap();
        let pooled7 = t_quantile(7, 0.975).unwrap() * 2.8_f64.sqrt();
        assert!(
            w.half_width() > pooled7 && w.half_width() < 1.01 * pooled7,
            "{w:?}"
        );
        assert!(welch_interval(&Spread { n: 1, ..a }, &b, 0.95).is_err());
    }

    #[test]
    fn equivalence_needs_the_whole_interval_inside_the_band() {
        let i = |low, high| Interval { low, high };
        assert_eq!(equivalence(i(-0.05, 0.08), 0.1), Equivalence::Equivalent);
        // Containing zero is not enough.
        assert_eq!(equivalence(i(-0.15, 0.05), 0.1), Equivalence::Undecided);
        assert_eq!(equivalence(i(0.12, 0.30), 0.1), Equivalence::Different);
        assert_eq!(equivalence(i(-0.30, -0.11), 0.1), Equivalence::Different);
    }
}
