//! Attributes that a file carries beside positions and polygons, kept so that they survive a
//! round trip. Each kind of attribute is a typed field of [`Attributes`]; data a format has
//! and egregium has no name for (extra PLY properties and elements) is kept generically as
//! [`Property`] and [`Element`] columns.

use crate::error::Error;

/// Scalar type of a stored value, as binary formats declare it (PLY's `char` … `double`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ScalarType {
    /// Signed 8-bit integer (`char`, `int8`).
    I8,
    /// Unsigned 8-bit integer (`uchar`, `uint8`).
    U8,
    /// Signed 16-bit integer (`short`, `int16`).
    I16,
    /// Unsigned 16-bit integer (`ushort`, `uint16`).
    U16,
    /// Signed 32-bit integer (`int`, `int32`).
    I32,
    /// Unsigned 32-bit integer (`uint`, `uint32`).
    U32,
    /// 32-bit float (`float`, `float32`).
    F32,
    /// 64-bit float (`double`, `float64`).
    F64,
}

impl ScalarType {
    /// Size of one value in bytes.
    pub fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::I32 | Self::U32 | Self::F32 => 4,
            Self::F64 => 8,
        }
    }

    /// Whether this is an integer type.
    pub fn is_integer(self) -> bool {
        !matches!(self, Self::F32 | Self::F64)
    }
}

/// Values of one property. Every scalar type a mesh format has (up to 32-bit integers and
/// 64-bit floats) is exactly representable as `f64`, so values are stored as `f64` together
/// with the type they had in the file.
#[derive(Clone, Debug, PartialEq)]
pub enum PropertyData {
    /// One value per element.
    Scalar {
        /// Declared type.
        ty: ScalarType,
        /// One value per element.
        values: Vec<f64>,
    },
    /// A list per element: element `i` holds `values[offsets[i]..offsets[i + 1]]`.
    List {
        /// Declared type of the list length.
        count_ty: ScalarType,
        /// Declared type of the items.
        item_ty: ScalarType,
        /// `len + 1` offsets into `values`, the first 0.
        offsets: Vec<u32>,
        /// All items concatenated.
        values: Vec<f64>,
    },
}

impl PropertyData {
    /// Number of elements this property has values for.
    pub fn len(&self) -> usize {
        match self {
            Self::Scalar { values, .. } => values.len(),
            Self::List { offsets, .. } => offsets.len().saturating_sub(1),
        }
    }

    /// Whether the property holds no element.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A named property (column) of vertices, faces or another element.
#[derive(Clone, Debug, PartialEq)]
pub struct Property {
    /// Name as in the file.
    pub name: String,
    /// The values.
    pub data: PropertyData,
}

/// An element (PLY `element NAME COUNT`) that is neither vertices nor faces, kept with all
/// its properties in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct Element {
    /// Name as in the file.
    pub name: String,
    /// Number of entries.
    pub count: usize,
    /// Its properties, in declaration order.
    pub properties: Vec<Property>,
}

/// An attribute stored per polygon corner through an index into its own value array, like
/// OBJ's `vt` and `vn`: corner `c` (an index into [`PolygonSoup::indices`](crate::PolygonSoup))
/// has the value `values[corners[c]]`, or none when `corners[c] == CornerAttribute::NONE`.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct CornerAttribute<T> {
    /// The values, in file order (OBJ: all `vt` or `vn` lines, referenced or not).
    pub values: Vec<T>,
    /// One entry per polygon corner: an index into `values`, or [`Self::NONE`].
    pub corners: Vec<u32>,
}

impl<T> CornerAttribute<T> {
    /// Marks a corner without a value.
    pub const NONE: u32 = u32::MAX;

    /// Value of corner `c`, if it has one.
    ///
    /// # Panics
    /// If `c` is not a corner of the soup, or the stored index is out of range (the readers
    /// never produce that; [`Attributes::validate`] checks it).
    pub fn get(&self, c: usize) -> Option<&T> {
        match self.corners[c] {
            Self::NONE => None,
            i => Some(&self.values[i as usize]),
        }
    }
}

/// A label per face drawn from a list of names (OBJ `o`, `g`, `usemtl`).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct FaceLabels {
    /// Distinct names in order of first appearance.
    pub names: Vec<String>,
    /// One entry per face: an index into `names`, or [`FaceLabels::NONE`] before the first
    /// statement.
    pub labels: Vec<u32>,
}

impl FaceLabels {
    /// Marks a face that precedes every label statement.
    pub const NONE: u32 = u32::MAX;

    /// Name of face `f`'s label, if it has one.
    ///
    /// # Panics
    /// If `f` is out of range.
    pub fn name(&self, f: usize) -> Option<&str> {
        match self.labels[f] {
            Self::NONE => None,
            i => self.names.get(i as usize).map(String::as_str),
        }
    }
}

