//! What a mesh build found in the soup and what the repair policy did about it.

use crate::ids::{FaceId, VertexId};

/// Why a soup face was left out of the mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SkipReason {
    /// The polygon has fewer than three corners.
    TooFewCorners {
        /// Its number of corners (0, 1 or 2).
        corners: usize,
    },
    /// The polygon uses one vertex at two of its corners.
    RepeatedVertex {
        /// The first vertex found twice (input id).
        vertex: VertexId,
    },
}

/// A soup face that is not in the mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SkippedFace {
    /// The face's index in the soup.
    pub face: FaceId,
    /// Why it was skipped.
    pub reason: SkipReason,
}

/// An undirected edge of the input with more than two incident faces.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NonManifoldEdge {
    /// Its endpoints (input ids), smaller first.
    pub vertices: [VertexId; 2],
    /// The incident faces (soup indices), in face order. The first face and the first later
    /// face of opposite direction (if any) share the mesh edge; each other face was cut off
    /// onto its own copy of the edge.
    pub faces: Vec<FaceId>,
}

/// Two faces, and only two, that traverse an edge in the same direction: their winding is
/// inconsistent (a flipped face, a Möbius band's seam or a duplicated face).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WindingConflict {
    /// The directed edge (input ids) as both faces traverse it.
    pub vertices: [VertexId; 2],
    /// The two faces (soup indices), in face order. The edge was cut: each face has its own
    /// copy, a boundary edge.
    pub faces: [FaceId; 2],
}

/// What [`SurfaceMesh::from_soup`](super::SurfaceMesh::from_soup) found and repaired. All ids refer to the soup: vertex ids are input vertices, face ids soup
/// faces. Every list is in ascending order of its first id.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BuildReport {
    /// Faces left out: fewer than three corners, or a repeated vertex.
    pub skipped_faces: Vec<SkippedFace>,
    /// Edges with more than two incident faces, in lexicographic order of their vertices.
    pub non_manifold_edges: Vec<NonManifoldEdge>,
    /// Edges with two faces of the same direction, in lexicographic order of their vertices
    /// (smaller id first).
    pub winding_conflicts: Vec<WindingConflict>,
    /// Input vertices whose faces form several fans (bowties, cones touching at an apex, and
    /// vertices on cut edges that the cut separated), ascending. Each was split into one mesh
    /// vertex per fan.
    pub non_manifold_vertices: Vec<VertexId>,
    /// Input vertices that no kept face references, ascending. They stay in the mesh as
    /// isolated vertices (no outgoing halfedge).
    pub unreferenced_vertices: Vec<VertexId>,
    /// Number of mesh vertices appended by splitting (mesh vertices minus input vertices).
    pub n_split_vertices: usize,
    /// Number of edges the cut policy added: mesh edges minus the undirected edges of the
    /// kept faces.
    pub n_cut_edges: usize,
}

impl BuildReport {
    /// Whether the soup was a clean oriented 2-manifold (with or without boundary): nothing
    /// skipped, cut or split. Unreferenced vertices do not count against it.
    pub fn is_manifold(&self) -> bool {
        self.skipped_faces.is_empty()
            && self.non_manifold_edges.is_empty()
            && self.winding_conflicts.is_empty()
            && self.non_manifold_vertices.is_empty()
    }
}
