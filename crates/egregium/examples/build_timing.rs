//! Times the soup → half-edge mesh build of one file: the first, fastest and median of `N`
//! builds in this process, each mesh dropped before the next (as `time_ops` does, so the
//! allocator's handling of the freed ~60 MB shows in the median; the fastest is the build
//! least disturbed). `cargo run --release -p egregium --example build_timing -- FILE [N]`;
//! BENCHMARKS.md runs it in fresh processes, interleaved with the code it compares against.

mod timing;

use egregium::core::SurfaceMesh;

fn main() {
    let (path, runs) = timing::args("build_timing");
    let soup = match egregium::io::read(&path) {
        Ok(l) => l.soup,
        Err(e) => {
            eprintln!("build_timing: {e}");
            std::process::exit(2);
        }
    };
    timing::time_runs("build_timing", &path, runs, "builds", || {
        SurfaceMesh::from_soup(&soup)
    });
}
