//! One way to stream a response curve's table: rows go into `<name>.partial` as the points are
//! found (the file opened with the first row, so that a run rejected before any point writes
//! nothing), and at the end the whole table is written to `<name>` and the partial file
//! removed. `frc --method hbm` and `--method qp` (and the report's `frc.csv`, `frc_qp.csv`) use
//! it alike.

use crate::output::{csv_row, csv_string, write_atomic};
use anyhow::Result;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A table streamed into its `.partial` file.
pub struct StreamedCsv {
    out: PathBuf,
    path: PathBuf,
    partial: PathBuf,
    header: &'static [&'static str],
    file: Option<std::fs::File>,
    io_error: Option<anyhow::Error>,
    rows: usize,
}

impl StreamedCsv {
    /// The table `out/<file_name>` with the columns `header`; nothing is written yet.
    pub fn new(out: &Path, file_name: &str, header: &'static [&'static str]) -> Self {
        let path = out.join(file_name);
        StreamedCsv {
            out: out.to_path_buf(),
            partial: crate::output::temp_path(&path),
            path,
            header,
            file: None,
            io_error: None,
            rows: 0,
        }
    }

    fn open(&self) -> Result<std::fs::File> {
        std::fs::create_dir_all(&self.out)?;
        let mut f = crate::output::create_stream(&self.partial)?;
        f.write_all(csv_string(self.header, &[])?.as_bytes())?;
        Ok(f)
    }

    /// The next row starts the partial file afresh (a new round of harmonic convergence).
    pub fn restart(&mut self) {
        self.file = None;
        self.rows = 0;
    }

    /// Appends a row (opening the partial file with the first); the first error is kept for
    /// [`StreamedCsv::finish`].
    pub fn row(&mut self, cells: &[String]) {
        if self.file.is_none() && self.io_error.is_none() {
            match self.open() {
                Ok(f) => self.file = Some(f),
                Err(e) => self.io_error = Some(e),
            }
        }
        let Some(f) = self.file.as_mut() else { return };
        if let Err(e) = csv_row(cells)
            .map_err(std::io::Error::other)
            .and_then(|l| f.write_all(l.as_bytes()))
        {
            self.io_error.get_or_insert(e.into());
        }
        self.rows += 1;
    }

    /// Rows streamed since the file was (re)started.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Writes the whole table `csv` to the final name and removes the partial file; the
    /// first streaming error, if any, instead (naming the final file).
    pub fn finish(self, csv: &[u8]) -> Result<()> {
        if let Some(e) = self.io_error {
            return Err(e.context(format!("writing {}", self.path.display())));
        }
        drop(self.file);
        write_atomic(&self.path, csv)?;
        crate::output::remove_output(&self.partial)?;
        Ok(())
    }
}
