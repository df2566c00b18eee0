//! `egregium depth from-mesh` and `depth to-points`: a mesh seen and back-projected, the
//! JSON keys, and the errors of bad cameras, sizes, poses and images.

use crate::{TempDir, egregium, error_line};

const CAM: &str = "300,300,159.5,119.5";
const POSE: &str = "1,0,0,0,0,-1,0,0.3,0,0,-1,2.5,0,0,0,1";

fn spot() -> String {
    format!("{}/src/spot.obj", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn mesh_to_depth_to_points_and_a_mesh() {
    let t = TempDir::new("depth-round-trip");
    let mesh = spot();
    let mesh = mesh.as_str();
    let j = egregium(
        t.dir(),
        [
            "depth",
            "from-mesh",
            mesh,
            "--intrinsics",
            CAM,
            "--size",
            "320,240",
            "--pose",
            POSE,
            "-o",
            "d.png",
            "--json",
        ],
    )
    .success()
    .json();
    let mut keys: Vec<&str> = j.as_object().unwrap().keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        [
            "depth_max",
            "depth_min",
            "height",
            "input",
            "n_valid_pixels",
            "output",
            "width"
        ]
    );
    let n = j["n_valid_pixels"].as_u64().unwrap();
    assert!(n > 10_000, "{j}");
    let (lo, hi) = (
        j["depth_min"].as_f64().unwrap(),
        j["depth_max"].as_f64().unwrap(),
    );
    assert!(1.0 < lo && lo < hi && hi < 4.0, "{j}");
    let p = egregium(
        t.dir(),
        [
            "depth",
            "to-points",
            "d.png",
            "--intrinsics",
            CAM,
            "--normals",
            "-o",
            "p.ply",
            "--json",
        ],
    )
    .success()
    .json();
    assert_eq!(p["n_points"].as_u64(), Some(n));
    assert!(p["n_faces"].is_null());
    let m = egregium(
        t.dir(),
        [
            "depth",
            "to-points",
            "d.png",
            "--intrinsics",
            CAM,
            "--mesh",
            "-o",
            "m.obj",
            "--json",
        ],
    )
    .success()
    .json();
    assert_eq!(m["n_points"].as_u64(), Some(n));
    assert!(m["n_faces"].as_u64().unwrap() > n);
    // the OpenGL camera: the same picture from the pose in its axes (y and z negated)
    let gl_pose = "1,0,0,0,0,1,0,-0.3,0,0,1,-2.5,0,0,0,1";
    let g = egregium(
        t.dir(),
        [
            "depth",
            "from-mesh",
            mesh,
            "--intrinsics",
            CAM,
            "--size",
            "320,240",
            "--pose",
            gl_pose,
            "--convention",
            "opengl",
            "-o",
            "g.png",
            "--json",
        ],
    )
    .success()
    .json();
    assert_eq!(g["n_valid_pixels"], j["n_valid_pixels"]);
    assert_eq!(
        std::fs::read(t.path("g.png")).unwrap(),
        std::fs::read(t.path("d.png")).unwrap()
    );
}

#[test]
fn bad_cameras_sizes_poses_and_images_are_one_line_errors() {
    let t = TempDir::new("depth-errors");
    let mesh = spot();
    let mesh = mesh.as_str();
    let run = |args: &[&str]| error_line(egregium(t.dir(), args.iter().copied()));
    let e = run(&[
        "depth",
        "from-mesh",
        mesh,
        "--intrinsics",
        "0,300,1,1",
        "--size",
        "4,4",
        "-o",
        "d.png",
    ]);
    assert!(e.contains("focal length fx = 0"), "{e}");
    let e = run(&[
        "depth",
        "from-mesh",
        mesh,
        "--intrinsics",
        "300,300",
        "--size",
        "4,4",
        "-o",
        "d.png",
    ]);
    assert!(e.contains("--intrinsics \"300,300\""), "{e}");
    let e = run(&[
        "depth",
        "from-mesh",
        mesh,
        "--intrinsics",
        CAM,
        "--size",
        "100000,100000",
        "-o",
        "d.png",
    ]);
    assert!(e.contains("at most 67108864 pixels"), "{e}");
    let e = run(&[
        "depth",
        "from-mesh",
        mesh,
        "--intrinsics",
        CAM,
        "--size",
        "4.5,4",
        "-o",
        "d.png",
    ]);
    assert!(e.contains("whole numbers"), "{e}");
    let e = run(&[
        "depth",
        "from-mesh",
        mesh,
        "--intrinsics",
        CAM,
        "--size",
        "4,4",
        "--pose",
        "1,0,0,0,0,1,0,0,0,0,1,0,1,1,1,1",
        "-o",
        "d.png",
    ]);
    assert!(e.contains("last row 0 0 0 1"), "{e}");
    let e = run(&[
        "depth",
        "from-mesh",
        mesh,
        "--intrinsics",
        "3,3,1.5,1.5",
        "--size",
        "4,4",
        "--pose",
        POSE,
        "--scale",
        "1e9",
        "-o",
        "d.png",
    ]);
    assert!(e.contains("16-bit PNG holds"), "{e}");
    // an 8-bit RGB picture is not a depth image
    egregium(
        t.dir(),
        ["render", mesh, "-o", "pic.png", "--size", "32x24"],
    )
    .success();
    let e = run(&[
        "depth",
        "to-points",
        "pic.png",
        "--intrinsics",
        CAM,
        "-o",
        "p.ply",
    ]);
    assert!(
        e.contains("pic.png") && e.contains("16-bit grayscale"),
        "{e}"
    );
    t.write("bad.npy", b"\x93NUMPY\x01\x00garbage");
    let e = run(&[
        "depth",
        "to-points",
        "bad.npy",
        "--intrinsics",
        CAM,
        "-o",
        "p.ply",
    ]);
    assert!(e.contains("bad.npy"), "{e}");
    let e = run(&[
        "depth",
        "to-points",
        "missing.png",
        "--intrinsics",
        CAM,
        "-o",
        "p.ply",
    ]);
    assert!(e.contains("missing.png"), "{e}");
}
