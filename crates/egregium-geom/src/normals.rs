//! Vertex normals: uniform, area-weighted and angle-weighted averages of the face normals.

use egregium_core::VertexId;

use crate::geometry::{DEGENERATE_REL, Geometry, cross, dot, norm, sub};

/// How face normals are weighted in a vertex normal (libigl's `PER_VERTEX_NORMALS_WEIGHTING_TYPE`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum NormalWeighting {
    /// Every incident face counts the same (libigl `UNIFORM`).
    Uniform = 0,
    /// Weighted by face area (libigl `AREA`; trimesh and Open3D weight by angle instead).
    #[default]
    Area = 1,
    /// Weighted by the face's interior angle at the vertex (libigl `ANGLE`, Thürmer and
    /// Wüthrich 1998; also trimesh's `vertex_normals`).
    Angle = 2,
}

/// Unit vertex normals and the vertices that have none.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexNormals {
    /// One unit normal per vertex of the geometry's space; **NaN** (all three components) for every vertex in
    /// [`undefined`](Self::undefined), and only for those.
    pub normals: Vec<[f64; 3]>,
    /// Vertices without a normal, ascending: isolated vertices, vertices whose faces are all
    /// degenerate, and vertices where the weighted sum cancels (e.g. two faces back to
    /// back): its length is at most [`CANCELLED`] times the largest term's, so its
    /// direction would be rounding noise.
    pub undefined: Vec<VertexId>,
}

/// A weighted normal sum shorter than this fraction of its largest term has cancelled: a
/// fan of k faces sums with an error of about k·ε of that term, so below 1e-12 nothing of
/// the direction is left but rounding (a genuine fold that sharp, ~1e-12 rad, is one too).
pub const CANCELLED: f64 = 1e-12;

/// Unit vertex normals: the normalized weighted sum of the unit normals of the incident
/// non-degenerate faces (degenerate faces, see [`Geometry`], contribute nothing). In the
/// file's vertex space (the default) a non-manifold vertex sums the faces of all its fans,
/// as libigl does, so the fans of a pinched vertex can cancel (it is then undefined); on
/// [`Geometry::split`] each fan has its own normal. Equal to
/// libigl's `per_vertex_normals` with the same weighting (tested to 1e-9 on real meshes);
/// where libigl would return NaN (0/0), the vertex is listed in
/// [`VertexNormals::undefined`].
///
/// Cost: one pass over the faces (scatter into the vertices) and one over the vertices.
pub fn vertex_normals(geom: &Geometry<'_>, weighting: NormalWeighting) -> VertexNormals {
    let n = geom.n_vertices();
    let mut acc = vec![[0.0f64; 3]; n];
    // The largest squared term at each vertex, for the cancellation test.
    let mut big = vec![0.0f64; n];
    if weighting == NormalWeighting::Area {
        // Area × unit normal = ½ (e1 × e2): one pass over the faces straight from the
        // positions, no square root or division per face, and the face cache is neither
        // read nor filled (so the result does not depend on what was computed before).
        // The degeneracy test of [`Geometry`], squared (4th powers of the coordinates:
        // beyond ~1e75 they overflow and every face counts as degenerate, reported).
        let p = geom.positions();
        for t in geom.triangles() {
            let (a, b, c) = (p[t[0] as usize], p[t[1] as usize], p[t[2] as usize]);
            let (ab, ac) = (sub(b, a), sub(c, a));
            let nv = cross(ab, ac);
            let d2 = dot(nv, nv);
            let r = DEGENERATE_REL * DEGENERATE_REL * dot(ab, ab) * dot(ac, ac);
            if d2 <= r || d2 == 0.0 {
                continue;
            }
            for &v in t {
                let x = &mut acc[v as usize];
                x[0] += nv[0];
                x[1] += nv[1];
                x[2] += nv[2];
                let b = &mut big[v as usize];
                *b = b.max(d2);
            }
        }
        return normalize(acc, &big);
    }
    let fnorm = geom.face_normals();
    let area = geom.face_areas();
    let angles = match weighting {
        NormalWeighting::Angle => Some(geom.corner_angles()),
        _ => None,
    };
    for (f, (t, nf)) in geom.triangles().iter().zip(fnorm).enumerate() {
        // A degenerate face's normal is [0, 0, 0]: it adds nothing whatever its weight.
        for k in 0..3 {
            let w = match weighting {
                NormalWeighting::Uniform => 1.0,
                NormalWeighting::Area => area[f],
                NormalWeighting::Angle => angles.map_or(0.0, |a| a[f][k]),
            };
            let a = &mut acc[t[k] as usize];
            a[0] += w * nf[0];
            a[1] += w * nf[1];
            a[2] += w * nf[2];
            if nf != &[0.0; 3] {
                let b = &mut big[t[k] as usize];
                *b = b.max(w * w);
            }
        }
    }
    normalize(acc, &big)
}

/// Normalizes the weighted sums; NaN and listed where a sum is zero or has cancelled
/// (`big`: the largest squared term at each vertex).
fn normalize(mut acc: Vec<[f64; 3]>, big: &[f64]) -> VertexNormals {
    let mut undefined = Vec::new();
    for (v, a) in acc.iter_mut().enumerate() {
        let l = norm(*a);
        if l > 0.0 && l.is_finite() && l * l > CANCELLED * CANCELLED * big[v] {
            let inv = 1.0 / l;
            *a = [a[0] * inv, a[1] * inv, a[2] * inv];
        } else {
            *a = [f64::NAN; 3];
            undefined.push(VertexId(v as u32));
        }
    }
    VertexNormals {
        normals: acc,
        undefined,
    }
}
