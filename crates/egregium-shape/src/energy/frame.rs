//! Symmetric 2×2 tensors of a triangle, expressed in an orthonormal frame of its reference
//! triangle: the common ground of the stretching (metric) and bending (second fundamental
//! form) densities. `linalg` has 3×3 routines only; these are the closed 2×2 forms.

use egregium_core::vec3::{cross, dot, norm, sub};

/// A symmetric 2×2 matrix `[[a, b], [b, d]]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Sym2 {
    pub a: f64,
    pub b: f64,
    pub d: f64,
}

impl Sym2 {
    /// The Gram matrix `[u v]ᵀ [p q]`, symmetrized: `[[u·p, ½(u·q + v·p)], [·, v·q]]`.
    pub fn sym_product(u: [f64; 3], v: [f64; 3], p: [f64; 3], q: [f64; 3]) -> Self {
        Self {
            a: dot(u, p),
            b: 0.5 * (dot(u, q) + dot(v, p)),
            d: dot(v, q),
        }
    }

    /// `self − other`.
    pub fn minus(self, o: Self) -> Self {
        Self {
            a: self.a - o.a,
            b: self.b - o.b,
            d: self.d - o.d,
        }
    }

    /// The trace.
    pub fn trace(self) -> f64 {
        self.a + self.d
    }

    /// The squared Frobenius norm `a² + 2b² + d²`.
    pub fn norm_sq(self) -> f64 {
        self.a * self.a + 2.0 * self.b * self.b + self.d * self.d
    }

    /// `λ₁ − λ₂ ≥ 0`, the spread of the eigenvalues, without the cancellation of
    /// `√(tr² − 4 det)`.
    pub fn eigen_spread(self) -> f64 {
        (self.a - self.d).hypot(2.0 * self.b)
    }
}

/// The upper-triangular factor `R` of the QR decomposition of a reference triangle's edge
/// matrix `[e₁ e₂] = Q R` (`Q` an orthonormal 3×2 frame, `e₁` along its first axis). A 2×2
/// tensor `M` written on the edge basis becomes `R⁻ᵀ M R⁻¹` in the orthonormal frame.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Frame {
    /// `1 / r₁₁`, `−r₁₂ / (r₁₁ r₂₂)`, `1 / r₂₂`: the entries of `R⁻¹`.
    p: f64,
    q: f64,
    s: f64,
    /// The reference triangle's area `½ r₁₁ r₂₂`.
    pub area: f64,
}

impl Frame {
    /// The frame of the triangle with edges `e1 = x₁ − x₀`, `e2 = x₂ − x₀`; `None` when it
    /// has no area (callers skip degenerate faces before).
    pub fn new(e1: [f64; 3], e2: [f64; 3]) -> Option<Self> {
        let r11 = norm(e1);
        let twice_area = norm(cross(e1, e2));
        if r11 == 0.0 || twice_area == 0.0 {
            return None;
        }
        let r12 = dot(e2, e1) / r11;
        let r22 = twice_area / r11;
        Some(Self {
            p: 1.0 / r11,
            q: -r12 / (r11 * r22),
            s: 1.0 / r22,
            area: 0.5 * twice_area,
        })
    }

    /// `R⁻ᵀ M R⁻¹`: the tensor `M` given on the edge basis, in the orthonormal frame.
    pub fn pull_back(&self, m: Sym2) -> Sym2 {
        let (p, q, s) = (self.p, self.q, self.s);
        let t = m.a * q + m.b * s;
        Sym2 {
            a: m.a * p * p,
            b: p * t,
            d: q * t + s * (m.b * q + m.d * s),
        }
    }
}

/// The two edge vectors `x₁ − x₀`, `x₂ − x₀` of triangle `t`.
pub(crate) fn edges(p: &[[f64; 3]], t: [u32; 3]) -> ([f64; 3], [f64; 3]) {
    let x0 = p[t[0] as usize];
    (sub(p[t[1] as usize], x0), sub(p[t[2] as usize], x0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pull_back_of_the_own_metric_is_the_identity() {
        let (e1, e2) = ([2.0, 0.5, -1.0], [0.3, 1.7, 0.4]);
        let f = Frame::new(e1, e2).unwrap();
        let g = f.pull_back(Sym2::sym_product(e1, e2, e1, e2));
        assert!((g.a - 1.0).abs() < 1e-14 && g.b.abs() < 1e-14 && (g.d - 1.0).abs() < 1e-14);
        assert!((f.area - 0.5 * norm(cross(e1, e2))).abs() < 1e-14);
    }

    #[test]
    fn spread_is_the_eigenvalue_gap() {
        let m = Sym2 {
            a: 3.0,
            b: 1.0,
            d: 1.0,
        };
        // eigenvalues 2 ± √2
        assert!((m.eigen_spread() - 2.0 * 2f64.sqrt()).abs() < 1e-14);
        assert_eq!(
            Frame::new([1.0, 0.0, 0.0], [2.0, 0.0, 0.0]).map(|f| f.area),
            None
        );
    }
}
