//! Procrustes alignment of configurations in correspondence (point `i` of one matches point
//! `i` of the other) and Kendall's shape distances (Dryden & Mardia, *Statistical Shape
//! Analysis*, ch. 3–4).
//!
//! - [`procrustes`] — ordinary Procrustes superimposition: the similarity (rotation,
//!   translation, optionally a uniform scale; a reflection only when allowed) that moves a
//!   *source* onto a *target* in the least-squares sense, in the target's units. Not
//!   symmetric: the target is fixed.
//! - [`full_procrustes`] — the shapes themselves: both configurations centred and scaled
//!   to unit centroid size (Kendall's pre-shapes), the optimal rotation and scale between
//!   them, and the symmetric distances: full Procrustes `d_F = sin ρ`, partial Procrustes
//!   `d_P = 2 sin(ρ/2)` and the Riemannian (Kendall) distance `ρ ∈ [0, π/2]`, the arc length
//!   on the pre-shape sphere between the optimally rotated pre-shapes.
//!
//! Rotations come from the signed SVD of the 3×3 cross-covariance (Kabsch): `R = U Vᵀ`, and
//! `U diag(1, 1, −1) Vᵀ` only when reflections are allowed and improve the fit.

use egregium_core::PolygonSoup;

use crate::error::Error;
use crate::linalg::{Blocked, Mat3, add, det, dot, mat_mul, mat_vec, scale, sub, svd, transpose};

/// Whether a uniform scale is fitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Scaling {
    /// Rigid motion only (`s = 1`).
    #[default]
    Fixed,
    /// The least-squares uniform scale too.
    Uniform,
}

/// Whether the fitted orthogonal map may be a reflection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Reflection {
    /// Proper rotations only (det +1), even when a reflection would fit better.
    #[default]
    Forbid,
    /// An improper orthogonal map (det −1) where it fits better.
    Allow,
}

/// Options of [`procrustes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ProcrustesOptions {
    /// Fit a scale or not.
    pub scaling: Scaling,
    /// Allow reflections or not.
    pub reflection: Reflection,
}

/// A similarity `x ↦ scale · rotation · x + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Similarity {
    /// An orthogonal matrix (row-major); det −1 only when a reflection was allowed and
    /// chosen.
    pub rotation: Mat3,
    /// The uniform scale (> 0).
    pub scale: f64,
    /// The translation, applied last.
    pub translation: [f64; 3],
}

impl Similarity {
    /// The image of a point.
    #[inline]
    pub fn transform_point(&self, p: [f64; 3]) -> [f64; 3] {
        add(
            scale(mat_vec(&self.rotation, p), self.scale),
            self.translation,
        )
    }

    /// The map as a 4×4 homogeneous matrix, row-major, on column vectors `(x, y, z, 1)ᵀ`.
    pub fn matrix(&self) -> [[f64; 4]; 4] {
        let (r, s, t) = (&self.rotation, self.scale, self.translation);
        let mut m = [[0.0; 4]; 4];
        for i in 0..3 {
            m[i] = [s * r[i][0], s * r[i][1], s * r[i][2], t[i]];
        }
        m[3][3] = 1.0;
        m
    }

    /// Whether the map reverses orientation (a reflection).
    pub fn is_reflection(&self) -> bool {
        det(&self.rotation) < 0.0
    }

    /// Applies the map to a soup: every position, the vertex and corner normals (rotated,
    /// and reflected with the shape). A reflection reverses orientation, so the polygons
    /// are reversed too, `(c0, c1, …, ck) → (c0, ck, …, c1)` (the first corner stays first,
    /// as the fan convention wants), with their per-corner attributes, so that the normals
    /// the winding implies still agree with the stored ones.
    pub fn apply_to_soup(&self, soup: &mut PolygonSoup) {
        for p in &mut soup.positions {
            *p = self.transform_point(*p);
        }
        let rotate = |n: &mut Vec<[f64; 3]>| {
            for v in n.iter_mut() {
                *v = mat_vec(&self.rotation, *v);
            }
        };
        if let Some(n) = &mut soup.attributes.vertex_normals {
            rotate(n);
        }
        if let Some(n) = &mut soup.attributes.corner_normals {
            rotate(&mut n.values);
        }
        if self.is_reflection() {
            reverse_polygons(soup);
        }
    }
}

/// Reverses every polygon keeping its first corner, with the per-corner attributes.
fn reverse_polygons(soup: &mut PolygonSoup) {
    let offsets = &soup.offsets;
    let rev = |v: &mut Vec<u32>| {
        for w in offsets.windows(2) {
            let (s, e) = (w[0] as usize, w[1] as usize);
            if e > s + 2 && e <= v.len() {
                v[s + 1..e].reverse();
            }
        }
    };
    rev(&mut soup.indices);
    if let Some(a) = &mut soup.attributes.corner_normals {
        rev(&mut a.corners);
    }
    if let Some(a) = &mut soup.attributes.corner_texcoords {
        rev(&mut a.corners);
    }
}

