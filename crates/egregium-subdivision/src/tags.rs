//! Creases, corners, holes and boundary rules: OpenSubdiv's subdivision tags, read from and
//! written back to [`SubdivisionTags`] (the OBJ `t` statements).
//!
//! | tag | meaning here |
//! |---|---|
//! | `t crease k/1/0 V0 … Vk-1 S` or `k/(k-1)/0 V0 … S0 …` | the edges `V0–V1`, `V1–V2`, … get sharpness `S` (or one each) |
//! | `t corner k/1/0 V … S` or `k/k/0 …` | the vertices get sharpness `S` (or one each) |
//! | `t interpolateboundary 1/0/0 M` | [`BoundaryInterpolation`]: 0 none, 1 edge only, 2 edge and corner |
//! | `t creasemethod 0/0/1 chaikin` (or `normal`, `uniform`) | [`CreaseMethod`] |
//! | `t hole k/0/0 F …` | the faces are holes: they shape their neighbours but are not output |
//!
//! Sharpness is OpenSubdiv's: 0 smooth, values in (0, 10) semi-sharp, 10 and above
//! infinitely sharp (held as `f64::INFINITY`, written back as 10). A later tag on the same
//! edge or vertex replaces an earlier one. Other tags (`facevarying*`, `smoothtriangles`,
//! hierarchical `vertexedit` / `edgeedit` / `faceedit`) are not honoured: they are counted in
//! [`Tags::ignored`], and all but the hierarchical edits and holes (which name base-mesh
//! elements) are written back unchanged.

use egregium_core::SubdivisionTags;

use crate::error::Error;

/// OpenSubdiv's sharpness value for "infinitely sharp".
pub const SHARPNESS_INFINITE: f64 = 10.0;

/// How boundary edges and vertices are treated (OpenSubdiv's `VtxBoundaryInterpolation`).
///
/// In every mode a boundary edge is infinitely sharp (its points are its midpoints and
/// boundary vertices follow the crease rule along the boundary). The modes differ in what
/// else they do.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum BoundaryInterpolation {
    /// `interpolateboundary 0`: as `EdgeOnly`, and the faces with a vertex on the boundary
    /// are holes (they support their neighbours but are not output), as OpenSubdiv documents
    /// for `VTX_BOUNDARY_NONE`.
    None,
    /// `interpolateboundary 1`: boundary edges are creases; a corner of one face is rounded.
    /// The default when a file does not say (the rule of Hoppe et al. 1994 and libigl).
    #[default]
    EdgeOnly,
    /// `interpolateboundary 2`: as `EdgeOnly`, and every boundary vertex of exactly one face
    /// is an infinitely sharp corner.
    EdgeAndCorner,
}

/// How a semi-sharp crease's sharpness is passed to its child edges.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum CreaseMethod {
    /// Each child edge has its parent's sharpness less 1 (OpenSubdiv's `CREASE_UNIFORM`).
    #[default]
    Uniform,
    /// Chaikin's rule (DeRose et al. 1998, §3): the child edge at vertex `v` of edge `e` gets
    /// `max(0, (3 s_e + s̄) / 4 − 1)`, where `s̄` is the mean sharpness of the other
    /// semi-sharp (finite) edges at `v`; an edge with no other semi-sharp edge at `v` is
    /// decremented uniformly. Infinitely sharp edges stay infinite and do not enter `s̄`.
    Chaikin,
}

/// One sharp edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crease {
    /// Its endpoints (vertex indices of the level).
    pub edge: [u32; 2],
    /// Its sharpness, > 0; `f64::INFINITY` when infinitely sharp.
    pub sharpness: f64,
}

/// One sharp vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Corner {
    /// The vertex.
    pub vertex: u32,
    /// Its sharpness, > 0; `f64::INFINITY` when infinitely sharp.
    pub sharpness: f64,
}

/// The subdivision tags of a mesh, as the schemes read them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tags {
    /// Sharp edges, in tag order (a later entry for the same edge wins).
    pub creases: Vec<Crease>,
    /// Sharp vertices, in tag order (a later entry for the same vertex wins).
    pub corners: Vec<Corner>,
    /// Faces that are holes.
    pub holes: Vec<u32>,
    /// The boundary rule.
    pub boundary: BoundaryInterpolation,
    /// Whether the file named the boundary rule (it is then written back).
    pub boundary_given: bool,
    /// The crease sharpness rule.
    pub crease_method: CreaseMethod,
    /// Tags not honoured, by name, with how many there were, in order of first appearance.
    pub ignored: Vec<(String, usize)>,
    /// Tags carried unchanged into the output (the ignored ones that name no base-mesh
    /// element: not the hierarchical edits).
    pub carried: SubdivisionTags,
}

