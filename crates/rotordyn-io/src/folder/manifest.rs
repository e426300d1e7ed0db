//! The manifest of an output folder (`manifest.json`): which files each command's latest run
//! wrote, with the size and SHA-256 of each as written, so that a later run removes only its own
//! files and only while they are as it left them.
//!
//! The manifest is read back as untrusted input: a `manifest.json` that is not one of this
//! tool's (unreadable, larger than [`MAX_BYTES`], not JSON, `tool` not `rotordyn`) is refused
//! with an error (exit status 2) rather than overwritten; a listed name that is not a plain
//! file name of the folder is ignored.

use crate::digest::{is_sha, sha256_hex};
use crate::error::ConfigError;
use anyhow::Result;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Name of the manifest in an output folder.
pub const MANIFEST: &str = "manifest.json";

/// The largest manifest read back (bytes): a folder's manifest lists a few hundred names.
pub const MAX_BYTES: u64 = 16 << 20;

/// What a run wrote into a file: its size and SHA-256, as lower-case hex.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Written {
    /// Size (bytes).
    pub bytes: u64,
    /// SHA-256 of the content (64 hex digits).
    pub sha256: String,
}

impl Written {
    /// The record of `content`.
    pub fn of(content: &[u8]) -> Self {
        Written {
            bytes: content.len() as u64,
            sha256: sha256_hex(content),
        }
    }

    /// Whether the plain file at `path` (not a link) still holds what was written.
    pub fn matches(&self, path: &Path) -> bool {
        let Ok(meta) = std::fs::symlink_metadata(path) else {
            return false;
        };
        if !meta.is_file() || meta.len() != self.bytes {
            return false;
        }
        std::fs::read(path).is_ok_and(|c| sha256_hex(&c) == self.sha256)
    }
}

/// One command's latest run in a folder.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RunEntry {
    /// The command (`sweep`, `report`, …).
    pub command: String,
    /// Whether the run ended normally.
    pub complete: bool,
    /// The files it wrote that are on disk: the name, and what was written where the file was
    /// written whole (`None` for a file streamed as it grows, e.g. `sweep.csv.partial`).
    pub files: BTreeMap<String, Option<Written>>,
}

/// Whether `name` can be a file of the folder: a plain name, no separator, not `.`/`..`.
fn plain_name(name: &str) -> bool {
    !name.is_empty()
        && name != "."
        && name != ".."
        && !name.contains(['/', '\\', '\0'])
        && name.len() <= 255
}

impl RunEntry {
    /// The run as it is written into the manifest: `files` (the names, as before) and
    /// `written` (name → `{bytes, sha256}` for the files written whole).
    pub fn to_json(&self) -> serde_json::Value {
        let written: serde_json::Map<String, serde_json::Value> = self
            .files
            .iter()
            .filter_map(|(n, w)| {
                w.as_ref().map(|w| {
                    (
                        n.clone(),
                        serde_json::json!({ "bytes": w.bytes, "sha256": w.sha256 }),
                    )
                })
            })
            .collect();
        serde_json::json!({
            "command": self.command,
            "complete": self.complete,
            "files": self.files.keys().collect::<Vec<_>>(),
            "written": written,
        })
    }

    /// A run read back; `None` where `command` or `complete` is missing. Names that are not
    /// plain file names are dropped; a `written` record that is not well formed is dropped (the
    /// file is then not removed by a later run).
    pub fn from_json(v: &serde_json::Value) -> Option<Self> {
        let written = v.get("written").and_then(|w| w.as_object());
        let record = |name: &str| -> Option<Written> {
            let w = written?.get(name)?;
            let bytes = w.get("bytes")?.as_u64()?;
            let sha256 = w.get("sha256")?.as_str()?.to_ascii_lowercase();
            is_sha(&sha256).then_some(Written { bytes, sha256 })
        };
        Some(RunEntry {
            command: v.get("command")?.as_str()?.to_string(),
            complete: v.get("complete")?.as_bool()?,
            files: v
                .get("files")?
                .as_array()?
                .iter()
                .filter_map(|f| f.as_str())
                .filter(|f| plain_name(f))
                .map(|f| (f.to_string(), record(f)))
                .collect(),
        })
    }

    /// The names it lists.
    pub fn names(&self) -> BTreeSet<String> {
        self.files.keys().cloned().collect()
    }
}

