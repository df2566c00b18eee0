//! The PLY writer: resolve the layout (which element and property, in which order, of which
//! type), check that every value fits, then write header and rows.

use std::io::Write;

use egregium_core::{PolygonSoup, PropertyData, ScalarType};

use super::header::{PropKind, type_name};
use crate::text;
use crate::{Encoding, Error, Format, WriteOptions};

/// Where a written property takes its values from.
#[derive(Clone, Copy)]
enum Src<'a> {
    Pos(usize),
    Normal(usize),
    /// Colour channel (× 255 when written as an integer).
    Color(usize),
    Tex(usize),
    FaceColor(usize),
    Polygons,
    Extra(&'a PropertyData),
}

struct WProp<'a> {
    name: String,
    kind: PropKind,
    src: Src<'a>,
}

struct WElem<'a> {
    name: String,
    count: usize,
    props: Vec<WProp<'a>>,
}

fn unsupported(reason: impl Into<String>) -> Error {
    Error::Unsupported {
        path: None,
        format: Format::Ply,
        reason: reason.into(),
    }
}

/// Range of an integer type, as `f64` (exact for every type up to 32 bits).
fn range(ty: ScalarType) -> (f64, f64) {
    match ty {
        ScalarType::I8 => (i8::MIN.into(), i8::MAX.into()),
        ScalarType::U8 => (0.0, u8::MAX.into()),
        ScalarType::I16 => (i16::MIN.into(), i16::MAX.into()),
        ScalarType::U16 => (0.0, u16::MAX.into()),
        ScalarType::I32 => (i32::MIN.into(), i32::MAX.into()),
        ScalarType::U32 => (0.0, u32::MAX.into()),
        ScalarType::F32 | ScalarType::F64 => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

/// Whether `v` is stored exactly (integers) or at all (floats: rounded) by `ty`.
fn fits(ty: ScalarType, v: f64) -> bool {
    if ty.is_integer() {
        let (lo, hi) = range(ty);
        v.fract() == 0.0 && v >= lo && v <= hi
    } else {
        true
    }
}

/// `ty` if every value fits it, otherwise `double`.
fn or_double<'v>(ty: ScalarType, mut values: impl Iterator<Item = &'v f64>) -> ScalarType {
    let exact = |v: f64| match ty {
        ScalarType::F64 => true,
        // NaN payloads aside, a value survives float32 only if it is a float32.
        ScalarType::F32 => v.is_nan() || f64::from(v as f32) == v,
        _ => fits(ty, v),
    };
    if values.all(|&v| exact(v)) {
        ty
    } else {
        ScalarType::F64
    }
}

/// The type to write colour channels (in [0, 1]) as: the recorded type when every value
/// survives it exactly (integers hold `k / 255`), else `uchar` when every value is some
/// `k / 255`, else the narrowest float that holds them all. Colours are never quantised.
fn color_type<'v>(
    recorded: Option<ScalarType>,
    values: impl Iterator<Item = &'v [f64; 4]> + Clone,
) -> ScalarType {
    let survives = |ty: ScalarType| {
        values.clone().flatten().all(|&c| {
            if ty.is_integer() {
                color_int(c, ty) / 255.0 == c
            } else {
                ty == ScalarType::F64 || c.is_nan() || f64::from(c as f32) == c
            }
        })
    };
    [recorded, Some(ScalarType::U8), Some(ScalarType::F32)]
        .into_iter()
        .flatten()
        .find(|&t| survives(t))
        .unwrap_or(ScalarType::F64)
}

/// An integer type able to hold `max` (non-negative): `ty` if it does, else the next wider
/// type of the same signedness (`uint` last).
fn widen(ty: ScalarType, max: u64) -> ScalarType {
    use ScalarType::{I8, I16, I32, U8, U16, U32};
    let ladder: &[ScalarType] = match ty {
        U8 => &[U8, U16, U32],
        U16 => &[U16, U32],
        I8 => &[I8, I16, I32, U32],
        I16 => &[I16, I32, U32],
        I32 => &[I32, U32],
        U32 => &[U32],
        _ => &[I32, U32],
    };
    ladder
        .iter()
        .copied()
        .find(|&t| max as f64 <= range(t).1)
        .unwrap_or(U32)
}

/// A colour channel in [0, 1] as an integer of type `ty` (× 255, rounded, clamped).
#[inline]
fn color_int(c: f64, ty: ScalarType) -> f64 {
    let (lo, hi) = range(ty);
    let v = (c * 255.0).round();
    if v.is_nan() { 0.0 } else { v.clamp(lo, hi) }
}

