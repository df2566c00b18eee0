//! Summary statistics of per-element values, as the JSON reports print them.

use serde::Serialize;

/// Min, max and percentiles of the finite values (`null`s when there are none).
#[derive(Debug, Serialize)]
pub struct Stats {
    n_finite: usize,
    pub(crate) min: Option<f64>,
    pub(crate) max: Option<f64>,
    p01: Option<f64>,
    pub(crate) p50: Option<f64>,
    p99: Option<f64>,
}

impl Stats {
    /// The statistics of `x`, NaN and infinite values left out.
    pub(crate) fn of(x: &[f64]) -> Self {
        let mut v: Vec<f64> = x.iter().copied().filter(|x| x.is_finite()).collect();
        // Unstable is exact here: values equal under total_cmp are bit-identical.
        v.sort_unstable_by(f64::total_cmp);
        // Linear interpolation between closest ranks (numpy's default).
        let pct = |p: f64| {
            (!v.is_empty()).then(|| {
                let r = p / 100.0 * (v.len() - 1) as f64;
                let (i, t) = (r.floor() as usize, r - r.floor());
                let j = (i + 1).min(v.len() - 1);
                v[i] + t * (v[j] - v[i])
            })
        };
        Self {
            n_finite: v.len(),
            min: v.first().copied(),
            max: v.last().copied(),
            p01: pct(1.0),
            p50: pct(50.0),
            p99: pct(99.0),
        }
    }
}
