//! The cubic blending matrices of Smith §4.1 (eqs. 4.7–4.8) and the power rows
//! `U = [u³ u² u 1]` they multiply, shared by the cubic curves and the bicubic patches.
//!
//! A cubic segment is `c(t) = T M G` with `T = [t³ t² t 1]`, `M` one of the matrices below and
//! `G` the four control points as rows; its derivatives replace `T` by `T′ = [3t² 2t 1 0]`,
//! `T″ = [6t 2 0 0]` and `T‴ = [6 0 0 0]`.

/// The Bézier matrix of eq. 4.8: `T M` are the cubic Bernstein polynomials
/// `((1−t)³, 3t(1−t)², 3t²(1−t), t³)`.
pub const BEZIER: [[f64; 4]; 4] = [
    [-1.0, 3.0, -3.0, 1.0],
    [3.0, -6.0, 3.0, 0.0],
    [-3.0, 3.0, 0.0, 0.0],
    [1.0, 0.0, 0.0, 0.0],
];

/// The uniform cubic B-spline matrix of eq. 4.7: `T M` are the four uniform cubic B-spline
/// basis functions on one knot span (they sum to 1 and are ≥ 0 on `[0, 1]`).
pub const BSPLINE: [[f64; 4]; 4] = [
    [-1.0 / 6.0, 1.0 / 2.0, -1.0 / 2.0, 1.0 / 6.0],
    [1.0 / 2.0, -1.0, 1.0 / 2.0, 0.0],
    [-1.0 / 2.0, 0.0, 1.0 / 2.0, 0.0],
    [1.0 / 6.0, 2.0 / 3.0, 1.0 / 6.0, 0.0],
];

/// Which cubic basis a curve segment or bicubic patch uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CubicBasis {
    /// Bézier (eq. 4.8): interpolates the first and last control point.
    Bezier,
    /// Uniform cubic B-spline (eq. 4.7): C² across segments, interpolates no control point in
    /// general.
    BSpline,
}

impl CubicBasis {
    /// The blending matrix `M`.
    pub fn matrix(self) -> &'static [[f64; 4]; 4] {
        match self {
            Self::Bezier => &BEZIER,
            Self::BSpline => &BSPLINE,
        }
    }

    /// The lower-case name (`bezier`, `bspline`), as the CLI spells it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Bezier => "bezier",
            Self::BSpline => "bspline",
        }
    }
}

/// The power row `T` and its first three derivatives at `t`: `[[t³ t² t 1], [3t² 2t 1 0],
/// [6t 2 0 0], [6 0 0 0]]`.
#[inline]
pub fn power_rows(t: f64) -> [[f64; 4]; 4] {
    let t2 = t * t;
    [
        [t2 * t, t2, t, 1.0],
        [3.0 * t2, 2.0 * t, 1.0, 0.0],
        [6.0 * t, 2.0, 0.0, 0.0],
        [6.0, 0.0, 0.0, 0.0],
    ]
}

/// The row vector `T M` (a 1×4 row times the 4×4 matrix `M`).
#[inline]
pub fn row_times(t: &[f64; 4], m: &[[f64; 4]; 4]) -> [f64; 4] {
    let mut out = [0.0; 4];
    for (k, tk) in t.iter().enumerate() {
        for (o, mkj) in out.iter_mut().zip(m[k]) {
            *o += tk * mkj;
        }
    }
    out
}

/// `Σ_i w_i G_i`: a 1×4 row of blending weights times four control points.
#[inline]
pub fn blend(w: &[f64; 4], g: &[[f64; 3]; 4]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (wi, gi) in w.iter().zip(g) {
        for c in 0..3 {
            out[c] += wi * gi[c];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both bases are partitions of unity: `T M [1 1 1 1]ᵀ = 1`, and the Bézier rows are the
    /// Bernstein polynomials.
    #[test]
    fn the_bases_are_partitions_of_unity() {
        for t in [0.0, 0.3, 0.5, 1.0] {
            for b in [CubicBasis::Bezier, CubicBasis::BSpline] {
                let w = row_times(&power_rows(t)[0], b.matrix());
                assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-15);
                assert!(w.iter().all(|&x| x >= -1e-16));
            }
            let w = row_times(&power_rows(t)[0], &BEZIER);
            let s = 1.0 - t;
            let bern = [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t];
            for (a, b) in w.iter().zip(bern) {
                assert!((a - b).abs() < 1e-15);
            }
        }
    }
}