/// Subdivision tags in file order: OpenSubdiv's OBJ extension
/// `t NAME nint/nfloat/nstring ARGS…` (`t crease 2/1/0 V0 V1 SHARPNESS`,
/// `t corner 1/1/0 V SHARPNESS`, `t interpolateboundary 1/0/0 MODE`, `t hole 1/0/0 F`,
/// `t creasemethod 0/0/1 chaikin` …), each with its integer, float and string arguments.
///
/// Kept as data, not interpreted: a subdivision algorithm gives the names their meaning.
/// Vertex and face ids in tags are 0-based (OpenSubdiv's convention) in the soup's numbering,
/// which is file order; nothing here checks them against the soup.
///
/// Stored flat, like the soup's polygons, so that a file of many short tags costs a few
/// bytes per argument rather than several allocations per tag; [`get`](Self::get) and
/// [`iter`](Self::iter) give each tag as a [`SubdivisionTag`] view.
#[derive(Clone, PartialEq, Default)]
pub struct SubdivisionTags {
    /// Per tag: where its name, integers, floats and strings end.
    ends: Vec<TagEnds>,
    names: String,
    ints: Vec<i64>,
    floats: Vec<f64>,
    strings: String,
    /// End of each string argument in `strings`.
    string_ends: Vec<usize>,
}

/// Ends of one tag's parts in the flat arrays of [`SubdivisionTags`].
#[derive(Clone, Copy, PartialEq, Eq, Debug, Default)]
struct TagEnds {
    name: usize,
    ints: usize,
    floats: usize,
    strings: usize,
}

/// One subdivision tag, borrowed from [`SubdivisionTags`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubdivisionTag<'a> {
    /// The tag's name (`crease`, `corner`, `interpolateboundary` …).
    pub name: &'a str,
    /// Its integer arguments, in order.
    pub ints: &'a [i64],
    /// Its float arguments, in order.
    pub floats: &'a [f64],
    strings: &'a str,
    string_ends: &'a [usize],
    /// Offset of the first string in `strings`.
    string_start: usize,
}

impl<'a> SubdivisionTag<'a> {
    /// Its string arguments, in order.
    pub fn strings(&self) -> impl ExactSizeIterator<Item = &'a str> + 'a {
        let (text, mut start) = (self.strings, self.string_start);
        self.string_ends.iter().map(move |&end| {
            let s = &text[start..end];
            start = end;
            s
        })
    }
}

impl SubdivisionTags {
    /// Number of tags.
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// Whether there is no tag.
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// Appends a tag.
    pub fn push(&mut self, name: &str, ints: &[i64], floats: &[f64], strings: &[&str]) {
        self.push_from(name, ints, floats, strings);
    }

    /// Appends a tag whose strings come from an iterator (a reader's tokens), so that no
    /// list of them need be built first.
    pub fn push_from<S: AsRef<str>>(
        &mut self,
        name: &str,
        ints: &[i64],
        floats: &[f64],
        strings: impl IntoIterator<Item = S>,
    ) {
        self.names.push_str(name);
        self.ints.extend_from_slice(ints);
        self.floats.extend_from_slice(floats);
        for s in strings {
            self.strings.push_str(s.as_ref());
            self.string_ends.push(self.strings.len());
        }
        self.ends.push(TagEnds {
            name: self.names.len(),
            ints: self.ints.len(),
            floats: self.floats.len(),
            strings: self.string_ends.len(),
        });
    }

    /// Tag `i`, in file order.
    ///
    /// # Panics
    /// If `i >= len()`.
    pub fn get(&self, i: usize) -> SubdivisionTag<'_> {
        let start = if i == 0 {
            TagEnds::default()
        } else {
            self.ends[i - 1]
        };
        let end = self.ends[i];
        let first_string = start.strings;
        SubdivisionTag {
            name: &self.names[start.name..end.name],
            ints: &self.ints[start.ints..end.ints],
            floats: &self.floats[start.floats..end.floats],
            strings: &self.strings,
            string_ends: &self.string_ends[first_string..end.strings],
            string_start: match first_string {
                0 => 0,
                k => self.string_ends[k - 1],
            },
        }
    }

    /// The tags in file order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = SubdivisionTag<'_>> + '_ {
        (0..self.len()).map(|i| self.get(i))
    }
}

impl std::fmt::Debug for SubdivisionTags {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list()
            .entries(
                self.iter()
                    .map(|t| (t.name, t.ints, t.floats, t.strings().collect::<Vec<_>>())),
            )
            .finish()
    }
}

