//! The worker side of `egregium batch`: the hidden `egregium batch-worker` command, which
//! the batch starts `--jobs` times. Each worker reads one request per line on stdin (the
//! mesh's path as a JSON string) and answers one line on stdout, the record's worker part:
//! `{"format":…,"status":"ok"|"error","error":…,"seconds":…,"info":…,…}`, then waits for the
//! next. Stdin closing ends it.
//!
//! A worker limits its own address space (`RLIMIT_AS`) when asked, so that a mesh that
//! allocates without bound makes the allocator fail and the worker abort (the batch records
//! `memory` and starts another); it catches panics (the record says `error`, the worker goes
//! on); and it exits as soon as the batch that started it is gone, even while an analysis
//! runs (a watchdog thread compares its parent's process id), so that killing a batch
//! leaves no worker behind.

use std::io::{self, BufRead, Write};
use std::path::Path;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use clap::Args;
use egregium::io::NonFinite;
use serde::Serialize;

use super::analyses::Analysis;
use crate::input::ReadArgs;

/// Arguments of the hidden `egregium batch-worker`.
#[derive(Debug, Args)]
pub struct WorkerArgs {
    /// The analyses, as `batch --analysis` takes them.
    #[arg(long)]
    pub analysis: String,
    /// The address-space limit in bytes (none when absent).
    #[arg(long)]
    pub memory_limit: Option<u64>,
}

/// The fixed head of a record's worker part (the analyses' members follow it).
#[derive(Serialize)]
struct Head<'a> {
    format: Option<&'static str>,
    status: &'static str,
    error: Option<&'a str>,
    seconds: f64,
}

/// The last panic's message, set by the panic hook and taken by the job that caught it.
static PANIC_MESSAGE: Mutex<Option<String>> = Mutex::new(None);

/// `egregium batch-worker`.
pub fn worker(args: &WorkerArgs) -> Result<()> {
    let analyses = Analysis::parse_list(&args.analysis)?;
    if let Some(bytes) = args.memory_limit {
        limit_address_space(bytes).context("cannot set the worker's memory limit")?;
    }
    watch_parent();
    // Panics become error records: the hook keeps the message instead of printing it.
    std::panic::set_hook(Box::new(|info| {
        let msg = info
            .payload()
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| info.payload().downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".to_owned());
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        *PANIC_MESSAGE.lock().unwrap_or_else(|e| e.into_inner()) = Some(format!("{msg}{at}"));
    }));
    let stdin = io::stdin();
    let mut stdout = io::stdout().lock();
    let mut line = String::new();
    loop {
        line.clear();
        if stdin.lock().read_line(&mut line)? == 0 {
            return Ok(());
        }
        let path: String = serde_json::from_str(line.trim_end())
            .context("batch-worker: a request is the path as a JSON string")?;
        let reply = job(&path, &analyses);
        stdout.write_all(reply.as_bytes())?;
        stdout.write_all(b"\n")?;
        stdout.flush()?;
    }
}

/// One mesh: reads it, runs the analyses, returns the record's worker part as one line.
fn job(path: &str, analyses: &[Analysis]) -> String {
    let start = Instant::now();
    // The format the extension names until the reader says which it read.
    let mut format = egregium::io::Format::from_path(Path::new(path))
        .ok()
        .map(egregium::io::Format::extension);
    let mut members: Vec<(&'static str, String)> = Vec::new();
    let mut errors: Vec<String> = Vec::new();
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| -> Result<()> {
        let loaded = egregium::io::read_with(
            Path::new(path),
            &ReadArgs::default().options(NonFinite::Reject),
        )?;
        format = Some(loaded.format.extension());
        for a in analyses {
            match a.run(path, &loaded.soup) {
                Ok(Some(json)) => members.push((a.key().unwrap_or("?"), json)),
                Ok(None) => {}
                Err(e) => {
                    // `FILE: ANALYSIS: what went wrong`, so that every error starts with
                    // the file (the analyses' own messages name it first).
                    let m = crate::chain_message(&e);
                    let rest = m.strip_prefix(path).and_then(|r| r.strip_prefix(": "));
                    errors.push(format!("{path}: {a}: {}", rest.unwrap_or(&m)));
                }
            }
        }
        Ok(())
    }));
    let mut out_of_memory = false;
    match outcome {
        Ok(Ok(())) => {}
        Ok(Err(e)) => {
            // The reader asks for the file's buffer with `try_reserve`: under the memory
            // limit a file too big for it is an `OutOfMemory` error, not an abort.
            out_of_memory = e.chain().any(|c| {
                c.downcast_ref::<io::Error>()
                    .is_some_and(|x| x.kind() == io::ErrorKind::OutOfMemory)
            });
            errors.push(crate::chain_message(&e));
        }
        Err(_) => {
            let msg = PANIC_MESSAGE
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .take()
                .unwrap_or_default();
            errors.push(format!("{path}: panic: {msg}"));
        }
    }
    let error = (!errors.is_empty()).then(|| crate::one_line(&errors.join("; ")));
    let head = Head {
        format,
        status: match (&error, out_of_memory) {
            (None, _) => "ok",
            (Some(_), true) => "memory",
            (Some(_), false) => "error",
        },
        error: error.as_deref(),
        seconds: start.elapsed().as_secs_f64(),
    };
    let mut out = serde_json::to_string(&head).unwrap_or_else(|_| "{}".to_owned());
    out.pop(); // the closing brace
    for a in analyses {
        let Some(key) = a.key() else { continue };
        out.push_str(",\"");
        out.push_str(key);
        out.push_str("\":");
        match members.iter().find(|(k, _)| *k == key) {
            Some((_, json)) => out.push_str(json),
            None => out.push_str("null"),
        }
    }
    out.push('}');
    out
}

/// Exits the worker when the batch that started it is gone (its parent process changes:
/// the orphan is adopted by init or a subreaper). Checked ten times a second.
fn watch_parent() {
    let parent = std::os::unix::process::parent_id();
    std::thread::spawn(move || {
        loop {
            std::thread::sleep(Duration::from_millis(100));
            if std::os::unix::process::parent_id() != parent {
                std::process::exit(1);
            }
        }
    });
}

/// Sets this process's address-space limit (`RLIMIT_AS`, soft and hard) to `bytes`.
#[cfg(unix)]
fn limit_address_space(bytes: u64) -> io::Result<()> {
    let limit = libc::rlimit {
        rlim_cur: bytes as libc::rlim_t,
        rlim_max: bytes as libc::rlim_t,
    };
    // SAFETY: `setrlimit` reads the `rlimit` struct behind the pointer, which lives on this
    // stack frame for the whole call, and touches no other memory of the process. (std
    // offers no safe way to set a resource limit; the crates that do would add a
    // dependency for this one call.)
    #[allow(unsafe_code)]
    let rc = unsafe { libc::setrlimit(libc::RLIMIT_AS, &limit) };
    if rc == 0 {
        Ok(())
    } else {
        Err(io::Error::last_os_error())
    }
}

#[cfg(not(unix))]
fn limit_address_space(_: u64) -> io::Result<()> {
    Ok(())
}
