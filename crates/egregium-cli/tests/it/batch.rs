//! `egregium batch` (issue 20): one record per input whatever the input, the records the
//! single-file commands' `--json` would print, the timeout / memory / crash paths, no
//! worker left behind, and kill-and-resume giving the same records as an uninterrupted run.

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::{CUBE_OBJ, TETRA_OBJ, TempDir, assert_diagnosis_keys, egregium, test_data};

/// The records of every shard in `out`, in shard order, each line checked to be JSON.
fn records(out: &Path) -> Vec<Value> {
    let mut names: Vec<String> = std::fs::read_dir(out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with("part-") && n.ends_with(".jsonl"))
        .collect();
    names.sort();
    let mut v = Vec::new();
    for n in names {
        let text = std::fs::read_to_string(out.join(&n)).unwrap();
        assert!(text.ends_with('\n') || text.is_empty(), "{n}: torn shard");
        for (i, l) in text.lines().enumerate() {
            v.push(
                serde_json::from_str(l)
                    .unwrap_or_else(|e| panic!("{n} line {}: not JSON ({e}): {l}", i + 1)),
            );
        }
    }
    v
}

/// The record keys, in order, for the analyses `keys`.
#[track_caller]
fn assert_record_keys(r: &Value, keys: &[&str]) {
    let got: Vec<&str> = r.as_object().unwrap().keys().map(String::as_str).collect();
    let mut want = vec![
        "path", "size", "sha256", "format", "status", "error", "seconds",
    ];
    want.extend(keys);
    // serde_json's map is sorted here (no preserve_order), so compare as sets; the order
    // on disk is checked on the raw text in `records_match_the_single_file_commands`.
    let mut g = got.clone();
    g.sort_unstable();
    want.sort_unstable();
    assert_eq!(g, want, "{r}");
}

/// Process ids of the live children of `pid` (Linux /proc).
fn children(pid: u32) -> Vec<u32> {
    let mut out = Vec::new();
    let Ok(dir) = std::fs::read_dir("/proc") else {
        return out;
    };
    for e in dir.flatten() {
        let Ok(p) = e.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(format!("/proc/{p}/stat")) else {
            continue;
        };
        // pid (comm) state ppid …: comm may hold spaces, so split after the last ')'.
        let Some(rest) = stat.rsplit_once(')').map(|x| x.1) else {
            continue;
        };
        let f: Vec<&str> = rest.split_whitespace().collect();
        if f.get(1).and_then(|x| x.parse::<u32>().ok()) == Some(pid) {
            out.push(p);
        }
    }
    out
}

/// Whether a process `pid` that was a batch worker still runs.
fn worker_alive(pid: u32) -> bool {
    let cmd = std::fs::read(format!("/proc/{pid}/cmdline")).unwrap_or_default();
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
    let zombie = stat
        .rsplit_once(')')
        .is_some_and(|(_, r)| r.trim_start().starts_with('Z'));
    !zombie && String::from_utf8_lossy(&cmd).contains("batch-worker")
}

