//! What a writer cannot store: the CLI reports it, so that converting never loses data
//! silently.

use egregium_core::PolygonSoup;

use crate::Format;

/// The parts of `soup` that writing it as `format` leaves out, in words, one entry per kind
/// of data (empty when the format holds everything the soup has).
///
/// Per format: OBJ has no face colours, PLY `obj_info` lines or extra PLY properties and
/// elements; PLY has no per-corner attributes, `w` weights, groups, material libraries or
/// subdivision tags; OFF has neither of those; STL holds only the triangles' positions (polygons are
/// fan-triangulated, unreferenced vertices and every attribute are dropped, and binary STL
/// rounds positions to `f32`).
pub fn dropped_by(format: Format, soup: &PolygonSoup) -> Vec<String> {
    let a = &soup.attributes;
    let mut out = Vec::new();
    let mut note = |present: bool, what: &str| {
        if present {
            out.push(format!("{format} cannot hold {what}; not written"));
        }
    };
    let stl = format == Format::Stl;
    let ply = format == Format::Ply;
    let obj = format == Format::Obj;
    let extras =
        !a.extra_vertex.is_empty() || !a.extra_face.is_empty() || !a.extra_elements.is_empty();
    note(!ply && extras, "extra PLY properties or elements");
    note(!ply && !a.obj_info.is_empty(), "PLY obj_info lines");
    note(
        !obj && a.corner_texcoords.is_some(),
        "per-corner texture coordinates",
    );
    note(!obj && a.corner_normals.is_some(), "per-corner normals");
    note(
        !obj && a.vertex_weights.is_some(),
        "vertex weights (OBJ `w`)",
    );
    let labels = a.face_objects.is_some() || a.face_groups.is_some() || a.face_materials.is_some();
    // STL keeps object names as separate solids; groups and materials it cannot.
    let stl_labels = a.face_groups.is_some() || a.face_materials.is_some();
    note(!obj && !stl && labels, "face groups, objects or materials");
    note(stl && stl_labels, "face groups or materials");
    note(
        !obj && !a.material_libraries.is_empty(),
        "material libraries",
    );
    let tags = a.subdivision_tags.len();
    note(
        !obj && tags > 0,
        &format!("{tags} subdivision tags (OBJ `t`)"),
    );
    note(obj && a.face_colors.is_some(), "face colours");
    if stl {
        note(stl && a.face_colors.is_some(), "face colours");
        note(a.vertex_normals.is_some(), "vertex normals");
        note(a.vertex_colors.is_some(), "vertex colours");
        note(a.vertex_texcoords.is_some(), "vertex texture coordinates");
        note(
            !soup.is_triangle_mesh(),
            "polygons (fan-triangulated from their first corner)",
        );
        let mut used = vec![false; soup.n_vertices()];
        for &v in &soup.indices {
            used[v as usize] = true;
        }
        let unused = used.iter().filter(|u| !**u).count();
        note(unused > 0, &format!("{unused} unreferenced vertices"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_name_what_they_drop() {
        let mut s = PolygonSoup::from_polygons(vec![[0.0; 3]; 5], &[vec![0u32, 1, 2, 3]]);
        assert!(dropped_by(Format::Ply, &s).is_empty());
        assert!(dropped_by(Format::Obj, &s).is_empty());
        let stl = dropped_by(Format::Stl, &s);
        assert_eq!(stl.len(), 2, "{stl:?}");
        assert!(stl[0].contains("polygons") && stl[1].contains("1 unreferenced"));
        s.attributes.face_colors = Some(vec![[1.0; 4]]);
        assert_eq!(
            dropped_by(Format::Obj, &s),
            ["OBJ cannot hold face colours; not written"]
        );
        assert!(dropped_by(Format::Off, &s).is_empty());
        s.attributes
            .subdivision_tags
            .push("crease", &[0, 1], &[2.0], &[]);
        s.attributes
            .subdivision_tags
            .push("corner", &[2], &[1.0], &[]);
        for f in [Format::Ply, Format::Off, Format::Stl] {
            let d = dropped_by(f, &s);
            assert!(
                d.contains(&format!(
                    "{f} cannot hold 2 subdivision tags (OBJ `t`); not written"
                )),
                "{f}: {d:?}"
            );
        }
        assert!(
            dropped_by(Format::Obj, &s)
                .iter()
                .all(|d| !d.contains("subdivision"))
        );
    }
}
