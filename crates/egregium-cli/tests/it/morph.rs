//! `egregium morph build | sample | fit | evaluate`: the JSON keys, exact fits of training
//! shapes, samples, and the errors of mismatched meshes and lying model files.

use egregium::morph::MorphableModel;

use crate::{TempDir, egregium, error_line};

/// A 4×4-vertex grid (18 triangles) bent by `a`, `b`, `c`: `z = a x y + b x² + c sin y`.
fn grid_obj(a: f64, b: f64, c: f64) -> String {
    let mut s = String::new();
    for j in 0..4 {
        for i in 0..4 {
            let (x, y) = (i as f64, j as f64);
            s.push_str(&format!(
                "v {x} {y} {}\n",
                a * x * y + b * x * x + c * y.sin()
            ));
        }
    }
    for j in 0..3 {
        for i in 0..3 {
            let v = |i: usize, j: usize| j * 4 + i + 1;
            s.push_str(&format!(
                "f {} {} {}\n",
                v(i, j),
                v(i + 1, j),
                v(i + 1, j + 1)
            ));
            s.push_str(&format!(
                "f {} {} {}\n",
                v(i, j),
                v(i + 1, j + 1),
                v(i, j + 1)
            ));
        }
    }
    s
}

/// Seven bent grids in `dir/train/`.
fn training(t: &TempDir) {
    std::fs::create_dir_all(t.path("train")).unwrap();
    let p = [
        (0.1, 0.0, 0.3),
        (-0.2, 0.1, 0.0),
        (0.05, -0.1, 0.2),
        (0.3, 0.2, -0.1),
        (0.0, 0.05, 0.5),
        (-0.1, -0.2, 0.1),
        (0.2, 0.1, 0.25),
    ];
    for (i, (a, b, c)) in p.iter().enumerate() {
        t.write(&format!("train/g{i}.obj"), grid_obj(*a, *b, *c));
    }
}

fn keys(stdout: &str) -> Vec<String> {
    stdout
        .lines()
        .filter(|l| l.starts_with("  \""))
        .map(|l| l.trim().split('"').nth(1).unwrap().to_owned())
        .collect()
}

#[test]
fn build_json_has_the_issues_keys() {
    let t = TempDir::new("morph-build-json");
    training(&t);
    let r = egregium(
        t.dir(),
        ["morph", "build", "train", "-o", "m.npz", "--json"],
    )
    .success();
    assert_eq!(
        keys(&r.stdout),
        [
            "n_samples",
            "n_vertices",
            "n_components",
            "sigma",
            "explained_variance_ratio",
            "compactness",
            "alignment"
        ]
    );
    let j = r.json();
    assert_eq!(j["n_samples"], 7);
    assert_eq!(j["n_vertices"], 16);
    // three bending modes: the other components are zero
    assert_eq!(j["n_components"], 3);
    let a = j["alignment"].as_object().unwrap();
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        ["iterations", "method", "residual"]
    );
    assert_eq!(j["alignment"]["method"], "none");
    let c = j["compactness"].as_array().unwrap();
    assert!((c[2].as_f64().unwrap() - 1.0).abs() < 1e-12);
    // the file is the model, and it says the same
    let m = MorphableModel::load(&t.path("m.npz")).unwrap();
    assert_eq!(m.n_components(), 3);
    for (s, v) in m.sigma().iter().zip(j["sigma"].as_array().unwrap()) {
        assert_eq!(*s, v.as_f64().unwrap());
    }
    // --components and --variance
    let r = egregium(
        t.dir(),
        [
            "morph",
            "build",
            "train",
            "-o",
            "m2.npz",
            "--components",
            "2",
            "--json",
            "--align",
            "similarity",
        ],
    )
    .success();
    assert_eq!(r.json()["n_components"], 2);
    assert_eq!(r.json()["alignment"]["method"], "similarity");
    assert!(r.json()["alignment"]["iterations"].as_u64().unwrap() >= 1);
    let r = egregium(
        t.dir(),
        [
            "morph",
            "build",
            "train",
            "-o",
            "m3.npz",
            "--variance",
            "0.5",
            "--json",
        ],
    )
    .success();
    assert_eq!(r.json()["n_components"], 1);
}