/// The result of [`procrustes`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Procrustes {
    /// The fitted map from source to target.
    pub similarity: Similarity,
    /// The source after the map, in the target's coordinates.
    pub aligned: Vec<[f64; 3]>,
    /// `Σᵢ ‖aligned_i − target_i‖²`.
    pub residual: f64,
    /// The Procrustes distance of the superimposition, `√(residual / n)`: the root mean
    /// square distance between corresponding points, in the target's units.
    pub rms: f64,
}

fn check_pair(a: &[[f64; 3]], b: &[[f64; 3]]) -> Result<(), Error> {
    if a.len() != b.len() {
        return Err(Error::CountMismatch {
            source_len: a.len(),
            target_len: b.len(),
        });
    }
    if a.is_empty() {
        return Err(Error::Empty { what: "no point" });
    }
    for x in [a, b] {
        if let Some(vertex) = x.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(Error::NonFinite { vertex });
        }
    }
    Ok(())
}

fn mean(x: &[[f64; 3]]) -> [f64; 3] {
    let mut acc = Blocked::<3>::new();
    for p in x {
        acc.add(p);
    }
    acc.value().map(|s| s / x.len() as f64)
}

/// `Σ (y_i − ȳ)(x_i − x̄)ᵀ` and `Σ ‖x_i − x̄‖²`.
fn cross_covariance(x: &[[f64; 3]], xm: [f64; 3], y: &[[f64; 3]], ym: [f64; 3]) -> (Mat3, f64) {
    let mut acc = Blocked::<10>::new();
    for (p, q) in x.iter().zip(y) {
        let (a, b) = (sub(*p, xm), sub(*q, ym));
        acc.add(&[
            b[0] * a[0],
            b[0] * a[1],
            b[0] * a[2],
            b[1] * a[0],
            b[1] * a[1],
            b[1] * a[2],
            b[2] * a[0],
            b[2] * a[1],
            b[2] * a[2],
            dot(a, a),
        ]);
    }
    let v = acc.value();
    (
        [[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]],
        v[9],
    )
}

/// The orthogonal map maximising `tr(Rᵀ m)` and the maximum.
fn best_rotation(m: &Mat3, reflection: Reflection) -> (Mat3, f64) {
    let s = svd(m);
    let d = if reflection == Reflection::Allow && s.sigma[2] < 0.0 {
        -1.0
    } else {
        1.0
    };
    let ud = [
        [s.u[0][0], s.u[0][1], d * s.u[0][2]],
        [s.u[1][0], s.u[1][1], d * s.u[1][2]],
        [s.u[2][0], s.u[2][1], d * s.u[2][2]],
    ];
    let r = mat_mul(&ud, &transpose(&s.v));
    (r, s.sigma[0] + s.sigma[1] + d * s.sigma[2])
}

/// Ordinary Procrustes superimposition of `source` onto `target` (same length, point `i`
/// matching point `i`): the similarity `x ↦ s R x + t` minimising `Σ ‖s R xᵢ + t − yᵢ‖²`,
/// with `s = 1` unless [`Scaling::Uniform`], and `R` a proper rotation unless
/// [`Reflection::Allow`].
///
/// `t` maps the source centroid onto the target centroid; `R` comes from the signed SVD of
/// the cross-covariance `Σ (yᵢ − ȳ)(xᵢ − x̄)ᵀ`; the scale is `tr(Rᵀ M) / Σ ‖xᵢ − x̄‖²`. A
/// similarity is recovered exactly (to rounding) from a configuration and its image when
/// the configuration is not collinear; for a collinear (or single-point) configuration the
/// rotation about its line is not determined and one is chosen deterministically.
///
/// # Errors
/// [`Error::CountMismatch`], [`Error::Empty`] for no points, [`Error::NonFinite`] (the
/// index of the first bad point of the source, else of the target), and
/// [`Error::ZeroSize`] when a scale is asked for and the source has all its points at one
/// place.
pub fn procrustes(
    source: &[[f64; 3]],
    target: &[[f64; 3]],
    opts: &ProcrustesOptions,
) -> Result<Procrustes, Error> {
    check_pair(source, target)?;
    let (xm, ym) = (mean(source), mean(target));
    let (m, xx) = cross_covariance(source, xm, target, ym);
    let (rotation, tr) = best_rotation(&m, opts.reflection);
    let s = match opts.scaling {
        Scaling::Fixed => 1.0,
        Scaling::Uniform => {
            if xx.is_nan() || xx <= 0.0 || tr <= 0.0 {
                return Err(Error::ZeroSize { which: "source" });
            }
            tr / xx
        }
    };
    let similarity = Similarity {
        rotation,
        scale: s,
        translation: sub(ym, scale(mat_vec(&rotation, xm), s)),
    };
    // centred form for accuracy: s R (x − x̄) + ȳ
    let aligned: Vec<[f64; 3]> = source
        .iter()
        .map(|p| add(scale(mat_vec(&rotation, sub(*p, xm)), s), ym))
        .collect();
    let mut acc = Blocked::<1>::new();
    for (a, y) in aligned.iter().zip(target) {
        let d = sub(*a, *y);
        acc.add(&[dot(d, d)]);
    }
    let residual = acc.value()[0];
    Ok(Procrustes {
        similarity,
        aligned,
        residual,
        rms: (residual / source.len() as f64).sqrt(),
    })
}

