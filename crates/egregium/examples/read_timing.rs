//! Times reading one mesh file into a soup (the file read included): the first, fastest and
//! median of `N` reads in this process, each soup dropped before the next.
//! `cargo run --release -p egregium --example read_timing -- FILE [N]`; BENCHMARKS.md runs
//! it in fresh processes, interleaved with the code it compares against.

mod timing;

fn main() {
    let (path, runs) = timing::args("read_timing");
    timing::time_runs("read_timing", &path, runs, "reads", || {
        egregium::io::read(&path)
    });
}
