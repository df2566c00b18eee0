//! The data of the page's WebGL viewer: the mesh and its scalar fields, quantised and
//! inlined as base64 of little-endian arrays.
//!
//! - positions: `uint16` ×3 per vertex, in a cube over the bounding box of the drawn
//!   vertices (world = `origin + q · scale`; error at most half a step, 1/131070 of the
//!   largest extent: invisible on screen, and a third of float32's size);
//! - triangles: `uint32` ×3, the fan triangulation from each polygon's first corner,
//!   without the triangles with an out-of-range index or a non-finite corner;
//! - each field: `uint16` per vertex, the value's position `t` in the colour-map range
//!   stored over [−0.5, 1.5] (so that interpolation before clamping matches the renderer),
//!   65535 for no value (drawn grey, as the renderer does), with the map's 256-colour table
//!   from egregium-render.
//!
//! Very large meshes: above `max_triangles` (default [`MAX_VIEWER_TRIANGLES`]) no mesh is
//! embedded and the page says so; the pictures still show the whole mesh. At the default
//! cap the page carries at most about 2 M × 12 B of triangles plus the vertices, about
//! 36 MB of base64, which Chromium opens in a few seconds.

use egregium::core::PolygonSoup;
use egregium_geom::SoupCurvatures;
use egregium_render::{ColorMap, ScalarField};
use serde::Serialize;

use super::encode::{base64, u16_le, u32_le};

/// Most triangles the viewer embeds by default (igea_loop1's 1.07 M fit).
pub const MAX_VIEWER_TRIANGLES: usize = 2_000_000;

/// The quantised value of a vertex without one.
const NO_VALUE: u16 = u16::MAX;

/// A per-vertex scalar field the report shows.
pub struct Field {
    /// Key in the report (`gaussian`, `mean`, …).
    pub key: &'static str,
    /// Label for people.
    pub label: &'static str,
    /// One value per input vertex (NaN where undefined).
    pub values: Vec<f64>,
    /// The colour map, resolved.
    pub map: ColorMap,
    /// The range the map spans, as egregium-render chooses it; `None` when no value is
    /// finite.
    pub range: Option<(f64, f64)>,
}

/// The fields of a mesh: the curvatures (Gaussian, mean, principal k1 and k2, angle defect,
/// Voronoi area) when they could be computed (signed ones with the diverging map), nothing
/// otherwise.
pub fn fields(soup: &PolygonSoup, curvatures: Option<&SoupCurvatures>) -> Vec<Field> {
    let Some(sc) = curvatures else {
        return Vec::new();
    };
    let c = &sc.curvatures;
    let n = soup.n_vertices();
    let field = |key, label, values: &Vec<f64>, map| {
        let (map, range) = ScalarField::new(values.clone()).resolve(map, n);
        Field {
            key,
            label,
            values: values.clone(),
            map,
            range,
        }
    };
    vec![
        field(
            "gaussian",
            "Gaussian curvature",
            &c.gaussian,
            ColorMap::Diverging,
        ),
        field("mean", "mean curvature", &c.mean, ColorMap::Diverging),
        field(
            "k1",
            "principal curvature k1",
            &sc.principal.k1,
            ColorMap::Diverging,
        ),
        field(
            "k2",
            "principal curvature k2",
            &sc.principal.k2,
            ColorMap::Diverging,
        ),
        field(
            "angle_defect",
            "angle defect",
            &c.angle_defect,
            ColorMap::Diverging,
        ),
        field("area", "mixed Voronoi area", &c.area, ColorMap::Viridis),
    ]
}

/// The name of a resolved map in the report.
pub fn map_name(map: ColorMap) -> &'static str {
    if map == ColorMap::Diverging {
        "diverging"
    } else {
        "viridis"
    }
}

