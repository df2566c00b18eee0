#![allow(unsafe_code)] // a counting global allocator needs `unsafe impl GlobalAlloc`
//! Memory bound of the readers: on every file of the bad-input corpus (`tests/data/bad/FMT/`)
//! and on the small meshes of `tests/data`, reading allocates at most a small multiple of the
//! file size. A counting global allocator records the peak of live heap bytes, which is why
//! this is its own test binary.

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use egregium_io::{Format, NonFinite, ReadOptions, read_bytes};

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
/// Serialises the measurements: the test harness runs tests on several threads.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let live = LIVE.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
        PEAK.fetch_max(live, Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if new_size > layout.size() {
            let live = LIVE.fetch_add(new_size - layout.size(), Ordering::Relaxed) + new_size
                - layout.size();
            PEAK.fetch_max(live, Ordering::Relaxed);
        } else {
            LIVE.fetch_sub(layout.size() - new_size, Ordering::Relaxed);
        }
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static A: Counting = Counting;

/// Peak heap bytes allocated while reading `bytes` (above what was live before).
fn peak_of_read(bytes: &[u8], format: Format) -> usize {
    let _guard = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let opts = ReadOptions {
        non_finite: NonFinite::Keep,
        ..ReadOptions::default()
    };
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let r = read_bytes(bytes, format, &opts);
    let peak = PEAK.load(Ordering::Relaxed) - base;
    drop(r);
    peak
}

/// The allowance: a soup stores at most ~3 × 8 bytes per coordinate written as ≥ 2 text
/// bytes, or 8 bytes of f64 per 4-byte f32; 48× the file size covers both with headroom for
/// vector doubling, plus 1 MiB for fixed buffers.
fn allowance(len: usize) -> usize {
    48 * len + (1 << 20)
}

/// Reads every file of `dir` whose format `format_of` names and checks its allocation peak;
/// returns how many files were checked.
fn check_dir(dir: &Path, format_of: impl Fn(&Path) -> Option<Format>) -> usize {
    let mut n = 0;
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    for e in entries.flatten() {
        let path = e.path();
        let Some(format) = format_of(&path).filter(|_| path.is_file()) else {
            continue;
        };
        let bytes = std::fs::read(&path).expect("readable test file");
        let peak = peak_of_read(&bytes, format);
        assert!(
            peak <= allowance(bytes.len()),
            "{}: reading allocated {peak} bytes for a {}-byte file",
            path.display(),
            bytes.len()
        );
        n += 1;
    }
    n
}

#[test]
fn bad_inputs_allocate_a_small_multiple_of_the_file_size() {
    let root = egregium_testkit::data("bad");
    let mut n = 0;
    for f in Format::ALL {
        n += check_dir(&root.join(f.extension()), |_| Some(f));
    }
    assert!(n > 0, "no bad-input files found under {}", root.display());
}

#[test]
fn good_meshes_allocate_a_small_multiple_of_the_file_size() {
    let dir = egregium_testkit::data("");
    let by_extension = |p: &Path| {
        p.extension()
            .and_then(|e| e.to_str())
            .and_then(Format::from_extension)
    };
    let mut n = check_dir(&dir, by_extension);
    // spot.obj lives in the CLI crate (egregium_testkit::spot), the only mesh there
    let spot = egregium_testkit::spot();
    n += check_dir(spot.parent().unwrap(), |p| {
        (p == spot).then(|| by_extension(p)).flatten()
    });
    assert!(n > 1, "no meshes in {}", dir.display());
}

#[test]
fn realworld_files_allocate_a_small_multiple_of_the_file_size() {
    let dir = egregium_testkit::data("realworld");
    let n = check_dir(&dir, |p| {
        p.extension()
            .and_then(|e| e.to_str())
            .and_then(Format::from_extension)
    });
    assert!(n >= 5, "{n} files in {}", dir.display());
}

/// The OBJ inputs whose bookkeeping grows with the file: many short subdivision tags, tags
/// of many short strings, and faces naming ever larger `vt` indices before any `vt` line
/// (each such corner is a forward reference the lenient reader records).
#[test]
fn tag_and_forward_reference_floods_stay_within_the_allowance() {
    let tags = "t a 0/0/0\n".repeat(100_000);
    let strings = format!("t a 0/0/200000{}\n", " b".repeat(200_000));
    let mut forward = String::new();
    for i in 0..60_000 {
        let k = 3 * i + 1;
        forward.push_str(&format!("f 1/{k} 1/{} 1/{}\n", k + 1, k + 2));
    }
    forward.push_str("v 0 0 0\nvt 0 0\n");
    for (what, text) in [("tags", tags), ("strings", strings), ("forward", forward)] {
        let peak = peak_of_read(text.as_bytes(), Format::Obj);
        eprintln!(
            "{what}: {:.1} bytes allocated per file byte",
            peak as f64 / text.len() as f64
        );
        // Measured 4.7–6.7×: the tags cost a few bytes per argument byte (flat arrays, no
        // allocation per tag or string), the forward references one record per corner. 8×
        // holds that with room for one more vector doubling; a list of the strings, or a
        // String per tag, would break it.
        assert!(
            peak <= 8 * text.len(),
            "{what}: reading allocated {peak} bytes for a {}-byte file",
            text.len()
        );
    }
}
