//! Moments of a polygon soup: centroids (vertex mean, surface, Voronoi-weighted vertices,
//! enclosed solid), covariances (vertices, continuous surface) and third moments along a
//! direction.
//!
//! # Conventions
//!
//! - **Faces** take part when they have at least three corners; they are fan-triangulated
//!   from their first corner, `(c0,c1,c2), (c0,c2,c3), …` (the project's convention).
//!   Faces with fewer corners contribute nothing.
//! - **Vertex** measures run over the *referenced* vertices: those that a face taking part
//!   uses. Unreferenced (stray) vertices are ignored, as in the peers' `pca_vertex_*`.
//! - **Surface** measures are exact integrals over the fan triangles of a uniform area
//!   density: for a triangle with corners `a, b, c` and area `A`, `∫ x dA = A (a+b+c)/3`,
//!   `∫ x xᵀ dA = A/12 (Σ v vᵀ + (Σ v)(Σ v)ᵀ)` and
//!   `∫ x_i x_j x_k dA = A/60 (s_i s_j s_k + s_i Q_jk + s_j Q_ik + s_k Q_ij + 2 Σ_v v_i v_j v_k)`
//!   (`s = Σ v`, `Q = Σ v vᵀ`), all accumulated in one pass.
//! - Sums are blocked compensated sums (see `linalg::Blocked`): ~1e-14 relative.
//! - Vertex second and third moments are taken about the vertex mean, computed first;
//!   surface moments about a point of the surface (the first corner of the first face)
//!   and shifted to the centroid, so that a mesh far from the origin loses no digits to
//!   cancellation.

use egregium_core::PolygonSoup;
use egregium_geom::geometry::DEGENERATE_REL;
use egregium_geom::laplacian::mixed_voronoi_corners;

use crate::error::Error;
use crate::linalg::{Blocked, Mat3, Sum, cross, dot, norm, sub};
use crate::normalize::{Center, Moments};

/// The centroid of a soup by the given definition (see [`Center`] for each).
///
/// # Errors
/// As [`normalize`](crate::normalize::normalize) for the same centre: invalid soup,
/// non-finite positions, no area or no referenced vertex, not closed or zero volume.
pub fn centroid(soup: &PolygonSoup, center: Center) -> Result<[f64; 3], Error> {
    check_soup(soup)?;
    let surface = surface_mean(soup)?;
    Ok(match center {
        Center::Vertex => vertex_mean(soup, &referenced(soup))?.0,
        Center::Area => surface.centroid,
        Center::Voronoi => weighted_vertex_mean(soup, &voronoi_areas(soup))?,
        Center::Volume => solid_mean(soup, surface.area)?.0,
    })
}

/// The signed volume the surface encloses, by signed tetrahedra (see [`Center::Volume`]).
///
/// # Errors
/// As [`centroid`] with [`Center::Volume`].
pub fn enclosed_volume(soup: &PolygonSoup) -> Result<f64, Error> {
    check_soup(soup)?;
    let surface = surface_mean(soup)?;
    Ok(solid_mean(soup, surface.area)?.1)
}

/// The mean and covariance matrix of the measure the PCA uses (see [`Moments`]): for
/// [`Moments::Surface`] the surface centroid and `∫ (x−c)(x−c)ᵀ dA / A`, for
/// [`Moments::Vertex`] the vertex mean and `Σ (x−m)(x−m)ᵀ / n` over referenced vertices.
///
/// # Errors
/// Invalid soup, non-finite positions, no area (surface) or no referenced vertex.
pub fn covariance(soup: &PolygonSoup, moments: Moments) -> Result<([f64; 3], Mat3), Error> {
    check_soup(soup)?;
    match moments {
        Moments::Surface => {
            let s = surface_moments(soup)?;
            Ok((s.mean.centroid, s.covariance))
        }
        Moments::Vertex => {
            let mask = referenced(soup);
            let (m, n) = vertex_mean(soup, &mask)?;
            Ok((m, vertex_covariance(soup, &mask, m, n)))
        }
    }
}

