//! PCD: Open3D's files in its three encodings (made by `bench/pcd_peers.py`), round trips
//! of every encoding, and headers that lie about their data.

use egregium_core::ScalarType;
use egregium_io::Encoding;
use egregium_points::{
    CloudFormat, CloudWriteOptions, PointCloud, ScalarField, read_cloud, read_cloud_bytes,
    write_cloud,
};

use crate::data;

#[test]
fn reads_open3d_ascii_binary_and_compressed() {
    let bytes = std::fs::read(data("open3d_pcd_reference.npy")).unwrap();
    let want = egregium_io::npy::read_npy(&bytes).unwrap();
    assert_eq!(want.shape, [500, 9]);
    for kind in ["ascii", "binary", "compressed"] {
        let r = read_cloud(data(&format!("open3d_{kind}.pcd"))).unwrap();
        assert_eq!(r.format, CloudFormat::Pcd);
        let c = r.cloud;
        assert_eq!(c.len(), 500, "{kind}");
        let (n, col) = (c.normals.as_ref().unwrap(), c.colors.as_ref().unwrap());
        for i in 0..500 {
            let w = &want.values[9 * i..9 * i + 9];
            assert_eq!(c.positions[i], [w[0], w[1], w[2]], "{kind} point {i}");
            for k in 0..3 {
                // Open3D stores its float64 normals as float32
                assert!((n[i][k] - w[3 + k]).abs() < 1e-7, "{kind} normal {i}");
                assert!((col[i][k] - w[6 + k]).abs() < 1e-12, "{kind} colour {i}");
            }
            assert_eq!(col[i][3], 1.0);
        }
        assert!(c.fields.is_empty(), "{kind}: {:?}", c.fields);
    }
}

fn sample_cloud(f64_positions: bool) -> PointCloud {
    let n = 300;
    let mut c = PointCloud::new(
        (0..n)
            .map(|i| {
                let t = i as f64 * 0.1;
                let p = [t.cos(), t.sin(), 0.01 * i as f64];
                if f64_positions {
                    p
                } else {
                    p.map(|x| f64::from(x as f32))
                }
            })
            .collect(),
    );
    c.normals = Some(
        (0..n)
            .map(|i| {
                if i % 2 == 0 {
                    [0.0, 0.0, 1.0]
                } else {
                    [0.6, 0.8, 0.0]
                }
            })
            .collect(),
    );
    c.colors = Some(
        (0..n)
            .map(|i| {
                [
                    (i % 256) as f64 / 255.0,
                    0.5f64.min(1.0) * 0.0 + 1.0,
                    0.0,
                    if f64_positions { 0.2 } else { 1.0 },
                ]
            })
            .collect(),
    );
    c.fields.push(ScalarField {
        name: "intensity".into(),
        ty: ScalarType::U16,
        values: (0..n).map(|i| (i * 7 % 65536) as f64).collect(),
    });
    c.fields.push(ScalarField {
        name: "curvature".into(),
        ty: ScalarType::F32,
        values: (0..n).map(|i| f64::from(i as f32 * 0.125)).collect(),
    });
    c.fields.push(ScalarField {
        name: "label".into(),
        ty: ScalarType::I8,
        values: (0..n).map(|i| (i % 200) as f64 - 100.0).collect(),
    });
    c
}

