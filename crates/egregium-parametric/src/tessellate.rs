//! Tessellation of a [`Surface`] on its parameter grid into a triangle [`PolygonSoup`] whose
//! vertices carry the surface's exact geometry, so that discrete estimators can be measured
//! against it.
//!
//! # The grid
//! `nu × nv` cells: vertex `(i, j)` is `S(u_i, v_j)` with `u_i = u0 + (u1 − u0) i/nu`,
//! `v_j = v0 + (v1 − v0) j/nv`. The domain's topology is welded: a periodic direction's last
//! column is its first (no duplicate vertices along the seam), a collapsed edge is one
//! vertex (evaluated at its first grid point). Vertices are numbered in grid order, `i`
//! outer, `j` inner, skipping the welded ones.
//!
//! Each cell `(i, j)` gives the triangles `(a, b, c)` and `(a, c, d)` with `a = (i, j)`,
//! `b = (i+1, j)`, `c = (i+1, j+1)`, `d = (i, j+1)`: counter-clockwise seen from the side
//! `S_u × S_v` points to, so the closed built-ins come out outward oriented. A triangle
//! that welding made degenerate (two equal corners, next to a collapsed edge) is left out;
//! so a sphere or torus is watertight and manifold, a sphere with poles of valence `nv`.
//!
//! # Attributes
//! [`Attributes::vertex_normals`](egregium_core::Attributes::vertex_normals) holds the exact unit normals, and
//! [`Attributes::extra_vertex`](egregium_core::Attributes::extra_vertex) the exact `k1`, `k2`, `mean`, `gaussian` (f64 properties
//! with these names, written by the PLY writer as vertex properties), each from
//! [`Surface::geometry`] at the vertex's parameters (so with the documented limits at
//! singular points: NaN curvatures only at a [`Regularity::Singular`](crate::Regularity)
//! vertex, the cone apex).

use egregium_core::PolygonSoup;
use egregium_core::attributes::{Property, PropertyData, ScalarType};

use crate::error::Error;
use crate::surface::{DomainEdge, Regularity, Surface};

/// The most vertices a grid may have before welding, `(nu + 1)(nv + 1) ≤ 2²⁴`, so that a
/// count from user input cannot ask for unbounded memory (about 2 GB at the cap).
pub const MAX_GRID_VERTICES: usize = 1 << 24;

/// The names of the per-vertex scalar properties, in order.
pub const SCALAR_NAMES: [&str; 4] = ["k1", "k2", "mean", "gaussian"];

/// A tessellated surface: the soup with its exact attributes, and each vertex's parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Tessellation {
    /// Triangles, positions, exact normals and curvatures (see the module docs).
    pub soup: PolygonSoup,
    /// `(u, v)` of each vertex.
    pub params: Vec<[f64; 2]>,
    /// The vertices whose geometry is not [`Regularity::Regular`], ascending, with how it
    /// was obtained.
    pub irregular: Vec<(u32, Regularity)>,
}

impl Tessellation {
    /// The exact per-vertex values of one of [`SCALAR_NAMES`], or `None` for another name.
    pub fn scalar(&self, name: &str) -> Option<&[f64]> {
        scalar_of(&self.soup, name)
    }

    /// The exact unit normals.
    pub fn normals(&self) -> &[[f64; 3]] {
        normals_of(&self.soup)
    }
}

/// The vertex normals of a soup (empty without).
pub(crate) fn normals_of(soup: &PolygonSoup) -> &[[f64; 3]] {
    soup.attributes.vertex_normals.as_deref().unwrap_or(&[])
}

/// The f64 vertex property `name` of a soup, if it has one.
pub(crate) fn scalar_of<'a>(soup: &'a PolygonSoup, name: &str) -> Option<&'a [f64]> {
    soup.attributes
        .extra_vertex
        .iter()
        .find(|p| p.name == name)
        .and_then(|p| match &p.data {
            PropertyData::Scalar { values, .. } => Some(values.as_slice()),
            PropertyData::List { .. } => None,
        })
}

/// Checks a grid's cell counts: ≥ 1 (≥ 3 along a periodic direction, so that the welded
/// seam leaves no degenerate triangle) and `(nu + 1)(nv + 1) ≤ MAX_GRID_VERTICES`.
pub(crate) fn check_grid(nu: usize, nv: usize, periodic: (bool, bool)) -> Result<(), Error> {
    for (what, n, p) in [
        ("grid steps in u", nu, periodic.0),
        ("grid steps in v", nv, periodic.1),
    ] {
        let min = if p { 3 } else { 1 };
        if n < min {
            return Err(Error::InvalidCount {
                what,
                value: n,
                reason: format!(
                    "must be ≥ {min}{}",
                    if p { " along a periodic direction" } else { "" }
                ),
            });
        }
    }
    let total = nu
        .checked_add(1)
        .zip(nv.checked_add(1))
        .and_then(|(a, b)| a.checked_mul(b))
        .filter(|&t| t <= MAX_GRID_VERTICES);
    if total.is_none() {
        return Err(Error::InvalidCount {
            what: "grid vertices",
            value: nu.saturating_add(1).saturating_mul(nv.saturating_add(1)),
            reason: format!("(nu + 1)(nv + 1) must be ≤ {MAX_GRID_VERTICES}"),
        });
    }
    Ok(())
}

