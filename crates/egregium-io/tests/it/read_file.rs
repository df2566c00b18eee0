//! `read` on what `std::fs::read` handles specially: missing files, directories, empty
//! files, files whose metadata length is 0 (FIFOs, `/proc`) and lengths no buffer can hold.
//! The reader sizes its buffer from the metadata; these check that it loses no byte and
//! maps every failure as `std::fs::read` does.

use std::io::ErrorKind;
use std::path::{Path, PathBuf};

use egregium_io::{Error, Format, ReadOptions, read, read_bytes, read_with};

/// A fresh directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("egregium-read-file-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The `Io` error of `read(path)`, checked to name `path` and to have the kind that
/// `std::fs::read` gives.
fn io_kind(path: &Path) -> ErrorKind {
    let expected = std::fs::read(path)
        .expect_err("std::fs::read fails too")
        .kind();
    match read(path) {
        Err(Error::Io { path: p, source }) => {
            assert_eq!(p, path);
            assert_eq!(source.kind(), expected, "{source}");
            source.kind()
        }
        other => panic!("{}: expected an Io error, got {other:?}", path.display()),
    }
}

/// `read(path)`'s outcome (soup, warnings or error), for comparison with `read_bytes`.
fn outcome(r: Result<egregium_io::Loaded, Error>) -> String {
    match r {
        Ok(l) => format!("{:?} {:?} {:?}", l.soup, l.encoding, l.warnings),
        Err(e) => format!("error: {e}"),
    }
}

/// An OBJ grid of `n × n` quads: `n` = 400 gives ~4.3 MB, more than any buffer grows to at
/// once, so a reader that stopped early would lose faces.
fn grid_obj(n: u32) -> Vec<u8> {
    let mut s = String::new();
    for j in 0..=n {
        for i in 0..=n {
            s += &format!("v {i} {j} 0.{i}{j}\n");
        }
    }
    let at = |i: u32, j: u32| j * (n + 1) + i + 1;
    for j in 0..n {
        for i in 0..n {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            s += &format!("f {a} {b} {c} {d}\n");
        }
    }
    s.into_bytes()
}

#[test]
fn missing_file_is_not_found_naming_it() {
    let d = scratch("missing");
    assert_eq!(io_kind(&d.join("absent.ply")), ErrorKind::NotFound);
}

#[test]
fn directory_is_an_io_error_naming_it() {
    let d = scratch("dir");
    let dir = d.join("folder.obj");
    std::fs::create_dir(&dir).unwrap();
    assert_eq!(io_kind(&dir), ErrorKind::IsADirectory);
}

#[test]
fn empty_file_reads_as_empty_bytes() {
    let d = scratch("empty");
    for (name, format) in [
        ("e.obj", Format::Obj),
        ("e.ply", Format::Ply),
        ("e.off", Format::Off),
    ] {
        let p = d.join(name);
        std::fs::write(&p, b"").unwrap();
        let from_bytes =
            read_bytes(&[], format, &ReadOptions::default()).map_err(|e| e.with_path(&p));
        assert_eq!(outcome(read(&p)), outcome(from_bytes), "{name}");
    }
}

#[test]
fn file_reads_byte_for_byte() {
    let d = scratch("file");
    let p = d.join("grid.obj");
    let bytes = grid_obj(400);
    std::fs::write(&p, &bytes).unwrap();
    let got = read(&p).unwrap();
    assert_eq!(got.soup.n_faces(), 400 * 400);
    let want = read_bytes(&bytes, Format::Obj, &ReadOptions::default()).unwrap();
    assert_eq!(outcome(Ok(got)), outcome(Ok(want)));
}

#[cfg(unix)]
#[test]
fn fifo_with_zero_metadata_length_is_read_to_its_end() {
    let d = scratch("fifo");
    let p = d.join("pipe.obj");
    let made = std::process::Command::new("mkfifo").arg(&p).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: no mkfifo");
        return;
    }
    assert_eq!(std::fs::metadata(&p).unwrap().len(), 0);
    let bytes = grid_obj(400);
    let writer = {
        let (p, bytes) = (p.clone(), bytes.clone());
        std::thread::spawn(move || std::fs::write(p, bytes).unwrap())
    };
    let got = read(&p);
    if got.is_err() {
        // Lets a writer still waiting for a reader go on (and fail), instead of hanging.
        let _ = std::fs::File::open(&p);
    }
    writer.join().unwrap();
    let got = got.unwrap();
    assert_eq!(got.soup.n_faces(), 400 * 400);
    let want = read_bytes(&bytes, Format::Obj, &ReadOptions::default()).unwrap();
    assert_eq!(outcome(Ok(got)), outcome(Ok(want)));
}

#[cfg(target_os = "linux")]
#[test]
fn proc_file_with_zero_metadata_length_is_read_whole() {
    // `/proc/version` reports length 0 but holds a line of text, which shows in what the
    // OBJ reader makes of it (an unknown statement): an empty read would not.
    let p = Path::new("/proc/version");
    assert_eq!(std::fs::metadata(p).unwrap().len(), 0);
    let opts = ReadOptions {
        format: Some(Format::Obj),
        ..ReadOptions::default()
    };
    let bytes = std::fs::read(p).unwrap();
    assert!(!bytes.is_empty());
    let want = outcome(read_bytes(&bytes, Format::Obj, &opts).map_err(|e| e.with_path(p)));
    let empty = outcome(read_bytes(&[], Format::Obj, &opts).map_err(|e| e.with_path(p)));
    assert_ne!(want, empty, "the text must show in the result");
    assert_eq!(outcome(read_with(p, &opts)), want);
}

#[test]
fn length_beyond_memory_is_out_of_memory() {
    // A sparse file of 1 TiB: more than this machine's memory and swap, so the buffer sized
    // from its length cannot be had (as for `std::fs::read`) and no byte is read.
    #[cfg(target_os = "linux")]
    if std::fs::read_to_string("/proc/sys/vm/overcommit_memory").is_ok_and(|s| s.trim() == "1") {
        eprintln!("skipped: memory overcommitted always, a 1 TiB buffer would be granted");
        return;
    }
    let d = scratch("huge");
    let p = d.join("huge.ply");
    let f = std::fs::File::create(&p).unwrap();
    if f.set_len(1 << 40).is_err() {
        eprintln!("skipped: no sparse file of 1 TiB here");
        return;
    }
    drop(f);
    let kind = io_kind(&p);
    std::fs::remove_file(&p).unwrap();
    assert_eq!(kind, ErrorKind::OutOfMemory);
}
