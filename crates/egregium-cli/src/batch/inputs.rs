//! The meshes a batch runs over, from its INPUTS: files, folders and lists of paths.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use egregium::io::Format;

/// Whether a path names a mesh by its extension (`.obj`, `.ply`, `.stl`, `.off`, `.coff`,
/// `.noff`, any case).
fn is_mesh_name(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .and_then(Format::from_extension)
        .is_some()
}

/// The meshes of INPUTS, in order, each path once (its first place kept):
/// - a folder: every file under it (recursively) with a mesh extension, sorted by path
///   (byte order); symbolic links to files are followed, links to folders are not (no
///   cycles);
/// - a file with a mesh extension: that file;
/// - any other file: a list of paths, one a line (blank lines and lines starting with `#`
///   skipped; relative paths are relative to the current folder, as `find > list.txt`
///   writes them); each listed path is a mesh input whatever its extension, and one that
///   does not exist gets an `error` record.
///
/// # Errors
/// An INPUT that does not exist, or a folder or list that cannot be read (naming it).
pub fn collect(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    let mut seen = HashSet::new();
    let mut push = |p: PathBuf, out: &mut Vec<PathBuf>| {
        if seen.insert(p.clone()) {
            out.push(p);
        }
    };
    for input in inputs {
        let meta = std::fs::metadata(input).with_context(|| input.display().to_string())?;
        if meta.is_dir() {
            let mut found = Vec::new();
            walk(input, &mut found)?;
            found.sort();
            for p in found {
                push(p, &mut out);
            }
        } else if is_mesh_name(input) {
            push(input.clone(), &mut out);
        } else if meta.is_file() {
            let text = std::fs::read(input).with_context(|| input.display().to_string())?;
            let Ok(text) = String::from_utf8(text) else {
                bail!(
                    "{}: neither a mesh (by its extension) nor a list of paths (not UTF-8 text)",
                    input.display()
                );
            };
            for line in text.lines() {
                let line = line.trim_end_matches('\r');
                if line.trim().is_empty() || line.starts_with('#') {
                    continue;
                }
                push(PathBuf::from(line), &mut out);
            }
        } else {
            bail!("{}: not a file or a folder", input.display());
        }
    }
    Ok(out)
}

/// The mesh files under `dir`, recursively, in no particular order.
fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    let entries = std::fs::read_dir(dir).with_context(|| dir.display().to_string())?;
    for e in entries {
        let e = e.with_context(|| dir.display().to_string())?;
        let path = e.path();
        let ty = e.file_type().with_context(|| path.display().to_string())?;
        if ty.is_dir() {
            walk(&path, out)?;
        } else if is_mesh_name(&path) && (ty.is_file() || (ty.is_symlink() && path.is_file())) {
            out.push(path);
        }
    }
    Ok(())
}
