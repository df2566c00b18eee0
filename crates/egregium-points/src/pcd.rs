//! PCD, the Point Cloud Library's format (v0.7, and the v0.5/0.6 headers without
//! `VIEWPOINT`): a text header (`FIELDS`, `SIZE`, `TYPE`, `COUNT`, `WIDTH`, `HEIGHT`,
//! `VIEWPOINT`, `POINTS`, `DATA`), then the points as `ascii` rows, `binary` records
//! (little-endian, the fields of one point together) or `binary_compressed` (the sizes of
//! the compressed and the raw data, then LZF of the data field by field: all of the first
//! field's values, then the second's, …).
//!
//! Reading: `x y z` → positions (required), `normal_x normal_y normal_z` → normals, `rgb`
//! (a float or `U 4` holding `0x00RRGGBB` bits, as PCL packs it) or `rgba` (`0xAARRGGBB`)
//! → colours, every other field → a [`ScalarField`] of its type (8-byte integers as
//! `f64`); a field of `COUNT k > 1` becomes the fields `name_0 … name_{k−1}`; PCL's `_`
//! padding fields are skipped. Points are kept in file order, NaN ones included (an
//! organised cloud's gaps). The header is checked against the data: `POINTS` must be
//! `WIDTH · HEIGHT`, and the data must hold exactly that many points (binary), rows
//! (ascii) or bytes (compressed), checked before anything is allocated for them.
//!
//! Writing: `x y z` as `F 4` when every coordinate is exactly a float32, else `F 8`;
//! normals `F 4`/`F 8` likewise; colours as PCL's `rgb` float (or `rgba` `U 4` when some
//! alpha is not 1); fields with their recorded types; `WIDTH` the number of points,
//! `HEIGHT 1`, `VIEWPOINT 0 0 0 1 0 0 0`.

use egregium_core::ScalarType;

use crate::cloud::{PointCloud, ScalarField};
use crate::error::{Error, Result};
use crate::lzf;

/// How PCD data is stored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PcdData {
    /// Text rows.
    Ascii,
    /// Little-endian records.
    #[default]
    Binary,
    /// LZF-compressed field-by-field data.
    BinaryCompressed,
}

/// One declared field.
#[derive(Clone, Debug)]
struct Field {
    name: String,
    kind: u8, // b'F', b'I', b'U'
    size: usize,
    count: usize,
}

impl Field {
    fn bytes(&self) -> usize {
        self.size * self.count
    }

    fn scalar_type(&self) -> ScalarType {
        match (self.kind, self.size) {
            (b'I', 1) => ScalarType::I8,
            (b'U', 1) => ScalarType::U8,
            (b'I', 2) => ScalarType::I16,
            (b'U', 2) => ScalarType::U16,
            (b'I', 4) => ScalarType::I32,
            (b'U', 4) => ScalarType::U32,
            (b'F', 4) => ScalarType::F32,
            _ => ScalarType::F64,
        }
    }

    fn decode(&self, b: &[u8]) -> f64 {
        let mut a = [0u8; 8];
        a[..b.len()].copy_from_slice(b);
        match (self.kind, self.size) {
            (b'I', 1) => f64::from(a[0] as i8),
            (b'U', 1) => f64::from(a[0]),
            (b'I', 2) => f64::from(i16::from_le_bytes([a[0], a[1]])),
            (b'U', 2) => f64::from(u16::from_le_bytes([a[0], a[1]])),
            (b'I', 4) => f64::from(i32::from_le_bytes([a[0], a[1], a[2], a[3]])),
            (b'U', 4) => f64::from(u32::from_le_bytes([a[0], a[1], a[2], a[3]])),
            (b'F', 4) => f64::from(f32::from_le_bytes([a[0], a[1], a[2], a[3]])),
            (b'I', 8) => i64::from_le_bytes(a) as f64,
            (b'U', 8) => u64::from_le_bytes(a) as f64,
            _ => f64::from_le_bytes(a),
        }
    }

    fn is_padding(&self) -> bool {
        self.name == "_"
    }
}

fn parse_err(line: usize, reason: impl Into<String>) -> Error {
    Error::Parse {
        path: None,
        format: "PCD",
        line,
        reason: reason.into(),
    }
}

/// The header's fields, the point count, the data kind and where the data starts.
struct Header {
    fields: Vec<Field>,
    points: usize,
    data: PcdData,
    start: usize,
    /// The header's last line (for errors in ascii data).
    lines: usize,
}

