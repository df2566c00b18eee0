//! Reading and writing point clouds: PLY (every PLY type and encoding, through
//! egregium-io's PLY reader and writer), XYZ / PTS / CSV text, and vertex-only OBJ.
//!
//! # Formats, by extension
//! - `.ply`: the `vertex` element. `x y z` → positions, `nx ny nz` → normals, `red green
//!   blue [alpha]` → colours, every other scalar vertex property → a [`ScalarField`] with
//!   its declared type (texture coordinates become the fields `u`, `v`). Faces and other
//!   elements are not part of a cloud: they are counted in [`CloudRead::n_faces_ignored`]
//!   and [`CloudRead::n_elements_ignored`], never silently. A list-valued vertex property
//!   is an error. Written binary little-endian (or ASCII), the recorded types reproduced.
//! - `.xyz`, `.txt`, `.csv` (text): one point per line, values separated by blanks,
//!   tabs, commas or semicolons. Columns are *named* when the first non-empty line holds a
//!   token that is not a number (optionally after `#` or `//`): `x y z` are required,
//!   `nx ny nz` → normals, `red green blue [alpha]` (or `r g b [a]`) → colours, every other
//!   name → a field. Otherwise columns are *positional*: `x y z`, then the rest as fields
//!   `column_4`, `column_5`, … (nothing is dropped). `.xyzn` is positional `x y z nx ny
//!   nz`, `.xyzrgb` positional `x y z r g b` (Open3D's extensions).
//! - `.pts` (Leica): an optional first line holding the point count, then `x y z
//!   [intensity] [r g b]` (4 columns: intensity; 6: colours; 7: both).
//! - `.pcd`: the Point Cloud Library's format, ascii, binary or binary_compressed (see
//!   [`crate::pcd`]).
//! - `.obj`: `v x y z [r g b]` lines; `vn` lines become normals when there is one per `v`.
//!   Faces are counted in [`CloudRead::n_faces_ignored`].
//!
//! Text colours are in `[0, 1]` unless some colour value exceeds 1, in which case all of them
//! are divided by 255 (PTS colours always are). Lines that are empty or start with `#` or
//! `//` are comments. Every row must have as many values as the first: a row with more or
//! fewer, or a value that is not a number, is an error naming the file and line. NaN and
//! infinite coordinates are kept as read (the algorithms refuse them, naming the point). A
//! declared count (PTS) reserves nothing: memory grows with the rows actually read; a
//! count that disagrees with the rows is a warning.

use std::path::Path;

use egregium_core::{Attributes, CornerAttribute, PolygonSoup, Property, PropertyData, ScalarType};
use egregium_io::{Encoding, Format, NonFinite, ReadOptions, WriteOptions};

use crate::cloud::{PointCloud, ScalarField};
use crate::error::{Error, Result};

/// A point-cloud file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CloudFormat {
    /// Stanford PLY (vertex element).
    Ply,
    /// Whitespace- or comma-separated text: `.xyz`, `.txt`.
    Xyz,
    /// Positional `x y z nx ny nz` text (`.xyzn`).
    Xyzn,
    /// Positional `x y z r g b` text (`.xyzrgb`).
    Xyzrgb,
    /// Leica PTS text.
    Pts,
    /// Comma-separated values with a header line of names (written), named or positional
    /// (read).
    Csv,
    /// Vertex-only Wavefront OBJ.
    Obj,
    /// The Point Cloud Library's PCD (ascii, binary, binary_compressed).
    Pcd,
}

impl CloudFormat {
    /// The format named by an extension (case-insensitive).
    pub fn from_extension(ext: &str) -> Option<Self> {
        Some(match ext.to_ascii_lowercase().as_str() {
            "ply" => Self::Ply,
            "xyz" | "txt" => Self::Xyz,
            "xyzn" => Self::Xyzn,
            "xyzrgb" => Self::Xyzrgb,
            "pts" => Self::Pts,
            "csv" => Self::Csv,
            "obj" => Self::Obj,
            "pcd" => Self::Pcd,
            _ => return None,
        })
    }

    /// The format of a path, by its extension.
    ///
    /// # Errors
    /// [`Error::UnknownFormat`].
    pub fn from_path(path: &Path) -> Result<Self> {
        path.extension()
            .and_then(|e| e.to_str())
            .and_then(Self::from_extension)
            .ok_or_else(|| Error::UnknownFormat {
                path: path.to_path_buf(),
            })
    }

    fn name(self) -> &'static str {
        match self {
            Self::Ply => "PLY",
            Self::Xyz | Self::Xyzn | Self::Xyzrgb => "XYZ",
            Self::Pts => "PTS",
            Self::Csv => "CSV",
            Self::Obj => "OBJ",
            Self::Pcd => "PCD",
        }
    }
}

