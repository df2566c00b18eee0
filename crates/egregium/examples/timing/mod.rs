//! What `build_timing`, `read_timing` and `diagnose_timing` share: their arguments, the timed
//! loop and its one-line summary.

use std::fmt::Display;
use std::time::Instant;

/// `FILE [N]` from the command line (`N` defaults to 15, at least 1); exits with status 2
/// and a usage line naming `example` when `FILE` is missing.
pub fn args(example: &str) -> (String, usize) {
    let mut args = std::env::args().skip(1);
    let (Some(path), runs) = (args.next(), args.next()) else {
        eprintln!("usage: {example} FILE [N]");
        std::process::exit(2);
    };
    (
        path,
        runs.and_then(|r| r.parse().ok()).unwrap_or(15usize).max(1),
    )
}

/// Runs `op` `runs` times (each result dropped before the next) and prints the first,
/// fastest and median time as `{path}: … of {runs} {what}`; on an error, prints it after
/// `example:` and exits with status 2.
pub fn time_runs<T, E: Display>(
    example: &str,
    path: &str,
    runs: usize,
    what: &str,
    mut op: impl FnMut() -> Result<T, E>,
) {
    let mut ms = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t = Instant::now();
        let out = op();
        ms.push(t.elapsed().as_secs_f64() * 1e3);
        if let Err(e) = out {
            eprintln!("{example}: {e}");
            std::process::exit(2);
        }
    }
    let first = ms[0];
    ms.sort_by(f64::total_cmp);
    println!(
        "{path}: first {first:.1} ms, fastest {:.1} ms, median {:.1} ms of {runs} {what}",
        ms[0],
        ms[runs / 2]
    );
}