fn parse_header(bytes: &[u8]) -> Result<Header> {
    let mut at = 0;
    let mut line = 0;
    let (mut names, mut sizes, mut types, mut counts) = (None, None, None, None);
    let (mut width, mut height, mut points) = (None, None, None);
    loop {
        let end = bytes[at..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |p| at + p);
        line += 1;
        if end == bytes.len() && at >= bytes.len() {
            return Err(parse_err(line, "the header ends before its DATA line"));
        }
        let text = std::str::from_utf8(&bytes[at..end])
            .map_err(|_| parse_err(line, "the header is not text"))?
            .trim();
        at = (end + 1).min(bytes.len());
        if text.is_empty() || text.starts_with('#') {
            continue;
        }
        let mut words = text.split_whitespace();
        let key = words.next().unwrap_or_default().to_ascii_uppercase();
        let rest: Vec<&str> = words.collect();
        let count = |v: &str| {
            v.parse::<usize>()
                .map_err(|_| parse_err(line, format!("{key} {v:?} is not a count")))
        };
        match key.as_str() {
            "VERSION" | "VIEWPOINT" => {}
            "FIELDS" | "COLUMNS" => {
                names = Some(rest.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>())
            }
            "SIZE" => sizes = Some(rest.iter().map(|v| count(v)).collect::<Result<Vec<_>>>()?),
            "TYPE" => types = Some(rest.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>()),
            "COUNT" => counts = Some(rest.iter().map(|v| count(v)).collect::<Result<Vec<_>>>()?),
            "WIDTH" => width = Some(count(rest.first().copied().unwrap_or(""))?),
            "HEIGHT" => height = Some(count(rest.first().copied().unwrap_or(""))?),
            "POINTS" => points = Some(count(rest.first().copied().unwrap_or(""))?),
            "DATA" => {
                let data = match rest.first().map(|s| s.to_ascii_lowercase()).as_deref() {
                    Some("ascii") => PcdData::Ascii,
                    Some("binary") => PcdData::Binary,
                    Some("binary_compressed") => PcdData::BinaryCompressed,
                    other => {
                        return Err(parse_err(
                            line,
                            format!("DATA {other:?} is not ascii, binary or binary_compressed"),
                        ));
                    }
                };
                let names = names.ok_or_else(|| parse_err(line, "no FIELDS line"))?;
                let n = names.len();
                let sizes = sizes.ok_or_else(|| parse_err(line, "no SIZE line"))?;
                let types = types.ok_or_else(|| parse_err(line, "no TYPE line"))?;
                let counts = counts.unwrap_or_else(|| vec![1; n]);
                if sizes.len() != n || types.len() != n || counts.len() != n {
                    return Err(parse_err(
                        line,
                        format!(
                            "{n} FIELDS but {} SIZE, {} TYPE and {} COUNT entries",
                            sizes.len(),
                            types.len(),
                            counts.len()
                        ),
                    ));
                }
                let mut fields = Vec::with_capacity(n);
                for k in 0..n {
                    let kind = match types[k].as_str() {
                        "F" => b'F',
                        "I" => b'I',
                        "U" => b'U',
                        t => {
                            return Err(parse_err(
                                line,
                                format!("TYPE {t:?} of field {} is not F, I or U", names[k]),
                            ));
                        }
                    };
                    let ok = match kind {
                        b'F' => matches!(sizes[k], 4 | 8),
                        _ => matches!(sizes[k], 1 | 2 | 4 | 8),
                    };
                    if !ok || counts[k] == 0 || counts[k] > 4096 {
                        return Err(parse_err(
                            line,
                            format!(
                                "field {} has TYPE {} SIZE {} COUNT {}, which PCD does not define",
                                names[k], types[k], sizes[k], counts[k]
                            ),
                        ));
                    }
                    fields.push(Field {
                        name: names[k].clone(),
                        kind,
                        size: sizes[k],
                        count: counts[k],
                    });
                }
                let (w, h) = (width.unwrap_or(0), height.unwrap_or(1));
                let points = match (points, w.checked_mul(h)) {
                    (Some(p), Some(wh)) if width.is_none() || p == wh => p,
                    (Some(p), _) => {
                        return Err(parse_err(
                            line,
                            format!("POINTS {p} is not WIDTH {w} × HEIGHT {h}"),
                        ));
                    }
                    (None, Some(wh)) => wh,
                    (None, None) => return Err(parse_err(line, "WIDTH × HEIGHT overflows")),
                };
                return Ok(Header {
                    fields,
                    points,
                    data,
                    start: at,
                    lines: line,
                });
            }
            _ => return Err(parse_err(line, format!("unknown header line {text:?}"))),
        }
    }
}

