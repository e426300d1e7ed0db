//! Output plumbing: atomic files, CSV writers.

use anyhow::Result;
use std::path::{Path, PathBuf};

pub use crate::folder::manifest::MANIFEST;
pub use crate::folder::{
    create_stream, exit_now, finish_run, previous_run, remove_output, start_run, write_atomic,
};

/// The file a table is streamed into while a run goes on (`sweep.csv.partial` for `sweep.csv`),
/// renamed or rewritten into `path` when the run ends.
pub fn temp_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".partial");
    path.with_file_name(name)
}

/// Renders rows to CSV text.
pub fn csv_string(header: &[&str], rows: &[Vec<String>]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    if !header.is_empty() {
        w.write_record(header)?;
    }
    for r in rows {
        w.write_record(r)?;
    }
    Ok(String::from_utf8(
        w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
    )?)
}

/// Renders one CSV row (no header), as streamed to a file while a run goes on.
pub fn csv_row(row: &[String]) -> Result<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(row)?;
    Ok(String::from_utf8(
        w.into_inner().map_err(|e| anyhow::anyhow!("{e}"))?,
    )?)
}

/// A number for CSV: full precision, round-trippable.
pub fn num(x: f64) -> String {
    format!("{x:e}")
}

/// A number for bulky CSV (time histories, spectra): 7 significant digits.
pub fn short(x: f64) -> String {
    format!("{x:.6e}")
}

/// A 5×5 matrix as nested JSON arrays.
pub fn matrix_json(m: &[[f64; 5]; 5]) -> serde_json::Value {
    serde_json::Value::Array(m.iter().map(|r| serde_json::json!(r.to_vec())).collect())
}

/// A 5×5 matrix as an aligned text table with the coordinate names.
pub fn matrix_table(m: &[[f64; 5]; 5]) -> String {
    let names = ["x1", "y1", "x2", "y2", "z"];
    let mut s = format!("{:>6}", "");
    for n in names {
        s.push_str(&format!("{n:>13}"));
    }
    s.push('\n');
    // entries below 1e-12 of the largest are round-off of exact zeros: print them as 0
    let big = m.iter().flatten().map(|v| v.abs()).fold(0.0, f64::max);
    for (i, row) in m.iter().enumerate() {
        s.push_str(&format!("{:>6}", names[i]));
        for v in row {
            let v = if v.abs() <= 1e-12 * big { 0.0 } else { *v };
            s.push_str(&format!("{v:>13.4e}"));
        }
        s.push('\n');
    }
    s
}
