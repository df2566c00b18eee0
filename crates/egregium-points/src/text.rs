//! The text formats: XYZ (and `.xyzn`, `.xyzrgb`), PTS, CSV. See [`crate::io`].

use std::fmt::Write as _;

use egregium_core::ScalarType;

use crate::cloud::{PointCloud, ScalarField};
use crate::error::{Error, Result};
use crate::io::{CloudFormat, CloudRead, format_name};

/// What one column holds.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Col {
    Pos(usize),
    Normal(usize),
    Color(usize),
    Field(usize),
}

fn is_comment(line: &str) -> bool {
    line.starts_with('#') || line.starts_with("//")
}

fn tokens(line: &str) -> impl Iterator<Item = &str> {
    line.split(|c: char| c.is_whitespace() || c == ',' || c == ';')
        .filter(|t| !t.is_empty())
}

fn parse_num(t: &str) -> Option<f64> {
    t.parse::<f64>().ok()
}

/// Reads a text cloud.
pub(crate) fn read_text(bytes: &[u8], format: CloudFormat) -> Result<CloudRead> {
    let fname = format_name(format);
    let err = |line: usize, reason: String| Error::Parse {
        path: None,
        format: fname,
        line,
        reason,
    };
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
            + 1;
        err(line, "not UTF-8 text".into())
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
    let mut warnings = Vec::new();
    // The header: names, a PTS count, or nothing.
    let mut names: Option<Vec<String>> = None;
    let mut declared: Option<(usize, u64)> = None;
    let mut first: Option<(usize, &str)> = None;
    let mut comment_names: Option<Vec<String>> = None;
    for (no, line) in lines.by_ref() {
        if line.is_empty() {
            continue;
        }
        let body = line
            .strip_prefix("//")
            .or_else(|| line.strip_prefix('#'))
            .map(str::trim);
        let toks: Vec<&str> = tokens(body.unwrap_or(line)).collect();
        let named = !toks.is_empty() && toks.iter().any(|t| parse_num(t).is_none());
        let lower = || {
            toks.iter()
                .map(|t| t.to_ascii_lowercase())
                .collect::<Vec<_>>()
        };
        if body.is_some() {
            // a comment; the last one of names is the header if it fits the first row
            if named {
                comment_names = Some(lower());
            }
            continue;
        }
        if named && names.is_none() && declared.is_none() {
            names = Some(lower());
            continue;
        }
        if format == CloudFormat::Pts
            && declared.is_none()
            && first.is_none()
            && names.is_none()
            && let [t] = toks.as_slice()
        {
            let count = t
                .parse::<u64>()
                .map_err(|_| err(no, format!("expected the point count, found {t:?}")))?;
            declared = Some((no, count));
            continue;
        }
        first = Some((no, line));
        break;
    }
    let Some((first_no, first_line)) = first else {
        return Err(err(
            1,
            "no point: the file holds no row of numbers".to_owned(),
        ));
    };
    let n_cols = tokens(first_line).count();
    if names.is_none() {
        names = comment_names.filter(|c| c.len() == n_cols);
    }
    let cols = columns(format, names.as_deref(), n_cols).map_err(|r| err(first_no, r))?;
    let n_fields = cols.iter().filter(|c| matches!(c, Col::Field(_))).count();
    let has_normals = cols.iter().any(|c| matches!(c, Col::Normal(_)));
    let n_color = cols.iter().filter(|c| matches!(c, Col::Color(_))).count();
    let mut positions: Vec<[f64; 3]> = Vec::new();
    let mut normals: Vec<[f64; 3]> = Vec::new();
    let mut colors: Vec<[f64; 4]> = Vec::new();
    let mut fields: Vec<Vec<f64>> = vec![Vec::new(); n_fields];
    let mut row = Vec::with_capacity(n_cols);
    let rest = std::iter::once((first_no, first_line)).chain(lines);
    for (no, line) in rest {
        if line.is_empty() || is_comment(line) {
            continue;
        }
        row.clear();
        for t in tokens(line) {
            if row.len() == n_cols {
                return Err(err(
                    no,
                    format!("more than the {n_cols} values of the first row"),
                ));
            }
            row.push(parse_num(t).ok_or_else(|| err(no, format!("{t:?} is not a number")))?);
        }
        if row.len() != n_cols {
            return Err(err(
                no,
                format!("{} values, but the first row has {n_cols}", row.len()),
            ));
        }
        let mut p = [0.0; 3];
        let mut nrm = [0.0; 3];
        let mut c = [0.0, 0.0, 0.0, 1.0];
        for (&col, &v) in cols.iter().zip(&row) {
            match col {
                Col::Pos(k) => p[k] = v,
                Col::Normal(k) => nrm[k] = v,
                Col::Color(k) => c[k] = v,
                Col::Field(k) => fields[k].push(v),
            }
        }
        positions.push(p);
        if has_normals {
            normals.push(nrm);
        }
        if n_color > 0 {
            colors.push(c);
        }
    }
    if let Some((no, count)) = declared
        && count != positions.len() as u64
    {
        warnings.push(format!(
            "line {no}: the file declares {count} points but holds {}",
            positions.len()
        ));
    }
    if n_color > 0 {
        let scale255 = format == CloudFormat::Pts
            || colors.iter().any(|c| c[..n_color].iter().any(|&v| v > 1.0));
        if scale255 {
            for c in &mut colors {
                for v in &mut c[..n_color] {
                    *v /= 255.0;
                }
            }
        }
    }
    let field_names = field_names(format, names.as_deref(), &cols);
    Ok(CloudRead {
        cloud: PointCloud {
            positions,
            normals: has_normals.then_some(normals),
            colors: (n_color > 0).then_some(colors),
            fields: field_names
                .into_iter()
                .zip(fields)
                .map(|(name, values)| ScalarField {
                    name,
                    ty: ScalarType::F64,
                    values,
                })
                .collect(),
        },
        format,
        n_faces_ignored: 0,
        n_elements_ignored: 0,
        warnings,
    })
}

