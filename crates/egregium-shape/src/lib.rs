//! Shape analysis (issue 4, in progress): what is left of a shape when translation, scale and
//! rotation are filtered away — centroids, scales, PCA frames with sign rules — and the
//! alignment of shapes in correspondence.