const TEXCOORD_NAMES: [[&str; 2]; 3] = [["u", "v"], ["s", "t"], ["texture_u", "texture_v"]];

/// Resolves which properties of an element are written, in which order: the recorded
/// names first (extras by name take precedence, names without data skipped), then the
/// default order of what is left.
fn order<'a>(
    recorded: &[String],
    known: Vec<(String, PropKind, Src<'a>)>,
    extras: &'a [egregium_core::Property],
) -> Vec<WProp<'a>> {
    let mut known: Vec<Option<(String, PropKind, Src<'a>)>> = known.into_iter().map(Some).collect();
    let mut extra_done = vec![false; extras.len()];
    let mut out = Vec::new();
    for name in recorded {
        if let Some(j) = extras.iter().position(|p| &p.name == name) {
            if !extra_done[j] {
                extra_done[j] = true;
                out.push(extra_prop(&extras[j]));
            }
        } else if let Some(k) = known
            .iter()
            .position(|k| k.as_ref().is_some_and(|k| &k.0 == name))
            && let Some((name, kind, src)) = known[k].take()
        {
            out.push(WProp { name, kind, src });
        }
    }
    for (name, kind, src) in known.into_iter().flatten() {
        out.push(WProp { name, kind, src });
    }
    for (p, done) in extras.iter().zip(extra_done) {
        if !done {
            out.push(extra_prop(p));
        }
    }
    out
}

fn extra_prop(p: &egregium_core::Property) -> WProp<'_> {
    let kind = match &p.data {
        PropertyData::Scalar { ty, .. } => PropKind::Scalar(*ty),
        PropertyData::List {
            count_ty, item_ty, ..
        } => PropKind::List(*count_ty, *item_ty),
    };
    WProp {
        name: p.name.clone(),
        kind,
        src: Src::Extra(&p.data),
    }
}

/// Checks that every value of an extra property fits its declared type.
fn check_extra(owner: &str, p: &egregium_core::Property) -> Result<(), Error> {
    let bad = |row: usize, v: f64, ty: ScalarType| {
        unsupported(format!(
            "{owner} property `{}`, row {row}: {v} does not fit type `{}`",
            p.name,
            type_name(ty)
        ))
    };
    match &p.data {
        PropertyData::Scalar { ty, values } => {
            if let Some(r) = values.iter().position(|&v| !fits(*ty, v)) {
                return Err(bad(r, values[r], *ty));
            }
        }
        PropertyData::List {
            count_ty,
            item_ty,
            offsets,
            values,
        } => {
            if !count_ty.is_integer() {
                return Err(unsupported(format!(
                    "{owner} property `{}`: list count type `{}` is not an integer type",
                    p.name,
                    type_name(*count_ty)
                )));
            }
            for (r, w) in offsets.windows(2).enumerate() {
                let n = f64::from(w[1] - w[0]);
                if !fits(*count_ty, n) {
                    return Err(bad(r, n, *count_ty));
                }
                for &v in &values[w[0] as usize..w[1] as usize] {
                    if !fits(*item_ty, v) {
                        return Err(bad(r, v, *item_ty));
                    }
                }
            }
        }
    }
    Ok(())
}

fn check_name(what: &str, name: &str) -> Result<(), Error> {
    if name.is_empty() || name.bytes().any(|b| b.is_ascii_whitespace()) {
        return Err(unsupported(format!(
            "{what} name `{name}` is empty or holds white space"
        )));
    }
    Ok(())
}

