//! The human-readable report: aligned `label: value` lines under headings, written generically
//! over serialized reports (`serde_json::Value`), so that a field added to a library report
//! appears here without a change to the CLI. Known keys get a fixed order, heading and label;
//! unknown keys follow under "Other" with their key as label.

use std::io::{self, Write};

use serde_json::Value;

/// The sections of the diagnosis, in print order: heading, then (key, label) in order.
const DIAGNOSIS_SECTIONS: &[(&str, &[(&str, &str)])] = &[
    (
        "Counts",
        &[
            ("n_vertices", "vertices"),
            ("n_referenced_vertices", "referenced vertices"),
            ("n_unreferenced_vertices", "unreferenced vertices"),
            ("n_faces", "faces"),
            ("n_triangles", "triangles (fan)"),
            ("polygon_sides_histogram", "faces by number of sides"),
            ("n_edges", "edges"),
        ],
    ),
    (
        "Topology",
        &[
            ("n_components", "components"),
            ("n_boundary_edges", "boundary edges"),
            ("n_boundary_loops", "boundary loops"),
            ("boundary_loop_lengths", "boundary loop lengths"),
            ("n_boundary_components", "boundary components"),
            ("euler_characteristic", "Euler characteristic"),
            ("genus", "genus"),
            ("is_edge_manifold", "edge-manifold"),
            ("is_vertex_manifold", "vertex-manifold"),
            ("is_watertight", "watertight"),
            ("is_winding_consistent", "consistently wound"),
        ],
    ),
    (
        "Defects",
        &[
            ("n_nonmanifold_edges", "non-manifold edges"),
            ("n_nonmanifold_vertices", "non-manifold vertices"),
            ("n_faces_zero_area", "zero-area faces"),
            ("n_faces_repeated_index", "faces with a repeated index"),
            ("n_duplicate_faces", "duplicate faces"),
            ("n_duplicate_vertex_positions", "duplicate vertex positions"),
            ("n_nonfinite_vertices", "non-finite vertices"),
            ("n_faces_under_3_corners", "faces with under 3 corners"),
            ("n_faces_invalid", "invalid faces"),
        ],
    ),
    (
        "Geometry",
        &[
            ("surface_area", "surface area"),
            ("volume", "volume (signed)"),
            ("centroid_area_weighted", "centroid (area-weighted)"),
            ("bbox_min", "bounding box min"),
            ("bbox_max", "bounding box max"),
            ("bbox_diagonal", "bounding box diagonal"),
            ("mean_unique_edge_length", "mean edge length"),
        ],
    ),
];

/// Most list items shown on one line; the rest are counted.
const MAX_LIST_ITEMS: usize = 12;

/// A section of a report: a heading and its lines.
#[derive(Debug, Default)]
pub struct Section {
    /// The heading.
    pub heading: String,
    /// `(label, value)` lines, in order.
    pub lines: Vec<(String, String)>,
}

impl Section {
    /// An empty section.
    pub fn new(heading: impl Into<String>) -> Self {
        Self {
            heading: heading.into(),
            lines: Vec::new(),
        }
    }

    /// Adds a line.
    pub fn line(mut self, label: impl Into<String>, value: impl Into<String>) -> Self {
        self.lines.push((label.into(), value.into()));
        self
    }
}

/// Sections of the human report for a diagnosis, from its serialized form.
pub(crate) fn diagnosis_report(d: &egregium::core::Diagnosis) -> anyhow::Result<Vec<Section>> {
    Ok(diagnosis_sections(&serde_json::to_value(d)?))
}

/// Sections for a serialized diagnosis: the known keys in their fixed order, then any other
/// key under "Other". A non-object value yields one "Other" line.
pub fn diagnosis_sections(diagnosis: &Value) -> Vec<Section> {
    let Value::Object(map) = diagnosis else {
        return vec![Section::new("Other").line("diagnosis", format_value(diagnosis))];
    };
    let mut out = Vec::new();
    for (heading, keys) in DIAGNOSIS_SECTIONS {
        let mut s = Section::new(*heading);
        for (key, label) in *keys {
            if let Some(v) = map.get(*key) {
                s.lines.push(((*label).to_owned(), format_value(v)));
            }
        }
        if !s.lines.is_empty() {
            out.push(s);
        }
    }
    let mut other = Section::new("Other");
    for (key, v) in map {
        let known = DIAGNOSIS_SECTIONS
            .iter()
            .any(|(_, keys)| keys.iter().any(|(k, _)| k == key));
        if !known {
            other.lines.push((key.clone(), format_value(v)));
        }
    }
    if !other.lines.is_empty() {
        out.push(other);
    }
    out
}

/// Writes sections: each heading on its own line, then `  label: value` with the values
/// aligned across the whole report, a blank line between sections.
pub fn write_sections(w: &mut dyn Write, sections: &[Section]) -> io::Result<()> {
    let width = sections
        .iter()
        .flat_map(|s| s.lines.iter())
        .map(|(l, _)| l.chars().count())
        .max()
        .unwrap_or(0);
    for (i, s) in sections.iter().enumerate() {
        if i > 0 {
            writeln!(w)?;
        }
        writeln!(w, "{}", s.heading)?;
        for (label, value) in &s.lines {
            let pad = width - label.chars().count();
            writeln!(w, "  {label}:{:pad$} {value}", "")?;
        }
    }
    Ok(())
}

