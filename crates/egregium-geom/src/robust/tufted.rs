//! The tufted cover of a triangle soup (Sharp and Crane 2020, §4.3): every triangle doubled
//! into a front and a back copy, and around every edge the copies glued pairwise in the
//! angular order of the triangles about the edge, so that the result is a closed, oriented,
//! edge-manifold intrinsic triangulation whatever the input (non-manifold edges, boundaries,
//! inconsistent winding).
//!
//! Copy `2f` of triangle `f = (v0, v1, v2)` is the front `(v0, v1, v2)`, copy `2f + 1` the
//! back `(v0, v2, v1)`; front side `k` (from `v_k` to `v_{k+1}`) and back side `2 − k` lie on
//! the same edge.

use egregium_core::vec3::{cross, dot, norm, sub};

use super::intrinsic::Intrinsic;

/// Counts of what the cover glued, and what the grouping of the sides into edges gives
/// for free.
pub(crate) struct Cover {
    pub tri: Intrinsic,
    pub n_edges: usize,
    pub nonmanifold_edges: usize,
    pub boundary_edges: usize,
    /// Mean input length of the distinct edges (geometry-central's mean over the mesh's
    /// edges, so a non-manifold edge counts once); 0 without triangles.
    pub mean_edge_length: f64,
    /// Per position: whether it is a corner of an edge with one triangle.
    pub boundary: Vec<bool>,
}

/// One side of an input triangle on its edge.
#[derive(Clone, Copy)]
struct Side {
    key: (u32, u32),
    face: u32,
    corner: u8,
}

/// Builds the cover of `triangles` (three distinct vertices each) with side lengths `len`
/// (`len[f][k]` the length of side `k` of triangle `f`, not yet mollified: the mean edge
/// length is taken from them); `positions` give the angular order around non-manifold edges
/// and the number of vertices.
pub(crate) fn tufted_cover(
    positions: &[[f64; 3]],
    triangles: &[[u32; 3]],
    len: &[[f64; 3]],
) -> Cover {
    let nf = triangles.len();
    let mut tail = vec![0u32; 6 * nf];
    let mut lens = vec![0.0; 6 * nf];
    for (f, t) in triangles.iter().enumerate() {
        let (front, back) = (6 * f, 6 * f + 3);
        tail[front..front + 3].copy_from_slice(t);
        tail[back..back + 3].copy_from_slice(&[t[0], t[2], t[1]]);
        for k in 0..3 {
            lens[front + k] = len[f][k];
            lens[back + 2 - k] = len[f][k];
        }
    }
    let mut sides: Vec<Side> = triangles
        .iter()
        .enumerate()
        .flat_map(|(f, t)| {
            (0..3).map(move |k| {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                Side {
                    key: (a.min(b), a.max(b)),
                    face: f as u32,
                    corner: k as u8,
                }
            })
        })
        .collect();
    sides.sort_unstable_by_key(|s| (s.key, s.face, s.corner));
    let mut twin = vec![0u32; 6 * nf];
    let (mut n_edges, mut nonmanifold_edges, mut boundary_edges) = (0, 0, 0);
    let mut length_sum = 0.0;
    let mut boundary = vec![false; positions.len()];
    let mut start = 0;
    while start < sides.len() {
        let end = start + sides[start..].partition_point(|s| s.key == sides[start].key);
        let group = &mut sides[start..end];
        n_edges += 1;
        // Every side of one edge has the same (bit-identical) length.
        length_sum += len[group[0].face as usize][group[0].corner as usize];
        match group.len() {
            1 => {
                boundary_edges += 1;
                boundary[group[0].key.0 as usize] = true;
                boundary[group[0].key.1 as usize] = true;
            }
            2 => {}
            _ => {
                nonmanifold_edges += 1;
                sort_around_edge(positions, triangles, group);
            }
        }
        glue(triangles, group, &mut twin);
        start = end;
    }
    Cover {
        tri: Intrinsic {
            tail,
            twin,
            len: lens,
        },
        n_edges,
        nonmanifold_edges,
        boundary_edges,
        mean_edge_length: if n_edges > 0 {
            length_sum / n_edges as f64
        } else {
            0.0
        },
        boundary,
    }
}

/// Cover slot of side `s` on its edge `(lo, hi)`: the copy whose side runs lo → hi ("up",
/// it faces increasing angle about the axis lo → hi) or hi → lo ("down").
fn slot(triangles: &[[u32; 3]], s: &Side, up: bool) -> usize {
    let (f, k) = (s.face as usize, s.corner as usize);
    let forward = triangles[f][k] == s.key.0;
    if forward == up {
        6 * f + k
    } else {
        6 * f + 3 + (2 - k)
    }
}

/// Glues the wedge between consecutive triangles: the up side of each to the down side of
/// the next, cyclically (a lone triangle's front to its own back).
fn glue(triangles: &[[u32; 3]], group: &[Side], twin: &mut [u32]) {
    for i in 0..group.len() {
        let u = slot(triangles, &group[i], true);
        let d = slot(triangles, &group[(i + 1) % group.len()], false);
        twin[u] = d as u32;
        twin[d] = u as u32;
    }
}

/// Sorts the sides of one edge by the angle of their triangles about the axis lo → hi
/// (ties, such as collinear triangles, by face index: any order is a valid cover).
fn sort_around_edge(positions: &[[f64; 3]], triangles: &[[u32; 3]], group: &mut [Side]) {
    let (a, b) = (
        positions[group[0].key.0 as usize],
        positions[group[0].key.1 as usize],
    );
    let axis = sub(b, a);
    let axis_len2 = dot(axis, axis);
    let radial = |s: &Side| {
        let t = triangles[s.face as usize];
        let c = t[(s.corner as usize + 2) % 3];
        let w = sub(positions[c as usize], a);
        let along = if axis_len2 > 0.0 {
            dot(w, axis) / axis_len2
        } else {
            0.0
        };
        [
            w[0] - along * axis[0],
            w[1] - along * axis[1],
            w[2] - along * axis[2],
        ]
    };
    let e1 = group
        .iter()
        .map(radial)
        .find(|w| norm(*w) > 0.0)
        .unwrap_or([0.0; 3]);
    let e2 = cross(axis, e1);
    let angle = |s: &Side| {
        let w = radial(s);
        dot(w, e2).atan2(dot(w, e1))
    };
    group.sort_by(|x, y| angle(x).total_cmp(&angle(y)).then(x.face.cmp(&y.face)));
}