/// The elements to write, in order, with their properties.
fn plan<'a>(soup: &'a PolygonSoup) -> Result<Vec<WElem<'a>>, Error> {
    let a = &soup.attributes;
    let st = &a.scalar_types;
    let layout = &a.layout;
    let scalar = PropKind::Scalar;

    // Vertex properties.
    let mut known = Vec::new();
    let pos_ty = or_double(
        st.position.unwrap_or(ScalarType::F64),
        soup.positions.iter().flatten(),
    );
    for (k, n) in ["x", "y", "z"].into_iter().enumerate() {
        known.push((n.to_string(), scalar(pos_ty), Src::Pos(k)));
    }
    if let Some(nrm) = &a.vertex_normals {
        let ty = or_double(st.normal.unwrap_or(ScalarType::F64), nrm.iter().flatten());
        for (k, n) in ["nx", "ny", "nz"].into_iter().enumerate() {
            known.push((n.to_string(), scalar(ty), Src::Normal(k)));
        }
    }
    let recorded_alpha = |names: &[String], extras: &[egregium_core::Property]| {
        names.iter().any(|n| n == "alpha") && !extras.iter().any(|p| p.name == "alpha")
    };
    if let Some(c) = &a.vertex_colors {
        let ty = color_type(st.color, c.iter());
        let alpha = recorded_alpha(&layout.vertex_properties, &a.extra_vertex)
            || c.iter().any(|c| c[3] != 1.0);
        let n = if alpha { 4 } else { 3 };
        for (k, name) in ["red", "green", "blue", "alpha"][..n].iter().enumerate() {
            known.push((name.to_string(), scalar(ty), Src::Color(k)));
        }
    }
    if let Some(t) = &a.vertex_texcoords {
        let ty = or_double(st.texcoord.unwrap_or(ScalarType::F64), t.iter().flatten());
        let free = |n: &[&str; 2]| !a.extra_vertex.iter().any(|p| n.contains(&p.name.as_str()));
        let names = TEXCOORD_NAMES
            .iter()
            .find(|n| {
                free(n)
                    && layout
                        .vertex_properties
                        .iter()
                        .any(|p| n.contains(&p.as_str()))
            })
            .or_else(|| TEXCOORD_NAMES.iter().find(|n| free(n)))
            .unwrap_or(&TEXCOORD_NAMES[0]);
        for (k, name) in names.iter().enumerate() {
            known.push((name.to_string(), scalar(ty), Src::Tex(k)));
        }
    }
    let vertex = WElem {
        name: "vertex".into(),
        count: soup.n_vertices(),
        props: order(&layout.vertex_properties, known, &a.extra_vertex),
    };

    // Face properties.
    let mut known = Vec::new();
    let (ct, it) = st.face_list.unwrap_or((ScalarType::U8, ScalarType::I32));
    let max_len = soup
        .offsets
        .windows(2)
        .map(|w| u64::from(w[1] - w[0]))
        .max()
        .unwrap_or(0);
    let max_index = soup.indices.iter().copied().max().map_or(0, u64::from);
    let list_name = layout
        .face_properties
        .iter()
        .find(|n| *n == "vertex_indices" || *n == "vertex_index")
        .map_or("vertex_indices", String::as_str);
    known.push((
        list_name.to_string(),
        PropKind::List(widen(ct, max_len), widen(it, max_index)),
        Src::Polygons,
    ));
    if let Some(c) = &a.face_colors {
        let ty = color_type(st.face_color, c.iter());
        let alpha =
            recorded_alpha(&layout.face_properties, &a.extra_face) || c.iter().any(|c| c[3] != 1.0);
        let n = if alpha { 4 } else { 3 };
        for (k, name) in ["red", "green", "blue", "alpha"][..n].iter().enumerate() {
            known.push((name.to_string(), scalar(ty), Src::FaceColor(k)));
        }
    }
    let face = WElem {
        name: "face".into(),
        count: soup.n_faces(),
        props: order(&layout.face_properties, known, &a.extra_face),
    };

    // Elements.
    let face_extra = a.extra_elements.iter().any(|e| e.name == "face");
    if face_extra && soup.n_faces() > 0 {
        return Err(unsupported(
            "the soup has polygons and also an extra element named `face`",
        ));
    }
    let mut vertex = Some(vertex);
    // Without polygons, a face element is written only where the layout has one (or none
    // is recorded at all).
    let mut face = (!face_extra
        && (soup.n_faces() > 0
            || layout.elements.is_empty()
            || layout.elements.iter().any(|e| e == "face")))
    .then_some(face);
    let extra_elem = |e: &'a egregium_core::Element| WElem {
        name: e.name.clone(),
        count: e.count,
        props: e.properties.iter().map(extra_prop).collect(),
    };
    let mut extra_done = vec![false; a.extra_elements.len()];
    let mut out = Vec::new();
    for name in &layout.elements {
        if let Some(j) = a.extra_elements.iter().position(|e| &e.name == name) {
            if !extra_done[j] {
                extra_done[j] = true;
                out.push(extra_elem(&a.extra_elements[j]));
            }
        } else if name == "vertex" {
            out.extend(vertex.take());
        } else if name == "face" {
            out.extend(face.take());
        }
    }
    out.extend(vertex.take());
    out.extend(face.take());
    for (e, done) in a.extra_elements.iter().zip(extra_done) {
        if !done {
            out.push(extra_elem(e));
        }
    }

    // Names and values.
    for (i, e) in out.iter().enumerate() {
        check_name("element", &e.name)?;
        if out[..i].iter().any(|o| o.name == e.name) {
            return Err(unsupported(format!("two elements named `{}`", e.name)));
        }
        for (k, p) in e.props.iter().enumerate() {
            check_name("property", &p.name)?;
            if e.props[..k].iter().any(|o| o.name == p.name) {
                return Err(unsupported(format!(
                    "element `{}` would have two properties named `{}`",
                    e.name, p.name
                )));
            }
        }
    }
    for p in &a.extra_vertex {
        check_extra("vertex", p)?;
    }
    for p in &a.extra_face {
        check_extra("face", p)?;
    }
    for e in &a.extra_elements {
        for p in &e.properties {
            check_extra(&e.name, p)?;
        }
    }
    Ok(out)
}

