//! The error type of egregium-geom.

/// What can go wrong when setting up a geometry computation. Every variant names the
/// offending element.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// The positions slice does not have one entry per input (file) vertex.
    #[error("{found} positions for a mesh of {expected} vertices")]
    PositionCount {
        /// The mesh's number of input vertices.
        expected: usize,
        /// The length of the positions slice.
        found: usize,
    },
    /// A face is not a triangle (the algorithms of this crate are triangle-only; build from a
    /// soup with [`TriangleMesh::from_soup`](crate::TriangleMesh::from_soup), which
    /// fan-triangulates).
    #[error("face {face} has {corners} corners; a triangle mesh is needed")]
    NotTriangle {
        /// The mesh face.
        face: u32,
        /// Its number of corners.
        corners: usize,
    },
    /// A vertex that belongs to a face has a NaN or infinite coordinate.
    #[error("vertex {vertex} has a non-finite coordinate")]
    NonFinitePosition {
        /// The (input) vertex.
        vertex: u32,
    },
    /// A vertex that belongs to a face has a coordinate beyond ±[`MAX_COORDINATE`], where
    /// products of lengths (areas, their squares in Heron's formula) overflow f64.
    #[error(
        "vertex {vertex} has coordinate {value:e}, beyond ±{:e}: areas would overflow f64 \
         (scale the mesh down)",
        MAX_COORDINATE
    )]
    CoordinateTooLarge {
        /// The (input) vertex.
        vertex: u32,
        /// The offending coordinate.
        value: f64,
    },
    /// A sparse Cholesky factorization failed: the matrix is not (numerically) positive
    /// definite, e.g. a Laplacian without a shift or pinned vertex, or it has non-finite
    /// entries.
    #[error("sparse Cholesky factorization of a {n}×{n} matrix failed: {reason}")]
    Factorization {
        /// The matrix size.
        n: usize,
        /// What the backend reported.
        reason: String,
    },
    /// A geodesic query named no source vertex.
    #[error("no source vertex given")]
    NoSource,
    /// A geodesic source is not a vertex of the mesh.
    #[error("source vertex {vertex} is out of range: the mesh has {n_vertices} vertices")]
    SourceOutOfRange {
        /// The offending source id.
        vertex: u32,
        /// The number of vertices (valid ids are `0..n_vertices`).
        n_vertices: usize,
    },
    /// The options or operators given to the heat-method solver are invalid (a time factor
    /// that is not a positive finite number, operators whose sizes do not fit, negative or
    /// non-finite lengths or masses, a triangle index out of range).
    #[error("heat method: {reason}")]
    HeatInput {
        /// What is wrong, naming the element.
        reason: String,
    },
    /// The request to [`spectrum`] is invalid: a tolerance or shift that is not a positive
    /// finite number, a block size outside `1..=MAX_BLOCK_SIZE`, or more than
    /// `MAX_EIGENPAIRS` eigenpairs.
    ///
    /// [`spectrum`]: crate::spectrum()
    #[error("spectrum: {reason}")]
    SpectrumInput {
        /// What is wrong, naming the option and its value.
        reason: String,
    },
    /// Two matrices of one problem differ in size (e.g. `L` and `M` of [`spectrum`]).
    ///
    /// [`spectrum`]: crate::spectrum()
    #[error("matrix of size {found} where {expected} was expected")]
    MatrixSize {
        /// The size of the first matrix.
        expected: usize,
        /// The size of the other.
        found: usize,
    },
    /// A k-harmonic problem that cannot be set up or solved (see
    /// [`Harmonic`](crate::harmonic::Harmonic)).
    #[error("harmonic: {reason}")]
    HarmonicInput {
        /// What is wrong, naming the vertex or the value.
        reason: String,
    },
    /// A crease angle outside `[0, π]` radians, or NaN (see
    /// [`corner_normals`](crate::corner_normals::corner_normals)).
    #[error("crease angle {value} is not in [0, π] radians")]
    CreaseAngle {
        /// The angle given.
        value: f64,
    },
    /// A field has the wrong number of entries: one per vertex or per face was expected
    /// (see [`face_gradients`](crate::gradient::face_gradients)).
    #[error("{found} values for a field with one per {what}, and {expected} of them")]
    FieldSize {
        /// What the field is given per (`"vertex"` or `"face"`).
        what: &'static str,
        /// Entries given.
        found: usize,
        /// Entries expected.
        expected: usize,
    },
    /// A mass-matrix row is unusable for an eigenproblem: negative or non-finite diagonal,
    /// or zero mass on a row whose Laplacian row is not zero.
    #[error(
        "row {row} of the mass matrix is negative, non-finite, or zero on a non-zero Laplacian row"
    )]
    InvalidMass {
        /// The row (vertex).
        row: usize,
    },
    /// More eigenpairs were requested than there are rows in connected components.
    #[error("{requested} eigenpairs requested but the problem has only {available} rows with mass")]
    TooManyEigenpairs {
        /// The `k` asked for.
        requested: usize,
        /// The number of rows that belong to a component.
        available: usize,
    },
    /// The eigensolver did not converge within its restart budget.
    #[error("the eigensolver did not converge to {wanted} eigenpairs in {restarts} restarts")]
    NotConverged {
        /// The number of eigenpairs wanted on the component that failed.
        wanted: usize,
        /// The restarts done.
        restarts: usize,
    },
    /// A triangle of the soup given to the robust Laplacian names a vertex out of range.
    #[error("triangle {face} names vertex {vertex}, but there are only {n_vertices} vertices")]
    VertexIndex {
        /// The triangle.
        face: usize,
        /// The vertex it names.
        vertex: u32,
        /// The number of vertices.
        n_vertices: usize,
    },
    /// The soup could not be turned into a mesh (structural defect: bad offsets, index out
    /// of range, too large).
    #[error(transparent)]
    Mesh(#[from] egregium_core::Error),
}

/// The largest coordinate magnitude the geometry accepts: edges up to `2√3·10⁷⁵` long keep
/// the fourth powers of Heron's formula (`~10³⁰²`, below f64's `1.8·10³⁰⁸`) and the squared
/// cross products of the areas finite. Every f32 coordinate (`< 3.5·10³⁸`) is well inside; beyond it a mesh is either
/// that large or, far from the origin, has no significant digits left in its edges.
pub const MAX_COORDINATE: f64 = 1e75;

/// Checks the position of vertex `v` that belongs to a face: finite and within
/// ±[`MAX_COORDINATE`].
pub(crate) fn check_position(v: u32, p: &[f64; 3]) -> Result<(), Error> {
    if !p.iter().all(|c| c.is_finite()) {
        return Err(Error::NonFinitePosition { vertex: v });
    }
    match p.iter().find(|c| c.abs() > MAX_COORDINATE) {
        Some(&value) => Err(Error::CoordinateTooLarge { vertex: v, value }),
        None => Ok(()),
    }
}

/// [`Error::FieldSize`] unless a field of `found` entries, one per `what`, has the `expected`
/// number.
pub(crate) fn check_size(what: &'static str, found: usize, expected: usize) -> Result<(), Error> {
    if found == expected {
        Ok(())
    } else {
        Err(Error::FieldSize {
            what,
            found,
            expected,
        })
    }
}
