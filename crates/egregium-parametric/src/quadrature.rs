//! Adaptive Gauss–Kronrod quadrature (the 7-point Gauss and 15-point Kronrod pair of
//! QUADPACK's `qk15`), for arc lengths and areas.
//!
//! The interval with the largest error estimate is bisected until the summed estimate is at
//! most `max(rel · |I|, abs)` or [`QuadratureOptions::max_intervals`] is reached. The
//! estimate of an interval is `|K15 − G7|`, the error of the *Gauss* rule: on smooth
//! integrands the Kronrod value that is returned is many orders more accurate than that, so
//! the tolerance is met with a wide margin (the QUADPACK scaling that tightens the estimate
//! is not used: being conservative costs a few more intervals, never accuracy).

// The constants are QUADPACK's published digits, kept verbatim (rounded to f64 by the
// compiler) so that they can be checked against the source.

/// Nodes of the 15-point Kronrod rule on `[−1, 1]` (non-negative half, descending; the
/// odd-indexed ones are the 7-point Gauss nodes).
#[allow(clippy::excessive_precision)]
const XGK: [f64; 8] = [
    0.991_455_371_120_812_639_206_854_697_526_329,
    0.949_107_912_342_758_524_526_189_684_047_851,
    0.864_864_423_359_769_072_789_712_788_640_926,
    0.741_531_185_599_394_439_863_864_773_280_788,
    0.586_087_235_467_691_130_294_144_845_693_013,
    0.405_845_151_377_397_166_906_606_412_076_961,
    0.207_784_955_007_898_467_600_689_403_773_245,
    0.0,
];
/// Weights of the 15-point Kronrod rule, for the nodes of [`XGK`].
#[allow(clippy::excessive_precision)]
const WGK: [f64; 8] = [
    0.022_935_322_010_529_224_963_732_008_058_970,
    0.063_092_092_629_978_553_290_700_663_189_204,
    0.104_790_010_322_250_183_839_876_322_541_518,
    0.140_653_259_715_525_918_745_189_590_510_238,
    0.169_004_726_639_267_902_826_583_426_598_550,
    0.190_350_578_064_785_409_913_256_402_421_014,
    0.204_432_940_075_298_892_414_161_999_234_649,
    0.209_482_141_084_727_828_012_999_174_891_714,
];
/// Weights of the 7-point Gauss rule, for the nodes `XGK[1], XGK[3], XGK[5], XGK[7]`.
#[allow(clippy::excessive_precision)]
const WG: [f64; 4] = [
    0.129_484_966_168_869_693_270_611_432_679_082,
    0.279_705_391_489_276_667_901_467_771_423_780,
    0.381_830_050_505_118_944_950_369_775_488_975,
    0.417_959_183_673_469_387_755_102_040_816_327,
];

/// Tolerances and the work cap of [`integrate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadratureOptions {
    /// Relative tolerance on the integral (default `1e-13`, so that arc lengths of smooth
    /// curves are within 1e-12 relative with margin).
    pub rel: f64,
    /// Absolute tolerance, for integrals that are (close to) zero (default 0: relative only).
    pub abs: f64,
    /// The most intervals the adaptive bisection may create (default 2000); past it the
    /// result is returned with `converged: false`.
    pub max_intervals: usize,
}

impl Default for QuadratureOptions {
    fn default() -> Self {
        Self {
            rel: 1e-13,
            abs: 0.0,
            max_intervals: 2000,
        }
    }
}

/// The result of [`integrate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quadrature {
    /// The integral (the sum of the Kronrod values of the final intervals).
    pub value: f64,
    /// The summed error estimate `Σ |K15 − G7|` (an upper estimate, see the module docs).
    pub error: f64,
    /// Number of function evaluations.
    pub evaluations: usize,
    /// Whether the tolerance was met before the interval cap.
    pub converged: bool,
}

/// One Kronrod–Gauss pair on `[a, b]`: `(K15, |K15 − G7|)`.
fn kronrod<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    for j in 0..7 {
        let x = h * XGK[j];
        let s = f(c - x) + f(c + x);
        k += WGK[j] * s;
        if j % 2 == 1 {
            g += WG[j / 2] * s;
        }
    }
    (k * h, ((k - g) * h).abs())
}

/// `∫_a^b f(t) dt` by adaptive Gauss–Kronrod (see the module documentation). `b < a` gives
/// the negated integral over `[b, a]`; `a == b` gives 0 without evaluating `f`.
///
/// A non-finite value of `f` makes the result non-finite (it is not hidden).
pub fn integrate<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    opts: &QuadratureOptions,
) -> Quadrature {
    if a == b {
        return Quadrature {
            value: 0.0,
            error: 0.0,
            evaluations: 0,
            converged: true,
        };
    }
    // (a, b, value, error) of each live interval.
    let (k, e) = kronrod(&mut f, a, b);
    let mut live = vec![(a, b, k, e)];
    let mut evaluations = 15;
    loop {
        let (value, error) = totals(&live);
        let tol = (opts.rel * value.abs()).max(opts.abs);
        if error <= tol || !error.is_finite() || live.len() >= opts.max_intervals.max(1) {
            return Quadrature {
                value,
                error,
                evaluations,
                converged: error <= tol,
            };
        }
        let worst = live
            .iter()
            .enumerate()
            .max_by(|x, y| x.1.3.total_cmp(&y.1.3))
            .map_or(0, |(i, _)| i);
        let (lo, hi, _, _) = live.swap_remove(worst);
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            // The interval cannot be split further in f64: keep it and stop.
            live.push((lo, hi, 0.0, 0.0));
            let (value, error) = totals(&live);
            return Quadrature {
                value,
                error,
                evaluations,
                converged: false,
            };
        }
        let (k1, e1) = kronrod(&mut f, lo, mid);
        let (k2, e2) = kronrod(&mut f, mid, hi);
        evaluations += 30;
        live.push((lo, mid, k1, e1));
        live.push((mid, hi, k2, e2));
    }
}

/// Compensated sums of the values and errors of the live intervals.
fn totals(live: &[(f64, f64, f64, f64)]) -> (f64, f64) {
    let mut v = egregium_core::sum::Sum::default();
    let mut e = 0.0;
    for &(_, _, k, err) in live {
        v.add(k);
        e += err;
    }
    (v.value(), e)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// K15 integrates degree 22 exactly; where G7 does too (degree ≤ 13) the estimate is at
    /// rounding level and one interval suffices.
    #[test]
    fn kronrod_is_exact_on_polynomials() {
        let (k, _) = kronrod(&mut |t: f64| t.powi(22), 0.0, 1.0);
        assert!((k - 1.0 / 23.0).abs() < 1e-16, "{k}");
        let q = integrate(|t| t.powi(13), 0.0, 1.0, &QuadratureOptions::default());
        assert!((q.value - 1.0 / 14.0).abs() < 1e-16, "{}", q.value);
        assert_eq!(q.evaluations, 15);
    }

    /// A peaked integrand needs bisection and still meets 1e-13 relative.
    #[test]
    fn adaptive_bisection_meets_the_tolerance() {
        let f = |t: f64| 1.0 / (1e-4 + t * t);
        let exact = 2.0 * (1.0f64 / 1e-2).atan() / 1e-2;
        let q = integrate(f, -1.0, 1.0, &QuadratureOptions::default());
        assert!(q.converged && q.evaluations > 15);
        assert!(
            ((q.value - exact) / exact).abs() < 1e-13,
            "{} vs {exact}",
            q.value
        );
        let r = integrate(f, 1.0, -1.0, &QuadratureOptions::default());
        assert_eq!(r.value, -q.value);
    }
}
