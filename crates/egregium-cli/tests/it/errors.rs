//! The error policy: one line on stderr naming the file (and the line), exit status 2.

use crate::{Run, TempDir, egregium};

#[track_caller]
fn one_error_line(r: &Run, file: &str) -> String {
    assert!(r.stdout.is_empty(), "nothing on stdout: {r:#?}");
    let lines = r.stderr_lines();
    assert_eq!(lines.len(), 1, "exactly one stderr line: {r:#?}");
    let prefix = format!("egregium: {file}: ");
    assert!(
        lines[0].starts_with(&prefix),
        "starts with {prefix:?}: {r:#?}"
    );
    lines[0].to_owned()
}

#[test]
fn a_bad_obj_names_the_file_and_line() {
    let t = TempDir::new("err-obj");
    t.write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
    for cmd in ["info", "analyze"] {
        let r = egregium(t.dir(), [cmd, "bad.obj"]).failure();
        let line = one_error_line(&r, "bad.obj");
        assert!(line.ends_with("(line 4)"), "{cmd}: {line}");
    }
    let r = egregium(t.dir(), ["convert", "bad.obj", "out.ply"]).failure();
    one_error_line(&r, "bad.obj");
    assert!(
        !t.path("out.ply").exists(),
        "nothing written on a read error"
    );
}

#[test]
fn a_bad_ply_index_names_the_file_and_line() {
    let t = TempDir::new("err-ply");
    t.write(
        "bad.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
         property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\
         0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n",
    );
    let r = egregium(t.dir(), ["info", "bad.ply", "--json"]).failure();
    let line = one_error_line(&r, "bad.ply");
    assert!(line.ends_with("(line 13)"), "{line}");
}

#[test]
fn a_missing_file_is_one_line() {
    let t = TempDir::new("err-missing");
    let r = egregium(t.dir(), ["info", "nope.obj"]).failure();
    let line = one_error_line(&r, "nope.obj");
    // The OS reason once, not once from the error and again from its source.
    assert_eq!(line.matches("(os error").count(), 1, "{line}");
}

#[test]
fn an_empty_file_is_one_line() {
    let t = TempDir::new("err-empty");
    t.write("empty.off", "");
    let r = egregium(t.dir(), ["info", "empty.off"]).failure();
    one_error_line(&r, "empty.off");
}

#[test]
fn an_unknown_extension_is_one_line() {
    let t = TempDir::new("err-ext");
    t.write("mesh.xyz", "v 0 0 0\n");
    let r = egregium(t.dir(), ["info", "mesh.xyz"]).failure();
    let line = one_error_line(&r, "mesh.xyz");
    assert!(line.contains("extension"), "{line}");
    t.write("cube.obj", crate::CUBE_OBJ);
    let r = egregium(t.dir(), ["convert", "cube.obj", "out.xyz"]).failure();
    one_error_line(&r, "out.xyz");
    assert!(!t.path("out.xyz").exists());
}

/// Files under `dir`, recursively, sorted.
fn files_under(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap_or_else(|e| panic!("{}: {e}", d.display())) {
            let p = e.expect("read dir entry").path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn the_bad_input_corpus_gives_one_error_line_or_a_report() {
    // Every file of tests/data/bad either fails with exactly one line naming it and
    // status 2, or loads (repaired by a documented policy) with warnings naming it.
    let data = crate::test_data();
    let files = files_under(&data.join("bad"));
    assert!(
        !files.is_empty(),
        "no bad-input corpus in {}",
        data.display()
    );
    for path in files {
        let rel = path.strip_prefix(&data).expect("under tests/data");
        let name = rel.display().to_string();
        let r = egregium(&data, ["info".as_ref(), rel.as_os_str(), "--json".as_ref()]);
        match r.code {
            Some(2) => {
                one_error_line(&r, &name);
            }
            Some(0) => {
                crate::assert_diagnosis_keys(&r.json(), &name);
                let lines = r.stderr_lines();
                assert!(lines.len() <= 21, "{name}: warnings capped: {r:#?}");
                let prefix = format!("egregium: warning: {name}: ");
                assert!(
                    lines.iter().all(|l| l.starts_with(&prefix)),
                    "{name}: warnings name the file: {r:#?}"
                );
            }
            _ => panic!("{name}: exit status 0 or 2 expected: {r:#?}"),
        }
    }
}

#[test]
fn coordinates_too_large_for_areas_are_one_line_errors() {
    let t = TempDir::new("err-huge");
    t.write(
        "huge.obj",
        "v 0 0 0\nv 1e80 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    );
    for cmd in [
        vec!["curvature", "huge.obj"],
        vec!["geodesic", "huge.obj", "--source", "0"],
        vec!["spectrum", "huge.obj", "--k", "2"],
    ] {
        let r = egregium(t.dir(), &cmd).failure();
        let line = one_error_line(&r, "huge.obj");
        assert!(line.contains("vertex 1 has coordinate 1e80"), "{line}");
    }
}
