//! `egregium convert`.

use crate::{CUBE_OBJ, TETRA_OBJ, TempDir, egregium};

fn read(t: &TempDir, name: &str) -> Vec<u8> {
    std::fs::read(t.path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn obj_ply_obj_round_trip_is_exact() {
    let t = TempDir::new("convert-obj-ply");
    t.write("cube.obj", CUBE_OBJ);
    // The reference: the same soup written back as OBJ directly.
    egregium(t.dir(), ["convert", "cube.obj", "direct.obj"]).success();
    for (flag, header) in [
        ("--binary", "format binary_little_endian 1.0"),
        ("--ascii", "format ascii 1.0"),
    ] {
        let r = egregium(t.dir(), ["convert", "cube.obj", "cube.ply", flag]).success();
        assert!(
            r.stderr.is_empty(),
            "PLY holds everything the cube has: {r:#?}"
        );
        assert!(r.stdout.contains(": 8 vertices, 6 faces"), "{r:#?}");
        let ply = read(&t, "cube.ply");
        let text = String::from_utf8_lossy(&ply);
        assert!(text.starts_with("ply"), "{flag}: {text}");
        assert!(text.contains(header), "{flag}: no {header:?} in the header");
        egregium(t.dir(), ["convert", "cube.ply", "back.obj"]).success();
        assert_eq!(
            String::from_utf8_lossy(&read(&t, "back.obj")),
            String::from_utf8_lossy(&read(&t, "direct.obj")),
            "{flag}: OBJ -> PLY -> OBJ changed the mesh"
        );
        let a = egregium(t.dir(), ["info", "cube.obj", "--json"])
            .success()
            .json();
        let b = egregium(t.dir(), ["info", "back.obj", "--json"])
            .success()
            .json();
        assert_eq!(a, b, "{flag}: diagnosis changed");
    }
}

#[test]
fn obj_off_obj_round_trip_is_exact() {
    let t = TempDir::new("convert-obj-off");
    t.write("cube.obj", CUBE_OBJ);
    egregium(t.dir(), ["convert", "cube.obj", "direct.obj"]).success();
    egregium(t.dir(), ["convert", "cube.obj", "cube.off"]).success();
    let off = String::from_utf8(read(&t, "cube.off")).expect("OFF is text");
    assert!(off.lines().any(|l| l == "OFF"), "{off}");
    egregium(t.dir(), ["convert", "cube.off", "back.obj"]).success();
    assert_eq!(read(&t, "back.obj"), read(&t, "direct.obj"));
}

#[test]
fn stl_round_trip_welds_back_to_the_same_mesh() {
    let t = TempDir::new("convert-stl");
    t.write("tetra.obj", TETRA_OBJ);
    egregium(t.dir(), ["convert", "tetra.obj", "direct.obj"]).success();
    for flag in ["--binary", "--ascii"] {
        egregium(t.dir(), ["convert", "tetra.obj", "tetra.stl", flag]).success();
        let stl = read(&t, "tetra.stl");
        if flag == "--binary" {
            // 80-byte header, u32 count, 50 bytes per facet.
            assert_eq!(stl.len(), 84 + 4 * 50, "binary STL size");
        } else {
            assert!(stl.starts_with(b"solid"), "ASCII STL starts with `solid`");
        }
        let d = egregium(t.dir(), ["info", "tetra.stl", "--json"])
            .success()
            .json();
        assert_eq!(d["n_vertices"], 4, "{flag}: welded by exact equality");
        assert_eq!(d["n_faces"], 4);
        assert_eq!(d["is_watertight"], true);
        egregium(t.dir(), ["convert", "tetra.stl", "back.obj"]).success();
        assert_eq!(
            read(&t, "back.obj"),
            read(&t, "direct.obj"),
            "{flag}: vertices numbered by first appearance give the file order back"
        );
    }
}

#[test]
fn from_and_to_override_the_extensions() {
    let t = TempDir::new("convert-override");
    t.write("cube.txt", CUBE_OBJ);
    egregium(
        t.dir(),
        [
            "convert", "cube.txt", "cube.dat", "--from", "obj", "--to", "ply",
        ],
    )
    .success();
    assert!(read(&t, "cube.dat").starts_with(b"ply"));
    let d = egregium(t.dir(), ["info", "cube.dat", "--format", "ply", "--json"])
        .success()
        .json();
    assert_eq!(d["n_faces"], 6);
}

#[test]
fn unwritable_output_is_one_error_line_naming_it() {
    let t = TempDir::new("convert-unwritable");
    t.write("cube.obj", CUBE_OBJ);
    let r = egregium(t.dir(), ["convert", "cube.obj", "no/such/dir/out.ply"]).failure();
    let lines = r.stderr_lines();
    assert_eq!(lines.len(), 1, "{r:#?}");
    assert!(
        lines[0].starts_with("egregium: no/such/dir/out.ply: "),
        "{r:#?}"
    );
}

#[test]
fn binary_text_only_formats_is_one_error_line() {
    let t = TempDir::new("convert-binary-off");
    t.write("cube.obj", CUBE_OBJ);
    for out in ["cube.off", "cube2.obj"] {
        let r = egregium(t.dir(), ["convert", "cube.obj", out, "--binary"]).failure();
        let lines = r.stderr_lines();
        assert_eq!(lines.len(), 1, "{r:#?}");
        assert!(
            lines[0].starts_with(&format!("egregium: {out}: ")),
            "{r:#?}"
        );
    }
}

#[test]
fn what_the_target_cannot_hold_is_a_warning_naming_it() {
    let t = TempDir::new("convert-dropped");
    t.write(
        "cube.obj",
        CUBE_OBJ.replace("f 1 4 3 2", "g box\nf 1 4 3 2"),
    );
    let r = egregium(t.dir(), ["convert", "cube.obj", "cube.ply"]).success();
    let lines = r.stderr_lines();
    assert_eq!(lines.len(), 1, "{r:#?}");
    assert!(
        lines[0].starts_with("egregium: warning: cube.ply: PLY cannot hold ")
            && lines[0].contains("group"),
        "{r:#?}"
    );
}