impl Tags {
    /// Reads OpenSubdiv's tags for a mesh of `n_vertices` vertices and `n_faces` faces.
    ///
    /// # Errors
    /// [`Error::BadTag`] naming the tag: wrong argument counts, a vertex or face out of range,
    /// a negative or NaN sharpness, an unknown boundary mode or crease method.
    pub fn from_subdivision_tags(
        tags: &SubdivisionTags,
        n_vertices: usize,
        n_faces: usize,
    ) -> Result<Self, Error> {
        let mut out = Tags::default();
        for (i, t) in tags.iter().enumerate() {
            let bad = |reason: String| Error::BadTag {
                tag: i,
                name: t.name.to_owned(),
                reason,
            };
            let vertex = |x: i64| -> Result<u32, Error> {
                u32::try_from(x)
                    .ok()
                    .filter(|&v| (v as usize) < n_vertices)
                    .ok_or_else(|| {
                        bad(format!(
                            "vertex {x} is out of range (the mesh has {n_vertices})"
                        ))
                    })
            };
            let sharpness = |x: f64| -> Result<f64, Error> {
                if x.is_nan() || x < 0.0 {
                    Err(bad(format!("sharpness {x} is not a number ≥ 0")))
                } else if x >= SHARPNESS_INFINITE {
                    Ok(f64::INFINITY)
                } else {
                    Ok(x)
                }
            };
            match t.name {
                "crease" => {
                    let k = t.ints.len();
                    if k < 2 || !(t.floats.len() == 1 || t.floats.len() == k - 1) {
                        return Err(bad(format!(
                            "needs k ≥ 2 vertices and 1 or k − 1 sharpness values, has {k} and {}",
                            t.floats.len()
                        )));
                    }
                    for j in 0..k - 1 {
                        let s = sharpness(t.floats[j.min(t.floats.len() - 1)])?;
                        let edge = [vertex(t.ints[j])?, vertex(t.ints[j + 1])?];
                        out.creases.push(Crease { edge, sharpness: s });
                    }
                }
                "corner" => {
                    let k = t.ints.len();
                    if k < 1 || !(t.floats.len() == 1 || t.floats.len() == k) {
                        return Err(bad(format!(
                            "needs k ≥ 1 vertices and 1 or k sharpness values, has {k} and {}",
                            t.floats.len()
                        )));
                    }
                    for j in 0..k {
                        let s = sharpness(t.floats[j.min(t.floats.len() - 1)])?;
                        out.corners.push(Corner {
                            vertex: vertex(t.ints[j])?,
                            sharpness: s,
                        });
                    }
                }
                "interpolateboundary" => {
                    out.boundary = match t.ints {
                        [0] => BoundaryInterpolation::None,
                        [1] => BoundaryInterpolation::EdgeOnly,
                        [2] => BoundaryInterpolation::EdgeAndCorner,
                        _ => {
                            return Err(bad(format!("needs one mode 0, 1 or 2, has {:?}", t.ints)));
                        }
                    };
                    out.boundary_given = true;
                }
                "creasemethod" => {
                    let words: Vec<&str> = t.strings().collect();
                    out.crease_method = match words.as_slice() {
                        ["chaikin"] => CreaseMethod::Chaikin,
                        ["normal"] | ["uniform"] => CreaseMethod::Uniform,
                        _ => {
                            return Err(bad(format!(
                                "needs one method `chaikin`, `normal` or `uniform`, has {words:?}"
                            )));
                        }
                    };
                }
                "hole" => {
                    for &f in t.ints {
                        let f = u32::try_from(f)
                            .ok()
                            .filter(|&f| (f as usize) < n_faces)
                            .ok_or_else(|| {
                                bad(format!("face {f} is out of range (the mesh has {n_faces})"))
                            })?;
                        out.holes.push(f);
                    }
                }
                name => {
                    match out.ignored.iter_mut().find(|(n, _)| n == name) {
                        Some((_, count)) => *count += 1,
                        None => out.ignored.push((name.to_owned(), 1)),
                    }
                    if !name.ends_with("edit") {
                        out.carried.push_from(name, t.ints, t.floats, t.strings());
                    }
                }
            }
        }
        Ok(out)
    }

