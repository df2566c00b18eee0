//! Per-corner normals with a crease angle (libigl's `per_corner_normals`, the "auto smooth"
//! of modelling tools): every polygon corner averages the normals of the polygons around its
//! vertex that deviate from its own polygon's normal by at most the crease angle, so that
//! smooth regions shade smoothly and edges sharper than the angle stay sharp.
//!
//! Computed on the polygon soup itself (no half-edge structure: non-manifold input is
//! fine), per polygon corner in the soup's order, so the result can be stored as OBJ `vn`
//! corners.

use egregium_core::PolygonSoup;

use crate::Error;
use crate::error::check_position;
use crate::geometry::{DEGENERATE_REL, cross, dot, norm, sub};
use crate::normals::NormalWeighting;

/// Per-corner unit normals and the corners that have none.
#[derive(Clone, Debug, PartialEq)]
pub struct CornerNormals {
    /// One unit normal per polygon corner, in the order of [`PolygonSoup::indices`]; **NaN**
    /// (all three components) for the corners in [`undefined`](Self::undefined), and only
    /// for those.
    pub normals: Vec<[f64; 3]>,
    /// Corners without a normal, ascending: the weighted sum of the normals they average
    /// is zero (every polygon around the vertex degenerate, or normals cancelling).
    pub undefined: Vec<usize>,
}

/// A polygon's unit normal and area, from the cross products of its fan triangles
/// (`(p0, p_i, p_{i+1})`, the project's triangulation): `None` for a degenerate polygon
/// (fewer than three corners, or a total area vector within rounding of zero relative to
/// its fan's edge products).
fn polygon_normal(p: &[[f64; 3]], poly: &[u32]) -> Option<([f64; 3], f64)> {
    let q0 = *p.get(*poly.first()? as usize)?;
    let (mut s, mut scale) = ([0.0; 3], 0.0);
    for w in poly.get(1..)?.windows(2) {
        let (a, b) = (sub(p[w[0] as usize], q0), sub(p[w[1] as usize], q0));
        let c = cross(a, b);
        s = [s[0] + c[0], s[1] + c[1], s[2] + c[2]];
        scale += (dot(a, a) * dot(b, b)).sqrt();
    }
    let n = norm(s);
    if n == 0.0 || n <= DEGENERATE_REL * scale {
        return None;
    }
    Some(([s[0] / n, s[1] / n, s[2] / n], 0.5 * n))
}

/// The interior angle of polygon `poly` at its corner `k`.
fn corner_angle(p: &[[f64; 3]], poly: &[u32], k: usize) -> f64 {
    let d = poly.len();
    let v = p[poly[k] as usize];
    let a = sub(p[poly[(k + d - 1) % d] as usize], v);
    let b = sub(p[poly[(k + 1) % d] as usize], v);
    norm(cross(a, b)).atan2(dot(a, b))
}