/// The mixed Voronoi area of every vertex (0 for unreferenced ones), libigl's
/// `massmatrix(VORONOI)` diagonal on the fan triangles (Meyer et al. 2003): in a
/// non-obtuse triangle each corner gets its Voronoi cell, in an obtuse one the obtuse
/// corner gets `A/2` and the others `A/4`; a degenerate triangle (sine within 8ε of zero)
/// gives a third of its area to each corner. They sum to the surface area. Each triangle is
/// split by egregium-geom's [`mixed_voronoi_corners`], so these are the values of its
/// mixed Voronoi mass, bit for bit on a mesh without split vertices.
///
/// # Errors
/// [`Error::InvalidSoup`] for malformed offsets or indices, [`Error::NonFinite`] for a
/// referenced vertex with a NaN or infinite coordinate.
pub fn vertex_voronoi_areas(soup: &PolygonSoup) -> Result<Vec<f64>, Error> {
    check_soup(soup)?;
    find_non_finite(soup, None)?;
    Ok(voronoi_areas(soup))
}

/// Checks the soup's structure ([`PolygonSoup::validate`]): the rest of the work indexes
/// without failing.
pub(crate) fn check_soup(soup: &PolygonSoup) -> Result<(), Error> {
    soup.validate().map_err(Error::InvalidSoup)
}

/// Calls `f(a, b, c)` for every fan triangle of every face with three corners or more.
#[inline]
pub(crate) fn for_each_triangle(
    soup: &PolygonSoup,
    mut f: impl FnMut([f64; 3], [f64; 3], [f64; 3]),
) {
    let (pos, idx) = (&soup.positions, &soup.indices);
    if triangles_only(soup) {
        // the common case: no offsets to read, no branches
        for t in idx.chunks_exact(3) {
            f(pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]);
        }
        return;
    }
    for w in soup.offsets.windows(2) {
        let (s, e) = (w[0] as usize, w[1] as usize);
        if e < s + 3 {
            continue;
        }
        let a = pos[idx[s] as usize];
        for k in s + 1..e - 1 {
            f(a, pos[idx[k] as usize], pos[idx[k + 1] as usize]);
        }
    }
}

/// Whether every face is a triangle (`offsets[f] == 3f`): a branch-free pass that
/// vectorises, ~0.3 ms for 1 M faces.
fn triangles_only(soup: &PolygonSoup) -> bool {
    soup.indices.len() == 3 * (soup.offsets.len().saturating_sub(1))
        && soup
            .offsets
            .iter()
            .enumerate()
            .fold(true, |ok, (i, &o)| ok & (o as usize == 3 * i))
}

/// Marks the referenced vertices (used by a face with at least three corners).
pub(crate) fn referenced(soup: &PolygonSoup) -> Vec<bool> {
    let mut r = vec![false; soup.positions.len()];
    for w in soup.offsets.windows(2) {
        let (s, e) = (w[0] as usize, w[1] as usize);
        if e >= s + 3 {
            for &i in &soup.indices[s..e] {
                r[i as usize] = true;
            }
        }
    }
    r
}

/// The first vertex that takes part (referenced, or all when `mask` is `None`) and has a
/// non-finite coordinate, as an error; `Ok` when there is none.
pub(crate) fn find_non_finite(soup: &PolygonSoup, mask: Option<&[bool]>) -> Result<(), Error> {
    let owned;
    let mask = match mask {
        Some(m) => m,
        None => {
            owned = referenced(soup);
            &owned
        }
    };
    match soup
        .positions
        .iter()
        .zip(mask)
        .position(|(p, &m)| m && !p.iter().all(|x| x.is_finite()))
    {
        Some(vertex) => Err(Error::NonFinite { vertex }),
        None => Ok(()),
    }
}

/// Total area and area-weighted centroid of the fan triangles.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SurfaceMean {
    pub area: f64,
    pub centroid: [f64; 3],
}

/// Area and surface centroid (`∫ x dA / A`). Errors when a position is non-finite or the
/// area is zero.
pub(crate) fn surface_mean(soup: &PolygonSoup) -> Result<SurfaceMean, Error> {
    let mut acc = Blocked::<4>::new();
    for_each_triangle(soup, |a, b, c| {
        let area = 0.5 * norm(cross(sub(b, a), sub(c, a)));
        let w = area / 3.0;
        acc.add(&[
            area,
            w * (a[0] + b[0] + c[0]),
            w * (a[1] + b[1] + c[1]),
            w * (a[2] + b[2] + c[2]),
        ]);
    });
    let [area, x, y, z] = acc.value();
    if !(area.is_finite() && x.is_finite() && y.is_finite() && z.is_finite()) {
        return Err(not_finite(soup));
    }
    if area.is_nan() || area <= 0.0 {
        return Err(Error::Empty {
            what: "no face with positive area",
        });
    }
    Ok(SurfaceMean {
        area,
        centroid: [x / area, y / area, z / area],
    })
}