#[test]
fn every_encoding_round_trips() {
    let dir = std::env::temp_dir().join(format!("egregium-pcd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for f64_positions in [false, true] {
        let c = sample_cloud(f64_positions);
        for (name, opts) in [
            (
                "a.pcd",
                CloudWriteOptions {
                    encoding: Some(Encoding::Ascii),
                    ..Default::default()
                },
            ),
            ("b.pcd", CloudWriteOptions::default()),
            (
                "c.pcd",
                CloudWriteOptions {
                    pcd_compressed: true,
                    ..Default::default()
                },
            ),
        ] {
            let p = dir.join(name);
            write_cloud(&p, &c, &opts).unwrap();
            let back = read_cloud(&p).unwrap().cloud;
            assert_eq!(back.positions, c.positions, "{name}");
            assert_eq!(back.normals, c.normals, "{name}");
            let (a, b) = (back.colors.as_ref().unwrap(), c.colors.as_ref().unwrap());
            for (x, y) in a.iter().zip(b) {
                for k in 0..4 {
                    assert!((x[k] - y[k]).abs() <= 0.5 / 255.0, "{name}: {x:?} {y:?}");
                }
            }
            assert_eq!(back.fields, c.fields, "{name}");
        }
        // the compressed file is smaller than the binary one
        let (b, z) = (
            std::fs::metadata(dir.join("b.pcd")).unwrap().len(),
            std::fs::metadata(dir.join("c.pcd")).unwrap().len(),
        );
        assert!(z < b, "{z} vs {b}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

fn header(fields: &str, size: &str, ty: &str, count: &str, points: &str, data: &str) -> Vec<u8> {
    format!(
        "VERSION 0.7\nFIELDS {fields}\nSIZE {size}\nTYPE {ty}\nCOUNT {count}\nWIDTH {points}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA {data}\n"
    )
    .into_bytes()
}

#[test]
fn lying_headers_and_bad_data_are_errors() {
    let err = |b: &[u8]| {
        read_cloud_bytes(b, CloudFormat::Pcd)
            .unwrap_err()
            .to_string()
    };
    let mut ascii = header("x y z", "4 4 4", "F F F", "1 1 1", "2", "ascii");
    ascii.extend_from_slice(b"1 2 3\n4 5 6\n");
    assert_eq!(
        read_cloud_bytes(&ascii, CloudFormat::Pcd)
            .unwrap()
            .cloud
            .len(),
        2
    );
    let mut short = header("x y z", "4 4 4", "F F F", "1 1 1", "3", "ascii");
    short.extend_from_slice(b"1 2 3\n4 5 6\n");
    assert!(
        err(&short).contains("POINTS 3 but 2 rows"),
        "{}",
        err(&short)
    );
    let mut wide = header("x y z", "4 4 4", "F F F", "1 1 1", "1", "ascii");
    wide.extend_from_slice(b"1 2 3 4\n");
    assert!(err(&wide).contains("line 11"), "{}", err(&wide));
    let mut bad = header("x y z", "4 4 4", "F F F", "1 1 1", "1", "ascii");
    bad.extend_from_slice(b"1 two 3\n");
    assert!(err(&bad).contains("\"two\" is not a number"));
    // a billion binary points in 12 bytes: refused before allocating
    let mut huge = header("x y z", "4 4 4", "F F F", "1 1 1", "1000000000", "binary");
    huge.extend_from_slice(&[0; 12]);
    assert!(
        err(&huge).contains("need more than the 12 bytes"),
        "{}",
        err(&huge)
    );
    let mut comp = header(
        "x y z",
        "4 4 4",
        "F F F",
        "1 1 1",
        "1000000",
        "binary_compressed",
    );
    comp.extend_from_slice(&10u32.to_le_bytes());
    comp.extend_from_slice(&12_000_000u32.to_le_bytes());
    comp.extend_from_slice(&[0; 10]);
    assert!(err(&comp).contains("cannot make"), "{}", err(&comp));
    let no_xyz = header("a b c", "4 4 4", "F F F", "1 1 1", "0", "binary");
    assert!(err(&no_xyz).contains("x, y and z"));
    let mismatch = header("x y z", "4 4", "F F F", "1 1 1", "0", "binary");
    assert!(err(&mismatch).contains("3 FIELDS but 2 SIZE"));
    let badtype = header("x y z", "4 4 3", "F F F", "1 1 1", "0", "binary");
    assert!(err(&badtype).contains("does not define"));
    let lying = b"VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 5\nHEIGHT 2\nPOINTS 7\nDATA binary\n";
    assert!(err(lying).contains("POINTS 7 is not WIDTH 5 × HEIGHT 2"));
    assert!(err(b"VERSION 0.7\nFIELDS x y z\n").contains("before its DATA"));
    assert!(err(b"hello\n").contains("unknown header line"));
    let data = header("x y z", "4 4 4", "F F F", "1 1 1", "0", "lzma");
    assert!(err(&data).contains("not ascii, binary or binary_compressed"));
    // every prefix of a good file fails cleanly or reads
    let good = std::fs::read(data_path("open3d_compressed.pcd")).unwrap();
    for cut in (0..good.len()).step_by(97) {
        let _ = read_cloud_bytes(&good[..cut], CloudFormat::Pcd);
    }
}

fn data_path(name: &str) -> std::path::PathBuf {
    data(name)
}