/// The result of [`full_procrustes`]: Kendall's shape distances between two
/// configurations and the superimposition of the first pre-shape onto the second.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct FullProcrustes {
    /// The optimal orthogonal map from the first pre-shape to the second.
    pub rotation: Mat3,
    /// The optimal scale `β = cos ρ` of the full superimposition.
    pub scale: f64,
    /// The first configuration's pre-shape (centred, unit centroid size) after `β R`: the
    /// full Procrustes fit onto the second's pre-shape, which is returned beside it.
    pub aligned: Vec<[f64; 3]>,
    /// The second configuration's pre-shape.
    pub target: Vec<[f64; 3]>,
    /// Full Procrustes distance `d_F = sin ρ = ‖Z₂ − β R Z₁‖` (`√residual` of the full fit).
    pub full_distance: f64,
    /// Partial Procrustes distance `d_P = 2 sin(ρ/2) = ‖Z₂ − R Z₁‖` (rotation only).
    pub partial_distance: f64,
    /// Riemannian (Kendall) shape distance `ρ ∈ [0, π/2]`: the great-circle distance
    /// between the optimally rotated pre-shapes.
    pub kendall_distance: f64,
}

/// Full Procrustes fit and Kendall's shape distances between configurations `a` and `b` in
/// correspondence. Both are centred and scaled to unit centroid size `‖Z‖_F = 1`; then
/// `R` maximises `tr(Rᵀ Σ Z₂ᵢ Z₁ᵢᵀ)` (a reflection only with [`Reflection::Allow`], in which
/// case the distances are those of shape-and-reflection space), `cos ρ = tr(Rᵀ M)`.
///
/// The distances are computed from the residual `d_P = ‖Z₂ − R Z₁‖` (accurate to ~1e-16 for
/// near-identical shapes, where `arccos` of the trace would only be good to ~1e-8), then
/// `ρ = 2 asin(d_P/2)`, `d_F = sin ρ`. All three are symmetric in `a` and `b` and invariant
/// under similarity transforms of either.
///
/// # Errors
/// [`Error::CountMismatch`], [`Error::Empty`], [`Error::NonFinite`], and
/// [`Error::ZeroSize`] when either configuration has all its points at one place.
pub fn full_procrustes(
    a: &[[f64; 3]],
    b: &[[f64; 3]],
    reflection: Reflection,
) -> Result<FullProcrustes, Error> {
    check_pair(a, b)?;
    let pre = |x: &[[f64; 3]], which| -> Result<Vec<[f64; 3]>, Error> {
        let m = mean(x);
        let mut acc = Blocked::<1>::new();
        for p in x {
            let d = sub(*p, m);
            acc.add(&[dot(d, d)]);
        }
        let size = acc.value()[0].sqrt();
        // zero size, or a size at the rounding level of the coordinates
        let mag = x.iter().flatten().fold(0.0f64, |s, c| s.max(c.abs()));
        if size.is_nan() || size <= 1e-14 * mag * (x.len() as f64).sqrt() || size == 0.0 {
            return Err(Error::ZeroSize { which });
        }
        Ok(x.iter().map(|p| scale(sub(*p, m), 1.0 / size)).collect())
    };
    let (za, zb) = (pre(a, "first")?, pre(b, "second")?);
    let (m, _) = cross_covariance(&za, [0.0; 3], &zb, [0.0; 3]);
    let (rotation, tr) = best_rotation(&m, reflection);
    let rotated: Vec<[f64; 3]> = za.iter().map(|p| mat_vec(&rotation, *p)).collect();
    let mut acc = Blocked::<1>::new();
    for (p, q) in rotated.iter().zip(&zb) {
        let d = sub(*p, *q);
        acc.add(&[dot(d, d)]);
    }
    let dp = acc.value()[0].max(0.0).sqrt().min(std::f64::consts::SQRT_2);
    let rho = 2.0 * (dp / 2.0).asin();
    let beta = tr.clamp(0.0, 1.0);
    Ok(FullProcrustes {
        rotation,
        scale: beta,
        aligned: rotated.iter().map(|p| scale(*p, beta)).collect(),
        target: zb,
        full_distance: rho.sin(),
        partial_distance: dp,
        kendall_distance: rho,
    })
}