/// The attributes a file carried beside positions and polygons. Every field is optional or
/// empty when absent; lengths match the soup (checked by [`Attributes::validate`]).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Attributes {
    /// Per-vertex normals (PLY `nx ny nz`, NOFF).
    pub vertex_normals: Option<Vec<[f64; 3]>>,
    /// Per-vertex RGBA colours in `[0, 1]` (OBJ `v x y z r g b`, PLY `red green blue
    /// [alpha]`, COFF). Integer colours are divided by 255; alpha is 1 when absent.
    pub vertex_colors: Option<Vec<[f64; 4]>>,
    /// Per-vertex texture coordinates (PLY `u v`, `s t`, `texture_u texture_v`).
    pub vertex_texcoords: Option<Vec<[f64; 2]>>,
    /// OBJ's optional fourth coordinate `w` of `v` lines (1 when a line omits it).
    pub vertex_weights: Option<Vec<f64>>,
    /// Per-corner texture coordinates `(u, v, w)` (OBJ `vt`, `w` 0 when absent).
    pub corner_texcoords: Option<CornerAttribute<[f64; 3]>>,
    /// Per-corner normals (OBJ `vn`).
    pub corner_normals: Option<CornerAttribute<[f64; 3]>>,
    /// Per-face RGBA colours in `[0, 1]` (PLY face `red green blue`).
    pub face_colors: Option<Vec<[f64; 4]>>,
    /// OBJ `o` statements in force for each face.
    pub face_objects: Option<FaceLabels>,
    /// OBJ `g` statements in force for each face (several names kept as one string).
    pub face_groups: Option<FaceLabels>,
    /// OBJ `usemtl` statements in force for each face.
    pub face_materials: Option<FaceLabels>,
    /// OBJ `mtllib` file names, in order.
    pub material_libraries: Vec<String>,
    /// Comments of the file header (PLY `comment`, leading `#` lines of OBJ/OFF), without
    /// the comment marker.
    pub comments: Vec<String>,
    /// Scalar types the file used for known properties, so that writers can reproduce them
    /// (e.g. positions stored as `float` are written back as `float`).
    pub scalar_types: ScalarTypes,
    /// Vertex properties egregium has no name for, in declaration order.
    pub extra_vertex: Vec<Property>,
    /// Face properties egregium has no name for, in declaration order.
    pub extra_face: Vec<Property>,
    /// Elements other than vertices and faces, in file order.
    pub extra_elements: Vec<Element>,
    /// PLY `obj_info` header lines, without the keyword, in file order (kept apart from
    /// [`comments`](Self::comments) so that both are written back as they were).
    pub obj_info: Vec<String>,
    /// Declaration order of elements and properties in the file, so that writers can
    /// reproduce the layout (PLY). Empty when the file did not say (other formats).
    pub layout: Layout,
    /// Subdivision tags (OBJ `t` statements, OpenSubdiv's form), in file order.
    pub subdivision_tags: SubdivisionTags,
}

/// The order in which a file (PLY) declared its elements and the vertex and face
/// properties, by their names in the file — known ones (`x`, `nx`, `red`, `u`,
/// `vertex_indices` …) and extra ones alike. Writers follow it for the names that still
/// have data in the soup and append what it does not mention in their default order;
/// names with no data are skipped. Empty lists mean "no recorded order".
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Layout {
    /// Element names in file order (`vertex`, `face` and the extra elements).
    pub elements: Vec<String>,
    /// Vertex property names in declaration order.
    pub vertex_properties: Vec<String>,
    /// Face property names in declaration order.
    pub face_properties: Vec<String>,
}

/// Scalar types of the known properties as a file declared them; `None` where the file did
/// not say (text formats), in which case writers choose (`f64` for floats, `u8` colours).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ScalarTypes {
    /// Type of `x y z`.
    pub position: Option<ScalarType>,
    /// Type of the normals.
    pub normal: Option<ScalarType>,
    /// Type of the colour channels.
    pub color: Option<ScalarType>,
    /// Type of the texture coordinates.
    pub texcoord: Option<ScalarType>,
    /// Types of the face list: `(count, index)`.
    pub face_list: Option<(ScalarType, ScalarType)>,
    /// Type of the face colour channels.
    pub face_color: Option<ScalarType>,
}

