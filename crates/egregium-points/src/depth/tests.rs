use super::*;
use egregium_spatial::TriangleBvh;

fn cam() -> Intrinsics {
    Intrinsics::new(50.0, 40.0, 31.5, 23.5).unwrap()
}

fn tmp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("egregium-depth-{}-{name}", std::process::id()))
}

/// A square in z = `z` from −s to s, two triangles facing the camera.
fn plane(z: f64, s: f64) -> PolygonSoup {
    PolygonSoup::from_triangles(
        vec![[-s, -s, z], [s, -s, z], [s, s, z], [-s, s, z]],
        &[[0, 2, 1], [0, 3, 2]],
    )
}

/// A UV sphere of radius `r` around `c`.
fn sphere(c: [f64; 3], r: f64, n: usize) -> PolygonSoup {
    let mut p = vec![[c[0], c[1], c[2] + r], [c[0], c[1], c[2] - r]];
    for i in 1..n {
        let th = std::f64::consts::PI * i as f64 / n as f64;
        for j in 0..2 * n {
            let ph = std::f64::consts::PI * j as f64 / n as f64;
            p.push([
                c[0] + r * th.sin() * ph.cos(),
                c[1] + r * th.sin() * ph.sin(),
                c[2] + r * th.cos(),
            ]);
        }
    }
    let ring = |i: usize, j: usize| (2 + (i - 1) * 2 * n + j % (2 * n)) as u32;
    let mut t = Vec::new();
    for j in 0..2 * n {
        t.push([0, ring(1, j), ring(1, j + 1)]);
        t.push([1, ring(n - 1, j + 1), ring(n - 1, j)]);
        for i in 1..n - 1 {
            t.push([ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)]);
            t.push([ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)]);
        }
    }
    PolygonSoup::from_triangles(p, &t)
}

#[test]
fn bad_cameras_and_maps_are_errors() {
    assert!(Intrinsics::new(0.0, 1.0, 0.0, 0.0).is_err());
    assert!(Intrinsics::new(1.0, f64::NAN, 0.0, 0.0).is_err());
    assert!(Intrinsics::new(1.0, 1.0, f64::INFINITY, 0.0).is_err());
    assert!(DepthMap::new(0, 3, vec![]).is_err());
    assert!(DepthMap::new(1 << 14, 1 << 13, vec![]).is_err());
    assert!(DepthMap::new(2, 2, vec![1.0; 3]).is_err());
    let e = DepthMap::new(2, 2, vec![1.0, 1.0, -1.0, 1.0]).unwrap_err();
    assert!(e.to_string().contains("(u = 0, v = 1)"), "{e}");
    assert_eq!(
        DepthMap::new(2, 1, vec![0.0, f64::NAN]).unwrap().n_valid(),
        0
    );
}

#[test]
fn back_projection_is_the_pinhole_formula() {
    let c = cam();
    let d = DepthMap::new(3, 2, vec![1.0, 0.0, 2.0, f64::NAN, 4.0, 9.0]).unwrap();
    let o = back_project(&d, &c, &BackProjectOptions::default());
    assert_eq!(o.points[0], [(0.0 - 31.5) / 50.0, (0.0 - 23.5) / 40.0, 1.0]);
    assert_eq!(
        o.points[2],
        [(2.0 - 31.5) * 2.0 / 50.0, (0.0 - 23.5) * 2.0 / 40.0, 2.0]
    );
    assert!(o.points[1][0].is_nan() && o.points[3][0].is_nan());
    assert_eq!(o.n_valid(), 4);
    let t = back_project(
        &d,
        &c,
        &BackProjectOptions {
            truncate: Some(4.0),
            convention: Convention::OpenGl,
        },
    );
    assert_eq!(t.n_valid(), 3);
    let [x, y, z] = t.points[4];
    assert_eq!(
        [x, y, z],
        [
            (1.0 - 31.5) * 4.0 / 50.0,
            -((1.0 - 23.5) * 4.0 / 40.0),
            -4.0
        ]
    );
    let cloud = o.to_cloud(None);
    assert_eq!(cloud.len(), 4);
    assert_eq!(cloud.field("u").unwrap().values, [0.0, 2.0, 1.0, 2.0]);
    assert_eq!(cloud.field("v").unwrap().values, [0.0, 0.0, 1.0, 1.0]);
}

