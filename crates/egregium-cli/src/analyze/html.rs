//! `report.html`: one self-contained page. Styles and the viewer's script are inlined
//! (`report.css`, `viewer.js`), pictures are `data:image/png;base64` URIs and the mesh is a
//! JSON block of base64 arrays, so the page needs no network and no other file.

use std::fmt::Write as _;

use anyhow::Result;
use serde_json::Value;

use super::encode::base64;
use super::pictures::Picture;
use super::viewer::ViewerMesh;
use super::{Analysis, normalization_section, symmetry_section};
use crate::input::Input;
use crate::report::{Section, diagnosis_sections};

const CSS: &str = include_str!("report.css");
const VIEWER_JS: &str = include_str!("viewer.js");

/// The whole page.
pub fn page(
    input: &Input,
    analysis: &Analysis,
    pictures: &[Picture],
    mesh: &ViewerMesh,
) -> Result<String> {
    let diagnosis = serde_json::to_value(&analysis.diagnosis)?;
    let diagnosis_tables = diagnosis_sections(&diagnosis);
    let mut h = String::with_capacity(1 << 16);
    let title = format!("egregium report: {}", input.name);
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{}</title>\n<style>\n{CSS}</style>\n</head>\n<body>\n<header><h1>{}</h1>\
         <p>egregium {} · <code>analyze</code> report</p></header>\n<main>\n",
        escape(&title),
        escape(&input.name),
        env!("CARGO_PKG_VERSION")
    );
    summary(&mut h, &diagnosis, &diagnosis_tables, analysis);
    viewer(&mut h, mesh);
    h.push_str("<section id=\"tables\">\n<h2>Analysis</h2>\n<div class=\"tables\">\n");
    table(&mut h, &input.section());
    for s in &diagnosis_tables {
        table(&mut h, s);
    }
    match &analysis.curvature {
        Some(c) => table(&mut h, &c.section()),
        None => table(
            &mut h,
            &Section::new("Curvature").line("curvature", "not computed (see above)"),
        ),
    }
    normalization(&mut h, analysis)?;
    match &analysis.symmetry {
        Some(sym) => table(&mut h, &symmetry_section(sym)),
        None => table(
            &mut h,
            &Section::new("Symmetry").line("symmetry planes", "not computed (see above)"),
        ),
    }
    h.push_str("</div>\n</section>\n");
    figures(&mut h, pictures);
    // `<` only occurs inside JSON strings, where \u003c means the same: no `</script>`.
    let data = serde_json::to_string(&mesh.data)?.replace('<', "\\u003c");
    let _ = write!(
        h,
        "</main>\n<script type=\"application/json\" id=\"mesh-data\">{data}</script>\n\
         <script>\n{VIEWER_JS}</script>\n</body>\n</html>\n"
    );
    Ok(h)
}

/// "What is wrong": the defects found (non-zero counts), openness, winding, and the steps
/// that failed; or a line saying none was found.
fn summary(h: &mut String, diagnosis: &Value, tables: &[Section], analysis: &Analysis) {
    let mut items: Vec<String> = tables
        .iter()
        .filter(|s| s.heading == "Defects")
        .flat_map(|s| s.lines.iter())
        .filter(|(_, v)| v != "0")
        .map(|(label, v)| format!("{v} {label}"))
        .collect();
    let count = |key: &str| diagnosis.get(key).and_then(Value::as_u64).unwrap_or(0);
    if count("n_unreferenced_vertices") > 0 {
        items.push(format!(
            "{} unreferenced (isolated) vertices: no value in the curvature fields",
            count("n_unreferenced_vertices")
        ));
    }
    if count("n_boundary_edges") > 0 {
        items.push(format!(
            "open surface: {} boundary edges in {} loops (red in the defect picture)",
            count("n_boundary_edges"),
            count("n_boundary_loops")
        ));
    }
    if diagnosis.get("is_winding_consistent") == Some(&Value::Bool(false)) {
        items.push("inconsistent winding (neighbouring faces disagree on orientation)".into());
    }
    h.push_str("<section id=\"summary\">\n<h2>What is wrong</h2>\n");
    if items.is_empty() {
        h.push_str("<p class=\"ok\">No defect found: a clean mesh.</p>\n");
    } else {
        h.push_str("<ul class=\"defects\">\n");
        for i in &items {
            let _ = writeln!(h, "<li>{}</li>", escape(i));
        }
        h.push_str("</ul>\n");
    }
    for f in &analysis.failures {
        let _ = writeln!(
            h,
            "<p class=\"failure\"><strong>{} failed:</strong> {}</p>",
            escape(f.step),
            escape(&f.message)
        );
    }
    h.push_str("</section>\n");
}