impl Attributes {
    /// Checks that every attribute has one entry per element and every corner index is in
    /// range.
    ///
    /// # Errors
    /// [`Error::AttributeLength`] naming the first attribute of the wrong size.
    pub fn validate(
        &self,
        n_vertices: usize,
        n_faces: usize,
        n_corners: usize,
    ) -> Result<(), Error> {
        let check = |name: &str, found: Option<usize>, expected: usize| match found {
            Some(found) if found != expected => Err(Error::AttributeLength {
                name: name.to_string(),
                found,
                expected,
            }),
            _ => Ok(()),
        };
        check(
            "vertex_normals",
            self.vertex_normals.as_ref().map(Vec::len),
            n_vertices,
        )?;
        check(
            "vertex_colors",
            self.vertex_colors.as_ref().map(Vec::len),
            n_vertices,
        )?;
        check(
            "vertex_texcoords",
            self.vertex_texcoords.as_ref().map(Vec::len),
            n_vertices,
        )?;
        check(
            "vertex_weights",
            self.vertex_weights.as_ref().map(Vec::len),
            n_vertices,
        )?;
        check(
            "face_colors",
            self.face_colors.as_ref().map(Vec::len),
            n_faces,
        )?;
        for (name, c) in [
            (
                "corner_texcoords",
                self.corner_texcoords.as_ref().map(corner_check),
            ),
            (
                "corner_normals",
                self.corner_normals.as_ref().map(corner_check),
            ),
        ] {
            if let Some((len, bad)) = c {
                check(name, Some(len), n_corners)?;
                if bad {
                    return Err(Error::AttributeLength {
                        name: format!("{name} (index out of range)"),
                        found: len,
                        expected: n_corners,
                    });
                }
            }
        }
        for (name, l) in [
            ("face_objects", &self.face_objects),
            ("face_groups", &self.face_groups),
            ("face_materials", &self.face_materials),
        ] {
            check(name, l.as_ref().map(|l| l.labels.len()), n_faces)?;
        }
        for p in &self.extra_vertex {
            check(&p.name, Some(p.data.len()), n_vertices)?;
        }
        for p in &self.extra_face {
            check(&p.name, Some(p.data.len()), n_faces)?;
        }
        for e in &self.extra_elements {
            for p in &e.properties {
                check(
                    &format!("{}.{}", e.name, p.name),
                    Some(p.data.len()),
                    e.count,
                )?;
            }
        }
        for (owner, p) in self
            .extra_vertex
            .iter()
            .map(|p| ("vertex", p))
            .chain(self.extra_face.iter().map(|p| ("face", p)))
            .chain(
                self.extra_elements
                    .iter()
                    .flat_map(|e| e.properties.iter().map(move |p| (e.name.as_str(), p))),
            )
        {
            if let PropertyData::List {
                offsets, values, ..
            } = &p.data
            {
                let ok = offsets.first() == Some(&0)
                    && offsets.windows(2).all(|w| w[0] <= w[1])
                    && offsets.last().map(|&l| l as usize) == Some(values.len());
                if !ok {
                    return Err(Error::AttributeLength {
                        name: format!("{owner}.{} (list offsets malformed)", p.name),
                        found: values.len(),
                        expected: offsets.last().map_or(0, |&l| l as usize),
                    });
                }
            }
        }
        Ok(())
    }
}

fn corner_check<T>(c: &CornerAttribute<T>) -> (usize, bool) {
    let n = c.values.len();
    let bad = c
        .corners
        .iter()
        .any(|&i| i != CornerAttribute::<T>::NONE && i as usize >= n);
    (c.corners.len(), bad)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subdivision_tags_keep_order_and_arguments() {
        let mut t = SubdivisionTags::default();
        assert!(t.is_empty());
        t.push("crease", &[0, 1], &[2.5], &[]);
        t.push("creasemethod", &[], &[], &["chaikin"]);
        t.push("", &[-3], &[], &["a", "", "bc"]);
        t.push("hole", &[], &[], &[]);
        assert_eq!(t.len(), 4);
        let all: Vec<_> = t
            .iter()
            .map(|g| {
                let s: Vec<&str> = g.strings().collect();
                (g.name, g.ints.to_vec(), g.floats.to_vec(), s)
            })
            .collect();
        assert_eq!(
            all,
            vec![
                ("crease", vec![0, 1], vec![2.5], vec![]),
                ("creasemethod", vec![], vec![], vec!["chaikin"]),
                ("", vec![-3], vec![], vec!["a", "", "bc"]),
                ("hole", vec![], vec![], vec![]),
            ]
        );
        assert_eq!(t.get(2).strings().len(), 3);
        // Equal tag lists compare equal, different ones do not (the derived comparison of
        // the flat layout is the comparison of the tags).
        let mut u = SubdivisionTags::default();
        u.push("crease", &[0, 1], &[2.5], &[]);
        assert_ne!(t, u);
        u.push("creasemethod", &[], &[], &["chaikin"]);
        u.push("", &[-3], &[], &["a", "", "bc"]);
        u.push("hole", &[], &[], &[]);
        assert_eq!(t, u);
        assert_eq!(
            format!("{t:?}"),
            r#"[("crease", [0, 1], [2.5], []), ("creasemethod", [], [], ["chaikin"]), ("", [-3], [], ["a", "", "bc"]), ("hole", [], [], [])]"#
        );
    }
}