/// What `report.json` says about the viewer.
#[derive(Debug, Serialize)]
pub struct ViewerInfo {
    /// Whether the mesh is embedded in the page.
    pub embedded: bool,
    /// Vertices embedded (all of the file's, when embedded).
    pub n_vertices: usize,
    /// Triangles embedded.
    pub n_triangles: usize,
    /// Fan triangles left out (an out-of-range index or a non-finite corner).
    pub n_triangles_skipped: usize,
    /// The fields the selector offers besides "none".
    pub fields: Vec<FieldInfo>,
    /// Why the mesh is not embedded, when it is not.
    pub note: Option<String>,
}

/// A field of the viewer, in `report.json`.
#[derive(Debug, Serialize)]
pub struct FieldInfo {
    /// Its key.
    pub key: &'static str,
    /// Its label.
    pub label: &'static str,
    /// `diverging` or `viridis`.
    pub colormap: &'static str,
    /// The range the map spans (`null` when no value is finite).
    pub range: Option<(f64, f64)>,
}

/// The viewer's data, ready to inline.
pub struct ViewerMesh {
    /// What the report says about it.
    pub info: ViewerInfo,
    /// The JSON object the script reads (`null` when nothing is embedded).
    pub data: serde_json::Value,
}

impl ViewerMesh {
    /// Quantises the mesh and its fields, or embeds nothing when it has over
    /// `max_triangles` drawable triangles.
    pub fn new(soup: &PolygonSoup, fields: &[Field], max_triangles: usize) -> Self {
        let (fan, _) = soup.fan_triangles();
        let p = &soup.positions;
        let ok = |v: u32| {
            p.get(v as usize)
                .is_some_and(|q| q.iter().all(|x| x.is_finite()))
        };
        let tris: Vec<[u32; 3]> = fan
            .iter()
            .copied()
            .filter(|t| t.iter().all(|&v| ok(v)))
            .collect();
        let field_info = fields
            .iter()
            .map(|f| FieldInfo {
                key: f.key,
                label: f.label,
                colormap: map_name(f.map),
                range: f.range,
            })
            .collect();
        let mut info = ViewerInfo {
            embedded: false,
            n_vertices: 0,
            n_triangles: 0,
            n_triangles_skipped: fan.len() - tris.len(),
            fields: field_info,
            note: None,
        };
        if tris.len() > max_triangles {
            info.note = Some(format!(
                "the mesh has {} triangles, over the viewer's cap of {max_triangles} \
                 (--viewer-max-triangles): it is not embedded, so that the page stays small \
                 enough to open; the pictures show the whole mesh",
                tris.len()
            ));
            return Self {
                info,
                data: serde_json::Value::Null,
            };
        }
        if tris.is_empty() {
            info.note = Some("nothing to show: no triangle with finite corners".to_owned());
            return Self {
                info,
                data: serde_json::Value::Null,
            };
        }
        info.embedded = true;
        info.n_vertices = p.len();
        info.n_triangles = tris.len();
        let (origin, scale, q) = quantise_positions(p, &tris);
        let flat: Vec<u32> = tris.iter().flatten().copied().collect();
        let data = serde_json::json!({
            "origin": origin,
            "scale": scale,
            "positions": base64(&u16_le(&q)),
            "triangles": base64(&u32_le(&flat)),
            "fields": fields.iter().map(field_data).collect::<Vec<_>>(),
        });
        Self { info, data }
    }
}

/// Positions as `uint16` in a cube over the bounding box of the triangles' corners:
/// `(origin, scale, q)` with `p ≈ origin + q · scale`. Vertices no triangle uses get 0.
fn quantise_positions(p: &[[f64; 3]], tris: &[[u32; 3]]) -> ([f64; 3], f64, Vec<u16>) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for &v in tris.iter().flatten() {
        let q = p[v as usize];
        for k in 0..3 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    if tris.is_empty() {
        return ([0.0; 3], 1.0, vec![0; 3 * p.len()]);
    }
    let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    let step = if extent > 0.0 && extent.is_finite() {
        extent / f64::from(u16::MAX)
    } else {
        1.0
    };
    let mut used = vec![false; p.len()];
    for &v in tris.iter().flatten() {
        used[v as usize] = true;
    }
    let q = p
        .iter()
        .zip(&used)
        .flat_map(|(x, &u)| {
            (0..3).map(move |k| {
                if u {
                    ((x[k] - lo[k]) / step).round().clamp(0.0, 65535.0) as u16
                } else {
                    0
                }
            })
        })
        .collect();
    (lo, step, q)
}