/// How values become bytes.
trait Enc {
    fn value(out: &mut Vec<u8>, ty: ScalarType, v: f64);
    fn end_row(out: &mut Vec<u8>);
    /// A polygon's corner list: its length as `ct`, then its vertex indices as `it`.
    #[inline]
    fn corners(out: &mut Vec<u8>, ct: ScalarType, it: ScalarType, poly: &[u32]) {
        corners_by_value::<Self>(out, ct, it, poly);
    }
}

/// [`Enc::corners`] value by value.
#[inline]
fn corners_by_value<E: Enc + ?Sized>(
    out: &mut Vec<u8>,
    ct: ScalarType,
    it: ScalarType,
    poly: &[u32],
) {
    E::value(out, ct, poly.len() as f64);
    for &i in poly {
        E::value(out, it, f64::from(i));
    }
}

struct Ascii;

impl Enc for Ascii {
    #[inline]
    fn value(out: &mut Vec<u8>, ty: ScalarType, v: f64) {
        match ty {
            ScalarType::F32 => text::push_f32(out, v as f32),
            ScalarType::F64 => text::push_f64(out, v),
            _ => text::push_i64(out, v as i64),
        }
        out.push(b' ');
    }

    #[inline]
    fn end_row(out: &mut Vec<u8>) {
        match out.last_mut() {
            Some(b) if *b == b' ' => *b = b'\n',
            _ => out.push(b'\n'),
        }
    }
}

struct Bin<const BE: bool>;

macro_rules! put {
    ($out:expr, $be:expr, $v:expr) => {
        if $be {
            $out.extend_from_slice(&$v.to_be_bytes())
        } else {
            $out.extend_from_slice(&$v.to_le_bytes())
        }
    };
}

impl<const BE: bool> Enc for Bin<BE> {
    #[inline(always)]
    fn value(out: &mut Vec<u8>, ty: ScalarType, v: f64) {
        // Integer values were checked to fit (or produced in range) before writing.
        match ty {
            ScalarType::I8 => put!(out, BE, v as i8),
            ScalarType::U8 => put!(out, BE, v as u8),
            ScalarType::I16 => put!(out, BE, v as i16),
            ScalarType::U16 => put!(out, BE, v as u16),
            ScalarType::I32 => put!(out, BE, v as i32),
            ScalarType::U32 => put!(out, BE, v as u32),
            ScalarType::F32 => put!(out, BE, v as f32),
            ScalarType::F64 => put!(out, BE, v),
        }
    }

    #[inline]
    fn end_row(_out: &mut Vec<u8>) {}

    /// The common case of a binary face list (a `uchar` count and `int` or `uint` indices)
    /// as whole integers, without the round trip through `f64` of [`Enc::value`]: the same
    /// bytes (the indices were checked to fit; out of range both saturate). On the 64-step
    /// teapot's 262 k triangles, −13 M instructions (BENCHMARKS.md, the teapot's third
    /// round).
    #[inline(always)]
    fn corners(out: &mut Vec<u8>, ct: ScalarType, it: ScalarType, poly: &[u32]) {
        let Ok(n) = u8::try_from(poly.len()) else {
            return corners_by_value::<Self>(out, ct, it, poly);
        };
        match (ct, it) {
            (ScalarType::U8, ScalarType::I32) => {
                out.push(n);
                for &i in poly {
                    put!(out, BE, i32::try_from(i).unwrap_or(i32::MAX));
                }
            }
            (ScalarType::U8, ScalarType::U32) => {
                out.push(n);
                for &i in poly {
                    put!(out, BE, i);
                }
            }
            _ => corners_by_value::<Self>(out, ct, it, poly),
        }
    }
}

