//! Version, help and usage errors.

use crate::{TempDir, egregium};

#[test]
fn version_prints_name_and_crate_version() {
    let t = TempDir::new("version");
    let r = egregium(t.dir(), ["--version"]).success();
    assert_eq!(
        r.stdout.trim_end(),
        format!("egregium {}", env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn every_command_has_help() {
    let t = TempDir::new("help");
    let top = egregium(t.dir(), ["--help"]).success();
    assert!(top.stdout.contains("Usage: egregium"), "{top:#?}");
    for (cmd, flags) in [
        ("info", &["--format", "--json"][..]),
        ("convert", &["--ascii", "--binary", "--from", "--to"]),
        ("analyze", &["--format", "--json"]),
    ] {
        assert!(top.stdout.contains(cmd), "top-level help lacks {cmd}");
        let r = egregium(t.dir(), [cmd, "--help"]).success();
        assert!(
            r.stdout.contains(&format!("Usage: egregium {cmd}")),
            "{cmd} --help: {r:#?}"
        );
        for flag in flags {
            assert!(r.stdout.contains(flag), "{cmd} --help lacks {flag}");
        }
    }
}

#[test]
fn usage_errors_exit_2() {
    let t = TempDir::new("usage");
    for args in [
        &["frobnicate"][..],
        &["info"],
        &["info", "a.obj", "--no-such-flag"],
        &["info", "a.obj", "--format", "gltf"],
        &["convert", "a.obj"],
        &["convert", "a.obj", "b.ply", "--ascii", "--binary"],
    ] {
        let r = egregium(t.dir(), args).failure();
        assert!(r.stdout.is_empty(), "{args:?}: {r:#?}");
        assert!(!r.stderr.is_empty(), "{args:?}: {r:#?}");
    }
}