/// Starts `egregium ARGS` in `dir` without waiting.
fn spawn(dir: &Path, args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_egregium"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Waits for `child`, noting every worker it had; returns its output and the workers.
fn wait_noting_workers(mut child: Child) -> (std::process::Output, HashSet<u32>) {
    let mut seen = HashSet::new();
    let pid = child.id();
    // Drain the pipes meanwhile so that a chatty child cannot block on them.
    let mut so = child.stdout.take().unwrap();
    let mut se = child.stderr.take().unwrap();
    let t1 = std::thread::spawn(move || {
        let mut s = Vec::new();
        std::io::Read::read_to_end(&mut so, &mut s).unwrap();
        s
    });
    let t2 = std::thread::spawn(move || {
        let mut s = Vec::new();
        std::io::Read::read_to_end(&mut se, &mut s).unwrap();
        s
    });
    let status = loop {
        seen.extend(children(pid));
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let out = std::process::Output {
        status,
        stdout: t1.join().unwrap(),
        stderr: t2.join().unwrap(),
    };
    (out, seen)
}

/// A tiny deterministic generator (xorshift64*), so that the variants are the same each run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

/// Writes the generated variants into `dir`: a few hundred small meshes, good and bad, and
/// the files that hang or exhaust a naive reader. Returns (good ones, known-bad ones).
fn variants(dir: &Path) -> (Vec<PathBuf>, Vec<PathBuf>) {
    std::fs::create_dir_all(dir).unwrap();
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let (mut good, mut bad) = (Vec::new(), Vec::new());
    let cow = std::fs::read(test_data().join("cow.obj")).unwrap();
    // Scaled and moved tetrahedra and cubes: all readable.
    for i in 0..120 {
        let base = if i % 2 == 0 { TETRA_OBJ } else { CUBE_OBJ };
        let s = 10f64.powi(rng.below(17) as i32 - 8);
        let d = rng.below(1000) as f64;
        let text: String = base
            .lines()
            .map(|l| match l.strip_prefix("v ") {
                Some(v) => {
                    let c: Vec<f64> = v.split(' ').map(|x| x.parse().unwrap()).collect();
                    format!("v {} {} {}\n", c[0] * s + d, c[1] * s, c[2] * s - d)
                }
                None => format!("{l}\n"),
            })
            .collect();
        let p = dir.join(format!("good/v{i:03}.obj"));
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, text).unwrap();
        good.push(p);
    }
    // The cow cut at random bytes: some read, some do not; one record each.
    for i in 0..60 {
        let n = rng.below(cow.len() as u64) as usize;
        std::fs::write(dir.join(format!("cut/cow{i:02}.obj")).tap_dir(), &cow[..n]).unwrap();
    }
    // Random bytes under every mesh extension.
    for i in 0..80 {
        let ext = ["obj", "ply", "stl", "off"][i % 4];
        let n = 1 + rng.below(3000) as usize;
        let bytes: Vec<u8> = (0..n).map(|_| rng.next() as u8).collect();
        std::fs::write(dir.join(format!("noise/n{i:02}.{ext}")).tap_dir(), bytes).unwrap();
    }
    // PLY headers declaring absurd counts, ASCII and binary.
    for i in 0..30 {
        let count = 10u64.pow(6 + (i % 13) as u32);
        let enc = if i % 2 == 0 {
            "ascii"
        } else {
            "binary_little_endian"
        };
        let p = dir.join(format!("counts/c{i:02}.ply")).tap_dir();
        std::fs::write(
            &p,
            format!(
                "ply\nformat {enc} 1.0\nelement vertex {count}\nproperty float x\n\
                 property float y\nproperty float z\nelement face 1\n\
                 property list uchar int vertex_indices\nend_header\n0 0 0\n"
            ),
        )
        .unwrap();
        bad.push(p);
    }
    // The three that hang or exhaust a naive reader.
    let p = dir.join("naive/billion.ply").tap_dir();
    std::fs::write(
        &p,
        "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\n\
         property float y\nproperty float z\nend_header\n0 0 0\n",
    )
    .unwrap();
    bad.push(p);
    let p = dir.join("naive/sparse_1gb.stl");
    // 1 GiB of zeros that takes no disk: a binary STL header declaring 0 facets, then
    // far too many bytes.
    std::fs::File::create(&p).unwrap().set_len(1 << 30).unwrap();
    bad.push(p);
    let p = dir.join("naive/long_line.obj");
    let mut line = String::with_capacity(50 << 20);
    line.push('v');
    while line.len() < 50 << 20 {
        line.push_str(" 1.5");
    }
    line.push_str("\nv 0 1 0\nv 1 0 0\nf 1 2 3\n");
    std::fs::write(&p, line).unwrap();
    bad.push(p);
    (good, bad)
}

/// Creates the parent folder of a path and gives the path back.
trait TapDir {
    fn tap_dir(self) -> Self;
}

impl TapDir for PathBuf {
    fn tap_dir(self) -> Self {
        std::fs::create_dir_all(self.parent().unwrap()).unwrap();
        self
    }
}

/// Every mesh file under `dir` (by extension), as the batch finds them.
fn mesh_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            mesh_files(&p, out);
        } else if p.extension().and_then(|e| e.to_str()).is_some_and(|e| {
            ["obj", "ply", "stl", "off", "coff", "noff"].contains(&e.to_ascii_lowercase().as_str())
        }) {
            out.push(p);
        }
    }
}