/// Area, centroid, covariance and the third-moment tensor of the surface, from one pass
/// over the fan triangles (see [`surface_moments`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct SurfaceMoments {
    pub mean: SurfaceMean,
    /// `∫ (x−c)(x−c)ᵀ dA / A` about the centroid `c`.
    pub covariance: Mat3,
    /// The reference point `o` the raw moments are taken about.
    origin: [f64; 3],
    /// `∫ (x−o)(x−o)ᵀ dA / A`, upper triangle `xx, xy, xz, yy, yz, zz`.
    second: [f64; 6],
    /// `∫ (x−o)_i (x−o)_j (x−o)_k dA / A` for `i ≤ j ≤ k`, in the order of [`TRIPLES`].
    third: [f64; 10],
}

/// The index triples `i ≤ j ≤ k` of a symmetric 3-tensor, with their multiplicities in a
/// full contraction (`3!/(repeats)`).
const TRIPLES: [([usize; 3], f64); 10] = [
    ([0, 0, 0], 1.0),
    ([0, 0, 1], 3.0),
    ([0, 0, 2], 3.0),
    ([0, 1, 1], 3.0),
    ([0, 1, 2], 6.0),
    ([0, 2, 2], 3.0),
    ([1, 1, 1], 1.0),
    ([1, 1, 2], 3.0),
    ([1, 2, 2], 3.0),
    ([2, 2, 2], 1.0),
];

impl SurfaceMoments {
    /// `∫ ((x−c)·e)³ dA / A` about the centroid, for each direction: shifted from the raw
    /// moments about `o` by `δ = (c−o)·e`: `E[u³] − 3δ E[u²] + 2δ³` with `u = (x−o)·e`
    /// (`E[u] = δ`).
    pub fn third_moments(&self, e: [[f64; 3]; 2]) -> [f64; 2] {
        let d = sub(self.mean.centroid, self.origin);
        e.map(|e| {
            let t: f64 = TRIPLES
                .iter()
                .zip(&self.third)
                .map(|((ijk, m), v)| m * v * e[ijk[0]] * e[ijk[1]] * e[ijk[2]])
                .sum();
            let s = &self.second;
            let q = s[0] * e[0] * e[0]
                + s[3] * e[1] * e[1]
                + s[5] * e[2] * e[2]
                + 2.0 * (s[1] * e[0] * e[1] + s[2] * e[0] * e[2] + s[4] * e[1] * e[2]);
            let delta = dot(d, e);
            t - 3.0 * delta * q + 2.0 * delta * delta * delta
        })
    }
}