/// Writes the rows of all elements.
fn body<E: Enc>(
    w: &mut dyn Write,
    out: &mut Vec<u8>,
    soup: &PolygonSoup,
    elems: &[WElem<'_>],
) -> Result<(), Error> {
    let a = &soup.attributes;
    let empty3: &[[f64; 3]] = &[];
    let empty4: &[[f64; 4]] = &[];
    let empty2: &[[f64; 2]] = &[];
    let normals = a.vertex_normals.as_deref().unwrap_or(empty3);
    let colors = a.vertex_colors.as_deref().unwrap_or(empty4);
    let tex = a.vertex_texcoords.as_deref().unwrap_or(empty2);
    let fcolors = a.face_colors.as_deref().unwrap_or(empty4);
    for e in elems {
        if e.props.is_empty() {
            continue;
        }
        for r in 0..e.count {
            for p in &e.props {
                match (p.kind, p.src) {
                    (PropKind::Scalar(ty), src) => {
                        let v = match src {
                            Src::Pos(k) => soup.positions[r][k],
                            Src::Normal(k) => normals[r][k],
                            Src::Tex(k) => tex[r][k],
                            Src::Color(k) if ty.is_integer() => color_int(colors[r][k], ty),
                            Src::Color(k) => colors[r][k],
                            Src::FaceColor(k) if ty.is_integer() => color_int(fcolors[r][k], ty),
                            Src::FaceColor(k) => fcolors[r][k],
                            Src::Extra(PropertyData::Scalar { values, .. }) => values[r],
                            Src::Extra(_) | Src::Polygons => 0.0,
                        };
                        E::value(out, ty, v);
                    }
                    (PropKind::List(ct, it), Src::Polygons) => {
                        E::corners(out, ct, it, soup.polygon(r));
                    }
                    (
                        PropKind::List(ct, it),
                        Src::Extra(PropertyData::List {
                            offsets, values, ..
                        }),
                    ) => {
                        let items = &values[offsets[r] as usize..offsets[r + 1] as usize];
                        E::value(out, ct, items.len() as f64);
                        for &v in items {
                            E::value(out, it, v);
                        }
                    }
                    (PropKind::List(ct, _), _) => E::value(out, ct, 0.0),
                }
            }
            E::end_row(out);
            if out.len() >= 1 << 20 {
                w.write_all(out)?;
                out.clear();
            }
        }
    }
    Ok(())
}

pub(super) fn write(
    w: &mut dyn Write,
    soup: &PolygonSoup,
    opts: &WriteOptions,
) -> Result<(), Error> {
    let encoding = opts.encoding.unwrap_or(Encoding::BinaryLittleEndian);
    // `write_to` validated already; a direct caller may not have.
    soup.validate().map_err(|e| unsupported(e.to_string()))?;
    let elems = plan(soup)?;
    let a = &soup.attributes;
    let mut out: Vec<u8> = Vec::with_capacity(1 << 16);
    out.extend_from_slice(b"ply\nformat ");
    out.extend_from_slice(match encoding {
        Encoding::Ascii => b"ascii 1.0\n",
        Encoding::BinaryLittleEndian => b"binary_little_endian 1.0\n",
        Encoding::BinaryBigEndian => b"binary_big_endian 1.0\n",
    });
    for (keyword, lines) in [("comment", &a.comments), ("obj_info", &a.obj_info)] {
        for c in lines {
            if c.contains(['\n', '\r']) {
                return Err(unsupported(format!(
                    "a {keyword} holds a line break: `{c}`"
                )));
            }
            out.extend_from_slice(format!("{keyword} {c}\n").as_bytes());
        }
    }
    for e in &elems {
        out.extend_from_slice(format!("element {} {}\n", e.name, e.count).as_bytes());
        for p in &e.props {
            let line = match p.kind {
                PropKind::Scalar(t) => format!("property {} {}\n", type_name(t), p.name),
                PropKind::List(c, t) => format!(
                    "property list {} {} {}\n",
                    type_name(c),
                    type_name(t),
                    p.name
                ),
            };
            out.extend_from_slice(line.as_bytes());
        }
    }
    out.extend_from_slice(b"end_header\n");
    match encoding {
        Encoding::Ascii => body::<Ascii>(w, &mut out, soup, &elems)?,
        Encoding::BinaryLittleEndian => body::<Bin<false>>(w, &mut out, soup, &elems)?,
        Encoding::BinaryBigEndian => body::<Bin<true>>(w, &mut out, soup, &elems)?,
    }
    w.write_all(&out)?;
    Ok(())
}
