//! Normalization for translation, scale and rotation (Laga et al. §2.2.1): the similarity
//! `x ↦ s·R·(x − c)` that takes a shape to a canonical pose.
//!
//! ```
//! use egregium_shape::normalize::{normalize, NormalizeOptions};
//! # let soup = egregium_core::PolygonSoup::from_triangles(
//! #     vec![[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 1.0]],
//! #     &[[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]);
//! let n = normalize(&soup, &NormalizeOptions::default())?;
//! let mut p = soup.positions.clone();
//! n.apply(&mut p); // centred at the surface centroid, unit area, principal axes on x, y, z
//! # Ok::<(), egregium_shape::Error>(())
//! ```
//!
//! [`Rotate::Symmetry`] turns the normals of the principal symmetry planes (Podolak et
//! al., see [`symmetry`](crate::symmetry())) onto x, y, z instead of the principal axes.

use std::cell::OnceCell;

use egregium_core::PolygonSoup;

use crate::error::Error;
use crate::linalg::{IDENTITY, Mat3, cross, dot, mat_vec, norm, scale, sub, symmetric_eigen};
use crate::measure;
use crate::sphere::{Sphere, min_enclosing_sphere};
use crate::symmetry::{Symmetry, SymmetryOptions, symmetry};

/// Which point is moved to the origin.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Center {
    /// The mean of the referenced vertices (unreferenced vertices are ignored). Depends on
    /// the sampling: dense regions pull it.
    Vertex,
    /// The centroid of the surface with uniform area density, `∫ x dA / A`, exact over the
    /// fan triangles (the peers' `centroid_area_weighted`, trimesh's `centroid`).
    #[default]
    Area,
    /// The mean of the vertices weighted by their mixed Voronoi areas (Meyer et al. 2003;
    /// libigl's `massmatrix(VORONOI)`). Close to [`Center::Area`], and what a per-vertex
    /// integration with the lumped mass matrix gives.
    Voronoi,
    /// The centroid of the solid the surface encloses (uniform density), from signed
    /// tetrahedra. Needs a closed, consistently wound surface; an error otherwise, and when
    /// the enclosed volume is zero to rounding. A negative volume (inward-facing normals)
    /// gives the same centroid.
    Volume,
}

/// How the size is normalised: the factor `s` such that the result has unit size.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Scale {
    /// Unit surface area: `s = 1/√A`.
    #[default]
    Area,
    /// Unit bounding-sphere radius about the chosen centre: `s = 1/max_v ‖x_v − c‖` over the
    /// referenced vertices (the farthest point of a polygonal surface from any point is a
    /// vertex).
    Sphere,
    /// Unit radius of the minimal enclosing sphere of the referenced vertices (Welzl; its
    /// centre, reported in [`Normalization::sphere`], is in general not the chosen centre).
    MinSphere,
    /// No scaling: `s = 1`.
    None,
}

/// How the rotation is normalised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Rotate {
    /// Principal component analysis: the principal axes go onto x, y, z in order of
    /// decreasing variance, with the sign rule of [`Normalization::sign_rules`].
    #[default]
    Pca,
    /// The principal symmetry planes ([`symmetry`](crate::symmetry()), with
    /// [`NormalizeOptions::symmetry`]): their normals go onto x, y, z in order of decreasing
    /// symmetry score. A mirror symmetry leaves the sign of its own normal undetermined by
    /// the shape, so the signs of the *less* symmetric `e₁`, `e₂` are decided by the rules
    /// of [`Normalization::sign_rules`] (third moment of the [`Moments`] measure, extent,
    /// component) and `e₀ = e₁ × e₂` makes the rotation proper.
    Symmetry,
    /// No rotation: `R = I`.
    None,
}

/// Which distribution the PCA and its third-moment sign rule measure.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Moments {
    /// The surface with uniform area density, exact over the fan triangles; independent of
    /// how finely the surface is sampled. The covariance is taken about the surface
    /// centroid (the peers' `pca_surface_*`).
    #[default]
    Surface,
    /// The referenced vertices with equal weights, covariance divided by their number,
    /// about their mean (the peers' `pca_vertex_*`).
    Vertex,
}

