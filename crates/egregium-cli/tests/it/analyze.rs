//! `egregium analyze`, with and without a file.

use std::io::Read;
use std::process::{Command, Stdio};

use crate::{CUBE_OBJ, SQUARE_WITH_STRAY_OBJ, TempDir, assert_diagnosis_keys, egregium};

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
    for heading in [
        "Counts",
        "Topology",
        "Defects",
        "Geometry",
        "Curvature",
        "Normalization",
    ] {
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

/// Panics unless `path` is a PNG of 640×480 (the report's picture size) with something drawn
/// on its white background.
#[track_caller]
fn assert_picture(path: &std::path::Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", path.display());
    let image = egregium_render::Image::from_png_bytes(&bytes).expect("a valid PNG");
    assert_eq!(
        (image.width(), image.height()),
        (640, 480),
        "{}",
        path.display()
    );
    assert!(
        image
            .content_bounds([255, 255, 255], 0, image.width())
            .is_some(),
        "{}: blank",
        path.display()
    );
}

/// The report folder of `analyze ARGS -o out` run in `t`, as (report.json, report.html).
fn report(t: &TempDir, args: &[&str]) -> (serde_json::Value, String) {
    let mut all = vec!["analyze"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["-o", "out"]);
    let r = egregium(t.dir(), &all).success();
    assert!(r.stdout.contains("report.html"), "{r:#?}");
    let json = std::fs::read_to_string(t.path("out/report.json")).expect("report.json");
    let html = std::fs::read_to_string(t.path("out/report.html")).expect("report.html");
    (
        serde_json::from_str(&json).expect("report.json is JSON"),
        html,
    )
}

/// The value of every `attr="…"` in the page.
fn attribute_values<'a>(html: &'a str, attr: &str) -> Vec<&'a str> {
    let pat = format!("{attr}=\"");
    html.match_indices(&pat)
        .map(|(i, _)| {
            let rest = &html[i + pat.len()..];
            &rest[..rest.find('"').expect("closed attribute")]
        })
        .collect()
}

