//! Real roots of low-degree polynomials on an interval, robustly: the roots of the
//! derivative (recursively) cut the interval into monotone pieces, each sign change is
//! refined by safeguarded Newton–bisection to the last bit, and a critical point where the
//! polynomial vanishes within its rounding error is a double root (a tangency). No closed
//! form (Ferrari's quartic loses all digits near double roots); degree ≤ 4 here.

/// A root and whether it is a double root (the polynomial touches zero without crossing).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Root {
    pub t: f64,
    pub double: bool,
}

/// `Σ c[k] tᵏ` and a bound on its rounding error (Horner, `2k ε Σ |c[k]| |t|ᵏ`).
fn eval(c: &[f64], t: f64) -> (f64, f64) {
    let (mut p, mut bound) = (0.0, 0.0);
    for &ck in c.iter().rev() {
        p = p * t + ck;
        bound = bound * t.abs() + ck.abs();
    }
    (p, 4.0 * c.len() as f64 * f64::EPSILON * bound)
}

fn derivative(c: &[f64]) -> Vec<f64> {
    c.iter()
        .enumerate()
        .skip(1)
        .map(|(k, &ck)| k as f64 * ck)
        .collect()
}

/// The real roots of `Σ c[k] tᵏ` in `[lo, hi]`, ascending (trailing zero coefficients are
/// dropped; an identically zero polynomial has none reported).
pub(crate) fn real_roots(c: &[f64], lo: f64, hi: f64) -> Vec<Root> {
    let mut c = c.to_vec();
    while c.len() > 1 && c.last() == Some(&0.0) {
        c.pop();
    }
    let mut out = Vec::new();
    if c.len() < 2 || lo.is_nan() || hi.is_nan() || lo > hi {
        return out;
    }
    if c.len() == 2 {
        let t = -c[0] / c[1];
        if t >= lo && t <= hi {
            out.push(Root { t, double: false });
        }
        return out;
    }
    let crit = real_roots(&derivative(&c), lo, hi);
    let mut cuts = vec![lo];
    cuts.extend(crit.iter().map(|r| r.t));
    cuts.push(hi);
    for w in cuts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let ((pa, ea), (pb, eb)) = (eval(&c, a), eval(&c, b));
        // a root at a cut point is found from its own side only once
        if pa.abs() <= ea && out.last().is_none_or(|r: &Root| r.t < a) {
            let is_crit = crit.iter().any(|r| r.t == a);
            out.push(Root {
                t: a,
                double: is_crit,
            });
            continue;
        }
        if pb.abs() <= eb {
            continue; // found as the next piece's start
        }
        if (pa < 0.0) != (pb < 0.0) {
            out.push(Root {
                t: refine(&c, a, b, pa),
                double: false,
            });
        }
    }
    if let Some(&last) = cuts.last() {
        let (p, e) = eval(&c, last);
        if p.abs() <= e && out.last().is_none_or(|r| r.t < last) {
            out.push(Root {
                t: last,
                double: crit.iter().any(|r| r.t == last),
            });
        }
    }
    out
}

/// The root in `[a, b]` of a polynomial monotone there with `p(a) = pa` and a sign change.
fn refine(c: &[f64], mut a: f64, mut b: f64, pa: f64) -> f64 {
    let neg_at_a = pa < 0.0;
    let dc = derivative(c);
    let mut t = 0.5 * (a + b);
    for _ in 0..200 {
        let (p, _) = eval(c, t);
        if p == 0.0 {
            return t;
        }
        if (p < 0.0) == neg_at_a {
            a = t;
        } else {
            b = t;
        }
        let (dp, _) = eval(&dc, t);
        let newton = t - p / dp;
        let next = if newton > a && newton < b {
            newton
        } else {
            0.5 * (a + b)
        };
        if next == t || b - a <= 2.0 * f64::EPSILON * a.abs().max(b.abs()) {
            return next;
        }
        t = next;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn from_roots(r: &[f64]) -> Vec<f64> {
        let mut c = vec![1.0];
        for &x in r {
            let mut n = vec![0.0; c.len() + 1];
            for (k, &ck) in c.iter().enumerate() {
                n[k] -= x * ck;
                n[k + 1] += ck;
            }
            c = n;
        }
        c
    }

    #[test]
    fn quartics_with_simple_double_and_no_real_roots() {
        let c = from_roots(&[-2.5, -1.5, 1.5, 2.5]);
        let r: Vec<f64> = real_roots(&c, -10.0, 10.0).iter().map(|r| r.t).collect();
        assert_eq!(r.len(), 4);
        for (a, b) in r.iter().zip([-2.5, -1.5, 1.5, 2.5]) {
            assert!((a - b).abs() < 1e-14, "{r:?}");
        }
        // (t − 1)² (t + 3)(t − 4): a double root, flagged
        let d = real_roots(&from_roots(&[1.0, 1.0, -3.0, 4.0]), -10.0, 10.0);
        assert_eq!(d.len(), 3, "{d:?}");
        assert!(d[1].double && (d[1].t - 1.0).abs() < 1e-7, "{d:?}");
        // t⁴ + 1: none
        assert!(real_roots(&[1.0, 0.0, 0.0, 0.0, 1.0], -10.0, 10.0).is_empty());
        // the interval limits
        assert_eq!(real_roots(&c, 0.0, 2.0).len(), 1);
        // close roots stay apart
        let close = real_roots(&from_roots(&[1.0, 1.0 + 1e-6, 5.0, 7.0]), 0.0, 10.0);
        assert_eq!(close.len(), 4, "{close:?}");
    }
}