/// What each column holds, from the names or the format.
fn columns(
    format: CloudFormat,
    names: Option<&[String]>,
    n_cols: usize,
) -> std::result::Result<Vec<Col>, String> {
    if let Some(names) = names {
        if names.len() != n_cols {
            return Err(format!(
                "{n_cols} values, but the header names {} columns",
                names.len()
            ));
        }
        let mut cols = Vec::with_capacity(n_cols);
        let mut n_fields = 0;
        for name in names {
            let col = match name.as_str() {
                "x" => Col::Pos(0),
                "y" => Col::Pos(1),
                "z" => Col::Pos(2),
                "nx" | "normal_x" => Col::Normal(0),
                "ny" | "normal_y" => Col::Normal(1),
                "nz" | "normal_z" => Col::Normal(2),
                "red" | "r" => Col::Color(0),
                "green" | "g" => Col::Color(1),
                "blue" | "b" => Col::Color(2),
                "alpha" | "a" => Col::Color(3),
                _ => {
                    n_fields += 1;
                    Col::Field(n_fields - 1)
                }
            };
            if col != Col::Field(n_fields.wrapping_sub(1)) && cols.contains(&col) {
                return Err(format!("column {name:?} is named twice"));
            }
            cols.push(col);
        }
        let has = |c: Col| cols.contains(&c);
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            if !has(Col::Pos(k)) {
                return Err(format!("the header names no column {axis:?}"));
            }
        }
        let group = |f: fn(usize) -> Col, n: usize| (0..n).filter(|&k| has(f(k))).count();
        if !matches!(group(Col::Normal, 3), 0 | 3) {
            return Err("the header names some of nx ny nz but not all three".into());
        }
        if !matches!(group(Col::Color, 3), 0 | 3) || (has(Col::Color(3)) && !has(Col::Color(0))) {
            return Err("the header names some of red green blue but not all three".into());
        }
        return Ok(cols);
    }
    let pos = [Col::Pos(0), Col::Pos(1), Col::Pos(2)];
    let fixed: Vec<Col> = match (format, n_cols) {
        (_, 0..=2) => return Err(format!("{n_cols} values; a point needs x y z")),
        (CloudFormat::Xyzn, 6) => [pos, [Col::Normal(0), Col::Normal(1), Col::Normal(2)]].concat(),
        (CloudFormat::Xyzn, _) => return Err(format!("{n_cols} values; .xyzn rows hold 6")),
        (CloudFormat::Xyzrgb, 6) => [pos, [Col::Color(0), Col::Color(1), Col::Color(2)]].concat(),
        (CloudFormat::Xyzrgb, _) => return Err(format!("{n_cols} values; .xyzrgb rows hold 6")),
        (CloudFormat::Pts, 3) => pos.to_vec(),
        (CloudFormat::Pts, 4) => [&pos[..], &[Col::Field(0)]].concat(),
        (CloudFormat::Pts, 6) => [pos, [Col::Color(0), Col::Color(1), Col::Color(2)]].concat(),
        (CloudFormat::Pts, 7) => [
            &pos[..],
            &[Col::Field(0), Col::Color(0), Col::Color(1), Col::Color(2)],
        ]
        .concat(),
        (CloudFormat::Pts, _) => {
            return Err(format!(
                "{n_cols} values; PTS rows hold x y z [intensity] [r g b]"
            ));
        }
        _ => {
            let mut v = pos.to_vec();
            v.extend((0..n_cols - 3).map(Col::Field));
            v
        }
    };
    Ok(fixed)
}