/// A cloud as read, with what the file held beyond it.
#[derive(Clone, Debug)]
pub struct CloudRead {
    /// The points, in file order.
    pub cloud: PointCloud,
    /// The format read.
    pub format: CloudFormat,
    /// Faces in the file (PLY, OBJ), not part of a cloud.
    pub n_faces_ignored: usize,
    /// Other PLY elements (`edge`, `material`, …), not part of a cloud.
    pub n_elements_ignored: usize,
    /// Notices, in file order (the reader's repairs, a declared count that disagrees).
    pub warnings: Vec<String>,
}

/// Reads a point cloud, the format by extension (see the [module notes](self)).
///
/// # Errors
/// [`Error::Io`], [`Error::UnknownFormat`]; [`Error::Parse`] or [`Error::Mesh`] naming
/// the file and the line or byte offset of malformed contents.
pub fn read_cloud(path: impl AsRef<Path>) -> Result<CloudRead> {
    let path = path.as_ref();
    let format = CloudFormat::from_path(path)?;
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    read_cloud_bytes(&bytes, format).map_err(|e| with_path(e, path))
}

fn with_path(e: Error, path: &Path) -> Error {
    match e {
        Error::Parse {
            path: None,
            format,
            line,
            reason,
        } => Error::Parse {
            path: Some(path.to_path_buf()),
            format,
            line,
            reason,
        },
        Error::Unsupported { path: None, reason } => Error::Unsupported {
            path: Some(path.to_path_buf()),
            reason,
        },
        Error::Mesh(m) => Error::Mesh(m.with_path(path)),
        e => e,
    }
}

/// Reads a point cloud from bytes in the given format.
///
/// # Errors
/// As [`read_cloud`], without a path.
pub fn read_cloud_bytes(bytes: &[u8], format: CloudFormat) -> Result<CloudRead> {
    match format {
        CloudFormat::Ply | CloudFormat::Obj => {
            let mesh_format = if format == CloudFormat::Ply {
                Format::Ply
            } else {
                Format::Obj
            };
            let opts = ReadOptions {
                non_finite: NonFinite::Keep,
                ..ReadOptions::default()
            };
            let loaded = egregium_io::read_bytes(bytes, mesh_format, &opts)?;
            let warnings = loaded.warnings.iter().map(|w| w.to_string()).collect();
            let mut read = from_soup(loaded.soup)?;
            read.format = format;
            read.warnings = warnings;
            Ok(read)
        }
        CloudFormat::Pcd => Ok(CloudRead {
            cloud: crate::pcd::read_pcd(bytes)?,
            format,
            n_faces_ignored: 0,
            n_elements_ignored: 0,
            warnings: Vec::new(),
        }),
        _ => crate::text::read_text(bytes, format),
    }
}

/// The cloud of a soup's vertices (all of them, in order) with the vertex attributes a
/// cloud holds; faces and other elements are counted.
fn from_soup(soup: PolygonSoup) -> Result<CloudRead> {
    let n_faces = soup.n_faces();
    let n = soup.n_vertices();
    let a = soup.attributes;
    let mut fields = Vec::new();
    if let Some(uv) = &a.vertex_texcoords {
        let ty = a.scalar_types.texcoord.unwrap_or(ScalarType::F64);
        for (k, name) in ["u", "v"].into_iter().enumerate() {
            fields.push(ScalarField {
                name: name.to_owned(),
                ty,
                values: uv.iter().map(|t| t[k]).collect(),
            });
        }
    }
    if let Some(w) = a.vertex_weights {
        fields.push(ScalarField {
            name: "w".to_owned(),
            ty: ScalarType::F64,
            values: w,
        });
    }
    for p in a.extra_vertex {
        match p.data {
            PropertyData::Scalar { ty, values } => fields.push(ScalarField {
                name: p.name,
                ty,
                values,
            }),
            PropertyData::List { .. } => {
                return Err(Error::Unsupported {
                    path: None,
                    reason: format!(
                        "vertex property {:?} is a list; a point cloud holds scalar fields only",
                        p.name
                    ),
                });
            }
        }
    }
    // OBJ: `vn` lines without faces are the cloud's normals when there is one per vertex.
    let normals = a.vertex_normals.or_else(|| {
        a.corner_normals
            .filter(|c| n_faces == 0 && c.values.len() == n && n > 0)
            .map(|c| c.values)
    });
    Ok(CloudRead {
        cloud: PointCloud {
            positions: soup.positions,
            normals,
            colors: a.vertex_colors,
            fields,
        },
        format: CloudFormat::Ply,
        n_faces_ignored: n_faces,
        n_elements_ignored: a.extra_elements.len(),
        warnings: Vec::new(),
    })
}

