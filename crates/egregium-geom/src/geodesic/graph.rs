//! Exact shortest-path distances along the mesh edges (Dijkstra).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use egregium_core::VertexId;

use super::check_sources;
use crate::{Error, Geometry};

/// A non-negative, non-NaN distance ordered as a heap key (`f64::total_cmp` agrees with `<`
/// on these).
#[derive(Clone, Copy, PartialEq)]
struct Key(f64);

impl Eq for Key {}

impl PartialOrd for Key {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Key {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// The length of the shortest path along mesh edges from the nearest source to every vertex
/// of the geometry's space: Dijkstra with a binary heap, `O((V + E) log V)`, exact up to
/// rounding of the sums. Sources are at 0; vertices no edge path reaches (other components,
/// isolated vertices) are `+∞`. On a mesh this is an upper bound of the geodesic distance
/// (paths are restricted to edges); it is the minimum over sources by construction. In the
/// file space a non-manifold vertex is one node (paths pass from one of its fans to
/// another); on [`Geometry::split`] each fan is a node of its own.
///
/// Edge lengths are [`Geometry::edge_lengths`] (Euclidean, so every one is finite and ≥ 0).
///
/// # Errors
/// [`Error::NoSource`] for an empty `sources`, [`Error::SourceOutOfRange`] naming the first
/// source that is not a mesh vertex.
pub fn graph_distances(geom: &Geometry<'_>, sources: &[VertexId]) -> Result<Vec<f64>, Error> {
    let mesh = geom.mesh();
    let n = geom.n_vertices();
    check_sources(sources, n)?;
    let len = geom.edge_lengths();
    let fans = Fans::of(geom);
    let mut dist = vec![f64::INFINITY; n];
    let mut heap = BinaryHeap::with_capacity(sources.len());
    for s in sources {
        if dist[s.idx()] != 0.0 {
            dist[s.idx()] = 0.0;
            heap.push(Reverse((Key(0.0), s.0)));
        }
    }
    while let Some(Reverse((Key(d), v))) = heap.pop() {
        let v = VertexId(v);
        if d > dist[v.idx()] {
            continue; // A stale entry: v was settled through a shorter path.
        }
        for f in fans.of_vertex(v) {
            for h in mesh.outgoing_halfedges(f) {
                let w = geom.vertex_of(mesh.head(h));
                let nd = d + len[mesh.edge(h).idx()];
                if nd < dist[w.idx()] {
                    dist[w.idx()] = nd;
                    heap.push(Reverse((Key(nd), w.0)));
                }
            }
        }
    }
    Ok(dist)
}

/// The mesh vertices (fans) of every vertex of a geometry's space: the vertex itself, and in
/// the file space the fans split off it.
struct Fans {
    /// `extra[start[v]..start[v + 1]]`: the split fans of file vertex `v` (empty in the split
    /// space or without splits).
    start: Vec<u32>,
    extra: Vec<u32>,
}

impl Fans {
    fn of(geom: &Geometry<'_>) -> Self {
        let mesh = geom.mesh();
        let n_in = mesh.n_input_vertices();
        if geom.n_vertices() != n_in || !geom.has_split_vertices() {
            return Self {
                start: Vec::new(),
                extra: Vec::new(),
            };
        }
        let copies = || (n_in..mesh.n_vertices()).map(|v| VertexId(v as u32));
        let mut start = vec![0u32; n_in + 1];
        for c in copies() {
            start[mesh.vertex_origin(c).idx() + 1] += 1;
        }
        for v in 0..n_in {
            start[v + 1] += start[v];
        }
        let mut fill = start.clone();
        let mut extra = vec![0u32; mesh.n_vertices() - n_in];
        for c in copies() {
            let o = mesh.vertex_origin(c).idx();
            extra[fill[o] as usize] = c.0;
            fill[o] += 1;
        }
        Self { start, extra }
    }

    fn of_vertex(&self, v: VertexId) -> impl Iterator<Item = VertexId> + '_ {
        let more = if self.start.is_empty() {
            &[][..]
        } else {
            &self.extra[self.start[v.idx()] as usize..self.start[v.idx() + 1] as usize]
        };
        std::iter::once(v).chain(more.iter().map(|&c| VertexId(c)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::TriangleMesh;

    #[test]
    fn grid_distances_are_manhattan_or_diagonal_paths() {
        // On the unit grid with diagonals (i,j)–(i+1,j+1), the shortest edge path to (i,j)
        // from the origin uses min(i,j) diagonals and |i−j| axis steps.
        let tm = TriangleMesh::from_soup(&egregium_testkit::grid(6, 4)).unwrap();
        let g = tm.geometry().unwrap();
        let d = graph_distances(&g, &[VertexId(0)]).unwrap();
        for j in 0..=4u32 {
            for i in 0..=6u32 {
                let (lo, hi) = (i.min(j) as f64, i.max(j) as f64);
                let want = lo * 2f64.sqrt() + (hi - lo);
                assert!((d[(j * 7 + i) as usize] - want).abs() < 1e-12);
            }
        }
        assert!(matches!(
            graph_distances(&g, &[VertexId(35)]),
            Err(Error::SourceOutOfRange {
                vertex: 35,
                n_vertices: 35
            })
        ));
        assert!(matches!(graph_distances(&g, &[]), Err(Error::NoSource)));
    }
}