#[test]
fn the_report_folder_holds_json_pictures_and_a_self_contained_page() {
    let t = TempDir::new("analyze-report");
    let (j, html) = report(&t, &[]);
    // report.json: the members of `analyze --json`, then pictures and viewer.
    let keys: Vec<&str> = j.as_object().unwrap().keys().map(String::as_str).collect();
    for k in [
        "input",
        "diagnosis",
        "curvature",
        "normalization",
        "symmetry",
        "failures",
        "pictures",
        "viewer",
    ] {
        assert!(keys.contains(&k), "no {k} in {keys:?}");
    }
    let plain = egregium(t.dir(), ["analyze", "--json"]).success().json();
    for k in [
        "input",
        "diagnosis",
        "curvature",
        "normalization",
        "symmetry",
    ] {
        assert_eq!(j[k], plain[k], "{k} differs from analyze --json");
    }
    assert_diagnosis_keys(&j["diagnosis"], "report.json");
    // Symmetry: spot is mirror symmetric in x, so the best plane is x = 0 with a high score.
    let best = &j["symmetry"]["planes"][0];
    let n = best["plane"]["normal"].as_array().unwrap();
    assert!(
        n[0].as_f64().unwrap() > 0.9998,
        "normal {n:?} is not within 1° of +x"
    );
    assert!(best["score"].as_f64().unwrap() > 0.99, "{best}");
    assert_eq!(j["symmetry"]["planes"].as_array().unwrap().len(), 3);
    assert_eq!(j["failures"], serde_json::json!([]));
    // Normalization: a 4×4 similarity with last row (0 0 0 1), three descending eigenvalues.
    let m = j["normalization"]["transform"].as_array().unwrap();
    assert_eq!(m.len(), 4);
    assert_eq!(m[3], serde_json::json!([0.0, 0.0, 0.0, 1.0]));
    let ev: Vec<f64> = j["normalization"]["eigenvalues"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(
        ev.len() == 3 && ev[0] >= ev[1] && ev[1] >= ev[2] && ev[2] > 0.0,
        "{ev:?}"
    );
    assert!(j["normalization"]["ambiguities"].is_array());
    // Pictures: the four shaded views and the two curvature maps (spot has no defect).
    let files: Vec<&str> = j["pictures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["file"].as_str().unwrap())
        .collect();
    assert_eq!(
        files,
        [
            "shaded_front.png",
            "shaded_side.png",
            "shaded_top.png",
            "shaded_iso.png",
            "gaussian.png",
            "mean.png"
        ]
    );
    for f in &files {
        assert_picture(&t.path(&format!("out/{f}")));
    }
    assert!(!t.path("out/defects.png").exists());
    // The page loads nothing: no URL, every src a data: URI, no <link>.
    assert!(!html.contains("http://") && !html.contains("https://"));
    assert!(!html.contains("<link"));
    let srcs = attribute_values(&html, "src");
    assert_eq!(srcs.len(), files.len(), "one inline image per picture");
    assert!(srcs.iter().all(|s| s.starts_with("data:image/png;base64,")));
    assert!(html.contains("<canvas id=\"view\""));
    assert!(html.contains("<script>\n") && html.contains("<style>\n"));
    // The viewer: every vertex and triangle inlined, the selector offers the fields.
    let v = &j["viewer"];
    assert_eq!(v["embedded"], true);
    assert_eq!(v["n_vertices"], spot_vertices());
    assert_eq!(v["n_triangles"], j["diagnosis"]["n_triangles"]);
    for key in ["gaussian", "mean", "k1", "k2"] {
        assert!(html.contains(&format!("<option value=\"{key}\">")), "{key}");
    }
    let data = html
        .split("<script type=\"application/json\" id=\"mesh-data\">")
        .nth(1)
        .and_then(|s| s.split("</script>").next())
        .expect("the mesh data block");
    let data: serde_json::Value = serde_json::from_str(data).expect("mesh data is JSON");
    // base64 of 3 uint16 per vertex and 3 uint32 per triangle.
    let b64_len = |bytes: usize| bytes.div_ceil(3) * 4;
    let nv = spot_vertices();
    let nt = v["n_triangles"].as_u64().unwrap() as usize;
    assert_eq!(data["positions"].as_str().unwrap().len(), b64_len(6 * nv));
    assert_eq!(data["triangles"].as_str().unwrap().len(), b64_len(12 * nt));
    assert_eq!(
        data["fields"][0]["values"].as_str().unwrap().len(),
        b64_len(2 * nv)
    );
    assert_eq!(
        data["fields"][0]["lut"].as_str().unwrap().len(),
        b64_len(768)
    );
}

#[test]
fn json_with_a_folder_prints_report_json() {
    let t = TempDir::new("analyze-report-json");
    t.write("cube.obj", CUBE_OBJ);
    let r = egregium(t.dir(), ["analyze", "cube.obj", "-o", "out", "--json"]).success();
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(t.path("out/report.json")).unwrap()).unwrap();
    assert_eq!(r.json(), file);
    assert!(r.stderr.is_empty(), "{r:#?}");
}

#[test]
fn defects_are_listed_and_highlighted() {
    let t = TempDir::new("analyze-report-defects");
    // An open square, one stray vertex, and a fin: three triangles on the edge 1-2.
    t.write(
        "bad.obj",
        format!("{SQUARE_WITH_STRAY_OBJ}v 0.5 0.5 1\nv 0.5 0.5 -1\nf 1 3 6\nf 1 3 7\n"),
    );
    let (j, html) = report(&t, &["bad.obj"]);
    assert_eq!(j["diagnosis"]["n_unreferenced_vertices"], 1);
    assert!(j["diagnosis"]["n_nonmanifold_edges"].as_u64().unwrap() >= 1);
    assert!(
        j["pictures"]
            .as_array()
            .unwrap()
            .iter()
            .any(|p| p["file"] == "defects.png")
    );
    assert_picture(&t.path("out/defects.png"));
    let summary = html
        .split("<section id=\"summary\">")
        .nth(1)
        .and_then(|s| s.split("</section>").next())
        .unwrap();
    assert!(summary.contains("non-manifold edges"), "{summary}");
    assert!(
        summary.contains("1 unreferenced (isolated) vertices"),
        "{summary}"
    );
    assert!(summary.contains("open surface"), "{summary}");
    assert!(!summary.contains("No defect found"));
}

#[test]
fn a_failing_step_is_reported_in_the_page_not_fatal() {
    let t = TempDir::new("analyze-report-failure");
    // A face on a NaN vertex: no curvature, no normalization; the rest is still reported.
    t.write(
        "nan.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 0\nf 1 2 3\nf 1 3 4\n",
    );
    let (j, html) = report(&t, &["nan.obj", "--keep-non-finite"]);
    assert_eq!(j["curvature"], serde_json::Value::Null);
    assert_eq!(j["normalization"], serde_json::Value::Null);
    assert_eq!(j["symmetry"], serde_json::Value::Null);
    let steps: Vec<&str> = j["failures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["step"].as_str().unwrap())
        .collect();
    assert_eq!(steps, ["curvature", "normalization", "symmetry"]);
    assert!(html.contains("curvature failed:</strong> vertex 3 has a non-finite coordinate"));
    // The triangle on the NaN vertex is left out of the viewer, the other one shown.
    assert_eq!(j["viewer"]["n_triangles"], 1);
    assert_eq!(j["viewer"]["n_triangles_skipped"], 1);
    assert_picture(&t.path("out/shaded_iso.png"));
}

#[test]
fn over_the_cap_the_viewer_says_so_and_embeds_nothing() {
    let t = TempDir::new("analyze-report-cap");
    let (j, html) = report(&t, &["--viewer-max-triangles", "100"]);
    assert_eq!(j["viewer"]["embedded"], false);
    assert!(
        j["viewer"]["note"]
            .as_str()
            .unwrap()
            .contains("over the viewer's cap of 100")
    );
    assert!(html.contains("over the viewer&#39;s cap of 100"));
    assert!(html.contains("id=\"mesh-data\">null</script>"));
    // The pictures still show the whole mesh.
    assert_picture(&t.path("out/mean.png"));
}

#[test]
fn an_unwritable_folder_is_one_error_line() {
    let t = TempDir::new("analyze-report-unwritable");
    t.write("out", "a file, not a folder");
    let r = egregium(t.dir(), ["analyze", "-o", "out"]).failure();
    let lines = r.stderr_lines();
    assert!(lines.last().unwrap().starts_with("egregium: out"), "{r:#?}");
    assert!(!r.stderr.contains("panicked"));
}

#[test]
fn the_defective_shared_meshes_get_a_report_that_says_what_is_wrong() {
    // Extra evidence when ../shared/meshes is there: the small meshes with defects
    // (non-manifold vertex, non-manifold edges and inconsistent winding, open quads, an
    // open scan). The large ones were run by hand (README); they only take longer.
    let Some(dir) = egregium_testkit::shared_meshes() else {
        return;
    };
    let t = TempDir::new("analyze-report-shared");
    for (file, expect) in [
        ("cow.obj", "non-manifold vertices"),
        ("truck.obj", "inconsistent winding"),
        ("suzanne.obj", "open surface"),
        ("face.obj", "open surface"),
    ] {
        let out = t.path(file);
        let r = egregium(
            t.dir(),
            [
                "analyze".as_ref(),
                dir.join(file).as_os_str(),
                "-o".as_ref(),
                out.as_os_str(),
            ],
        )
        .success();
        assert!(!r.stderr.contains("panicked"), "{r:#?}");
        let j: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap())
                .unwrap();
        let html = std::fs::read_to_string(out.join("report.html")).unwrap();
        assert!(html.contains(expect), "{file}: no {expect:?} in the page");
        assert!(!html.contains("No defect found"), "{file}");
        assert_eq!(j["viewer"]["embedded"], true, "{file}");
        let d = &j["diagnosis"];
        let has_edge_defects = d["n_boundary_edges"].as_u64().unwrap() > 0
            || d["n_nonmanifold_edges"].as_u64().unwrap() > 0;
        assert_eq!(out.join("defects.png").exists(), has_edge_defects, "{file}");
        for p in j["pictures"].as_array().unwrap() {
            assert_picture(&out.join(p["file"].as_str().unwrap()));
        }
    }
}
