//! The output folder of a batch: shards `part-00000.jsonl`, … (each written under a
//! temporary name and renamed when complete, so a shard is whole or absent) and
//! `manifest.json` (rewritten the same way after every shard).
//!
//! Resuming trusts the shard files, not the manifest: a batch killed between renaming a
//! shard and rewriting the manifest has a shard the manifest does not list yet, and its
//! records count as done.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use egregium::io::atomic::write_atomically;
use serde::{Deserialize, Serialize};

use super::pool::Status;

/// The manifest's name in OUT_DIR.
const MANIFEST: &str = "manifest.json";

/// `manifest.json`.
#[derive(Debug, Default, Serialize, Deserialize)]
pub struct Manifest {
    /// The version of egregium that wrote it (the last run's).
    pub egregium_version: String,
    /// INPUTS as given to the last run.
    pub inputs: Vec<String>,
    /// How many meshes those INPUTS named.
    pub n_inputs: usize,
    /// The analyses, as `--analysis` names them.
    pub analyses: Vec<String>,
    /// `--shard-size` of the last run.
    pub shard_size: usize,
    /// The finished shards, in order.
    pub shards: Vec<ShardInfo>,
    /// Whether the last run finished (every input has a record).
    pub complete: bool,
}

/// One finished shard.
#[derive(Debug, Serialize, Deserialize)]
pub struct ShardInfo {
    /// Its file name in OUT_DIR.
    pub name: String,
    /// How many records it holds.
    pub records: usize,
}

/// What the summary reads of a record.
#[derive(Debug, Deserialize)]
pub struct Brief {
    pub path: String,
    #[serde(default)]
    pub sha256: Option<String>,
    pub status: Status,
    #[serde(default)]
    pub error: Option<String>,
    #[serde(default)]
    pub seconds: f64,
}

/// An open output folder.
pub struct Store {
    pub dir: PathBuf,
    pub manifest: Manifest,
    /// `(path, sha256)` of every record in the shards (`sha256` empty where the file could
    /// not be read).
    pub recorded: HashSet<(String, String)>,
    /// The next shard's number.
    next: usize,
}

/// The number of a shard file name `part-NNNNN.jsonl`.
fn shard_number(name: &str) -> Option<usize> {
    let digits = name.strip_prefix("part-")?.strip_suffix(".jsonl")?;
    (digits.len() >= 5 && digits.bytes().all(|b| b.is_ascii_digit()))
        .then(|| digits.parse().ok())
        .flatten()
}

/// The shard file name of number `i`.
fn shard_name(i: usize) -> String {
    format!("part-{i:05}.jsonl")
}

impl Store {
    /// Opens (creating it if needed) OUT_DIR. Without `resume`, a folder that holds a
    /// batch is an error; with it, its shards are read (and the manifest's analyses must
    /// be `analyses`). Temporary files of an interrupted write are removed.
    pub fn open(dir: &Path, resume: bool, analyses: &[String]) -> Result<Self> {
        std::fs::create_dir_all(dir).with_context(|| dir.display().to_string())?;
        let mut shards: Vec<(usize, String)> = Vec::new();
        for e in std::fs::read_dir(dir).with_context(|| dir.display().to_string())? {
            let e = e.with_context(|| dir.display().to_string())?;
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') && name.ends_with(".egregium-partial") {
                // A shard or manifest being written when the batch was killed.
                let _ = std::fs::remove_file(e.path());
            } else if let Some(i) = shard_number(&name) {
                shards.push((i, name));
            }
        }
        shards.sort();
        let manifest_path = dir.join(MANIFEST);
        let has_manifest = manifest_path.exists();
        if (has_manifest || !shards.is_empty()) && !resume {
            bail!(
                "{}: holds a batch already ({}); --resume completes it, or choose another folder",
                dir.display(),
                if has_manifest {
                    MANIFEST
                } else {
                    "part-*.jsonl"
                }
            );
        }
        if has_manifest {
            let text = std::fs::read_to_string(&manifest_path)
                .with_context(|| manifest_path.display().to_string())?;
            let m: Manifest = serde_json::from_str(&text)
                .with_context(|| format!("{}: not a batch manifest", manifest_path.display()))?;
            if m.analyses != analyses {
                bail!(
                    "{}: the batch there ran --analysis {}, not {}; resume it with the same \
                     analyses, or choose another folder",
                    dir.display(),
                    m.analyses.join(","),
                    analyses.join(",")
                );
            }
        }
        let mut store = Self {
            dir: dir.to_path_buf(),
            manifest: Manifest::default(),
            recorded: HashSet::new(),
            next: shards.last().map_or(0, |(i, _)| i + 1),
        };
        for (_, name) in shards {
            let records = store.read_shard(&name)?;
            for r in &records {
                store
                    .recorded
                    .insert((r.path.clone(), r.sha256.clone().unwrap_or_default()));
            }
            store.manifest.shards.push(ShardInfo {
                name,
                records: records.len(),
            });
        }
        Ok(store)
    }

    fn read_shard(&self, name: &str) -> Result<Vec<Brief>> {
        let path = self.dir.join(name);
        let text = std::fs::read_to_string(&path).with_context(|| path.display().to_string())?;
        text.lines()
            .enumerate()
            .map(|(i, l)| {
                serde_json::from_str(l).with_context(|| {
                    format!("{}: not a batch record (line {})", path.display(), i + 1)
                })
            })
            .collect()
    }

    /// Every record of the finished shards.
    pub fn read_all(&self) -> Result<Vec<Brief>> {
        let mut out = Vec::new();
        for s in &self.manifest.shards {
            out.extend(self.read_shard(&s.name)?);
        }
        Ok(out)
    }

    /// Writes the next shard (whole, or not at all) and then the manifest.
    pub fn write_shard(&mut self, lines: &[String]) -> Result<()> {
        let name = shard_name(self.next);
        let path = self.dir.join(&name);
        write_atomically(
            &path,
            |e| anyhow::Error::new(e).context(path.display().to_string()),
            |w| {
                for l in lines {
                    w.write_all(l.as_bytes())?;
                    w.write_all(b"\n")?;
                }
                Ok(())
            },
        )?;
        self.next += 1;
        self.manifest.shards.push(ShardInfo {
            name,
            records: lines.len(),
        });
        self.write_manifest()
    }

    /// Writes `manifest.json` (whole, or not at all).
    pub fn write_manifest(&self) -> Result<()> {
        let path = self.dir.join(MANIFEST);
        let text = serde_json::to_string_pretty(&self.manifest)?;
        write_atomically(
            &path,
            |e| anyhow::Error::new(e).context(path.display().to_string()),
            |w| {
                w.write_all(text.as_bytes())?;
                w.write_all(b"\n")?;
                Ok(())
            },
        )
    }
}