/// Reads a PCD file held in `bytes`.
///
/// # Errors
/// [`Error::Parse`] (format `"PCD"`) naming the line for a malformed header or ascii row,
/// or the header's `DATA` line for binary data that disagrees with it; the header must
/// declare `x`, `y` and `z`.
pub(crate) fn read_pcd(bytes: &[u8]) -> Result<PointCloud> {
    let h = parse_header(bytes)?;
    let data = &bytes[h.start..];
    let record: usize = h.fields.iter().map(Field::bytes).sum();
    let n = h.points;
    // one row of values per point, field by field
    let columns: Vec<Vec<f64>> = match h.data {
        PcdData::Ascii => read_ascii(data, &h)?,
        PcdData::Binary => {
            let need = n.checked_mul(record).filter(|&b| b <= data.len());
            if need.is_none() {
                return Err(parse_err(
                    h.lines,
                    format!(
                        "{n} points of {record} bytes need more than the {} bytes of data",
                        data.len()
                    ),
                ));
            }
            split_records(&data[..n * record], &h.fields, n, record)
        }
        PcdData::BinaryCompressed => {
            let word = |k: usize| {
                data.get(4 * k..4 * k + 4)
                    .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
            };
            let (Some(packed), Some(raw)) = (word(0), word(1)) else {
                return Err(parse_err(
                    h.lines,
                    "binary_compressed data without its two sizes",
                ));
            };
            if n.checked_mul(record) != Some(raw) {
                return Err(parse_err(
                    h.lines,
                    format!(
                        "{n} points of {record} bytes are {} bytes, the data declares {raw}",
                        n.saturating_mul(record)
                    ),
                ));
            }
            let body = data.get(8..8 + packed).ok_or_else(|| {
                parse_err(
                    h.lines,
                    format!(
                        "the data declares {packed} compressed bytes, the file has {}",
                        data.len().saturating_sub(8)
                    ),
                )
            })?;
            let unpacked = lzf::decompress(body, raw).map_err(|e| parse_err(h.lines, e))?;
            split_fields(&unpacked, &h.fields, n)
        }
    };
    assemble(&h.fields, columns, n).map_err(|reason| parse_err(h.lines, reason))
}

/// Column `c` of every component: `columns[k]` holds field component `k`'s values.
fn split_records(data: &[u8], fields: &[Field], n: usize, record: usize) -> Vec<Vec<f64>> {
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut offset = 0;
    for f in fields {
        for c in 0..f.count {
            let o = offset + c * f.size;
            columns.push(
                (0..n)
                    .map(|i| f.decode(&data[i * record + o..i * record + o + f.size]))
                    .collect(),
            );
        }
        offset += f.bytes();
    }
    columns
}

fn split_fields(data: &[u8], fields: &[Field], n: usize) -> Vec<Vec<f64>> {
    let mut columns = Vec::new();
    let mut at = 0;
    for f in fields {
        // the field's n · count values, point by point
        let block = &data[at..at + n * f.bytes()];
        for c in 0..f.count {
            columns.push(
                (0..n)
                    .map(|i| {
                        let o = (i * f.count + c) * f.size;
                        f.decode(&block[o..o + f.size])
                    })
                    .collect(),
            );
        }
        at += n * f.bytes();
    }
    columns
}

fn read_ascii(data: &[u8], h: &Header) -> Result<Vec<Vec<f64>>> {
    let width: usize = h.fields.iter().map(|f| f.count).sum();
    let text =
        std::str::from_utf8(data).map_err(|_| parse_err(h.lines + 1, "ascii data is not text"))?;
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); width];
    // a value's field: text is rounded to the declared type (a `F 4` field holds float32s)
    let single: Vec<bool> = h
        .fields
        .iter()
        .flat_map(|f| std::iter::repeat_n(f.kind == b'F' && f.size == 4, f.count))
        .collect();
    let mut rows = 0;
    for (k, line) in text.lines().enumerate() {
        let lineno = h.lines + 1 + k;
        let t = line.trim();
        if t.is_empty() {
            continue;
        }
        if rows == h.points {
            return Err(parse_err(
                lineno,
                format!("more rows than the {} POINTS declared", h.points),
            ));
        }
        let mut count = 0;
        for (j, tok) in t.split_whitespace().enumerate() {
            if j >= width {
                return Err(parse_err(
                    lineno,
                    format!("more than the {width} values the fields declare"),
                ));
            }
            let v = tok
                .parse::<f64>()
                .or_else(|_| {
                    // nan spelled as PCL writes it
                    if tok.eq_ignore_ascii_case("nan") {
                        Ok(f64::NAN)
                    } else {
                        Err(())
                    }
                })
                .map_err(|()| parse_err(lineno, format!("{tok:?} is not a number")))?;
            columns[j].push(if single[j] { f64::from(v as f32) } else { v });
            count += 1;
        }
        if count != width {
            return Err(parse_err(
                lineno,
                format!("{count} values, the fields declare {width}"),
            ));
        }
        rows += 1;
    }
    if rows != h.points {
        return Err(parse_err(
            h.lines,
            format!("POINTS {} but {rows} rows of data", h.points),
        ));
    }
    // an ascii `rgb` float holds the packed bits as a float value: reinterpret below as
    // binary does (PCL writes the float's decimal form)
    Ok(columns)
}