/// One field for the script: key, label, map, range, colour table and quantised values.
fn field_data(f: &Field) -> serde_json::Value {
    let lut: Vec<u8> = f.map.table().into_iter().flatten().collect();
    serde_json::json!({
        "key": f.key,
        "label": f.label,
        "colormap": map_name(f.map),
        "range": f.range,
        "lut": base64(&lut),
        "values": base64(&u16_le(&quantise_values(&f.values, f.range))),
    })
}

/// Each value's position `t` in `range` (0.5 for a range of zero width), stored as
/// `round((t + 0.5) / 2 · 65534)` (t clamped to [−0.5, 1.5]); [`NO_VALUE`] for NaN.
fn quantise_values(values: &[f64], range: Option<(f64, f64)>) -> Vec<u16> {
    values
        .iter()
        .map(|&v| match range {
            Some((a, b)) if v.is_finite() => {
                let t = if b > a { (v - a) / (b - a) } else { 0.5 };
                (((t + 0.5) / 2.0).clamp(0.0, 1.0) * 65534.0).round() as u16
            }
            _ => NO_VALUE,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_map_to_their_place_in_the_range() {
        let q = quantise_values(&[0.0, 1.0, 2.0, f64::NAN, -10.0, 10.0], Some((0.0, 2.0)));
        // t = 0, 0.5, 1 → (t + 0.5)/2 = 0.25, 0.5, 0.75 of 65534.
        assert_eq!(&q[..3], &[16384, 32767, 49151]);
        assert_eq!(q[3], NO_VALUE);
        // Far outside the range: clamped to t = −0.5 and 1.5, still distinct from NO_VALUE.
        assert_eq!(&q[4..], &[0, 65534]);
        assert_eq!(quantise_values(&[3.0], Some((3.0, 3.0))), [32767]);
        assert_eq!(quantise_values(&[3.0], None), [NO_VALUE]);
    }

    #[test]
    fn positions_round_trip_within_half_a_step() {
        let p = vec![
            [1.0, -2.0, 0.5],
            [4.0, 1.0, 0.5],
            [1.0, 1.0, 2.0],
            [f64::NAN, 0.0, 0.0],
        ];
        let (o, s, q) = quantise_positions(&p, &[[0, 1, 2]]);
        assert_eq!(o, [1.0, -2.0, 0.5]);
        // The largest extent (3, in x and y) spans the whole uint16 range.
        assert!((s - 3.0 / 65535.0).abs() < 1e-15);
        for (v, x) in p.iter().take(3).enumerate() {
            for k in 0..3 {
                let back = o[k] + f64::from(q[3 * v + k]) * s;
                assert!((back - x[k]).abs() <= 0.5 * s + 1e-12, "{v} {k}");
            }
        }
        assert_eq!(&q[9..], &[0, 0, 0], "an unused vertex gets 0");
    }

    #[test]
    fn triangles_with_bad_corners_are_left_out_and_the_cap_holds() {
        let mut soup = PolygonSoup::from_triangles(
            vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [f64::NAN; 3]],
            &[[0, 1, 2], [0, 1, 3]],
        );
        soup.push_polygon(&[0, 2, 1, 9]);
        let m = ViewerMesh::new(&soup, &[], 10);
        assert!(m.info.embedded);
        // The quad fans into (0,2,1), kept, and (0,1,9), out of range.
        assert_eq!((m.info.n_triangles, m.info.n_triangles_skipped), (2, 2));
        let capped = ViewerMesh::new(&soup, &[], 1);
        assert!(!capped.info.embedded && capped.data.is_null());
        assert!(capped.info.note.unwrap().contains("cap of 1"));
    }
}
