//! Stretching of one triangle: the Cauchy–Green tensor of the deformation pulled back to
//! the reference triangle, its invariants, the membrane energy density and the split of the
//! metric change into an area part and an area-preserving shape part.

use egregium_core::vec3::{cross, norm};

use super::frame::{Frame, Sym2};

/// What the stretching of one triangle measures (densities per unit reference area).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Strain {
    /// `tr G`.
    pub trace_g: f64,
    /// `det G = (A / Ã)²`.
    pub det_g: f64,
    /// `½ ln det G = ln(A / Ã)`.
    pub log_area_ratio: f64,
    /// `‖dev(½ ln G)‖_F = |ln(λ₁/λ₂)| / (2√2)`.
    pub shape_strain: f64,
    /// The membrane density `W(G)` (see [`membrane_density`]).
    pub membrane: f64,
    /// `‖G − I‖²_F`.
    pub metric: f64,
}

/// The strain of the triangle whose reference frame is `frame` and whose deformed edges are
/// `d1 = x₁ − x₀`, `d2 = x₂ − x₀`, with the membrane moduli `mu`, `lambda`.
///
/// `G = R⁻ᵀ (Dᵀ D) R⁻¹` is the deformed metric in an orthonormal frame of the reference
/// triangle (`D̃ = Q R`), i.e. `FᵀF` for the deformation gradient `F = D R⁻¹`. Its
/// determinant is taken from the areas (`(A/Ã)²`, exact to rounding), its eigenvalue
/// spread without cancellation, so that near-rigid faces get densities at rounding level.
pub(crate) fn strain(frame: &Frame, d1: [f64; 3], d2: [f64; 3], mu: f64, lambda: f64) -> Strain {
    let g = frame.pull_back(Sym2::sym_product(d1, d2, d1, d2));
    let ratio = 0.5 * norm(cross(d1, d2)) / frame.area;
    let det_g = ratio * ratio;
    let trace_g = g.trace();
    let log_area_ratio = ratio.ln();
    let spread = g.eigen_spread();
    let l1 = 0.5 * (trace_g + spread);
    let l2 = if l1 > 0.0 { det_g / l1 } else { 0.0 };
    // ln(λ₁/λ₂) = ln(1 + spread/λ₂): accurate when the face is nearly isotropic.
    let log_ratio = if l2 > 0.0 {
        (spread / l2).ln_1p()
    } else {
        f64::INFINITY
    };
    let metric = (g.a - 1.0).powi(2) + 2.0 * g.b * g.b + (g.d - 1.0).powi(2);
    Strain {
        trace_g,
        det_g,
        log_area_ratio,
        shape_strain: log_ratio / (2.0 * std::f64::consts::SQRT_2),
        membrane: membrane_density(trace_g, det_g, 2.0 * log_area_ratio, mu, lambda),
        metric,
    }
}

/// The membrane density of Heeren et al. (2014, after Wirth et al. 2011),
/// `W = μ/2 tr G + λ/4 det G − (μ/2 + λ/4) ln det G − μ − λ/4`, evaluated in the equal
/// form `μ/2 (tr G − 2 − ln det G) + λ/4 (det G − 1 − ln det G)`: a sum of two terms each
/// ≥ 0 (`x − 1 − ln x ≥ 0`), zero exactly at `G = I`, `+∞` as `det G → 0`.
pub(crate) fn membrane_density(trace_g: f64, det_g: f64, ln_det: f64, mu: f64, lambda: f64) -> f64 {
    0.5 * mu * ((trace_g - 2.0) - ln_det) + 0.25 * lambda * ((det_g - 1.0) - ln_det)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> Frame {
        Frame::new([1.0, 0.0, 0.0], [0.3, 0.8, 0.0]).unwrap()
    }

    #[test]
    fn anisotropic_stretch_has_the_analytic_invariants() {
        let (a, b) = (1.5_f64, 0.7_f64);
        let st = |e: [f64; 3]| [a * e[0], b * e[1], e[2]];
        let s = strain(&frame(), st([1.0, 0.0, 0.0]), st([0.3, 0.8, 0.0]), 1.0, 2.0);
        assert!((s.trace_g - (a * a + b * b)).abs() < 1e-14);
        assert!((s.det_g - (a * b).powi(2)).abs() < 1e-14);
        assert!((s.log_area_ratio - (a * b).ln()).abs() < 1e-14);
        assert!((s.shape_strain - (a / b).ln() / 2f64.sqrt()).abs() < 1e-14);
        let metric = (a * a - 1.0).powi(2) + (b * b - 1.0).powi(2);
        assert!((s.metric - metric).abs() < 1e-13);
        let (t, d) = (a * a + b * b, (a * b).powi(2));
        let w = t / 2.0 + 2.0 * d / 4.0 - (0.5 + 0.5) * d.ln() - 1.0 - 0.5;
        assert!((s.membrane - w).abs() < 1e-14);
    }

    #[test]
    fn collapse_costs_infinite_membrane_energy() {
        let s = strain(&frame(), [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], 1.0, 1.0);
        assert_eq!(s.membrane, f64::INFINITY);
        assert_eq!(s.log_area_ratio, f64::NEG_INFINITY);
        assert_eq!(s.shape_strain, f64::INFINITY);
    }
}
