//! `egregium analyze`, with and without a file.

use std::io::Read;
use std::process::{Command, Stdio};

use crate::{CUBE_OBJ, TempDir, assert_diagnosis_keys, egregium};

/// Vertices of the embedded default mesh, counted from its source.
fn spot_vertices() -> usize {
    let src = include_str!("../../src/spot.obj");
    src.lines().filter(|l| l.starts_with("v ")).count()
}

#[test]
fn with_no_file_it_analyses_the_embedded_mesh() {
    let t = TempDir::new("analyze-default");
    let r = egregium(t.dir(), ["analyze"]).success();
    let lines = r.stderr_lines();
    assert_eq!(lines.len(), 1, "one line on stderr: {r:#?}");
    assert!(
        lines[0].contains("embedded default mesh spot.obj"),
        "{r:#?}"
    );
    for heading in ["Counts", "Topology", "Defects", "Geometry", "Curvature"] {
        assert!(
            r.stdout.lines().any(|l| l == heading),
            "no {heading}: {r:#?}"
        );
    }
    // Every spot vertex has principal curvatures, hence a class.
    assert!(
        r.stdout
            .lines()
            .any(|l| l.contains("point classes") && l.ends_with(" 0 undefined")),
        "{r:#?}"
    );
    let j = egregium(t.dir(), ["analyze", "--json"]).success().json();
    assert_eq!(j["input"]["embedded"], true);
    assert_diagnosis_keys(&j["diagnosis"], "spot");
    assert_eq!(j["diagnosis"]["n_vertices"], spot_vertices());
    // Spot is a closed genus-0 triangle mesh.
    assert_eq!(j["diagnosis"]["genus"], 0);
    assert_eq!(j["diagnosis"]["is_watertight"], true);
    // Its curvature summary is that of `curvature --json`, with Gauss–Bonnet (χ = 2) holding
    // to rounding: 1e-9 of 4π is far above the ~1e-12 the summation leaves.
    let gb = &j["curvature"]["gauss_bonnet"];
    assert_eq!(gb["euler_characteristic"], 2);
    assert!(gb["error"].as_f64().unwrap().abs() < 1e-9, "{gb}");
    let t2 = TempDir::new("analyze-default-curvature");
    std::fs::write(t2.path("spot.obj"), include_str!("../../src/spot.obj")).unwrap();
    let mut c = egregium(t2.dir(), ["curvature", "spot.obj", "--json"])
        .success()
        .json();
    c["input"] = j["curvature"]["input"].clone();
    assert_eq!(j["curvature"], c);
}

#[test]
fn with_no_command_it_runs_analyze() {
    let t = TempDir::new("analyze-bare");
    let bare = egregium(t.dir(), std::iter::empty::<&str>()).success();
    let analyze = egregium(t.dir(), ["analyze"]).success();
    assert_eq!(bare.stdout, analyze.stdout);
}

#[test]
fn with_a_file_its_diagnosis_is_that_of_info() {
    let t = TempDir::new("analyze-file");
    t.write("cube.obj", CUBE_OBJ);
    let a = egregium(t.dir(), ["analyze", "cube.obj", "--json"]).success();
    assert!(a.stderr.is_empty(), "{a:#?}");
    let a = a.json();
    let i = egregium(t.dir(), ["info", "cube.obj", "--json"])
        .success()
        .json();
    assert_eq!(a["diagnosis"], i);
    assert_eq!(a["input"]["file"], "cube.obj");
    assert_eq!(a["input"]["format"], "obj");
    assert_eq!(a["input"]["embedded"], false);
}

#[test]
fn a_closed_stdout_ends_quietly() {
    // `egregium analyze | head -0`: the reader is gone before the report is written.
    let t = TempDir::new("analyze-pipe");
    let mut child = Command::new(env!("CARGO_BIN_EXE_egregium"))
        .arg("analyze")
        .current_dir(t.dir())
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn egregium");
    drop(child.stdout.take());
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .expect("stderr")
        .read_to_string(&mut stderr)
        .expect("read stderr");
    let status = child.wait().expect("wait");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(status.code(), Some(0), "{stderr}");
}
