//! Value histograms (the paper's amplitude distributions, Table 2) and distances between them.

use crate::error::{Error, Result};

/// Counts of values in `bins` equal bins over `[min, max]`; values below or above (and NaN,
/// counted as above) go to `under` / `over`, so the counts always add up to the sample count.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Histogram {
    /// The lower end of the first bin.
    pub min: f64,
    /// The upper end of the last bin (values equal to it count in the last bin).
    pub max: f64,
    /// The count of each bin, lowest first.
    pub counts: Vec<u64>,
    /// Values below `min`.
    pub under: u64,
    /// Values above `max`, and NaNs.
    pub over: u64,
}

impl Histogram {
    /// The histogram of `data` in `bins` bins (1 to 2^20) over `[min, max]` (finite, `min < max`).
    pub fn new(data: &[f32], bins: usize, min: f64, max: f64) -> Result<Histogram> {
        if bins == 0 || bins > 1 << 20 {
            return Err(Error::invalid("histogram bins", bins, "accepted: 1 to 1048576"));
        }
        if !(min.is_finite() && max.is_finite() && min < max) {
            return Err(Error::invalid("histogram range", format!("[{min}, {max}]"), "accepted: finite, min < max"));
        }
        let mut h = Histogram { min, max, counts: vec![0; bins], under: 0, over: 0 };
        let scale = bins as f64 / (max - min);
        for &v in data {
            let v = v as f64;
            if v < min {
                h.under += 1;
            } else if v <= max {
                // max itself goes into the last bin.
                let b = (((v - min) * scale) as usize).min(bins - 1);
                h.counts[b] += 1;
            } else {
                h.over += 1;
            }
        }
        Ok(h)
    }

    /// A histogram over the range both data sets span (for comparing two of them).
    pub fn pair(a: &[f32], b: &[f32], bins: usize) -> Result<(Histogram, Histogram)> {
        let (lo, hi) = common_range(&[a, b]);
        Ok((Histogram::new(a, bins, lo, hi)?, Histogram::new(b, bins, lo, hi)?))
    }

    /// The number of samples: every bin, `under` and `over`.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum::<u64>() + self.under + self.over
    }

    /// Fraction of the samples in each bin.
    pub fn probabilities(&self) -> Vec<f64> {
        let t = self.total().max(1) as f64;
        self.counts.iter().map(|&c| c as f64 / t).collect()
    }

    /// Bin centres.
    pub fn centres(&self) -> Vec<f64> {
        let n = self.counts.len();
        let w = (self.max - self.min) / n as f64;
        (0..n).map(|i| self.min + (i as f64 + 0.5) * w).collect()
    }

    fn same_bins(&self, other: &Histogram) -> Result<()> {
        if self.counts.len() != other.counts.len() || self.min != other.min || self.max != other.max {
            return Err(Error::invalid(
                "histogram bins",
                format!("{} over [{}, {}]", other.counts.len(), other.min, other.max),
                format!(
                    "comparisons need the same bins ({} over [{}, {}] here)",
                    self.counts.len(),
                    self.min,
                    self.max
                ),
            ));
        }
        Ok(())
    }

    /// Total-variation distance `1/2 sum |p - q|` of the two distributions, under and over
    /// counted as two more bins: 0 for identical distributions, 1 for disjoint ones.
    pub fn total_variation(&self, other: &Histogram) -> Result<f64> {
        self.same_bins(other)?;
        let (ta, tb) = (self.total().max(1) as f64, other.total().max(1) as f64);
        let mut s = 0.0;
        let pairs =
            self.counts.iter().zip(&other.counts).chain([(&self.under, &other.under), (&self.over, &other.over)]);
        for (&a, &b) in pairs {
            s += (a as f64 / ta - b as f64 / tb).abs();
        }
        Ok(0.5 * s)
    }

    /// The difference `p - q` of bin probabilities under one of Table 2's normalisations.
    pub fn difference(&self, other: &Histogram, norm: DiffNorm) -> Result<Vec<f64>> {
        self.same_bins(other)?;
        let (p, q) = (self.probabilities(), other.probabilities());
        let d: Vec<f64> = p.iter().zip(&q).map(|(a, b)| a - b).collect();
        let div = |x: f64| if x > 0.0 { 1.0 / x } else { 0.0 };
        Ok(match norm {
            DiffNorm::LargestBin => {
                let m = div(p.iter().chain(&q).cloned().fold(0.0, f64::max));
                d.iter().map(|v| v * m).collect()
            }
            DiffNorm::LargestDifference => {
                let m = div(d.iter().map(|v| v.abs()).fold(0.0, f64::max));
                d.iter().map(|v| v * m).collect()
            }
            DiffNorm::PerBin => d.iter().zip(p.iter().zip(&q)).map(|(v, (a, b))| v * div(a.max(*b))).collect(),
        })
    }
}

/// The three ways Table 2 of the paper scales a histogram difference; each gives values in
/// `[-1, 1]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DiffNorm {
    /// Table 2 (c) "difference": divided by the largest bin of either histogram.
    LargestBin,
    /// Table 2 (d) "normalized difference": divided by the largest |difference|, so its
    /// extremes are +-1 (they sit where the values are most frequent).
    LargestDifference,
    /// Table 2 (e) "difference normalized per bin": each bin divided by the larger of its two
    /// counts (large where values are rare).
    PerBin,
}

impl DiffNorm {
    /// Every normalisation, in Table 2's order.
    pub const ALL: [DiffNorm; 3] = [DiffNorm::LargestBin, DiffNorm::LargestDifference, DiffNorm::PerBin];
    /// The name Table 2 gives it, for captions.
    pub fn name(self) -> &'static str {
        match self {
            DiffNorm::LargestBin => "difference",
            DiffNorm::LargestDifference => "normalized difference",
            DiffNorm::PerBin => "difference normalized per bin",
        }
    }
    /// A short name for file names (`diff`, `diff-normalized`, `diff-per-bin`).
    pub fn slug(self) -> &'static str {
        match self {
            DiffNorm::LargestBin => "diff",
            DiffNorm::LargestDifference => "diff-normalized",
            DiffNorm::PerBin => "diff-per-bin",
        }
    }
}

/// Smallest and largest finite value over several data sets (`(0, 1)` if there are none; a
/// degenerate range is widened by 0.5 either side).
pub fn common_range(sets: &[&[f32]]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in sets {
        for &v in s.iter() {
            if v.is_finite() {
                lo = lo.min(v as f64);
                hi = hi.max(v as f64);
            }
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if lo == hi {
        return (lo - 0.5, hi + 0.5);
    }
    (lo, hi)
}
