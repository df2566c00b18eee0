//! Writing a file under a temporary name and moving it into place when complete.
//!
//! A failed write (a soup the format cannot hold, a full disk) leaves any existing file
//! untouched and no partial file behind, and at every moment `path` names either the old
//! file or the new one, whole.
//!
//! Replacing an existing regular file exchanges the two names (Linux `renameat2` with
//! `RENAME_EXCHANGE`) and then unlinks the old file, rather than renaming over it: ext4
//! (`auto_da_alloc`, on by default) starts the new file's writeback inside a rename that
//! replaces a file, 7–60 ms for the 64-step teapot's 13 MB `t.obj` on this project's VM
//! (BENCHMARKS.md, the teapot's fourth round). Neither way calls `fsync`: what survives a
//! system crash in the seconds after the write is the filesystem's usual delayed-write
//! behaviour, as for any file written without one. Elsewhere (another OS, a filesystem
//! without the exchange) it is a plain rename.

use std::ffi::OsString;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes `path` through `body` (given a 1 MiB buffered writer on a temporary file beside
/// `path`, named `.NAME.egregium-partial`), then moves it into place. `io_err` turns the
/// errors of creating, flushing and moving the file into the caller's error type; where
/// anything fails, the temporary file is removed and `path` is left as it was.
///
/// # Errors
/// `body`'s error, or `io_err`'s for a `path` with no file name or an I/O failure.
pub fn write_atomically<E>(
    path: &Path,
    io_err: impl Fn(io::Error) -> E,
    body: impl FnOnce(&mut dyn Write) -> Result<(), E>,
) -> Result<(), E> {
    let tmp = partial_name(path).ok_or_else(|| {
        io_err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a file name",
        ))
    })?;
    let result = File::create(&tmp).map_err(&io_err).and_then(|file| {
        let mut w = BufWriter::with_capacity(1 << 20, file);
        body(&mut w)?;
        w.flush().map_err(&io_err)?;
        drop(w);
        install(&tmp, path).map_err(&io_err)
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// `.NAME.egregium-partial` beside `path`, or `None` when `path` has no file name.
fn partial_name(path: &Path) -> Option<PathBuf> {
    let mut name = OsString::from(".");
    name.push(path.file_name()?);
    name.push(".egregium-partial");
    Some(path.with_file_name(name))
}

/// Moves the complete file `tmp` to `path`: exchanges the names where `path` is an existing
/// regular file and the system can, then removes the old file (now at `tmp`); otherwise
/// renames. A failure to remove the old file after the exchange is not an error: the new
/// file is in place, and the old one is left under the temporary name.
fn install(tmp: &Path, path: &Path) -> io::Result<()> {
    let replaces_file = std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_file());
    if replaces_file && exchange(tmp, path) {
        let _ = std::fs::remove_file(tmp);
        return Ok(());
    }
    std::fs::rename(tmp, path)
}

/// Swaps the names `a` and `b` atomically; `false` where the system or filesystem cannot
/// (or either name is not a path the system call takes), so the caller renames instead.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> bool {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let (Ok(a), Ok(b)) = (
        CString::new(a.as_os_str().as_bytes()),
        CString::new(b.as_os_str().as_bytes()),
    ) else {
        return false;
    };
    // SAFETY: both arguments are NUL-terminated strings that outlive the call; the system
    // call reads them and touches no other memory of this process.
    #[allow(unsafe_code)]
    let rc = unsafe {
        libc::syscall(
            libc::SYS_renameat2,
            libc::AT_FDCWD,
            a.as_ptr(),
            libc::AT_FDCWD,
            b.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    rc == 0
}

#[cfg(not(target_os = "linux"))]
fn exchange(_: &Path, _: &Path) -> bool {
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("egregium-atomic-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn write(path: &Path, text: &str) -> io::Result<()> {
        write_atomically(path, |e| e, |w| w.write_all(text.as_bytes()))
    }

    fn names(d: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn new_and_replaced_files_hold_the_new_bytes_and_nothing_is_left_behind() {
        let d = dir("replace");
        let p = d.join("a.obj");
        write(&p, "first").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "first");
        write(&p, "second, longer").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "second, longer");
        assert_eq!(names(&d), ["a.obj"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_failed_body_leaves_the_old_file_and_no_partial_one() {
        let d = dir("fail");
        let p = d.join("a.obj");
        write(&p, "old").unwrap();
        let r = write_atomically(
            &p,
            |e| e,
            |w| {
                w.write_all(b"half")?;
                Err(io::Error::other("the body failed"))
            },
        );
        assert_eq!(r.unwrap_err().to_string(), "the body failed");
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(names(&d), ["a.obj"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_directory_in_the_way_is_an_error_and_stays_a_directory() {
        let d = dir("dir");
        let p = d.join("a.obj");
        std::fs::create_dir(&p).unwrap();
        assert!(write(&p, "x").is_err());
        assert!(p.is_dir());
        assert_eq!(names(&d), ["a.obj"]);
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_replaced_by_the_file_and_its_target_kept() {
        let d = dir("link");
        let target = d.join("target.obj");
        write(&target, "target").unwrap();
        let p = d.join("a.obj");
        std::os::unix::fs::symlink(&target, &p).unwrap();
        write(&p, "new").unwrap();
        assert!(
            !std::fs::symlink_metadata(&p)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "target");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