/// Options of [`normalize`]. The defaults normalise by the surface measure throughout:
/// area centroid, unit area, surface PCA.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalizeOptions {
    /// Translation.
    pub center: Center,
    /// Scale.
    pub scale: Scale,
    /// Rotation.
    pub rotate: Rotate,
    /// What the PCA measures.
    pub moments: Moments,
    /// Eigenvalues `λᵢ ≥ λᵢ₊₁` with `(λᵢ − λᵢ₊₁)/λ₀` below this are reported as
    /// [`Ambiguity::CloseEigenvalues`]: their axes are fixed by details (tessellation, noise
    /// of this relative size) rather than the overall form, and a tiny change of the shape
    /// can swap or turn them. Default `1e-3`.
    pub eigen_gap: f64,
    /// A third moment along an axis whose skewness `|m₃| / λ^{3/2}` is below this is
    /// reported as [`Ambiguity::SignUndetermined`] and the sign falls back to the next rule.
    /// Default `1e-3`.
    pub skew_threshold: f64,
    /// The symmetry search of [`Rotate::Symmetry`].
    pub symmetry: SymmetryOptions,
}

impl Default for NormalizeOptions {
    fn default() -> Self {
        Self {
            center: Center::default(),
            scale: Scale::default(),
            rotate: Rotate::default(),
            moments: Moments::default(),
            eigen_gap: 1e-3,
            skew_threshold: 1e-3,
            symmetry: SymmetryOptions::default(),
        }
    }
}

/// How the sign of a principal axis was decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum SignRule {
    /// The axis points to the side that holds more mass far out: the third moment
    /// `∫ ((x − m)·e)³` (surface) or `Σ ((x − m)·e)³` (vertices) about the measure's mean
    /// `m` is positive.
    ThirdMoment,
    /// The third moment was ~0: the axis points to the side that reaches farther from the
    /// mean, `max ((x − m)·e) > −min ((x − m)·e)` over the referenced vertices.
    Extent,
    /// Both were ~0: the largest-magnitude component of the axis is positive (the peers'
    /// convention; deterministic, but not invariant under rotation of the input).
    Component,
    /// The third axis: `e₂ = e₀ × e₁`, so that the rotation is proper (det +1).
    Determinant,
    /// No rotation was asked for.
    None,
}

/// Something about the normalization that is not determined by the shape.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[cfg_attr(feature = "serde", serde(tag = "kind", rename_all = "snake_case"))]
pub enum Ambiguity {
    /// Eigenvalues `axes.0` and `axes.1` (consecutive) are nearly equal: the axes in their
    /// plane are not determined by the shape.
    CloseEigenvalues {
        /// The two axes (indices into the eigenvalues).
        axes: (usize, usize),
        /// `(λ_a − λ_b)/λ₀`.
        relative_gap: f64,
    },
    /// The third-moment sign rule could not decide the axis's sign.
    SignUndetermined {
        /// The axis (0 or 1 for [`Rotate::Pca`], 1 or 2 for [`Rotate::Symmetry`]).
        axis: usize,
        /// Its skewness `m₃ / λ^{3/2}`.
        skewness: f64,
        /// The rule that decided instead.
        resolved_by: SignRule,
    },
}

/// A normalizing similarity, `x ↦ scale · rotation · (x − centroid)`, and what it was
/// computed from.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Normalization {
    /// The same map as a 4×4 homogeneous matrix, row-major, acting on column vectors
    /// `(x, y, z, 1)ᵀ`: `[[s·R, −s·R·c], [0, 0, 0, 1]]`.
    pub transform: [[f64; 4]; 4],
    /// The point moved to the origin (of the chosen [`Center`]).
    pub centroid: [f64; 3],
    /// The scale factor `s` (> 0).
    pub scale: f64,
    /// The rotation `R`; its rows are the principal axes `e₀, e₁, e₂` in input
    /// coordinates (the symmetry-plane normals for [`Rotate::Symmetry`], the identity for
    /// [`Rotate::None`]). A proper rotation, det +1.
    pub rotation: Mat3,
    /// Eigenvalues of the covariance, descending, in the input's units (length²), for
    /// [`Rotate::Pca`]; `None` otherwise.
    pub eigenvalues: Option<[f64; 3]>,
    /// Skewness `m₃ / λ^{3/2}` after the sign rule (≥ 0 where the third moment decided)
    /// along the two axes whose sign it decides: `e₀`, `e₁` for [`Rotate::Pca`], `e₁`, `e₂`
    /// for [`Rotate::Symmetry`] (`λ` the variance along the axis).
    pub skewness: Option<[f64; 2]>,
    /// How the sign of each axis was decided.
    pub sign_rules: [SignRule; 3],
    /// The minimal enclosing sphere of the referenced vertices (input coordinates), for
    /// [`Scale::MinSphere`].
    pub sphere: Option<Sphere>,
    /// The principal symmetry planes (input coordinates), for [`Rotate::Symmetry`].
    pub symmetry: Option<Symmetry>,
    /// What the shape did not determine; empty when the normalization is unique.
    pub ambiguities: Vec<Ambiguity>,
}