    /// Whether any crease or corner is semi-sharp (finite sharpness).
    pub fn has_semi_sharp(&self) -> bool {
        self.creases.iter().any(|c| c.sharpness.is_finite())
            || self.corners.iter().any(|c| c.sharpness.is_finite())
    }

    /// The tags as OpenSubdiv writes them: one `crease 2/1/0` per edge, one `corner 1/1/0`
    /// per vertex (infinite sharpness as 10), `interpolateboundary` when the input named it,
    /// `creasemethod chaikin` when it is Chaikin's, then the carried tags unchanged. Holes
    /// are not written (the subdivided mesh leaves their faces out).
    pub fn to_subdivision_tags(&self) -> SubdivisionTags {
        let write = |s: f64| if s.is_finite() { s } else { SHARPNESS_INFINITE };
        let mut t = SubdivisionTags::default();
        for c in &self.creases {
            t.push(
                "crease",
                &[i64::from(c.edge[0]), i64::from(c.edge[1])],
                &[write(c.sharpness)],
                &[],
            );
        }
        for c in &self.corners {
            t.push("corner", &[i64::from(c.vertex)], &[write(c.sharpness)], &[]);
        }
        if self.boundary_given || self.boundary != BoundaryInterpolation::default() {
            let mode = match self.boundary {
                BoundaryInterpolation::None => 0,
                BoundaryInterpolation::EdgeOnly => 1,
                BoundaryInterpolation::EdgeAndCorner => 2,
            };
            t.push("interpolateboundary", &[mode], &[], &[]);
        }
        if self.crease_method == CreaseMethod::Chaikin {
            t.push("creasemethod", &[], &[], &["chaikin"]);
        }
        for c in self.carried.iter() {
            t.push_from(c.name, c.ints, c.floats, c.strings());
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tags_are_read_as_opensubdiv_defines_them() {
        let mut st = SubdivisionTags::default();
        st.push("crease", &[0, 1, 2], &[2.5], &[]);
        st.push("corner", &[3], &[12.0], &[]);
        st.push("interpolateboundary", &[2], &[], &[]);
        st.push("creasemethod", &[], &[], &["chaikin"]);
        st.push("facevaryinginterpolateboundary", &[1], &[], &[]);
        st.push("vertexedit", &[1], &[], &["add"]);
        let t = Tags::from_subdivision_tags(&st, 4, 1).unwrap();
        assert_eq!(t.creases.len(), 2);
        assert_eq!(t.creases[1].edge, [1, 2]);
        assert_eq!(t.creases[1].sharpness, 2.5);
        assert_eq!(t.corners[0].sharpness, f64::INFINITY);
        assert_eq!(t.boundary, BoundaryInterpolation::EdgeAndCorner);
        assert_eq!(t.crease_method, CreaseMethod::Chaikin);
        assert_eq!(t.ignored.len(), 2);
        assert_eq!(t.carried.len(), 1);
        let back = Tags::from_subdivision_tags(&t.to_subdivision_tags(), 4, 1).unwrap();
        assert_eq!(back.creases, t.creases);
        assert_eq!(back.corners, t.corners);
    }

    #[test]
    fn bad_tags_name_the_tag() {
        for (name, ints, floats) in [
            ("crease", &[0i64, 9][..], &[1.0][..]),
            ("crease", &[0, 1], &[-1.0]),
            ("crease", &[0, 1], &[f64::NAN]),
            ("crease", &[0], &[1.0]),
            ("corner", &[0], &[]),
            ("interpolateboundary", &[5], &[]),
            ("hole", &[3], &[]),
        ] {
            let mut st = SubdivisionTags::default();
            st.push("corner", &[0], &[1.0], &[]);
            st.push(name, ints, floats, &[]);
            match Tags::from_subdivision_tags(&st, 4, 1) {
                Err(Error::BadTag { tag: 1, .. }) => {}
                other => panic!("{name} {ints:?} {floats:?}: {other:?}"),
            }
        }
    }
}