/// The cloud from the columns of the declared fields.
fn assemble(
    fields: &[Field],
    columns: Vec<Vec<f64>>,
    n: usize,
) -> std::result::Result<PointCloud, String> {
    let mut by_name: Vec<(String, &Field, Vec<f64>)> = Vec::new();
    let mut cols = columns.into_iter();
    for f in fields {
        for c in 0..f.count {
            let values = cols.next().unwrap_or_default();
            if f.is_padding() {
                continue;
            }
            let name = if f.count == 1 {
                f.name.clone()
            } else {
                format!("{}_{c}", f.name)
            };
            by_name.push((name, f, values));
        }
    }
    let mut take = |name: &str| {
        by_name
            .iter()
            .position(|(n, _, _)| n == name)
            .map(|i| by_name.remove(i))
    };
    let (Some(x), Some(y), Some(z)) = (take("x"), take("y"), take("z")) else {
        return Err("the fields must include x, y and z".into());
    };
    let positions = (0..n).map(|i| [x.2[i], y.2[i], z.2[i]]).collect();
    let normals = match (take("normal_x"), take("normal_y"), take("normal_z")) {
        (Some(a), Some(b), Some(c)) => Some((0..n).map(|i| [a.2[i], b.2[i], c.2[i]]).collect()),
        (None, None, None) => None,
        _ => return Err("normal_x, normal_y and normal_z must come together".into()),
    };
    let colors = if let Some((_, f, v)) = take("rgba") {
        Some(v.iter().map(|&p| unpack(bits(f, p), true)).collect())
    } else {
        take("rgb").map(|(_, f, v)| v.iter().map(|&p| unpack(bits(f, p), false)).collect())
    };
    let fields = by_name
        .into_iter()
        .map(|(name, f, values)| ScalarField {
            name,
            ty: f.scalar_type(),
            values,
        })
        .collect();
    Ok(PointCloud {
        positions,
        normals,
        colors,
        fields,
    })
}

/// The 32 colour bits of a packed value: a float's bits, or an integer's value.
fn bits(f: &Field, v: f64) -> u32 {
    if f.kind == b'F' {
        (v as f32).to_bits()
    } else {
        v as u32
    }
}

fn unpack(b: u32, alpha: bool) -> [f64; 4] {
    let c = |s: u32| f64::from((b >> s) & 0xff) / 255.0;
    [c(16), c(8), c(0), if alpha { c(24) } else { 1.0 }]
}

fn pack(c: [f64; 4]) -> u32 {
    let q = |x: f64| (x.clamp(0.0, 1.0) * 255.0).round() as u32;
    q(c[3]) << 24 | q(c[0]) << 16 | q(c[1]) << 8 | q(c[2])
}

/// A column to write: name, `TYPE` letter, `SIZE`, one value per point.
type Column = (String, u8, usize, Vec<f64>);

