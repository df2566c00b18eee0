//! The half-edge assembly of the manifold fast path: from the twins and fans of
//! [`match_manifold_triangles`](super::match_manifold_triangles) to the mesh arrays.
//!
//! Memory: fresh pages cost a fault each (with 4 KiB pages, about a third of the build on
//! 1 M faces), so the fast path
//! touches little beyond the result: the corner buckets' allocation becomes
//! `he_next`, the partner array becomes the corner → halfedge map (numbered in place) and
//! then `he_prev` (the inverse of `next`, one extra pass that costs less than the ~2 100
//! faults of another per-corner array on 1 M faces), and the fan (in the degree array)
//! becomes `v_out`.

use std::hint::select_unpredictable;

use super::{ManifoldTriangles, NONE, OPEN, Prepared, SurfaceMesh};
use crate::surface_mesh::BuildReport;

impl SurfaceMesh {
    /// The build of a triangle soup without defects, from the twins and fans of
    /// [`match_manifold_triangles`](super::match_manifold_triangles): the same mesh as
    /// [`from_prepared`](Self::from_prepared) gives. One face pass numbers the halfedges and
    /// writes each face halfedge's next, head and face; the boundary halfedges follow from
    /// the fans, and `prev` inverts `next` in a last pass.
    pub(super) fn from_manifold_triangles(
        mut prep: Prepared<'_>,
        m: ManifoldTriangles,
    ) -> (SurfaceMesh, BuildReport) {
        let idx = &prep.indices[..];
        let n_he = idx.len() + m.n_boundary as usize;
        // Every slot of these is written below (a face halfedge in the face pass, a boundary
        // one from its fan); fresh zeroed pages need no memset. The buckets' allocation
        // becomes `next` (its entries are no longer needed).
        let mut next = overwritable(m.scratch, n_he);
        let mut head = vec![0u32; n_he];
        let mut face = vec![0u32; n_he];
        // The corner → halfedge map takes the partners' place.
        let mut corner_he = m.partner;
        let f_he = face_pass(idx, &mut corner_he, (&mut next, &mut head, &mut face));
        // A closed fan's outgoing halfedge is its first corner's, an open one's the boundary
        // halfedge twin of the halfedge into the vertex that has no face on its right.
        let mut out = m.fan;
        for x in out.iter_mut().filter(|x| **x != NONE) {
            *x = corner_he[(*x & !OPEN) as usize] | (*x >> 31);
        }
        // The twin of a corner without partner runs from its head back to its tail; its next
        // is the tail's outgoing (boundary) halfedge.
        for &c in &m.boundary {
            let b = corner_he[c as usize] as usize + 1;
            let v = idx[c as usize];
            next[b] = out[v as usize];
            head[b] = v;
            face[b] = NONE;
        }
        // `next` is a permutation of all halfedges: `prev` is its inverse.
        let mut prev = overwritable(corner_he, n_he);
        let prev_s = &mut prev[..n_he];
        for (h, &n) in next.iter().enumerate() {
            prev_s[n as usize] = h as u32;
        }
        // Give back the room the boundary did not use (a shrinking realloc, which glibc does
        // in place; nothing on a mesh whose boundary used all of it).
        next.shrink_to_fit();
        prev.shrink_to_fit();
        let mesh = SurfaceMesh {
            he_next: next,
            he_prev: prev,
            he_head: head,
            he_face: face,
            v_out: out,
            f_he,
            n_input_vertices: prep.n_vertices,
            split_origin: Vec::new(),
            face_origin: std::mem::take(&mut prep.face_origin),
        };
        (mesh, prep.report)
    }
}

/// A vector of `n` entries for the caller to overwrite (`v`'s values are not kept): `v`'s
/// allocation when it holds them (within the room reserved for the boundary; only the
/// extension is zeroed), else a fresh zeroed one of exactly `n`. So a boundary longer than
/// the room costs no copy: `v`'s entries are dead, so growing it would copy them for nothing.
fn overwritable(mut v: Vec<u32>, n: usize) -> Vec<u32> {
    if n <= v.capacity() {
        v.resize(n, 0);
        v
    } else {
        drop(v);
        vec![0u32; n]
    }
}

/// Numbers the halfedges of the corners in place, in face order (edges in order of first
/// appearance: a corner starts a new edge, its even halfedge, unless its partner comes
/// earlier, whose edge's odd halfedge it then is), so that `partner` becomes the corner →
/// halfedge map, and writes each face halfedge's next, head and face into `arrays` (next,
/// head, face). Returns each face's halfedge.
fn face_pass(
    idx: &[u32],
    partner: &mut [u32],
    arrays: (&mut [u32], &mut [u32], &mut [u32]),
) -> Vec<u32> {
    let (next, head, face) = arrays;
    // One bounds check per halfedge for the three arrays.
    let n_he = next.len().min(head.len()).min(face.len());
    let (next, head, face) = (&mut next[..n_he], &mut head[..n_he], &mut face[..n_he]);
    let mut f_he = Vec::with_capacity(idx.len() / 3);
    let mut e = 0u32;
    for (f, t) in idx.chunks_exact(3).enumerate() {
        let mut hs = [0u32; 3];
        for (k, h) in hs.iter_mut().enumerate() {
            let c = 3 * f + k;
            let p = partner[c];
            // NONE, the boundary's partner, is larger than every corner; an earlier partner's
            // slot already holds its (even) halfedge. Branch-free, as new and old edges
            // alternate unpredictably: a corner with a later partner reads its own slot.
            let later = p as usize > c;
            let earlier = partner[select_unpredictable(later, c, p as usize)];
            *h = select_unpredictable(later, 2 * e, earlier | 1);
            e += u32::from(later);
            partner[c] = *h;
        }
        let [h0, h1, h2] = hs;
        for (h, hn, v) in [(h0, h1, t[1]), (h1, h2, t[2]), (h2, h0, t[0])] {
            let h = h as usize;
            next[h] = hn;
            head[h] = v;
            face[h] = f as u32;
        }
        f_he.push(h0);
    }
    f_he
}
