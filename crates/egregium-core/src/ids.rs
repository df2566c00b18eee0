//! Typed element ids: plain `u32` indices wrapped so that a vertex id cannot be used as a
//! face id. Ids carry no borrow of the mesh; using an id from another mesh is a caller bug.

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
        pub struct $name(pub u32);

        impl $name {
            /// The id as a `usize` index into per-element arrays.
            #[inline]
            pub fn idx(self) -> usize {
                self.0 as usize
            }

            /// Id of the element at index `i`.
            ///
            /// # Panics
            /// If `i` does not fit in `u32` (a caller bug: meshes hold at most `u32::MAX` elements).
            #[inline]
            pub fn new(i: usize) -> Self {
                Self(u32::try_from(i).expect("element index exceeds u32"))
            }
        }

        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "{}", self.0)
            }
        }
    };
}

id_type!(
    /// Id of a vertex: its position in loading order.
    VertexId
);
id_type!(
    /// Id of a half-edge. The twin of `h` is `h ^ 1`; its edge is `h >> 1`.
    HalfedgeId
);
id_type!(
    /// Id of an undirected edge; its half-edges are `2e` and `2e + 1`.
    EdgeId
);
id_type!(
    /// Id of a face: its position in the stored face order.
    FaceId
);