/// Area, centroid, covariance and third moments of the surface in one pass over the fan
/// triangles (the default normalization's whole measurement), with the moments taken
/// about the first corner `o` of the first face, a point of the surface, so that a mesh far
/// from the origin loses no digits. Per triangle with corners `p, q, r` relative to `o`,
/// `s = p + q + r`, `Q = Σ v vᵀ`: `∫ x xᵀ = A/12 (Q + s sᵀ)` and
/// `∫ x_i x_j x_k = A/60 (s_i s_j s_k + s_i Q_jk + s_j Q_ik + s_k Q_ij + 2 Σ_v v_i v_j v_k)`.
/// Errors as [`surface_mean`].
pub(crate) fn surface_moments(soup: &PolygonSoup) -> Result<SurfaceMoments, Error> {
    let Some(o) = first_corner(soup) else {
        return Err(Error::Empty {
            what: "no face with positive area",
        });
    };
    let mut acc = Blocked::<20>::new();
    for_each_triangle(soup, |a, b, c| {
        let (p, q, r) = (sub(a, o), sub(b, o), sub(c, o));
        let area = 0.5 * norm(cross(sub(q, p), sub(r, p)));
        // Q = Σ v vᵀ and C = Σ v⊗v⊗v over the corners, written out: the compiler keeps
        // them in registers (a loop over index tables here costs 3× the instructions)
        let mut m = [0.0; 16];
        for v in [p, q, r] {
            let [x, y, z] = v;
            let (xx, yy, zz) = (x * x, y * y, z * z);
            m[0] += xx;
            m[1] += x * y;
            m[2] += x * z;
            m[3] += yy;
            m[4] += y * z;
            m[5] += zz;
            m[6] += xx * x;
            m[7] += xx * y;
            m[8] += xx * z;
            m[9] += x * yy;
            m[10] += x * y * z;
            m[11] += x * zz;
            m[12] += yy * y;
            m[13] += yy * z;
            m[14] += y * zz;
            m[15] += zz * z;
        }
        let [q00, q01, q02, q11, q12, q22] = [m[0], m[1], m[2], m[3], m[4], m[5]];
        let [s0, s1, s2] = [p[0] + q[0] + r[0], p[1] + q[1] + r[1], p[2] + q[2] + r[2]];
        let (w1, w2, w3) = (area / 3.0, area / 12.0, area / 60.0);
        acc.add(&[
            area,
            w1 * s0,
            w1 * s1,
            w1 * s2,
            w2 * (q00 + s0 * s0),
            w2 * (q01 + s0 * s1),
            w2 * (q02 + s0 * s2),
            w2 * (q11 + s1 * s1),
            w2 * (q12 + s1 * s2),
            w2 * (q22 + s2 * s2),
            w3 * (s0 * s0 * s0 + 3.0 * s0 * q00 + 2.0 * m[6]),
            w3 * (s0 * s0 * s1 + 2.0 * s0 * q01 + s1 * q00 + 2.0 * m[7]),
            w3 * (s0 * s0 * s2 + 2.0 * s0 * q02 + s2 * q00 + 2.0 * m[8]),
            w3 * (s0 * s1 * s1 + s0 * q11 + 2.0 * s1 * q01 + 2.0 * m[9]),
            w3 * (s0 * s1 * s2 + s0 * q12 + s1 * q02 + s2 * q01 + 2.0 * m[10]),
            w3 * (s0 * s2 * s2 + s0 * q22 + 2.0 * s2 * q02 + 2.0 * m[11]),
            w3 * (s1 * s1 * s1 + 3.0 * s1 * q11 + 2.0 * m[12]),
            w3 * (s1 * s1 * s2 + 2.0 * s1 * q12 + s2 * q11 + 2.0 * m[13]),
            w3 * (s1 * s2 * s2 + s1 * q22 + 2.0 * s2 * q12 + 2.0 * m[14]),
            w3 * (s2 * s2 * s2 + 3.0 * s2 * q22 + 2.0 * m[15]),
        ]);
    });
    let v = acc.value();
    if !v.iter().all(|x| x.is_finite()) {
        return Err(not_finite(soup));
    }
    let area = v[0];
    if area <= 0.0 {
        return Err(Error::Empty {
            what: "no face with positive area",
        });
    }
    let k = 1.0 / area;
    let d = [v[1] * k, v[2] * k, v[3] * k];
    let second: [f64; 6] = std::array::from_fn(|i| v[4 + i] * k);
    let third: [f64; 10] = std::array::from_fn(|i| v[10 + i] * k);
    let c = [
        second[0] - d[0] * d[0],
        second[1] - d[0] * d[1],
        second[2] - d[0] * d[2],
        second[3] - d[1] * d[1],
        second[4] - d[1] * d[2],
        second[5] - d[2] * d[2],
    ];
    Ok(SurfaceMoments {
        mean: SurfaceMean {
            area,
            centroid: [o[0] + d[0], o[1] + d[1], o[2] + d[2]],
        },
        covariance: sym_from(c, 1.0),
        origin: o,
        second,
        third,
    })
}

/// Mean of the referenced vertices and their number.
pub(crate) fn vertex_mean(soup: &PolygonSoup, mask: &[bool]) -> Result<([f64; 3], usize), Error> {
    let mut acc = Blocked::<3>::new();
    let mut n = 0usize;
    for (p, _) in soup.positions.iter().zip(mask).filter(|(_, m)| **m) {
        acc.add(p);
        n += 1;
    }
    if n == 0 {
        return Err(Error::Empty {
            what: "no referenced vertex",
        });
    }
    let s = acc.value();
    if !s.iter().all(|x| x.is_finite()) {
        find_non_finite(soup, Some(mask))?;
        return Err(Error::Overflow);
    }
    let k = n as f64;
    Ok(([s[0] / k, s[1] / k, s[2] / k], n))
}