#[test]
fn batch_corpus_every_input_gets_exactly_one_record_and_no_worker_is_left() {
    let t = TempDir::new("batch-corpus");
    let (good, bad) = variants(&t.path("gen"));
    // The project's meshes: tests/data (with its bad-input fixtures), the crates' test
    // data, and ../shared/meshes where this checkout has it.
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut folders = vec![t.path("gen"), test_data()];
    for e in std::fs::read_dir(root.join("crates")).unwrap().flatten() {
        let d = e.path().join("tests/data");
        if d.is_dir() {
            folders.push(d);
        }
    }
    let shared = root.join("../shared/meshes");
    if shared.is_dir() {
        folders.push(shared);
    }
    // A list of paths, with a comment, a path named twice (one record) and a missing file.
    let list = t.write(
        "list.txt",
        format!(
            "# listed\n{}\n{}\n{}\n",
            good[0].display(),
            t.path("gen/missing.obj").display(),
            good[0].display()
        ),
    );
    let mut expected: Vec<PathBuf> = Vec::new();
    for f in &folders {
        let mut v = Vec::new();
        mesh_files(f, &mut v);
        v.sort();
        expected.extend(v);
    }
    expected.push(t.path("gen/missing.obj"));
    let expected: Vec<String> = {
        let mut seen = HashSet::new();
        expected
            .into_iter()
            .map(|p| p.display().to_string())
            .filter(|p| seen.insert(p.clone()))
            .collect()
    };
    let out = t.path("out");
    let mut args: Vec<String> = folders.iter().map(|p| p.display().to_string()).collect();
    args.push(list.display().to_string());
    args.extend(
        [
            "-o",
            out.to_str().unwrap(),
            "--jobs",
            "2",
            "--shard-size",
            "100",
            "--timeout",
            "60",
            "--json",
        ]
        .map(String::from),
    );
    let mut argv = vec!["batch".to_owned()];
    argv.extend(args);
    let argv: Vec<&str> = argv.iter().map(String::as_str).collect();
    let (o, workers) = wait_noting_workers(spawn(t.dir(), &argv));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{stdout}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(!workers.is_empty(), "the batch ran workers");
    let leftover: Vec<u32> = workers.into_iter().filter(|&p| worker_alive(p)).collect();
    assert!(leftover.is_empty(), "workers still running: {leftover:?}");

    let recs = records(&out);
    let paths: Vec<String> = recs
        .iter()
        .map(|r| r["path"].as_str().unwrap().to_owned())
        .collect();
    // Exactly one record per input, in input order.
    assert_eq!(paths, expected);
    let by_path: BTreeMap<&str, &Value> = recs
        .iter()
        .map(|r| (r["path"].as_str().unwrap(), r))
        .collect();
    for r in &recs {
        assert_record_keys(r, &["info"]);
        match r["status"].as_str().unwrap() {
            "ok" => {
                assert!(r["error"].is_null(), "{r}");
                assert_diagnosis_keys(&r["info"], r["path"].as_str().unwrap());
                assert_eq!(r["sha256"].as_str().unwrap().len(), 64);
            }
            "error" => {
                let e = r["error"].as_str().unwrap();
                assert!(
                    e.starts_with(r["path"].as_str().unwrap()),
                    "errors name the file: {r}"
                );
                assert!(r["info"].is_null());
            }
            other => panic!("no timeout or memory expected here, got {other}: {r}"),
        }
    }
    for p in &good {
        assert_eq!(
            by_path[p.to_str().unwrap()]["status"],
            "ok",
            "{}",
            p.display()
        );
    }
    for p in &bad {
        assert_eq!(
            by_path[p.to_str().unwrap()]["status"],
            "error",
            "{}",
            p.display()
        );
    }
    let sparse = by_path[t.path("gen/naive/sparse_1gb.stl").to_str().unwrap()];
    assert_eq!(sparse["size"], 1u64 << 30);
    let missing = by_path[t.path("gen/missing.obj").to_str().unwrap()];
    assert_eq!(missing["status"], "error");
    assert!(missing["sha256"].is_null());
    // The project's bad-input fixtures: the record agrees with `egregium info` on each
    // (ok where info reads it, else the same one-line error).
    let bad_dir = test_data().join("bad");
    for (path, r) in &by_path {
        if !Path::new(path).starts_with(&bad_dir) {
            continue;
        }
        let info = egregium(t.dir(), ["info", *path, "--json"]);
        match info.code {
            Some(0) => {
                assert_eq!(r["status"], "ok", "{path}");
                assert_eq!(r["info"], info.json(), "{path}");
            }
            _ => {
                assert_eq!(r["status"], "error", "{path}");
                let line = info.stderr.lines().last().unwrap_or_default();
                assert_eq!(
                    Some(line.strip_prefix("egregium: ").unwrap_or(line)),
                    r["error"].as_str(),
                    "{path}"
                );
            }
        }
    }
    // The manifest and the summary.
    let m: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(m["complete"], true);
    assert_eq!(m["analyses"], serde_json::json!(["info"]));
    assert_eq!(m["n_inputs"], expected.len());
    let n_shards = expected.len().div_ceil(100);
    assert_eq!(m["shards"].as_array().unwrap().len(), n_shards);
    assert_eq!(m["shards"][0]["name"], "part-00000.jsonl");
    let s: Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(s["n_records"], expected.len());
    let n_err = recs.iter().filter(|r| r["status"] == "error").count();
    assert_eq!(s["status"]["error"], n_err);
    assert_eq!(s["status"]["ok"], expected.len() - n_err);
    assert_eq!(s["slowest"].as_array().unwrap().len(), 5);
    assert!(s["common_errors"][0]["count"].as_u64().unwrap() >= 2, "{s}");
    // No temporary file is left.
    for e in std::fs::read_dir(&out).unwrap().flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        assert!(!n.starts_with('.'), "left behind: {n}");
    }
}

