//! The polygon soup: what readers produce and writers consume.

use crate::attributes::Attributes;
use crate::error::Error;

/// Positions and polygons of any size, as flat arrays, plus the attributes a file carried.
///
/// Polygon `f` has the corners `indices[offsets[f]..offsets[f + 1]]`, in file order.
/// `offsets` always starts with 0 and has `n_faces() + 1` entries. Vertices are in loading
/// order, all of them, including vertices no polygon references. Polygons of any size are
/// kept as given, including degenerate ones with fewer than three corners or repeated
/// indices: the soup is a faithful record of the file, and
/// [`diagnose`](crate::diagnosis::diagnose) reports what is wrong with it.
#[derive(Clone, Debug, PartialEq)]
pub struct PolygonSoup {
    /// Vertex positions, in loading order.
    pub positions: Vec<[f64; 3]>,
    /// Polygon corners (vertex indices), all polygons concatenated.
    pub indices: Vec<u32>,
    /// Start of each polygon in `indices`; `n_faces() + 1` entries, the first 0.
    pub offsets: Vec<u32>,
    /// Attributes carried by the file (normals, colours, texture coordinates, groups, extra
    /// PLY properties …).
    pub attributes: Attributes,
}

impl Default for PolygonSoup {
    fn default() -> Self {
        Self::new()
    }
}

impl PolygonSoup {
    /// An empty soup.
    pub fn new() -> Self {
        Self {
            positions: Vec::new(),
            indices: Vec::new(),
            offsets: vec![0],
            attributes: Attributes::default(),
        }
    }

    /// A soup from positions and polygons given as slices of corner indices.
    ///
    /// # Panics
    /// If the total number of corners exceeds `u32::MAX`.
    pub fn from_polygons<P: AsRef<[u32]>>(positions: Vec<[f64; 3]>, polygons: &[P]) -> Self {
        let mut soup = Self {
            positions,
            ..Self::new()
        };
        for p in polygons {
            soup.push_polygon(p.as_ref());
        }
        soup
    }

    /// A soup of triangles.
    pub fn from_triangles(positions: Vec<[f64; 3]>, triangles: &[[u32; 3]]) -> Self {
        Self::from_polygons(positions, triangles)
    }

    /// Appends one polygon.
    ///
    /// # Panics
    /// If the total number of corners exceeds `u32::MAX`.
    pub fn push_polygon(&mut self, corners: &[u32]) {
        self.indices.extend_from_slice(corners);
        let end = u32::try_from(self.indices.len()).expect("more than u32::MAX polygon corners");
        self.offsets.push(end);
    }

    /// Number of vertices (all of them, referenced or not).
    #[inline]
    pub fn n_vertices(&self) -> usize {
        self.positions.len()
    }

    /// Number of stored polygons.
    #[inline]
    pub fn n_faces(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Number of polygon corners, all polygons together.
    #[inline]
    pub fn n_corners(&self) -> usize {
        self.indices.len()
    }

    /// Corners of polygon `f`.
    ///
    /// # Panics
    /// If `f >= n_faces()`.
    #[inline]
    pub fn polygon(&self, f: usize) -> &[u32] {
        &self.indices[self.offsets[f] as usize..self.offsets[f + 1] as usize]
    }

    /// Iterator over all polygons in stored order.
    pub fn polygons(&self) -> impl ExactSizeIterator<Item = &[u32]> + '_ {
        self.offsets
            .windows(2)
            .map(move |w| &self.indices[w[0] as usize..w[1] as usize])
    }

    /// Whether every polygon is a triangle.
    pub fn is_triangle_mesh(&self) -> bool {
        self.offsets.windows(2).all(|w| w[1] - w[0] == 3)
    }

    /// Fan triangulation from each polygon's first corner: `(c0,c1,c2), (c0,c2,c3), …`.
    /// Polygons with fewer than three corners yield no triangle. Returns the triangles and,
    /// for each, the polygon it came from.
    pub fn fan_triangles(&self) -> (Vec<[u32; 3]>, Vec<u32>) {
        let n = self
            .offsets
            .windows(2)
            .map(|w| (w[1] - w[0]).saturating_sub(2) as usize)
            .sum();
        let mut tris = Vec::with_capacity(n);
        let mut origin = Vec::with_capacity(n);
        for (f, p) in self.polygons().enumerate() {
            for k in 1..p.len().saturating_sub(1) {
                tris.push([p[0], p[k], p[k + 1]]);
                origin.push(f as u32);
            }
        }
        (tris, origin)
    }

    /// Checks the structural invariants: offsets well formed, every index in range, every
    /// attribute of the right length.
    ///
    /// # Errors
    /// [`Error::BadOffsets`], [`Error::IndexOutOfRange`] or [`Error::AttributeLength`] naming
    /// the first offending element.
    pub fn validate(&self) -> Result<(), Error> {
        if self.offsets.first() != Some(&0)
            || *self.offsets.last().unwrap_or(&0) as usize != self.indices.len()
        {
            return Err(Error::BadOffsets { face: 0 });
        }
        for (f, w) in self.offsets.windows(2).enumerate() {
            if w[1] < w[0] {
                return Err(Error::BadOffsets { face: f });
            }
        }
        let n = self.positions.len();
        // max() vectorises where a per-face search does not, so the faces are searched only
        // to name the first bad one (2 M triangles on the dev VM: the whole validation ~3 ms,
        // the per-face search alone 5–12 ms)
        if self
            .indices
            .iter()
            .copied()
            .max()
            .is_some_and(|m| m as usize >= n)
        {
            for (f, p) in self.polygons().enumerate() {
                if let Some(&v) = p.iter().find(|&&v| v as usize >= n) {
                    return Err(Error::IndexOutOfRange {
                        face: f,
                        vertex: v,
                        n_vertices: n,
                    });
                }
            }
        }
        self.attributes
            .validate(n, self.n_faces(), self.indices.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fan_triangulation_follows_the_convention() {
        let soup =
            PolygonSoup::from_polygons(vec![[0.0; 3]; 5], &[vec![0, 1, 2, 3, 4], vec![1, 2]]);
        let (t, o) = soup.fan_triangles();
        assert_eq!(t, vec![[0, 1, 2], [0, 2, 3], [0, 3, 4]]);
        assert_eq!(o, vec![0, 0, 0]);
        assert_eq!(soup.n_faces(), 2);
        assert!(!soup.is_triangle_mesh());
    }

    #[test]
    fn validate_names_the_bad_face() {
        let soup = PolygonSoup::from_triangles(vec![[0.0; 3]; 3], &[[0, 1, 2], [0, 1, 3]]);
        assert_eq!(
            soup.validate(),
            Err(Error::IndexOutOfRange {
                face: 1,
                vertex: 3,
                n_vertices: 3
            })
        );
    }
}