/// Mixed Voronoi vertex areas (Meyer, Desbrun, Schröder & Barr 2003) of the soup's
/// vertices, summed over the fan triangles: each triangle is split by egregium-geom's
/// [`mixed_voronoi_corners`] (in a non-obtuse triangle each corner gets its Voronoi cell, in
/// an obtuse one the obtuse corner gets `A/2` and the others `A/4`), with geom's rule for
/// degenerate triangles: one whose sine is within [`DEGENERATE_REL`] of zero
/// (`|e₁ × e₂| ≤ 8ε |e₁||e₂|`) has cotangents that are rounding noise, so it gives a third of
/// its (tiny) area to each corner. On a mesh without split vertices these are the values of
/// `vertex_areas(MassKind::MixedVoronoi)` bit for bit (a test checks it), and libigl's
/// `massmatrix(VORONOI)` to rounding wherever no triangle is degenerate.
///
/// Why not geom's `vertex_areas` itself: it needs a `Geometry` over a half-edge
/// `SurfaceMesh`, which costs a half-edge build (and drops the soup faces the build skips,
/// e.g. with repeated corners) where one pass over the soup suffices. So the triangle's
/// area, cotangents and degeneracy are computed here with the expressions of `Geometry`'s
/// face pass.
pub(crate) fn voronoi_areas(soup: &PolygonSoup) -> Vec<f64> {
    let mut w = vec![0.0; soup.positions.len()];
    let (pos, idx) = (&soup.positions, &soup.indices);
    for o in soup.offsets.windows(2) {
        let (s, e) = (o[0] as usize, o[1] as usize);
        if e < s + 3 {
            continue;
        }
        let i0 = idx[s] as usize;
        for k in s + 1..e - 1 {
            let (i1, i2) = (idx[k] as usize, idx[k + 1] as usize);
            let (a, b, c) = (pos[i0], pos[i1], pos[i2]);
            let (ab, bc, ca) = (sub(b, a), sub(c, b), sub(a, c));
            let dn = norm(cross(ab, sub(c, a)));
            let degenerate =
                dn <= DEGENERATE_REL * (dot(ab, ab).sqrt() * dot(ca, ca).sqrt()) || dn == 0.0;
            let cot = if degenerate {
                [0.0; 3]
            } else {
                let inv = 1.0 / dn;
                [-dot(ab, ca) * inv, -dot(bc, ab) * inv, -dot(ca, bc) * inv]
            };
            let q = mixed_voronoi_corners(0.5 * dn, cot, degenerate);
            w[i0] += q[0];
            w[i1] += q[1];
            w[i2] += q[2];
        }
    }
    w
}

/// Weighted mean of the vertices, `Σ w_v x_v / Σ w_v`.
pub(crate) fn weighted_vertex_mean(soup: &PolygonSoup, w: &[f64]) -> Result<[f64; 3], Error> {
    let mut acc = Blocked::<4>::new();
    for (p, &w) in soup.positions.iter().zip(w) {
        if w != 0.0 {
            acc.add(&[w, w * p[0], w * p[1], w * p[2]]);
        }
    }
    let [s, x, y, z] = acc.value();
    if !(s.is_finite() && x.is_finite() && y.is_finite() && z.is_finite()) {
        return Err(not_finite(soup));
    }
    if s.is_nan() || s <= 0.0 {
        return Err(Error::Empty {
            what: "no face with positive area",
        });
    }
    Ok([x / s, y / s, z / s])
}

/// Checks that every stored polygon edge is used exactly twice, once in each direction.
pub(crate) fn check_closed(soup: &PolygonSoup) -> Result<(), Error> {
    // (edge = min << 32 | max, runs max → min); sorted, equal edges are adjacent
    let mut keys: Vec<(u64, bool)> = Vec::with_capacity(soup.indices.len());
    for w in soup.offsets.windows(2) {
        let (s, e) = (w[0] as usize, w[1] as usize);
        if e < s + 3 {
            continue;
        }
        let p = &soup.indices[s..e];
        for i in 0..p.len() {
            let (a, b) = (p[i], p[(i + 1) % p.len()]);
            let (lo, hi) = (u64::from(a.min(b)), u64::from(a.max(b)));
            keys.push((lo << 32 | hi, a > b));
        }
    }
    if keys.is_empty() {
        return Err(Error::Empty {
            what: "no face with three corners",
        });
    }
    keys.sort_unstable();
    let mut i = 0;
    while i < keys.len() {
        let edge = keys[i].0;
        let mut j = i + 1;
        while j < keys.len() && keys[j].0 == edge {
            j += 1;
        }
        let problem = match j - i {
            1 => Some("a boundary edge"),
            2 if keys[i].1 == keys[i + 1].1 => Some("wound the same way by both faces"),
            2 => None,
            _ => Some("used more than twice"),
        };
        if let Some(problem) = problem {
            return Err(Error::NotClosed {
                a: (edge >> 32) as u32,
                b: (edge & 0xFFFF_FFFF) as u32,
                problem,
            });
        }
        i = j;
    }
    Ok(())
}