/// The records of a batch without `seconds` (the one member that varies between runs),
/// as sorted JSON texts.
fn comparable(out: &Path) -> Vec<String> {
    let mut v: Vec<String> = records(out)
        .into_iter()
        .map(|mut r| {
            r.as_object_mut().unwrap().remove("seconds");
            r.to_string()
        })
        .collect();
    v.sort();
    v
}

#[test]
fn batch_killed_at_any_moment_and_resumed_gives_the_records_of_an_uninterrupted_run() {
    let t = TempDir::new("batch-resume");
    let (good, _) = variants(&t.path("gen"));
    // Slow enough to be killed mid-run: the test-only `debug-slow:/` makes every mesh take
    // 20 ms more (every path holds a `/`).
    let gen_dir = t.path("gen");
    let gen_dir = gen_dir.to_str().unwrap();
    let common = [
        "--analysis",
        "info,curvature-summary,debug-slow:/",
        "--jobs",
        "2",
        "--shard-size",
        "7",
    ];
    let whole = t.path("whole");
    let mut a = vec!["batch", gen_dir, "-o", whole.to_str().unwrap()];
    a.extend(common);
    let (o, _) = wait_noting_workers(spawn(t.dir(), &a));
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let want = comparable(&whole);
    assert!(want.len() > good.len());

    let cut = t.path("cut");
    let mut a = vec!["batch", gen_dir, "-o", cut.to_str().unwrap()];
    a.extend(common);
    let mut resumed = a.clone();
    resumed.push("--resume");
    // Kill it three times at different moments (after 1, 3 and 6 shards, or at once when
    // it gets there first), resuming each time; the last run completes.
    let mut kills = 0;
    for (round, shards_before_kill) in [1usize, 3, 6].into_iter().enumerate() {
        let mut child = spawn(t.dir(), if round == 0 { &a } else { &resumed });
        let pid = child.id();
        let mut workers = HashSet::new();
        let deadline = Instant::now() + Duration::from_secs(120);
        let finished = loop {
            workers.extend(children(pid));
            if child.try_wait().unwrap().is_some() {
                break true;
            }
            let n = std::fs::read_dir(&cut)
                .map(|d| {
                    d.flatten()
                        .filter(|e| e.file_name().to_string_lossy().starts_with("part-"))
                        .count()
                })
                .unwrap_or(0);
            if n >= shards_before_kill || Instant::now() > deadline {
                break false;
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        if !finished {
            child.kill().unwrap(); // SIGKILL
            child.wait().unwrap();
            kills += 1;
            // Its workers notice within a fraction of a second and exit.
            let t0 = Instant::now();
            while workers.iter().any(|&p| worker_alive(p)) && t0.elapsed() < Duration::from_secs(5)
            {
                std::thread::sleep(Duration::from_millis(20));
            }
            let alive: Vec<_> = workers.iter().filter(|&&p| worker_alive(p)).collect();
            assert!(
                alive.is_empty(),
                "workers outlived a killed batch: {alive:?}"
            );
            // Every shard on disk is whole: each line parses.
            records(&cut);
        }
    }
    assert!(kills >= 1, "the batch was killed at least once");
    let r = egregium(t.dir(), &resumed).success();
    assert!(r.stdout.contains("already recorded"), "{r:#?}");
    assert_eq!(comparable(&cut), want, "same records, each mesh once");
    // Resuming a complete batch does nothing more.
    let r = egregium(t.dir(), resumed.iter().copied().chain(["--json"])).success();
    let s = r.json();
    assert_eq!(s["run"]["n_processed"], 0, "{s}");
    assert_eq!(s["n_records"], want.len());
    assert_eq!(comparable(&cut), want);
}

#[test]
fn batch_hangs_allocations_panics_and_crashes_become_records_and_the_run_goes_on() {
    let t = TempDir::new("batch-limits");
    for name in ["a", "hang", "b", "eat", "c", "boom", "d", "quit", "e"] {
        t.write(&format!("in/{name}.obj").tap_dir_in(&t), TETRA_OBJ);
    }
    // A real input too big for the limit: the reader's buffer cannot be had (1 GiB of
    // zeros that take no disk, against a 256 MiB limit).
    std::fs::File::create(t.path("in/sparse.obj"))
        .unwrap()
        .set_len(1 << 30)
        .unwrap();
    // The test-only analyses (hidden from --help) misbehave on the meshes whose path holds
    // the text: no real input hangs or allocates without bound, the readers see to that.
    let r = egregium(
        t.dir(),
        [
            "batch",
            "in",
            "-o",
            "out",
            "--analysis",
            "info,debug-sleep:hang,debug-alloc:eat,debug-panic:boom,debug-exit:quit",
            "--timeout",
            "4",
            "--memory-limit",
            "256M",
            "--jobs",
            "2",
            "--json",
        ],
    )
    .success();
    let recs = records(&t.path("out"));
    let status: BTreeMap<String, (String, String)> = recs
        .iter()
        .map(|r| {
            (
                r["path"].as_str().unwrap().to_owned(),
                (
                    r["status"].as_str().unwrap().to_owned(),
                    r["error"].as_str().unwrap_or("").to_owned(),
                ),
            )
        })
        .collect();
    let st = |n: &str| status[&format!("in/{n}.obj")].clone();
    for n in ["a", "b", "c", "d", "e"] {
        assert_eq!(st(n).0, "ok", "{n}: {:?}", st(n));
    }
    assert_eq!(st("hang").0, "timeout");
    assert!(
        st("hang").1.contains("time limit (4 s)"),
        "{:?}",
        st("hang")
    );
    assert_eq!(st("eat").0, "memory");
    assert!(st("eat").1.contains("out of memory"), "{:?}", st("eat"));
    assert_eq!(st("sparse").0, "memory", "{:?}", st("sparse"));
    assert!(
        st("sparse").1.contains("out of memory"),
        "{:?}",
        st("sparse")
    );
    assert_eq!(st("boom").0, "error");
    assert!(
        st("boom").1.contains("panic: debug-panic"),
        "{:?}",
        st("boom")
    );
    assert_eq!(st("quit").0, "error");
    assert!(
        st("quit").1.contains("exited unexpectedly"),
        "{:?}",
        st("quit")
    );
    let s = r.json();
    assert_eq!(s["status"]["ok"], 5);
    assert_eq!(s["status"]["timeout"], 1);
    assert_eq!(s["status"]["memory"], 2);
    assert_eq!(s["status"]["error"], 2);
    // The hang ran its 4 s before it was killed: among the slowest, with at least that.
    let hang = s["slowest"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["path"] == "in/hang.obj")
        .unwrap_or_else(|| panic!("{s}"));
    assert!(hang["seconds"].as_f64().unwrap() >= 4.0, "{s}");
}

/// Writes relative to a temp dir, creating parent folders.
trait TapDirIn {
    fn tap_dir_in(self, t: &TempDir) -> Self;
}

impl TapDirIn for String {
    fn tap_dir_in(self, t: &TempDir) -> Self {
        std::fs::create_dir_all(t.path(&self).parent().unwrap()).unwrap();
        self
    }
}

#[test]
fn batch_records_match_the_single_file_commands() {
    let t = TempDir::new("batch-same");
    std::fs::copy(test_data().join("cow.obj"), t.path("cow.obj")).unwrap();
    let r = egregium(
        t.dir(),
        [
            "batch",
            "cow.obj",
            "-o",
            "out",
            "--analysis",
            "info,curvature-summary,normalize,symmetry,spectrum:4",
        ],
    )
    .success();
    assert!(r.stdout.contains("1 ok"), "{r:#?}");
    let text = std::fs::read_to_string(t.path("out/part-00000.jsonl")).unwrap();
    // The members in their documented order, on the raw line.
    let order = [
        "\"path\"",
        "\"size\"",
        "\"sha256\"",
        "\"format\"",
        "\"status\"",
        "\"error\"",
        "\"seconds\"",
        "\"info\"",
        "\"curvature_summary\"",
        "\"normalize\"",
        "\"symmetry\"",
        "\"spectrum\"",
    ];
    let at: Vec<usize> = order.iter().map(|k| text.find(k).unwrap()).collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "member order: {at:?}");
    let rec = &records(&t.path("out"))[0];
    assert_eq!(rec["status"], "ok", "{rec}");
    assert_eq!(rec["format"], "obj");
    assert_eq!(
        rec["size"],
        std::fs::metadata(t.path("cow.obj")).unwrap().len()
    );
    let single = |args: &[&str]| egregium(t.dir(), args).success().json();
    assert_eq!(rec["info"], single(&["info", "cow.obj", "--json"]));
    assert_eq!(
        rec["curvature_summary"],
        single(&["curvature", "cow.obj", "--json"])
    );
    assert_eq!(rec["symmetry"], single(&["symmetry", "cow.obj", "--json"]));
    assert_eq!(
        rec["spectrum"],
        single(&["spectrum", "cow.obj", "--k", "4", "--json"])
    );
    let mut n = single(&["normalize", "cow.obj", "-o", "n.obj", "--json"]);
    assert_eq!(n["output"], "n.obj");
    n["output"] = Value::Null; // a batch writes no mesh
    assert_eq!(rec["normalize"], n);
}

#[test]
fn batch_refuses_what_it_cannot_do_with_one_line() {
    let t = TempDir::new("batch-usage");
    t.write("a.obj", TETRA_OBJ);
    egregium(t.dir(), ["batch", "a.obj", "-o", "out"]).success();
    let line = crate::error_line(egregium(t.dir(), ["batch", "a.obj", "-o", "out"]));
    assert!(
        line.contains("out: holds a batch already") && line.contains("--resume"),
        "{line}"
    );
    let line = crate::error_line(egregium(
        t.dir(),
        [
            "batch",
            "a.obj",
            "-o",
            "out",
            "--resume",
            "--analysis",
            "info,normalize",
        ],
    ));
    assert!(
        line.contains("ran --analysis info, not info,normalize"),
        "{line}"
    );
    let line = crate::error_line(egregium(
        t.dir(),
        ["batch", "a.obj", "-o", "o2", "--analysis", "colour"],
    ));
    assert!(line.contains("unknown analysis `colour`"), "{line}");
    let line = crate::error_line(egregium(t.dir(), ["batch", "nope", "-o", "o3"]));
    assert!(line.starts_with("egregium: nope: "), "{line}");
    let line = crate::error_line(egregium(
        t.dir(),
        ["batch", "a.obj", "-o", "o4", "--memory-limit", "lots"],
    ));
    assert!(line.contains("--memory-limit lots"), "{line}");
    let line = crate::error_line(egregium(
        t.dir(),
        ["batch", "a.obj", "-o", "o5", "--jobs", "0"],
    ));
    assert!(line.contains("--jobs"), "{line}");
}