impl Normalization {
    /// The normalized position of the point `p`.
    #[inline]
    pub fn transform_point(&self, p: [f64; 3]) -> [f64; 3] {
        scale(mat_vec(&self.rotation, sub(p, self.centroid)), self.scale)
    }

    /// Applies the map to positions in place.
    pub fn apply(&self, positions: &mut [[f64; 3]]) {
        for p in positions {
            *p = self.transform_point(*p);
        }
    }

    /// Rotates normals (or any direction vectors) in place; translation and the positive
    /// uniform scale do not change directions, so unit normals stay unit.
    pub fn apply_to_normals(&self, normals: &mut [[f64; 3]]) {
        for n in normals {
            *n = mat_vec(&self.rotation, *n);
        }
    }

    /// Applies the map to a soup: all positions (unreferenced ones too), and the vertex and
    /// corner normals it carries. Nothing else changes (the rotation is proper, so the
    /// winding keeps its meaning; texture coordinates and colours are not geometry).
    pub fn apply_to_soup(&self, soup: &mut PolygonSoup) {
        self.apply(&mut soup.positions);
        if let Some(n) = &mut soup.attributes.vertex_normals {
            self.apply_to_normals(n);
        }
        if let Some(n) = &mut soup.attributes.corner_normals {
            self.apply_to_normals(&mut n.values);
        }
    }
}

/// Computes the normalizing similarity of a polygon soup.
///
/// Faces are fan-triangulated from their first corner; faces with fewer than three corners
/// and unreferenced vertices take no part (see the [`measure`] module
/// conventions, repeated on [`Center`], [`Scale`], [`Moments`]).
///
/// The rotation (for [`Rotate::Pca`]) has as rows the eigenvectors of the covariance in
/// order of decreasing eigenvalue. Signs: `e₀` and `e₁` each by the first [`SignRule`] that
/// decides (third moment, then extent, then component), `e₂ = e₀ × e₁`. Near-equal
/// eigenvalues and undecided third moments are listed in
/// [`Normalization::ambiguities`]; on a shape without them the result is invariant under
/// similarity transforms and renumbering of the input to rounding (~1e-13 of the size).
/// For [`Rotate::Symmetry`] the rows are the symmetry-plane normals by decreasing score,
/// `e₁` and `e₂` signed by the same rules and `e₀ = e₁ × e₂`; that search samples the
/// surface, so it is deterministic and invariant to its accuracy (~0.01°), not to rounding.
///
/// Runs in one linear pass over the faces with the default options (area, centroid,
/// second and third moments about a point of the surface, shifted to the centroid; the
/// third moments along the axes are then contractions of the 3-tensor): ~450 M
/// instructions for 1 M triangles (callgrind; the three passes it replaced took ~400 M
/// but read the mesh three times), 105–128 ms against their 158–201 ms (fastest of 30,
/// interleaved) on the shared 2-core development machine at load 10; see BENCHMARKS.md.
/// [`Center::Volume`] adds an edge sort for the closedness check, [`Scale::MinSphere`]
/// Welzl's algorithm on a copy of the vertices.
///
/// # Errors
/// [`Error::InvalidSoup`] for malformed offsets or indices; [`Error::NonFinite`] when a
/// vertex taking part has a NaN or infinite coordinate, [`Error::Overflow`] when the
/// moments of finite coordinates overflow; [`Error::Empty`] when there is no face with
/// positive area (required by every option: the input must be a surface); [`Error::NotClosed`]
/// and [`Error::ZeroVolume`] for [`Center::Volume`] on a surface that encloses no solid;
/// [`Error::ZeroSize`] when the scale is zero (all referenced vertices at one point).
pub fn normalize(soup: &PolygonSoup, opts: &NormalizeOptions) -> Result<Normalization, Error> {
    measure::check_soup(soup)?;
    // the referenced vertices, computed only where a vertex measure needs them
    let mask: OnceCell<Vec<bool>> = OnceCell::new();
    let mask = || mask.get_or_init(|| measure::referenced(soup)).as_slice();
    // the surface mean is needed by the default centre, area scale and surface PCA, and
    // rejects soups without area early; once it is finite, so is every referenced vertex.
    // The measure of the rotation rules comes with it: the surface moments from the same
    // single pass as the area and centroid, or the vertex mean after it.
    let (surface, rotation) = match (opts.rotate, opts.moments) {
        (Rotate::None, _) => (measure::surface_mean(soup)?, None),
        (_, Moments::Surface) => {
            let m = measure::surface_moments(soup)?;
            (m.mean, Some(Measure::Surface(m)))
        }
        (_, Moments::Vertex) => {
            let surface = measure::surface_mean(soup)?;
            let (mean, count) = measure::vertex_mean(soup, mask())?;
            (surface, Some(Measure::Vertex { mean, count }))
        }
    };
    let centroid = match opts.center {
        Center::Area => surface.centroid,
        Center::Vertex => match rotation {
            Some(Measure::Vertex { mean, .. }) => mean,
            _ => measure::vertex_mean(soup, mask())?.0,
        },
        Center::Voronoi => measure::weighted_vertex_mean(soup, &measure::voronoi_areas(soup))?,
        Center::Volume => measure::solid_mean(soup, surface.area)?.0,
    };

    let mut sphere = None;
    let referenced_points = || {
        soup.positions
            .iter()
            .zip(mask())
            .filter(|(_, m)| **m)
            .map(|(p, _)| *p)
    };
    let size = match opts.scale {
        Scale::Area => surface.area.sqrt(),
        Scale::None => 1.0,
        Scale::Sphere => referenced_points()
            .map(|p| norm(sub(p, centroid)))
            .fold(0.0, f64::max),
        Scale::MinSphere => {
            let pts: Vec<[f64; 3]> = referenced_points().collect();
            let s = min_enclosing_sphere(&pts).ok_or(Error::Empty {
                what: "no referenced vertex",
            })?;
            sphere = Some(s);
            s.radius
        }
    };
    if !size.is_finite() {
        return Err(Error::Overflow);
    }
    if size <= 0.0 {
        return Err(Error::ZeroSize { which: "input" });
    }

    let mut out = Normalization {
        transform: [[0.0; 4]; 4],
        centroid,
        scale: 1.0 / size,
        rotation: IDENTITY,
        eigenvalues: None,
        skewness: None,
        sign_rules: [SignRule::None; 3],
        sphere,
        symmetry: None,
        ambiguities: Vec::new(),
    };
    // `rotation` holds a measure exactly when a rotation is asked for
    if let Some(measure) = rotation {
        let frame = Frame {
            soup,
            opts,
            measure,
            mask: &mask,
        };
        if opts.rotate == Rotate::Symmetry {
            frame.symmetry(&mut out)?;
        } else {
            frame.pca(&mut out)?;
        }
    }
    let (r, s, c) = (out.rotation, out.scale, out.centroid);
    let t = scale(mat_vec(&r, c), -s);
    for i in 0..3 {
        out.transform[i] = [s * r[i][0], s * r[i][1], s * r[i][2], t[i]];
    }
    out.transform[3] = [0.0, 0.0, 0.0, 1.0];
    Ok(out)
}

