//! The half-edge assembly of the manifold fast path: from the twins and fans of
//! [`match_manifold_triangles`](super::match_manifold_triangles) to the mesh arrays.
//!
//! Memory: fresh pages cost a fault each (about a third of the build on 1 M faces), so the
//! fast path's temporaries live in allocations that are kept: the partner array becomes
//! `he_face`, the fan (in the degree array) becomes `v_out`, and the corner buckets' array
//! holds the corner → halfedge map and then `f_he`.

use super::{ManifoldTriangles, NONE, OPEN, Prepared, SurfaceMesh};
use crate::surface_mesh::BuildReport;

impl SurfaceMesh {
    /// The build of a triangle soup without defects, from the twins and fans of
    /// [`match_manifold_triangles`](super::match_manifold_triangles): the same mesh as
    /// [`from_prepared`](Self::from_prepared) gives. One pass numbers the halfedges, a second
    /// writes each face halfedge's next, prev, head and face, and the boundary halfedges
    /// follow from the corners without a partner.
    pub(super) fn from_manifold_triangles(
        mut prep: Prepared<'_>,
        m: ManifoldTriangles,
    ) -> (SurfaceMesh, BuildReport) {
        let idx = &prep.indices[..];
        let n_he = idx.len() + m.n_boundary as usize;
        let (ch, boundary) = number_halfedges(&m.partner, m.scratch, m.n_boundary);
        // A closed fan's outgoing halfedge is its first corner's, an open one's the boundary
        // halfedge twin of the halfedge into the vertex that has no face on its right.
        let mut out = m.fan;
        for x in out.iter_mut().filter(|x| **x != NONE) {
            *x = ch[(*x & !OPEN) as usize] | (*x >> 31);
        }
        // Written per corner at its halfedge (scattered), so zeroed: fresh pages need no memset.
        let mut next = vec![0u32; n_he];
        let mut prev = vec![0u32; n_he];
        let mut head = vec![0u32; n_he];
        // The partners are read: their allocation takes the faces.
        let mut face = m.partner;
        face.resize(n_he, 0);
        // One bounds check per halfedge for the four arrays.
        let (next_s, prev_s, head_s, face_s) = (
            &mut next[..n_he],
            &mut prev[..n_he],
            &mut head[..n_he],
            &mut face[..n_he],
        );
        for (f, (t, hs)) in idx.chunks_exact(3).zip(ch.chunks_exact(3)).enumerate() {
            let (h0, h1, h2) = (hs[0], hs[1], hs[2]);
            for (h, hn, hp, v) in [(h0, h1, h2, t[1]), (h1, h2, h0, t[2]), (h2, h0, h1, t[0])] {
                let h = h as usize;
                next_s[h] = hn;
                prev_s[h] = hp;
                head_s[h] = v;
                face_s[h] = f as u32;
            }
        }
        // The twin of a corner without partner runs from its head back to its tail; its next
        // is the tail's outgoing (boundary) halfedge.
        for &c in &boundary {
            let b = ch[c as usize] as usize + 1;
            let v = idx[c as usize];
            let n = out[v as usize];
            next[b] = n;
            prev[n as usize] = b as u32;
            head[b] = v;
            face[b] = NONE;
        }
        let mesh = SurfaceMesh {
            he_next: next,
            he_prev: prev,
            he_head: head,
            he_face: face,
            v_out: out,
            f_he: face_halfedges(ch),
            n_input_vertices: prep.n_vertices,
            split_origin: Vec::new(),
            face_origin: std::mem::take(&mut prep.face_origin),
        };
        (mesh, prep.report)
    }
}

/// Numbers the halfedges of the corners (edges in order of first appearance: a corner starts
/// a new edge, its even halfedge, unless its partner comes earlier, whose edge's odd halfedge
/// it then is) into `scratch`. Returns the corner → halfedge map and the corners without a
/// partner (`n_boundary` of them).
fn number_halfedges(partner: &[u32], mut ch: Vec<u32>, n_boundary: u32) -> (Vec<u32>, Vec<u32>) {
    let n = partner.len();
    let mut boundary = Vec::with_capacity(n_boundary as usize);
    let mut e = 0u32;
    let map = &mut ch[..n];
    for c in 0..n {
        let p = partner[c];
        // NONE, the boundary's partner, is larger than every corner.
        map[c] = if p as usize > c {
            if p == NONE {
                boundary.push(c as u32);
            }
            e += 1;
            2 * (e - 1)
        } else {
            map[p as usize] | 1
        };
    }
    (ch, boundary)
}

/// Each face's halfedge (that of its corner 0), in place in the corner → halfedge map.
fn face_halfedges(mut ch: Vec<u32>) -> Vec<u32> {
    let n_f = ch.len() / 3;
    for f in 0..n_f {
        ch[f] = ch[3 * f];
    }
    ch.truncate(n_f);
    ch.shrink_to_fit();
    ch
}