/// A value for humans: yes/no for booleans, "n/a" for null, numbers with at most 10
/// significant digits, lists in brackets (long ones cut, with their length; "none" when
/// empty), maps and lists of pairs as `key: value` pairs.
pub fn format_value(v: &Value) -> String {
    match v {
        Value::Null => "n/a".to_owned(),
        Value::Bool(b) => if *b { "yes" } else { "no" }.to_owned(),
        Value::Number(n) => {
            if n.is_i64() || n.is_u64() {
                n.to_string()
            } else {
                n.as_f64().map_or_else(|| n.to_string(), format_float)
            }
        }
        Value::String(s) => s.clone(),
        Value::Array(items) if items.is_empty() => "none".to_owned(),
        Value::Array(items) => {
            // A list of [key, value] pairs (e.g. a histogram as pairs) reads as a map.
            let pairs = items
                .iter()
                .all(|i| matches!(i, Value::Array(p) if p.len() == 2 && !p[0].is_array()));
            let shown: Vec<String> = items
                .iter()
                .take(MAX_LIST_ITEMS)
                .map(|i| match i {
                    Value::Array(p) if pairs => {
                        format!("{}: {}", format_value(&p[0]), format_value(&p[1]))
                    }
                    _ => format_value(i),
                })
                .collect();
            let more = if items.len() > MAX_LIST_ITEMS {
                format!(", … ({} in all)", items.len())
            } else {
                String::new()
            };
            if pairs {
                format!("{}{more}", shown.join(", "))
            } else {
                format!("[{}{more}]", shown.join(", "))
            }
        }
        Value::Object(map) => {
            if map.is_empty() {
                return "none".to_owned();
            }
            let shown: Vec<String> = map
                .iter()
                .take(MAX_LIST_ITEMS)
                .map(|(k, v)| format!("{k}: {}", format_value(v)))
                .collect();
            let more = if map.len() > MAX_LIST_ITEMS {
                format!(", … ({} in all)", map.len())
            } else {
                String::new()
            };
            format!("{}{more}", shown.join(", "))
        }
    }
}

/// A float with at most 10 significant digits, trailing zeros dropped; scientific notation
/// outside [1e-4, 1e10).
fn format_float(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let a = x.abs();
    if (1e-4..1e10).contains(&a) {
        let int_digits = a.log10().floor() as i32 + 1;
        let decimals = (10 - int_digits).clamp(0, 14) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            s
        }
    } else {
        let s = format!("{x:.9e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn floats_are_short_and_exact_enough() {
        assert_eq!(format_float(1.0), "1");
        assert_eq!(format_float(-0.5), "-0.5");
        assert_eq!(format_float(1.0 / 3.0), "0.3333333333");
        assert_eq!(format_float(12345.678901234), "12345.6789");
        assert_eq!(format_float(1.5e-7), "1.5e-7");
        assert_eq!(format_float(-2.0e12), "-2e12");
    }

    #[test]
    fn values_read_naturally() {
        assert_eq!(format_value(&json!(null)), "n/a");
        assert_eq!(format_value(&json!(true)), "yes");
        assert_eq!(format_value(&json!(7)), "7");
        assert_eq!(format_value(&json!([])), "none");
        assert_eq!(format_value(&json!([0.5, 1.0, -2.0])), "[0.5, 1, -2]");
        assert_eq!(format_value(&json!({"3": 10, "4": 2})), "3: 10, 4: 2");
        assert_eq!(format_value(&json!([[3, 10], [4, 2]])), "3: 10, 4: 2");
        let long: Vec<u32> = (0..20).collect();
        assert_eq!(
            format_value(&json!(long)),
            "[0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, … (20 in all)]"
        );
    }

    #[test]
    fn known_keys_are_grouped_in_order_and_unknown_ones_kept() {
        let d = json!({"volume": 1.0, "n_faces": 6, "n_vertices": 8, "shiny_new_key": 3});
        let s = diagnosis_sections(&d);
        let headings: Vec<&str> = s.iter().map(|s| s.heading.as_str()).collect();
        assert_eq!(headings, ["Counts", "Geometry", "Other"]);
        assert_eq!(s[0].lines[0], ("vertices".into(), "8".into()));
        assert_eq!(s[0].lines[1], ("faces".into(), "6".into()));
        assert_eq!(s[2].lines[0], ("shiny_new_key".into(), "3".into()));
    }

    #[test]
    fn values_are_aligned() {
        let s = [
            Section::new("A").line("x", "1").line("longer", "2"),
            Section::new("B").line("mid", "3"),
        ];
        let mut out = Vec::new();
        write_sections(&mut out, &s).unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "A\n  x:      1\n  longer: 2\n\nB\n  mid:    3\n"
        );
    }
}