/// The distribution the rotation rules measure (of [`Moments`]), computed once.
#[derive(Clone, Copy)]
#[expect(
    clippy::large_enum_variant,
    reason = "one value per normalize call, on the stack: a box would only add an allocation"
)]
enum Measure {
    /// The surface: its moments up to the third.
    Surface(measure::SurfaceMoments),
    /// The referenced vertices: their mean and number.
    Vertex {
        /// The vertex mean.
        mean: [f64; 3],
        /// How many vertices are referenced.
        count: usize,
    },
}

/// What the rotation rules work on: the soup, the measure and the referenced-vertex mask.
struct Frame<'a, 'm> {
    soup: &'a PolygonSoup,
    opts: &'a NormalizeOptions,
    measure: Measure,
    mask: &'a dyn Fn() -> &'m [bool],
}

impl Frame<'_, '_> {
    /// The mean and covariance of the [`Moments`] measure.
    fn moments(&self) -> Result<([f64; 3], Mat3), Error> {
        let (mean, cov) = match self.measure {
            Measure::Surface(s) => (s.mean.centroid, s.covariance),
            Measure::Vertex { mean, count } => (
                mean,
                measure::vertex_covariance(self.soup, (self.mask)(), mean, count),
            ),
        };
        if !cov.iter().flatten().all(|x| x.is_finite()) {
            return Err(Error::Overflow);
        }
        Ok((mean, cov))
    }