/// The names of the field columns, in order.
fn field_names(format: CloudFormat, names: Option<&[String]>, cols: &[Col]) -> Vec<String> {
    cols.iter()
        .enumerate()
        .filter(|(_, c)| matches!(c, Col::Field(_)))
        .map(|(i, _)| match names {
            Some(n) => n[i].clone(),
            None if format == CloudFormat::Pts => "intensity".to_owned(),
            None => format!("column_{}", i + 1),
        })
        .collect()
}

/// Shortest round-trip text of a float (`{}` of f64 is exact and shortest in Rust).
fn num(s: &mut String, v: f64) {
    let _ = write!(s, "{v}");
}

/// The text of a cloud in a text format.
pub(crate) fn write_text(cloud: &PointCloud, format: CloudFormat) -> Result<String> {
    let unsupported = |reason: String| Error::Unsupported { path: None, reason };
    let mut header: Vec<String> = vec!["x".into(), "y".into(), "z".into()];
    let mut getters: Vec<Getter<'_>> = (0..3)
        .map(|k| Box::new(move |i: usize| cloud.positions[i][k]) as Getter)
        .collect();
    let normals = push_normals;
    let colors = push_colors;
    let with_header = match format {
        CloudFormat::Xyzn => {
            if cloud.normals.is_none() {
                return Err(unsupported(
                    ".xyzn needs normals; the cloud has none".into(),
                ));
            }
            normals(cloud, &mut getters, &mut header);
            false
        }
        CloudFormat::Xyzrgb => {
            if cloud.colors.is_none() {
                return Err(unsupported(
                    ".xyzrgb needs colours; the cloud has none".into(),
                ));
            }
            colors(cloud, &mut getters, &mut header, 3, 1.0);
            false
        }
        CloudFormat::Pts => {
            if cloud.normals.is_some() || cloud.fields.iter().any(|f| f.name != "intensity") {
                return Err(unsupported(
                    "PTS holds x y z [intensity] [r g b] only; write PLY or CSV".into(),
                ));
            }
            if let Some(f) = cloud.field("intensity") {
                getters.push(Box::new(move |i| f.values[i]));
            }
            // PTS colours are 0–255 integers.
            if let Some(c) = &cloud.colors {
                for k in [0, 1, 2] {
                    let byte = move |i: usize| (c[i][k] * 255.0).round().clamp(0.0, 255.0);
                    getters.push(Box::new(byte));
                }
            }
            false
        }
        _ => {
            normals(cloud, &mut getters, &mut header);
            colors(cloud, &mut getters, &mut header, 4, 1.0);
            for f in &cloud.fields {
                let name = f.name.to_ascii_lowercase();
                if f.name.is_empty()
                    || f.name
                        .chars()
                        .any(|c| c.is_whitespace() || c == ',' || c == ';')
                    || parse_num(&f.name).is_some()
                    || header.contains(&name)
                    || ["r", "g", "b", "a", "normal_x", "normal_y", "normal_z"]
                        .contains(&name.as_str())
                {
                    return Err(unsupported(format!(
                        "the field name {:?} cannot be a text column name",
                        f.name
                    )));
                }
                header.push(f.name.clone());
                getters.push(Box::new(move |i| f.values[i]));
            }
            format == CloudFormat::Csv || header.len() > 3
        }
    };
    let sep = if format == CloudFormat::Csv { "," } else { " " };
    let mut s = String::with_capacity(cloud.len() * getters.len() * 12);
    if with_header {
        if format != CloudFormat::Csv {
            s.push_str("# ");
        }
        s.push_str(&header.join(sep));
        s.push('\n');
    }
    if format == CloudFormat::Pts {
        let _ = writeln!(s, "{}", cloud.len());
    }
    for i in 0..cloud.len() {
        for (j, g) in getters.iter().enumerate() {
            if j > 0 {
                s.push_str(sep);
            }
            num(&mut s, g(i));
        }
        s.push('\n');
    }
    Ok(s)
}

/// A column's value at point `i`.
type Getter<'a> = Box<dyn Fn(usize) -> f64 + 'a>;

fn push_normals<'a>(
    cloud: &'a PointCloud,
    getters: &mut Vec<Getter<'a>>,
    header: &mut Vec<String>,
) {
    if let Some(n) = &cloud.normals {
        for (k, name) in ["nx", "ny", "nz"].into_iter().enumerate() {
            header.push(name.into());
            getters.push(Box::new(move |i| n[i][k]));
        }
    }
}

fn push_colors<'a>(
    cloud: &'a PointCloud,
    getters: &mut Vec<Getter<'a>>,
    header: &mut Vec<String>,
    n: usize,
    s: f64,
) {
    if let Some(c) = &cloud.colors {
        for (k, name) in ["red", "green", "blue", "alpha"][..n].iter().enumerate() {
            header.push((*name).into());
            getters.push(Box::new(move |i| c[i][k] * s));
        }
    }
}