#[test]
fn fit_reproduces_a_training_mesh_and_sample_synthesizes() {
    let t = TempDir::new("morph-fit");
    training(&t);
    for align in ["none", "rigid", "similarity"] {
        egregium(
            t.dir(),
            ["morph", "build", "train", "-o", "m.npz", "--align", align],
        )
        .success();
        let r = egregium(
            t.dir(),
            [
                "morph",
                "fit",
                "m.npz",
                "train/g3.obj",
                "--json",
                "-o",
                "fit.obj",
            ],
        )
        .success();
        assert_eq!(keys(&r.stdout), ["b", "rms_error", "mahalanobis"]);
        let j = r.json();
        // the grid is ~4 units across: the training mesh back to 1e-9 of its size
        assert!(j["rms_error"].as_f64().unwrap() < 1e-9, "{align}: {j}");
        let orig = egregium::io::read(t.path("train/g3.obj")).unwrap().soup;
        let fit = egregium::io::read(t.path("fit.obj")).unwrap().soup;
        assert_eq!(fit.indices, orig.indices);
        for (p, q) in orig.positions.iter().zip(&fit.positions) {
            for k in 0..3 {
                assert!((p[k] - q[k]).abs() < 1e-9, "{align}: {p:?} {q:?}");
            }
        }
        let b: Vec<f64> = j["b"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let m = b.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!((j["mahalanobis"].as_f64().unwrap() - m).abs() < 1e-12);
    }
    // sample --b: the synthesized shape, written with the model's faces
    egregium(t.dir(), ["morph", "build", "train", "-o", "m.npz"]).success();
    egregium(
        t.dir(),
        ["morph", "sample", "m.npz", "--b", "1.5,-2", "-o", "s.obj"],
    )
    .success();
    let m = MorphableModel::load(&t.path("m.npz")).unwrap();
    let want = m.synthesize(&[1.5, -2.0]).unwrap();
    let s = egregium::io::read(t.path("s.obj")).unwrap().soup;
    for (p, q) in s.positions.iter().flatten().zip(&want) {
        // OBJ text is shortest round-trip: exact
        assert_eq!(p, q);
    }
    // and fitting it gives b back
    let r = egregium(t.dir(), ["morph", "fit", "m.npz", "s.obj", "--json"]).success();
    let b = r.json()["b"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect::<Vec<_>>();
    assert!(
        (b[0] - 1.5).abs() < 1e-9 && (b[1] + 2.0).abs() < 1e-9 && b[2].abs() < 1e-9,
        "{b:?}"
    );
    // a prior pulls b toward zero
    let r = egregium(
        t.dir(),
        [
            "morph",
            "fit",
            "m.npz",
            "s.obj",
            "--json",
            "--prior",
            "1",
            "--components",
            "2",
        ],
    )
    .success();
    let bp = r.json()["b"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect::<Vec<_>>();
    assert_eq!(bp.len(), 2);
    assert!(bp[0].abs() < 1.5 && bp[1].abs() < 2.0);
}

#[test]
fn random_samples_are_seeded() {
    let t = TempDir::new("morph-random");
    training(&t);
    egregium(t.dir(), ["morph", "build", "train", "-o", "m.npz"]).success();
    egregium(
        t.dir(),
        [
            "morph", "sample", "m.npz", "--random", "4", "--seed", "9", "-o", "a",
        ],
    )
    .success();
    egregium(
        t.dir(),
        [
            "morph", "sample", "m.npz", "--random", "4", "--seed", "9", "-o", "b",
        ],
    )
    .success();
    let csv = std::fs::read_to_string(t.path("a/coefficients.csv")).unwrap();
    assert_eq!(
        csv,
        std::fs::read_to_string(t.path("b/coefficients.csv")).unwrap()
    );
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "file,b1,b2,b3");
    assert_eq!(lines.len(), 5);
    let m = MorphableModel::load(&t.path("m.npz")).unwrap();
    for (i, l) in lines[1..].iter().enumerate() {
        let mut it = l.split(',');
        let name = it.next().unwrap();
        assert_eq!(name, format!("sample_{:04}.obj", i + 1));
        let b: Vec<f64> = it.map(|x| x.parse().unwrap()).collect();
        let s = egregium::io::read(t.path("a").join(name)).unwrap().soup;
        let want = m.synthesize(&b).unwrap();
        for (p, q) in s.positions.iter().flatten().zip(&want) {
            assert_eq!(p, q);
        }
    }
    egregium(
        t.dir(),
        [
            "morph", "sample", "m.npz", "--random", "4", "--seed", "10", "-o", "c",
        ],
    )
    .success();
    assert_ne!(
        csv,
        std::fs::read_to_string(t.path("c/coefficients.csv")).unwrap()
    );
}

#[test]
fn evaluate_json_has_the_three_curves() {
    let t = TempDir::new("morph-evaluate");
    training(&t);
    let r = egregium(
        t.dir(),
        ["morph", "evaluate", "train", "--json", "--samples", "10"],
    )
    .success();
    assert_eq!(
        keys(&r.stdout),
        ["compactness", "generalization", "specificity"]
    );
    let j = r.json();
    // 7 shapes: leave-one-out models of 6 have up to 5 components; the data have 3 modes
    for k in ["compactness", "generalization", "specificity"] {
        assert_eq!(j[k].as_array().unwrap().len(), 3, "{k}: {j}");
    }
    // with all three bending modes the left-out grid is reproduced
    assert!(j["generalization"][2].as_f64().unwrap() < 1e-9, "{j}");
    let r = egregium(
        t.dir(),
        [
            "morph",
            "evaluate",
            "train",
            "--json",
            "--max-components",
            "1",
        ],
    )
    .success();
    assert_eq!(r.json()["compactness"].as_array().unwrap().len(), 1);
}

#[test]
fn errors_are_one_line() {
    let t = TempDir::new("morph-errors");
    training(&t);
    // a mesh whose second face differs
    let bad = grid_obj(0.0, 0.0, 0.0).replacen("f 1 6 5", "f 1 5 6", 1);
    t.write("bad.obj", bad);
    let e = error_line(egregium(
        t.dir(),
        [
            "morph",
            "build",
            "train/g0.obj",
            "train/g1.obj",
            "bad.obj",
            "-o",
            "m.npz",
        ],
    ));
    assert_eq!(
        e,
        "egregium: bad.obj: connectivity differs from train/g0.obj's: face 1 (0-based) has corners [0, 4, 5], the reference's has [0, 5, 4]"
    );
    assert!(!t.path("m.npz").exists());
    let e = error_line(egregium(
        t.dir(),
        ["morph", "build", "train/g0.obj", "-o", "m.npz"],
    ));
    assert!(e.contains("at least 2 training meshes, got 1"), "{e}");
    let e = error_line(egregium(
        t.dir(),
        [
            "morph",
            "build",
            "train",
            "-o",
            "m.npz",
            "--components",
            "9",
        ],
    ));
    assert!(
        e.contains("9 components asked for, the training set has 3"),
        "{e}"
    );
    egregium(t.dir(), ["morph", "build", "train", "-o", "m.npz"]).success();
    let e = error_line(egregium(
        t.dir(),
        ["morph", "sample", "m.npz", "--b", "1,x", "-o", "s.obj"],
    ));
    assert!(
        e.contains("--b: coefficient 2 (\"x\") is not a finite number"),
        "{e}"
    );
    let e = error_line(egregium(
        t.dir(),
        ["morph", "sample", "m.npz", "--b", "1,2,3,4", "-o", "s.obj"],
    ));
    assert!(
        e.contains("4 coefficients for a model of 3 components"),
        "{e}"
    );
    t.write("four.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n");
    let e = error_line(egregium(t.dir(), ["morph", "fit", "m.npz", "four.obj"]));
    assert_eq!(e, "egregium: four.obj: 4 vertices, the model has 16");
    t.write("liar.npz", b"PK\x05\x06 not a zip at all");
    let e = error_line(egregium(
        t.dir(),
        ["morph", "fit", "liar.npz", "train/g0.obj"],
    ));
    assert!(e.starts_with("egregium: liar.npz: not a valid .npz"), "{e}");
    let e = error_line(egregium(
        t.dir(),
        ["morph", "fit", "m.npz", "train/g0.obj", "--prior", "-1"],
    ));
    assert!(e.contains("prior weight -1"), "{e}");
}

/// The SIMPOP faces (../shared/data): build with similarity alignment, fit a face.
#[test]
fn simpop_build_and_fit() {
    let Some(d) = egregium_testkit::shared_data() else {
        return;
    };
    let faces = d.join("morph/simpop_faces");
    let t = TempDir::new("morph-simpop");
    let r = egregium(
        t.dir(),
        [
            "morph".as_ref(),
            "build".as_ref(),
            faces.as_os_str(),
            "-o".as_ref(),
            "m.npz".as_ref(),
            "--align".as_ref(),
            "similarity".as_ref(),
            "--json".as_ref(),
        ],
    )
    .success();
    let j = r.json();
    assert_eq!(j["n_samples"], 45);
    assert_eq!(j["n_vertices"], 7160);
    assert_eq!(j["n_components"], 44);
    // the reader's one warning per file is said once, with a count of the others
    assert!(
        r.stderr
            .contains("44 more file(s) had the same reader warnings"),
        "{}",
        r.stderr
    );
    let face = faces.join("SIMPOP_07.obj");
    let r = egregium(
        t.dir(),
        [
            "morph".as_ref(),
            "fit".as_ref(),
            "m.npz".as_ref(),
            face.as_os_str(),
            "--json".as_ref(),
        ],
    )
    .success();
    // a face ~130 mm across, reproduced to 1e-9 of it (1.3e-7 mm)
    assert!(
        r.json()["rms_error"].as_f64().unwrap() < 1e-7,
        "{}",
        r.stdout
    );
    let r = egregium(
        t.dir(),
        [
            "morph".as_ref(),
            "fit".as_ref(),
            "m.npz".as_ref(),
            face.as_os_str(),
            "--json".as_ref(),
            "--components".as_ref(),
            "5".as_ref(),
        ],
    )
    .success();
    let e = r.json()["rms_error"].as_f64().unwrap();
    assert!(
        e > 1e-3 && e < 5.0,
        "5 components fit to about a millimetre: {e}"
    );
}

#[test]
fn report_writes_the_page_and_the_pictures() {
    let t = TempDir::new("morph-report");
    training(&t);
    egregium(t.dir(), ["morph", "build", "train", "-o", "m.npz"]).success();
    let r = egregium(
        t.dir(),
        ["morph", "report", "m.npz", "-o", "rep", "--modes", "5"],
    )
    .success();
    // the model has 3 modes: 3 rows
    assert!(r.stdout.contains("6 mode pictures"), "{}", r.stdout);
    let html = std::fs::read_to_string(t.path("rep/index.html")).unwrap();
    for f in [
        "mean.png",
        "mode1_minus3.png",
        "mode3_plus3.png",
        "compactness.png",
    ] {
        assert!(html.contains(f), "{f}");
        let img = egregium::render::Image::read_png(t.path("rep").join(f)).unwrap();
        let bg = img.pixel(0, 0);
        let drawn = (0..img.height())
            .flat_map(|y| (0..img.width()).map(move |x| (x, y)))
            .filter(|&(x, y)| img.pixel(x, y) != bg)
            .count();
        assert!(drawn > 1000, "{f}: {drawn} pixels drawn");
    }
    assert!(!t.path("rep/mode4_plus3.png").exists());
    let grid = egregium::render::Image::read_png(t.path("rep/modes.png")).unwrap();
    assert_eq!((grid.width(), grid.height()), (960, 1080));
    // the mean sits in the middle column of every row
    let mean = egregium::render::Image::read_png(t.path("rep/mean.png")).unwrap();
    for row in 0..3 {
        for (x, y) in [(160, 180), (100, 200), (200, 150)] {
            assert_eq!(grid.pixel(320 + x, row * 360 + y), mean.pixel(x, y));
        }
    }
    let e = error_line(egregium(
        t.dir(),
        ["morph", "report", "m.npz", "-o", "rep", "--modes", "0"],
    ));
    assert!(e.contains("--modes must be at least 1"), "{e}");
}

#[test]
fn weights_from_a_file() {
    let t = TempDir::new("morph-weights");
    training(&t);
    // weight 0 on the first row of the grid: the model of the other 12 vertices
    let w: String = (0..16)
        .map(|v| if v < 4 { "0\n" } else { "1 # kept\n" })
        .collect();
    t.write("w.txt", &w);
    let r = egregium(
        t.dir(),
        [
            "morph",
            "build",
            "train",
            "-o",
            "w.npz",
            "--weights",
            "w.txt",
            "--json",
        ],
    )
    .success();
    let m = MorphableModel::load(&t.path("w.npz")).unwrap();
    assert_eq!(&m.weights()[..5], &[0.0, 0.0, 0.0, 0.0, 1.0]);
    assert_eq!(r.json()["n_vertices"], 16);
    // the same σ's as the model built from the 12 kept vertices alone
    let mut sub = egregium::morph::TrainingSet::new();
    for i in 0..7 {
        let p = egregium::io::read(t.path(&format!("train/g{i}.obj")))
            .unwrap()
            .soup
            .positions;
        sub.push_positions(&i.to_string(), &p[4..]).unwrap();
    }
    let s = MorphableModel::build(sub, &Default::default()).unwrap();
    for (a, b) in m.sigma().iter().zip(s.sigma()) {
        assert!((a - b).abs() < 1e-12 * b, "{a} {b}");
    }
    t.write("short.txt", "1 1 1\n");
    let e = error_line(egregium(
        t.dir(),
        [
            "morph",
            "build",
            "train",
            "-o",
            "x.npz",
            "--weights",
            "short.txt",
        ],
    ));
    assert_eq!(e, "egregium: short.txt: weights: 3 weights for 16 vertices");
    t.write("bad.txt", "1\n1\nx\n");
    let e = error_line(egregium(
        t.dir(),
        [
            "morph",
            "build",
            "train",
            "-o",
            "x.npz",
            "--weights",
            "bad.txt",
        ],
    ));
    assert_eq!(e, "egregium: bad.txt: \"x\" is not a number (line 3)");
}