    /// The PCA frame with its sign rules, into `out`.
    fn pca(&self, out: &mut Normalization) -> Result<(), Error> {
        let (mean, cov) = self.moments()?;
        let eig = symmetric_eigen(&cov);
        let l = eig.values;
        let l0 = l[0].max(0.0);
        for i in 0..2 {
            let gap = if l0 > 0.0 {
                (l[i] - l[i + 1]) / l0
            } else {
                0.0
            };
            if gap < self.opts.eigen_gap {
                out.ambiguities.push(Ambiguity::CloseEigenvalues {
                    axes: (i, i + 1),
                    relative_gap: gap,
                });
            }
        }
        let mut e = eig.vectors;
        self.orient(mean, &mut e, [0, 1], [l[0], l[1]], out)?;
        e[2] = cross(e[0], e[1]);
        // e₀ ⟂ e₁ to rounding: renormalise the product
        e[2] = scale(e[2], 1.0 / norm(e[2]));
        out.sign_rules[2] = SignRule::Determinant;
        out.rotation = e;
        out.eigenvalues = Some(l);
        Ok(())
    }

    /// The symmetry-plane frame: normals by decreasing score, `e₁`, `e₂` signed by the
    /// rules, `e₀ = e₁ × e₂`.
    fn symmetry(&self, out: &mut Normalization) -> Result<(), Error> {
        let sym = symmetry(self.soup, &self.opts.symmetry)?;
        let (mean, cov) = self.moments()?;
        let mut e = sym.planes.map(|p| p.plane.normal);
        let var = |v: [f64; 3]| dot(v, mat_vec(&cov, v));
        let v = [var(e[1]), var(e[2])];
        self.orient(mean, &mut e, [1, 2], v, out)?;
        e[0] = cross(e[1], e[2]);
        e[0] = scale(e[0], 1.0 / norm(e[0]));
        out.sign_rules[0] = SignRule::Determinant;
        out.rotation = e;
        out.symmetry = Some(sym);
        Ok(())
    }

    /// Decides the signs of `e[axes[0]]`, `e[axes[1]]` (variances `var`) by the first rule
    /// that decides: third moment about `mean`, extent, component; records the rules, the
    /// skewness and the undecided cases in `out`.
    fn orient(
        &self,
        mean: [f64; 3],
        e: &mut Mat3,
        axes: [usize; 2],
        var: [f64; 2],
        out: &mut Normalization,
    ) -> Result<(), Error> {
        let dirs = [e[axes[0]], e[axes[1]]];
        let m3 = match self.measure {
            Measure::Surface(s) => s.third_moments(dirs),
            Measure::Vertex { count, .. } => {
                measure::vertex_third_moments(self.soup, (self.mask)(), mean, dirs, count)
            }
        };
        if !m3.iter().all(|x| x.is_finite()) {
            return Err(Error::Overflow);
        }
        let mut skew = [0.0; 2];
        for (k, &axis) in axes.iter().enumerate() {
            let sd3 = var[k].max(0.0).powf(1.5);
            let s = if sd3 > 0.0 { m3[k] / sd3 } else { 0.0 };
            let threshold = self.opts.skew_threshold;
            let (flip, rule) = if s.abs() >= threshold {
                (s < 0.0, SignRule::ThirdMoment)
            } else {
                let rule = extent_sign(self.soup, (self.mask)(), mean, e[axis], var[k], threshold);
                out.ambiguities.push(Ambiguity::SignUndetermined {
                    axis,
                    skewness: s,
                    resolved_by: rule.1,
                });
                rule
            };
            if flip {
                e[axis] = scale(e[axis], -1.0);
            }
            skew[k] = if flip { -s } else { s };
            out.sign_rules[axis] = rule;
        }
        out.skewness = Some(skew);
        Ok(())
    }
}

/// The extent rule (and the component fallback): whether to flip `e`, and the rule used.
fn extent_sign(
    soup: &PolygonSoup,
    mask: &[bool],
    mean: [f64; 3],
    e: [f64; 3],
    lambda: f64,
    threshold: f64,
) -> (bool, SignRule) {
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for (p, _) in soup.positions.iter().zip(mask).filter(|(_, m)| **m) {
        let s = dot(sub(*p, mean), e);
        lo = lo.min(s);
        hi = hi.max(s);
    }
    // decided when the two reaches differ by more than `threshold` standard deviations
    // (the skewness threshold, reused: both are relative sizes of an asymmetry)
    let sd = lambda.max(0.0).sqrt();
    if (hi + lo).abs() > threshold * sd {
        return (hi + lo < 0.0, SignRule::Extent);
    }
    let k = (0..3)
        .max_by(|&i, &j| e[i].abs().total_cmp(&e[j].abs()))
        .unwrap_or(0);
    (e[k] < 0.0, SignRule::Component)
}