/// The runs listed in the manifest of `dir`: `Ok(None)` where the folder has no manifest.
///
/// # Errors
///
/// A `manifest.json` that is not this tool's ([`ConfigError`], exit status 2): the run would
/// otherwise overwrite a file it did not write.
pub fn read(dir: &Path) -> Result<Option<Vec<RunEntry>>> {
    let path = dir.join(MANIFEST);
    let meta = match std::fs::symlink_metadata(&path) {
        Ok(m) => m,
        Err(_) => return Ok(None),
    };
    let refuse = |why: &str| -> anyhow::Error {
        ConfigError(format!(
            "{}: {why}; it is not a manifest this tool wrote, and a run would replace it \
             (move it away or choose another --out)",
            path.display()
        ))
        .into()
    };
    if meta.file_type().is_symlink() {
        return Err(refuse("is a symbolic link"));
    }
    if !meta.is_file() {
        return Err(refuse("is not a plain file"));
    }
    if meta.len() > MAX_BYTES {
        return Err(refuse(&format!(
            "is {} bytes, more than the {MAX_BYTES} a manifest can have",
            meta.len()
        )));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| refuse(&format!("unreadable ({e})")))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| refuse(&format!("not JSON ({e})")))?;
    if v.get("tool").and_then(|t| t.as_str()) != Some("rotordyn") {
        return Err(refuse("its `tool` is not \"rotordyn\""));
    }
    let runs = v
        .get("runs")
        .and_then(|r| r.as_array())
        .ok_or_else(|| refuse("`runs` is not a list"))?;
    Ok(Some(runs.iter().filter_map(RunEntry::from_json).collect()))
}

/// The manifest's text for the runs `others` and this run `run` (the latest).
pub fn render(others: &[RunEntry], run: &RunEntry) -> Result<Vec<u8>> {
    let mut runs: Vec<serde_json::Value> = others.iter().map(RunEntry::to_json).collect();
    runs.push(run.to_json());
    Ok(serde_json::to_string_pretty(&serde_json::json!({
        "tool": "rotordyn",
        "version": env!("CARGO_PKG_VERSION"),
        "latest": run.command,
        "runs": runs,
    }))?
    .into_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_round_trips_and_hostile_names_and_records_are_dropped() {
        let mut run = RunEntry {
            command: "sweep".into(),
            complete: true,
            files: BTreeMap::new(),
        };
        run.files
            .insert("sweep.csv".into(), Some(Written::of(b"a,b\n1,2\n")));
        run.files.insert("sweep.csv.partial".into(), None);
        assert_eq!(RunEntry::from_json(&run.to_json()), Some(run.clone()));
        let mut v = run.to_json();
        v["files"] = serde_json::json!(["../x", "/etc/passwd", "a/b", ".", "", "ok.csv", 7]);
        v["written"] = serde_json::json!({ "ok.csv": { "bytes": 3, "sha256": "zz" } });
        let back = RunEntry::from_json(&v).unwrap();
        assert_eq!(back.names(), BTreeSet::from(["ok.csv".to_string()]));
        assert_eq!(back.files["ok.csv"], None);
    }

    #[test]
    fn a_file_matches_its_record_only_while_unchanged() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.csv");
        std::fs::write(&p, "x,y\n").unwrap();
        let w = Written::of(b"x,y\n");
        assert!(w.matches(&p));
        std::fs::write(&p, "x,z\n").unwrap();
        assert!(!w.matches(&p), "same size, other content");
        std::fs::write(&p, "x,y\n\n").unwrap();
        assert!(!w.matches(&p));
    }

    #[test]
    fn a_foreign_manifest_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        assert!(read(dir.path()).unwrap().is_none());
        std::fs::write(dir.path().join(MANIFEST), "{\"my\": \"notes\"}").unwrap();
        let err = read(dir.path()).unwrap_err();
        assert!(err.downcast_ref::<ConfigError>().is_some());
        std::fs::write(dir.path().join(MANIFEST), "not json").unwrap();
        assert!(read(dir.path()).is_err());
        std::fs::write(
            dir.path().join(MANIFEST),
            "{\"tool\":\"rotordyn\",\"runs\":[]}",
        )
        .unwrap();
        assert_eq!(read(dir.path()).unwrap(), Some(vec![]));
    }
}