/// The first corner of the first face that takes part (three corners or more).
fn first_corner(soup: &PolygonSoup) -> Option<[f64; 3]> {
    soup.offsets
        .windows(2)
        .find(|w| w[1] >= w[0] + 3)
        .map(|w| soup.positions[soup.indices[w[0] as usize] as usize])
}

/// What to say when sums are not finite: a non-finite vertex, or else overflow.
fn not_finite(soup: &PolygonSoup) -> Error {
    match find_non_finite(soup, None) {
        Err(e) => e,
        Ok(()) => Error::Overflow,
    }
}

/// Signed volume and centroid of the solid a closed surface encloses: a sum of signed
/// tetrahedra `(o, a, b, c)` over the fan triangles, `o` the first corner of the first face
/// (on a closed surface the result does not depend on `o`; taking it on the surface keeps
/// the rounding relative to the shape's size rather than to its distance from the origin).
pub(crate) fn solid_mean(soup: &PolygonSoup, area: f64) -> Result<([f64; 3], f64), Error> {
    check_closed(soup)?;
    let o = first_corner(soup).ok_or(Error::Empty {
        what: "no face with three corners",
    })?;
    let mut acc = Blocked::<4>::new();
    let mut abs = Sum::default();
    for_each_triangle(soup, |a, b, c| {
        let (a, b, c) = (sub(a, o), sub(b, o), sub(c, o));
        let v = dot(a, cross(b, c)) / 6.0;
        abs.add(v.abs());
        let w = v / 4.0;
        acc.add(&[
            v,
            w * (a[0] + b[0] + c[0]),
            w * (a[1] + b[1] + c[1]),
            w * (a[2] + b[2] + c[2]),
        ]);
    });
    let [vol, x, y, z] = acc.value();
    if !(vol.is_finite() && x.is_finite() && y.is_finite() && z.is_finite()) {
        return Err(not_finite(soup));
    }
    // zero to rounding: below 1e-12 of the volume scale A^{3/2}, or below what the rounding
    // of the tetrahedra (~ε each, summed) could produce
    let threshold = (1e-12 * area.powf(1.5)).max(64.0 * f64::EPSILON * abs.value());
    if vol.abs() <= threshold {
        return Err(Error::ZeroVolume {
            volume: vol,
            threshold,
        });
    }
    Ok(([o[0] + x / vol, o[1] + y / vol, o[2] + z / vol], vol))
}

/// `Σ (x−c)(x−c)ᵀ / n` over the referenced vertices.
pub(crate) fn vertex_covariance(soup: &PolygonSoup, mask: &[bool], c: [f64; 3], n: usize) -> Mat3 {
    let mut acc = Blocked::<6>::new();
    for (p, _) in soup.positions.iter().zip(mask).filter(|(_, m)| **m) {
        let q = sub(*p, c);
        acc.add(&[
            q[0] * q[0],
            q[0] * q[1],
            q[0] * q[2],
            q[1] * q[1],
            q[1] * q[2],
            q[2] * q[2],
        ]);
    }
    sym_from(acc.value(), 1.0 / n as f64)
}

fn sym_from(v: [f64; 6], k: f64) -> Mat3 {
    let v = v.map(|x| x * k);
    [[v[0], v[1], v[2]], [v[1], v[3], v[4]], [v[2], v[4], v[5]]]
}

/// Third moments `Σ ((x−c)·e_k)³ / n` of the referenced vertices along two directions.
pub(crate) fn vertex_third_moments(
    soup: &PolygonSoup,
    mask: &[bool],
    c: [f64; 3],
    e: [[f64; 3]; 2],
    n: usize,
) -> [f64; 2] {
    let mut acc = Blocked::<2>::new();
    for (p, _) in soup.positions.iter().zip(mask).filter(|(_, m)| **m) {
        let q = sub(*p, c);
        let (s, t) = (dot(q, e[0]), dot(q, e[1]));
        acc.add(&[s * s * s, t * t * t]);
    }
    acc.value().map(|x| x / n as f64)
}