#[test]
fn png_npy_and_pfm_files() {
    let d = DepthMap::new(
        4,
        3,
        vec![
            0.0, 1.0, 1.5, 2.0, 0.25, 0.0, 3.0, 65.535, 0.001, 7.0, 8.0, 9.0,
        ],
    )
    .unwrap();
    let png = tmp("d.png");
    write_depth(&png, &d, 1000.0).unwrap();
    assert_eq!(read_depth(&png, 1000.0).unwrap(), d);
    // the scale divides what is stored
    let half = read_depth(&png, 2000.0).unwrap();
    assert_eq!(half.depth[3], 1.0);
    let e = write_depth(&png, &DepthMap::new(1, 1, vec![70.0]).unwrap(), 1000.0).unwrap_err();
    assert!(e.to_string().contains("65.535"), "{e}");
    let npy = tmp("d.npy");
    let mut f = d.clone();
    f.depth[5] = f64::NAN;
    write_depth(&npy, &f, 1.0).unwrap();
    let back = read_depth(&npy, 1.0).unwrap();
    assert!(back.depth[5].is_nan());
    for (a, b) in back.depth.iter().zip(&f.depth) {
        assert!(a.is_nan() && b.is_nan() || *a == f64::from(*b as f32));
    }
    // an 8-bit PNG is refused, naming what it is
    let rgb = egregium_render_free_png();
    let p8 = tmp("rgb.png");
    std::fs::write(&p8, rgb).unwrap();
    let e = read_depth(&p8, 1000.0).unwrap_err();
    assert!(
        e.to_string().contains("16-bit grayscale") && e.to_string().contains("Rgb"),
        "{e}"
    );
    // PFM: 2 × 2, little-endian, bottom row first
    let mut pfm = b"Pf\n2 2\n-1.0\n".to_vec();
    for v in [3.0f32, 4.0, 1.0, 2.0] {
        pfm.extend_from_slice(&v.to_le_bytes());
    }
    let pf = tmp("d.pfm");
    std::fs::write(&pf, &pfm).unwrap();
    assert_eq!(read_depth(&pf, 1.0).unwrap().depth, [1.0, 2.0, 3.0, 4.0]);
    std::fs::write(&pf, &pfm[..pfm.len() - 1]).unwrap();
    assert!(
        read_depth(&pf, 1.0)
            .unwrap_err()
            .to_string()
            .contains("need 16 bytes")
    );
    assert!(read_depth(tmp("d.jpg"), 1.0).is_err());
    for p in [png, npy, p8, pf] {
        let _ = std::fs::remove_file(p);
    }
}

/// A 2 × 1 8-bit RGB PNG.
fn egregium_render_free_png() -> Vec<u8> {
    let mut out = Vec::new();
    let mut enc = png::Encoder::new(&mut out, 2, 1);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()
        .unwrap()
        .write_image_data(&[0; 6])
        .unwrap();
    out
}

#[test]
fn a_plane_facing_the_camera_has_its_depth_everywhere() {
    let c = cam();
    let d = depth_from_mesh(&plane(2.0, 10.0), &c, 64, 48, None, Convention::OpenCv).unwrap();
    assert!(
        d.depth.iter().all(|z| (z - 2.0).abs() < 1e-14),
        "{:?}",
        &d.depth[..4]
    );
    let o = back_project(&d, &c, &BackProjectOptions::default());
    let n = o.normals(0.05);
    assert!(n.iter().all(|v| (v[2] + 1.0).abs() < 1e-12), "{:?}", n[0]);
    let mesh = o.triangulate(0.05);
    assert_eq!((mesh.n_vertices(), mesh.n_faces()), (64 * 48, 2 * 63 * 47));
    // every triangle faces the camera
    for f in 0..mesh.n_faces() {
        let t = &mesh.indices[3 * f..3 * f + 3];
        let [a, b, cc] = [0, 1, 2].map(|k| mesh.positions[t[k] as usize]);
        assert!(dot(cross(sub(b, a), sub(cc, a)), a) < 0.0);
    }
    // behind the camera: nothing
    let back = depth_from_mesh(&plane(-2.0, 10.0), &c, 8, 6, None, Convention::OpenCv).unwrap();
    assert_eq!(back.n_valid(), 0);
    // the same plane seen in OpenGL's axes sits at z = −2
    let gl = depth_from_mesh(&plane(-2.0, 10.0), &c, 8, 6, None, Convention::OpenGl).unwrap();
    assert!(gl.depth.iter().all(|z| (z - 2.0).abs() < 1e-14));
}

#[test]
fn depth_jumps_are_not_bridged() {
    let c = cam();
    let mut z = vec![1.0; 64 * 48];
    for (i, d) in z.iter_mut().enumerate() {
        if i % 64 >= 32 {
            *d = 3.0;
        }
    }
    let o = back_project(
        &DepthMap::new(64, 48, z).unwrap(),
        &c,
        &BackProjectOptions::default(),
    );
    let mesh = o.triangulate(0.05);
    assert_eq!(mesh.n_faces(), 2 * 62 * 47);
    let n = o.normals(0.05);
    assert!(n.iter().all(|v| (v[2] + 1.0).abs() < 1e-12));
}

#[test]
fn mesh_to_depth_to_points_lands_on_the_mesh() {
    let s = sphere([0.2, -0.1, 4.0], 1.0, 40);
    let c = Intrinsics::new(120.0, 120.0, 63.5, 47.5).unwrap();
    let pose = [
        [1.0, 0.0, 0.0, 0.1],
        [0.0, 0.0, -1.0, 4.0],
        [0.0, 1.0, 0.0, 0.3],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let d = depth_from_mesh(&s, &c, 128, 96, Some(&pose), Convention::OpenCv).unwrap();
    assert!(d.n_valid() > 1000, "{}", d.n_valid());
    let o = back_project(&d, &c, &BackProjectOptions::default());
    // the mesh in camera coordinates
    let moved: Vec<[f64; 3]> = s
        .positions
        .iter()
        .map(|p| {
            std::array::from_fn(|r| {
                pose[r][0] * p[0] + pose[r][1] * p[1] + pose[r][2] * p[2] + pose[r][3]
            })
        })
        .collect();
    let tris: Vec<[u32; 3]> = s.indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
    let bvh = TriangleBvh::new(&moved, &tris).unwrap();
    for p in o.points.iter().filter(|p| !p[0].is_nan()) {
        let cp = bvh.closest_point(*p).unwrap();
        assert!(cp.distance_squared.sqrt() < 1e-12, "{p:?}");
    }
    let bad = [[1.0; 4]; 4];
    assert!(depth_from_mesh(&s, &c, 4, 4, Some(&bad), Convention::OpenCv).is_err());
    assert!(depth_from_mesh(&PolygonSoup::new(), &c, 4, 4, None, Convention::OpenCv).is_err());
}