/// The PCD bytes of a cloud (see the [module](self) docs for the fields written).
pub(crate) fn write_pcd(cloud: &PointCloud, data: PcdData) -> Vec<u8> {
    let is_f32 = |v: &[[f64; 3]]| {
        v.iter()
            .flatten()
            .all(|&x| x.is_nan() || f64::from(x as f32) == x)
    };
    let pos_size = if is_f32(&cloud.positions) { 4 } else { 8 };
    let mut cols: Vec<Column> = Vec::new();
    for (k, name) in ["x", "y", "z"].into_iter().enumerate() {
        cols.push((
            name.into(),
            b'F',
            pos_size,
            cloud.positions.iter().map(|p| p[k]).collect(),
        ));
    }
    if let Some(nrm) = &cloud.normals {
        let size = if is_f32(nrm) { 4 } else { 8 };
        for (k, name) in ["normal_x", "normal_y", "normal_z"].into_iter().enumerate() {
            cols.push((name.into(), b'F', size, nrm.iter().map(|p| p[k]).collect()));
        }
    }
    if let Some(colors) = &cloud.colors {
        let packed: Vec<u32> = colors.iter().map(|&c| pack(c)).collect();
        if colors.iter().all(|c| c[3] == 1.0) {
            // PCL's rgb: the bits 0x00RRGGBB read as a float
            cols.push((
                "rgb".into(),
                b'F',
                4,
                packed
                    .iter()
                    .map(|&p| f64::from(f32::from_bits(p & 0xff_ffff)))
                    .collect(),
            ));
        } else {
            cols.push((
                "rgba".into(),
                b'U',
                4,
                packed.iter().map(|&p| f64::from(p)).collect(),
            ));
        }
    }
    for f in &cloud.fields {
        let (kind, size) = match f.ty {
            ScalarType::I8 => (b'I', 1),
            ScalarType::U8 => (b'U', 1),
            ScalarType::I16 => (b'I', 2),
            ScalarType::U16 => (b'U', 2),
            ScalarType::I32 => (b'I', 4),
            ScalarType::U32 => (b'U', 4),
            ScalarType::F32 => (b'F', 4),
            ScalarType::F64 => (b'F', 8),
        };
        cols.push((f.name.clone(), kind, size, f.values.clone()));
    }
    let n = cloud.len();
    let join = |f: &dyn Fn(&Column) -> String| cols.iter().map(f).collect::<Vec<_>>().join(" ");
    let mut out = format!(
        "# .PCD v0.7 - Point Cloud Data file format (egregium)\nVERSION 0.7\nFIELDS {}\nSIZE {}\nTYPE {}\nCOUNT {}\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {}\n",
        join(&|c| c.0.clone()),
        join(&|c| c.2.to_string()),
        join(&|c| (c.1 as char).to_string()),
        join(&|_| "1".into()),
        match data {
            PcdData::Ascii => "ascii",
            PcdData::Binary => "binary",
            PcdData::BinaryCompressed => "binary_compressed",
        }
    )
    .into_bytes();
    let encode = |buf: &mut Vec<u8>, kind: u8, size: usize, v: f64| match (kind, size) {
        (b'I', 1) => buf.push(v as i8 as u8),
        (b'U', 1) => buf.push(v as u8),
        (b'I', 2) => buf.extend_from_slice(&(v as i16).to_le_bytes()),
        (b'U', 2) => buf.extend_from_slice(&(v as u16).to_le_bytes()),
        (b'I', 4) => buf.extend_from_slice(&(v as i32).to_le_bytes()),
        (b'U', 4) => buf.extend_from_slice(&(v as u32).to_le_bytes()),
        (b'F', 4) => buf.extend_from_slice(&(v as f32).to_le_bytes()),
        _ => buf.extend_from_slice(&v.to_le_bytes()),
    };
    match data {
        PcdData::Ascii => {
            use std::fmt::Write as _;
            let mut text = String::new();
            for i in 0..n {
                for (k, (name, kind, size, v)) in cols.iter().enumerate() {
                    if k > 0 {
                        text.push(' ');
                    }
                    let x = v[i];
                    let _ = match (*kind, *size) {
                        // the packed colour as its float's shortest decimal form
                        (b'F', 4) if name == "rgb" => write!(text, "{:e}", x as f32),
                        (b'F', 4) => write!(text, "{}", x as f32),
                        (b'F', _) => write!(text, "{x}"),
                        _ => write!(text, "{}", x as i64),
                    };
                }
                text.push('\n');
            }
            out.extend_from_slice(text.as_bytes());
        }
        PcdData::Binary => {
            for i in 0..n {
                for (_, kind, size, v) in &cols {
                    encode(&mut out, *kind, *size, v[i]);
                }
            }
        }
        PcdData::BinaryCompressed => {
            let mut raw = Vec::new();
            for (_, kind, size, v) in &cols {
                for &x in v {
                    encode(&mut raw, *kind, *size, x);
                }
            }
            let packed = lzf::compress(&raw);
            out.extend_from_slice(&(packed.len() as u32).to_le_bytes());
            out.extend_from_slice(&(raw.len() as u32).to_le_bytes());
            out.extend_from_slice(&packed);
        }
    }
    out
}
