//! Small helpers on `[f64; 3]` beyond `egregium_core::vec3`.

pub(crate) use egregium_core::vec3::{add, cross, dot, norm, scale, sub};

/// `a + s·b`.
#[inline]
pub(crate) fn axpy(a: [f64; 3], s: f64, b: [f64; 3]) -> [f64; 3] {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

/// `a / |a|`, or `None` when `|a|` is 0 or not finite.
#[inline]
pub(crate) fn unit(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = norm(a);
    (n > 0.0 && n.is_finite()).then(|| scale(a, 1.0 / n))
}

/// Whether every coordinate is finite.
#[inline]
pub(crate) fn finite(a: [f64; 3]) -> bool {
    a.iter().all(|x| x.is_finite())
}