/// The surface on an `nu × nv` grid of its domain (see the module documentation).
///
/// # Errors
/// [`Error::InvalidCount`] when a count is 0, below 3 along a periodic direction, or the
/// grid has more than [`MAX_GRID_VERTICES`] vertices.
pub fn tessellate<S: Surface + ?Sized>(
    surface: &S,
    nu: usize,
    nv: usize,
) -> Result<Tessellation, Error> {
    let dom = surface.domain();
    check_grid(nu, nv, (dom.periodic_u, dom.periodic_v))?;
    let stride = nv + 1;
    let root = weld_roots(nu, nv, &dom);
    let mut id = vec![u32::MAX; (nu + 1) * stride];
    let mut t = Tessellation {
        soup: PolygonSoup::new(),
        params: Vec::new(),
        irregular: Vec::new(),
    };
    let mut normals = Vec::new();
    let mut scalars: [Vec<f64>; 4] = Default::default();
    for i in 0..=nu {
        for j in 0..=nv {
            if root[i * stride + j] as usize != i * stride + j {
                continue;
            }
            let u = lerp(dom.u, i, nu);
            let v = lerp(dom.v, j, nv);
            let g = surface.geometry(u, v);
            let k = t.params.len() as u32;
            id[i * stride + j] = k;
            if g.regularity != Regularity::Regular {
                t.irregular.push((k, g.regularity));
            }
            t.soup.positions.push(g.point);
            t.params.push([u, v]);
            normals.push(g.normal);
            for (s, x) in scalars.iter_mut().zip([g.k1, g.k2, g.mean, g.gaussian]) {
                s.push(x);
            }
        }
    }
    let vid = |i: usize, j: usize| id[root[i * stride + j] as usize];
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1));
            for tri in [[a, b, c], [a, c, d]] {
                if tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2] {
                    t.soup.push_polygon(&tri);
                }
            }
        }
    }
    t.soup.attributes.vertex_normals = Some(normals);
    t.soup.attributes.extra_vertex = scalar_properties(scalars);
    Ok(t)
}

/// For each grid point `i·(nv + 1) + j`, the smallest grid point it is welded to: the
/// periodic seams and the collapsed edges joined by union–find (a corner shared by two
/// collapsed edges joins both into one point, as it must).
fn weld_roots(nu: usize, nv: usize, dom: &crate::surface::Domain) -> Vec<u32> {
    let stride = nv + 1;
    let mut parent: Vec<u32> = (0..((nu + 1) * stride) as u32).collect();
    fn find(p: &mut [u32], mut x: u32) -> u32 {
        while p[x as usize] != x {
            p[x as usize] = p[p[x as usize] as usize];
            x = p[x as usize];
        }
        x
    }
    let mut union = |a: usize, b: usize| {
        let (ra, rb) = (find(&mut parent, a as u32), find(&mut parent, b as u32));
        let (lo, hi) = (ra.min(rb), ra.max(rb));
        parent[hi as usize] = lo;
    };
    for j in 0..=nv {
        if dom.periodic_u {
            union(j, nu * stride + j);
        }
        if dom.is_collapsed(DomainEdge::UMin) {
            union(0, j);
        }
        if dom.is_collapsed(DomainEdge::UMax) {
            union(nu * stride, nu * stride + j);
        }
    }
    for i in 0..=nu {
        if dom.periodic_v {
            union(i * stride, i * stride + nv);
        }
        if dom.is_collapsed(DomainEdge::VMin) {
            union(0, i * stride);
        }
        if dom.is_collapsed(DomainEdge::VMax) {
            union(nv, i * stride + nv);
        }
    }
    (0..parent.len() as u32)
        .map(|x| find(&mut parent, x))
        .collect()
}

/// The f64 vertex properties `k1`, `k2`, `mean`, `gaussian` of [`SCALAR_NAMES`].
pub(crate) fn scalar_properties(scalars: [Vec<f64>; 4]) -> Vec<Property> {
    SCALAR_NAMES
        .iter()
        .zip(scalars)
        .map(|(name, values)| Property {
            name: (*name).to_string(),
            data: PropertyData::Scalar {
                ty: ScalarType::F64,
                values,
            },
        })
        .collect()
}

/// `r0 + (r1 − r0) k/n`, exactly `r1` at `k = n`.
#[inline]
pub(crate) fn lerp(r: [f64; 2], k: usize, n: usize) -> f64 {
    if k == n {
        r[1]
    } else {
        r[0] + (r[1] - r[0]) * (k as f64 / n as f64)
    }
}
