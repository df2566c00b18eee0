//! The counts `egregium subdivide --json` prints (and the Python package returns): the
//! input's, then the output's.

use std::collections::BTreeMap;

use egregium_core::PolygonSoup;
use egregium_core::diagnosis::diagnose;

use crate::{Scheme, Subdivision};

/// What a subdivision was given and made. With the `serde` feature it serializes with
/// these field names, in this order.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Summary {
    /// The scheme's name ([`Scheme::name`]).
    pub scheme: &'static str,
    /// Levels of refinement.
    pub levels: u32,
    /// Vertices of the input.
    pub n_vertices: usize,
    /// Faces of the input.
    pub n_faces: usize,
    /// The input's faces by number of corners.
    pub polygon_sides_histogram: BTreeMap<usize, usize>,
    /// Sharp edges from the tags that are edges of the mesh ([`crate::Report::n_creases`]).
    pub n_creases: usize,
    /// Sharp vertices from the tags.
    pub n_corners: usize,
    /// Edges of more than two faces in the input (its diagnosis).
    pub n_nonmanifold_edges: usize,
    /// Vertices where the input's faces meet only at the vertex (its diagnosis).
    pub n_nonmanifold_vertices: usize,
    /// The last level's counts.
    pub output: OutputCounts,
}

/// Counts of the subdivided mesh.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct OutputCounts {
    /// Vertices of the last level.
    pub n_vertices: usize,
    /// Faces of the last level.
    pub n_faces: usize,
}

impl Summary {
    /// The summary of `s`, the result of subdividing `input` under `scheme` for `levels`
    /// levels (the input is diagnosed for its non-manifold counts).
    pub fn new(scheme: Scheme, levels: u32, input: &PolygonSoup, s: &Subdivision) -> Self {
        let d = diagnose(input);
        let mut sides = BTreeMap::new();
        for w in input.offsets.windows(2) {
            *sides.entry((w[1] - w[0]) as usize).or_insert(0) += 1;
        }
        Self {
            scheme: scheme.name(),
            levels,
            n_vertices: input.n_vertices(),
            n_faces: input.n_faces(),
            polygon_sides_histogram: sides,
            n_creases: s.report.n_creases,
            n_corners: s.report.n_corners,
            n_nonmanifold_edges: d.n_nonmanifold_edges,
            n_nonmanifold_vertices: d.n_nonmanifold_vertices,
            output: OutputCounts {
                n_vertices: s.soup.n_vertices(),
                n_faces: s.soup.n_faces(),
            },
        }
    }
}
