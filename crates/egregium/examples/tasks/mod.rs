//! What the task examples share: their command line.

use std::path::{Path, PathBuf};

/// `[MESH] [OUT]` from the command line. Defaults: the CLI's embedded default mesh
/// `crates/egregium-cli/src/spot.obj` (Keenan Crane's cow, public domain), and
/// `default_out` in the system's temporary folder.
pub fn input_and_output(default_out: &str) -> (PathBuf, PathBuf) {
    let mut a = std::env::args_os().skip(1);
    let input = a.next().map_or_else(
        || {
            let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../egregium-cli/src/spot.obj");
            p.canonicalize().unwrap_or(p)
        },
        Into::into,
    );
    let output = a
        .next()
        .map_or_else(|| std::env::temp_dir().join(default_out), Into::into);
    (input, output)
}