/// Options of [`write_cloud`].
#[derive(Clone, Copy, Debug, Default)]
pub struct CloudWriteOptions {
    /// PLY and PCD: `Some(Encoding::Ascii)` for text; binary little-endian by default.
    pub encoding: Option<Encoding>,
    /// PCD only: `binary_compressed` (LZF) data instead of `binary` (unless text).
    pub pcd_compressed: bool,
}

/// Writes a cloud, the format by extension: PLY keeps everything (field types included),
/// CSV and text keep everything as named columns (a header line; `.xyz` writes `x y z`
/// alone with no header when the cloud has no attribute, so that any reader takes it),
/// `.xyzn` / `.xyzrgb` write their fixed columns, PTS `x y z [intensity] [r g b]`, OBJ `v`
/// lines (with colours) and `vn` lines. The file is written under a temporary name and
/// moved into place when complete ([`egregium_io::atomic`]).
///
/// # Errors
/// [`Error::UnknownFormat`]; [`Error::Unsupported`] when the format cannot hold what the
/// cloud carries (`.xyzn` without normals, fields in OBJ, …) or the cloud is invalid
/// ([`PointCloud::validate`]); [`Error::Io`] when writing fails.
pub fn write_cloud(
    path: impl AsRef<Path>,
    cloud: &PointCloud,
    opts: &CloudWriteOptions,
) -> Result<()> {
    let path = path.as_ref();
    let format = CloudFormat::from_path(path)?;
    cloud.validate().map_err(|e| with_path(e, path))?;
    if cloud.is_empty() {
        return Err(Error::Unsupported {
            path: Some(path.to_path_buf()),
            reason: "the cloud is empty: no point to write".into(),
        });
    }
    match format {
        CloudFormat::Ply | CloudFormat::Obj => {
            let soup = to_soup(cloud, format).map_err(|e| with_path(e, path))?;
            let wopts = WriteOptions {
                format: Some(if format == CloudFormat::Ply {
                    Format::Ply
                } else {
                    Format::Obj
                }),
                encoding: if format == CloudFormat::Ply {
                    opts.encoding
                } else {
                    None
                },
            };
            egregium_io::write(path, &soup, &wopts)?;
            Ok(())
        }
        CloudFormat::Pcd => {
            let data = match (opts.encoding, opts.pcd_compressed) {
                (Some(Encoding::Ascii), _) => crate::pcd::PcdData::Ascii,
                (_, true) => crate::pcd::PcdData::BinaryCompressed,
                _ => crate::pcd::PcdData::Binary,
            };
            write_atomic(path, &crate::pcd::write_pcd(cloud, data))
        }
        _ => {
            let text = crate::text::write_text(cloud, format).map_err(|e| with_path(e, path))?;
            write_atomic(path, text.as_bytes())
        }
    }
}

/// The soup egregium-io writes for a cloud: its positions as vertices, no face.
fn to_soup(cloud: &PointCloud, format: CloudFormat) -> Result<PolygonSoup> {
    let mut soup = PolygonSoup::new();
    soup.positions = cloud.positions.clone();
    let mut a = Attributes {
        vertex_colors: cloud.colors.clone(),
        ..Attributes::default()
    };
    if format == CloudFormat::Ply {
        a.vertex_normals = cloud.normals.clone();
        a.extra_vertex = cloud
            .fields
            .iter()
            .map(|f| Property {
                name: f.name.clone(),
                data: PropertyData::Scalar {
                    ty: f.ty,
                    values: f.values.clone(),
                },
            })
            .collect();
        a.layout.elements = vec!["vertex".to_owned()];
    } else {
        if let Some(f) = cloud.fields.first() {
            return Err(Error::Unsupported {
                path: None,
                reason: format!(
                    "OBJ cannot hold the scalar field {:?}; write PLY or CSV",
                    f.name
                ),
            });
        }
        a.corner_normals = cloud.normals.as_ref().map(|n| CornerAttribute {
            values: n.clone(),
            corners: Vec::new(),
        });
    }
    soup.attributes = a;
    Ok(soup)
}

/// Writes `bytes` under a temporary name beside `path`, then moves it into place
/// ([`egregium_io::atomic::write_atomically`]).
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    egregium_io::atomic::write_atomically(path, io, |w| w.write_all(bytes).map_err(io))
}

pub(crate) fn format_name(f: CloudFormat) -> &'static str {
    f.name()
}
