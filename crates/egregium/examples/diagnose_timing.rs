//! Times the diagnosis of one mesh file (the soup read once, outside the timed loop): the
//! first, fastest and median of `N` diagnoses in this process.
//! `cargo run --release -p egregium --example diagnose_timing -- FILE [N]`; BENCHMARKS.md
//! runs it in fresh processes, interleaved with the code it compares against.

mod timing;

use egregium::core::diagnosis::diagnose;

fn main() {
    let (path, runs) = timing::args("diagnose_timing");
    let soup = match egregium::io::read(&path) {
        Ok(l) => l.soup,
        Err(e) => {
            eprintln!("diagnose_timing: {e}");
            std::process::exit(2);
        }
    };
    timing::time_runs("diagnose_timing", &path, runs, "diagnoses", || {
        Ok::<_, std::convert::Infallible>(diagnose(&soup))
    });
}
