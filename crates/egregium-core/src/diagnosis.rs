//! PLACEHOLDER: being written (issue 2). The topology and defect diagnosis of a soup as given.

use crate::PolygonSoup;

/// What a soup contains, computed on the soup as given (before any repair).
/// Field names are the stable keys of `egregium info --json`.
#[derive(Clone, Debug, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Diagnosis {
    /// Vertices in the file.
    pub n_vertices: usize,
}

/// Diagnoses a soup.
pub fn diagnose(soup: &PolygonSoup) -> Diagnosis {
    Diagnosis {
        n_vertices: soup.n_vertices(),
    }
}