/// Per-corner normals with the crease angle `crease` (radians, in `[0, π]`): corner `c` of
/// polygon `f` at vertex `v` gets the normalized sum, over the corners `c'` at `v` (of any
/// polygon `g`, `f` included) with `N_g · N_f ≥ cos(crease)`, of `w(c') N_g`, with `w` the
/// polygon's area, 1, or its angle at `c'` (`weighting`). `crease = π` gives every corner
/// its vertex's normal (for a triangle mesh, [`vertex_normals`](crate::vertex_normals)
/// with the same weighting); `crease = 0` gives each corner its polygon's normal (and the
/// normals of coplanar neighbours, averaged: the same up to rounding). Polygon normals come
/// from the fan triangles (the Newell normal of a planar polygon). Libigl's
/// `per_corner_normals(V, F, degrees)` is `weighting = Area` (tested to 1e-12).
///
/// A degenerate polygon (fewer than three corners, or an area vector within rounding of
/// zero, the test [`Geometry`](crate::Geometry) applies to triangles) has no normal to compare with: its corners
/// get their vertex's normal over all non-degenerate polygons, and it adds nothing to any
/// sum. Polygons with fewer than three corners are degenerate.
///
/// Cost: one pass over the polygons, a counting sort of the corners by vertex, and for each
/// corner a pass over the corners at its vertex (`O(Σ_v deg(v)²)`).
///
/// # Errors
/// [`Error::Mesh`] for a structurally invalid soup, [`Error::NonFinitePosition`] or
/// [`Error::CoordinateTooLarge`] naming the first referenced vertex with such a coordinate,
/// [`Error::CreaseAngle`] for a crease angle outside `[0, π]` or NaN.
pub fn corner_normals(
    soup: &PolygonSoup,
    weighting: NormalWeighting,
    crease: f64,
) -> Result<CornerNormals, Error> {
    soup.validate()?;
    if !(0.0..=std::f64::consts::PI).contains(&crease) {
        return Err(Error::CreaseAngle { value: crease });
    }
    let p = &soup.positions;
    let (start, around) = corners_by_vertex(soup);
    for v in 0..soup.n_vertices() {
        if start[v + 1] > start[v] {
            check_position(v as u32, &p[v])?;
        }
    }
    // Per face: unit normal and area, both zero when degenerate.
    let faces: Vec<([f64; 3], f64)> = soup
        .polygons()
        .map(|f| polygon_normal(p, f).unwrap_or(([0.0; 3], 0.0)))
        .collect();
    // Corner → face: `c / 3` for a triangle soup (the common case), else a table.
    let triangles = soup
        .offsets
        .iter()
        .enumerate()
        .all(|(f, &o)| o as usize == 3 * f);
    let face_of: Vec<u32> = if triangles {
        Vec::new()
    } else {
        soup.offsets
            .windows(2)
            .enumerate()
            .flat_map(|(f, w)| std::iter::repeat_n(f as u32, (w[1] - w[0]) as usize))
            .collect()
    };
    // At π every face counts, even an exactly opposite one whose dot rounds below −1.
    let cos_crease = if crease == std::f64::consts::PI {
        f64::NEG_INFINITY
    } else {
        crease.cos()
    };
    let mut normals = vec![[f64::NAN; 3]; soup.indices.len()];
    // Per corner at the current vertex: its face's unit normal (zero if degenerate) and
    // that normal times the corner's weight (zero if degenerate).
    let mut fan: Vec<([f64; 3], [f64; 3])> = Vec::new();
    for v in 0..soup.n_vertices() {
        let cs = &around[start[v] as usize..start[v + 1] as usize];
        fan.clear();
        fan.extend(cs.iter().map(|&c| {
            let f = if triangles {
                c as usize / 3
            } else {
                face_of[c as usize] as usize
            };
            let (n, area) = faces[f];
            let w = match weighting {
                _ if area == 0.0 => 0.0,
                NormalWeighting::Uniform => 1.0,
                NormalWeighting::Area => area,
                NormalWeighting::Angle => {
                    let first = soup.offsets[f];
                    corner_angle(p, soup.polygon(f), (c - first) as usize)
                }
            };
            (n, [w * n[0], w * n[1], w * n[2]])
        }));
        for (i, &c) in cs.iter().enumerate() {
            let own = fan[i].0;
            // A degenerate face (zero normal) takes every face at the vertex; the corner's
            // own face always counts (dot(N, N) may round below 1).
            let smooth = own == [0.0; 3];
            let mut s = [0.0; 3];
            for (j, (n, wn)) in fan.iter().enumerate() {
                if j == i || smooth || dot(own, *n) >= cos_crease {
                    s = [s[0] + wn[0], s[1] + wn[1], s[2] + wn[2]];
                }
            }
            let len = norm(s);
            if len > 0.0 && len.is_finite() {
                normals[c as usize] = [s[0] / len, s[1] / len, s[2] / len];
            }
        }
    }
    let undefined = (0..normals.len())
        .filter(|&c| normals[c][0].is_nan())
        .collect();
    Ok(CornerNormals { normals, undefined })
}

/// The corners at each vertex (CSR: vertex `v`'s are `around[start[v]..start[v + 1]]`, in
/// corner order).
fn corners_by_vertex(soup: &PolygonSoup) -> (Vec<u32>, Vec<u32>) {
    let mut start = vec![0u32; soup.n_vertices() + 1];
    for &v in &soup.indices {
        start[v as usize + 1] += 1;
    }
    for v in 0..soup.n_vertices() {
        start[v + 1] += start[v];
    }
    let mut fill = start.clone();
    let mut around = vec![0u32; soup.indices.len()];
    for (c, &v) in soup.indices.iter().enumerate() {
        around[fill[v as usize] as usize] = c as u32;
        fill[v as usize] += 1;
    }
    (start, around)
}
