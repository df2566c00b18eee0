use egregium_core::ScalarType;
use egregium_io::Encoding;
use egregium_points::{
    CloudFormat, CloudWriteOptions, Error, PointCloud, read_cloud, read_cloud_bytes, write_cloud,
};

fn sample_cloud() -> PointCloud {
    let mut c = PointCloud::new(vec![[0.1, 0.2, 0.3], [-1.5, 2.0, 1e-7], [3.0, 0.0, -4.25]]);
    c.normals = Some(vec![[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]);
    c.colors = Some(vec![
        [1.0, 0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 1.0],
        [0.0, 0.0, 1.0, 1.0],
    ]);
    c.set_field("intensity", vec![0.5, 0.25, 1.0]).unwrap();
    c
}

#[test]
fn ply_round_trips_every_attribute_in_both_encodings() {
    let dir = std::env::temp_dir().join(format!("egregium-points-io-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let c = sample_cloud();
    for enc in [None, Some(Encoding::Ascii)] {
        let path = dir.join("c.ply");
        write_cloud(
            &path,
            &c,
            &CloudWriteOptions {
                encoding: enc,
                ..Default::default()
            },
        )
        .unwrap();
        let back = read_cloud(&path).unwrap();
        assert_eq!(back.cloud, c, "{enc:?}");
        assert_eq!(back.n_faces_ignored, 0);
    }
    // CSV round-trips everything as named columns
    let path = dir.join("c.csv");
    write_cloud(&path, &c, &CloudWriteOptions::default()).unwrap();
    assert_eq!(read_cloud(&path).unwrap().cloud, c);
    // XYZ with attributes writes a `# names` header and reads it back
    let path = dir.join("c.xyz");
    write_cloud(&path, &c, &CloudWriteOptions::default()).unwrap();
    assert_eq!(read_cloud(&path).unwrap().cloud, c);
    // OBJ: positions, colours, normals
    let mut plain = c.clone();
    plain.fields.clear();
    let path = dir.join("c.obj");
    write_cloud(&path, &plain, &CloudWriteOptions::default()).unwrap();
    let back = read_cloud(&path).unwrap().cloud;
    assert_eq!(back.positions, plain.positions);
    assert_eq!(back.normals, plain.normals);
    // OBJ cannot hold a field: an error, not a silent drop
    let e = write_cloud(&path, &c, &CloudWriteOptions::default()).unwrap_err();
    assert!(e.to_string().contains("intensity"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn ply_fields_keep_their_types_and_faces_are_counted() {
    let ply = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
property float z\nproperty uchar label\nproperty double q\nelement face 1\n\
property list uchar int vertex_indices\nend_header\n0 0 0 7 0.5\n1 0 0 8 0.25\n0 1 0 9 2\n3 0 1 2\n";
    let r = read_cloud_bytes(ply, CloudFormat::Ply).unwrap();
    assert_eq!(r.cloud.len(), 3);
    assert_eq!(r.n_faces_ignored, 1);
    let label = r.cloud.field("label").unwrap();
    assert_eq!(
        (label.ty, label.values.clone()),
        (ScalarType::U8, vec![7.0, 8.0, 9.0])
    );
    assert_eq!(r.cloud.field("q").unwrap().values, [0.5, 0.25, 2.0]);
}

#[test]
fn bunny_ply_keeps_confidence_and_intensity() {
    let Some(dir) = egregium_testkit::shared_meshes() else {
        return;
    };
    let r = read_cloud(dir.join("bunny_ascii.ply")).unwrap();
    assert_eq!(r.cloud.len(), 35_947);
    assert_eq!(r.n_faces_ignored, 69_451);
    let names: Vec<&str> = r.cloud.fields.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["confidence", "intensity"]);
    assert_eq!(
        r.cloud.positions[0],
        [
            -0.0378297f32 as f64,
            0.12794f32 as f64,
            0.00447467f32 as f64
        ]
    );
}

#[test]
fn text_columns_named_and_positional() {
    let t = b"# scan\nx,y,z,Intensity,nx,ny,nz\n1,2,3,0.5,0,0,1\n4,5,6,0.7,0,1,0\n";
    let c = read_cloud_bytes(t, CloudFormat::Csv).unwrap().cloud;
    assert_eq!(c.positions, [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
    assert_eq!(c.normals.as_ref().unwrap()[1], [0.0, 1.0, 0.0]);
    assert_eq!(c.field("intensity").unwrap().values, [0.5, 0.7]);
    // positional: extra columns are kept as fields, nothing dropped
    let c = read_cloud_bytes(b"1 2 3 9 8\n4 5 6 7 6\n", CloudFormat::Xyz)
        .unwrap()
        .cloud;
    assert_eq!(c.fields.len(), 2);
    assert_eq!(c.field("column_5").unwrap().values, [8.0, 6.0]);
    // xyzn and xyzrgb (0–255 colours are scaled)
    let c = read_cloud_bytes(b"0 0 0 0 0 1\n", CloudFormat::Xyzn)
        .unwrap()
        .cloud;
    assert_eq!(c.normals.unwrap(), [[0.0, 0.0, 1.0]]);
    let c = read_cloud_bytes(b"0 0 0 255 0 51\n", CloudFormat::Xyzrgb)
        .unwrap()
        .cloud;
    assert_eq!(c.colors.unwrap(), [[1.0, 0.0, 0.2, 1.0]]);
    // PTS with a count line: intensity and 0–255 colours; a wrong count is a warning
    let r = read_cloud_bytes(
        b"3\n1 2 3 -100 255 0 0\n4 5 6 20 0 255 0\n",
        CloudFormat::Pts,
    )
    .unwrap();
    assert_eq!(r.cloud.len(), 2);
    assert_eq!(r.cloud.field("intensity").unwrap().values, [-100.0, 20.0]);
    assert_eq!(r.cloud.colors.as_ref().unwrap()[1], [0.0, 1.0, 0.0, 1.0]);
    assert!(r.warnings[0].contains("declares 3"), "{:?}", r.warnings);
}

#[test]
fn bad_text_names_the_file_and_line() {
    let dir = std::env::temp_dir().join(format!("egregium-points-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.xyz");
    std::fs::write(&path, "1 2 3\n4 5 6\n7 8\n").unwrap();
    let e = read_cloud(&path).unwrap_err().to_string();
    assert!(e.contains("bad.xyz") && e.contains("line 3"), "{e}");
    std::fs::write(&path, "1 2 3\n4 five 6\n").unwrap();
    let e = read_cloud(&path).unwrap_err().to_string();
    assert!(e.contains("line 2") && e.contains("five"), "{e}");
    std::fs::write(&path, "1 2 3 4\n4 5 6 7 8\n").unwrap();
    let e = read_cloud(&path).unwrap_err().to_string();
    assert!(e.contains("line 2"), "{e}");
    let e = read_cloud_bytes(b"a,b,c\n1,2,3\n", CloudFormat::Csv)
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 2") && e.contains("\"x\""), "{e}");
    let e = read_cloud_bytes(b"# nothing\n\n", CloudFormat::Xyz)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no point"), "{e}");
    assert!(matches!(
        read_cloud(dir.join("x.las")),
        Err(Error::UnknownFormat { .. })
    ));
    // a PTS count of 10¹⁸ reserves nothing: two rows are read, with a warning
    let r = read_cloud_bytes(b"1000000000000000000\n1 2 3\n", CloudFormat::Pts).unwrap();
    assert_eq!(r.cloud.len(), 1);
    // a PLY declaring 2³² vertices in a few bytes is refused before any allocation
    let ply = b"ply\nformat binary_little_endian 1.0\nelement vertex 4294967295\nproperty float x\nproperty float y\nproperty float z\nend_header\n\0\0\0\0";
    path.with_extension("ply");
    let ply_path = dir.join("huge.ply");
    std::fs::write(&ply_path, ply).unwrap();
    let e = read_cloud(&ply_path).unwrap_err().to_string();
    assert!(e.contains("huge.ply"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