/// The viewer: canvas, field selector, colour bar, and the note when nothing is embedded.
fn viewer(h: &mut String, mesh: &ViewerMesh) {
    h.push_str(
        "<section id=\"viewer\">\n<h2>3D viewer</h2>\n<div class=\"controls\">\
         <label>Field <select id=\"field\"><option value=\"\">none (shaded)</option>",
    );
    for f in &mesh.info.fields {
        let _ = write!(
            h,
            "<option value=\"{}\">{}</option>",
            escape(f.key),
            escape(f.label)
        );
    }
    let _ = write!(
        h,
        "</select></label> <span id=\"legend\"></span></div>\n\
         <canvas id=\"view\" width=\"800\" height=\"560\"></canvas>\n\
         <p class=\"hint\">Drag to rotate, wheel to zoom, double-click to reset. {} vertices, \
         {} triangles{}.</p>\n",
        mesh.info.n_vertices,
        mesh.info.n_triangles,
        if mesh.info.n_triangles_skipped > 0 {
            format!(
                " ({} triangles with a bad corner left out)",
                mesh.info.n_triangles_skipped
            )
        } else {
            String::new()
        }
    );
    if let Some(note) = &mesh.info.note {
        let _ = writeln!(h, "<p class=\"note\">Viewer: {}.</p>", escape(note));
    }
    h.push_str("<p id=\"viewer-status\" class=\"note\" hidden></p>\n</section>\n");
}

/// The normalization: the 4×4 transform as a matrix, then its other members as lines.
fn normalization(h: &mut String, analysis: &Analysis) -> Result<()> {
    let Some(n) = &analysis.normalization else {
        table(
            h,
            &Section::new("Normalization").line("normalization", "not computed (see above)"),
        );
        return Ok(());
    };
    h.push_str("<table><caption>Normalization</caption>\n<tr><th>transform (4×4)</th><td>");
    h.push_str("<table class=\"matrix\">");
    for row in &n.transform {
        h.push_str("<tr>");
        for x in row {
            let _ = write!(h, "<td>{x:.6}</td>");
        }
        h.push_str("</tr>");
    }
    h.push_str("</table></td></tr>\n");
    for (label, value) in normalization_section(n)?.lines {
        if label != "transform" {
            row(h, &label, &value);
        }
    }
    h.push_str("</table>\n");
    Ok(())
}

/// A section as a table, its heading as the caption.
fn table(h: &mut String, s: &Section) {
    let _ = writeln!(h, "<table><caption>{}</caption>", escape(&s.heading));
    for (label, value) in &s.lines {
        row(h, label, value);
    }
    h.push_str("</table>\n");
}

fn row(h: &mut String, label: &str, value: &str) {
    let _ = writeln!(
        h,
        "<tr><th>{}</th><td>{}</td></tr>",
        escape(label),
        escape(value)
    );
}

/// The pictures as inline PNGs with their captions.
fn figures(h: &mut String, pictures: &[Picture]) {
    h.push_str("<section id=\"pictures\">\n<h2>Pictures</h2>\n<div class=\"figures\">\n");
    for p in pictures {
        let Ok(png) = &p.png else { continue };
        let _ = writeln!(
            h,
            "<figure><img alt=\"{}\" src=\"data:image/png;base64,{}\"><figcaption><strong>{}\
             </strong> ({}): {}</figcaption></figure>",
            escape(&p.title),
            base64(png),
            escape(&p.title),
            escape(&p.file),
            escape(&p.caption)
        );
    }
    h.push_str("</div>\n</section>\n");
}

/// Text made safe for HTML content and attribute values.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_is_escaped() {
        assert_eq!(
            escape("<a href=\"x\">&'</a>"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;"
        );
    }
}
