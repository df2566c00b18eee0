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
