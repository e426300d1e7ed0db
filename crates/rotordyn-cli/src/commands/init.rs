//! `rotordyn init [FILE]`: write the commented default configuration.

use crate::config::DEFAULT_TOML;
use crate::error::ConfigError;
use anyhow::Result;
use std::path::Path;

pub fn run(file: &Path, force: bool, quiet: bool) -> Result<()> {
    if file.exists() && !force {
        return Err(ConfigError(format!(
            "{}: exists already; pass --force to overwrite it",
            file.display()
        ))
        .into());
    }
    crate::output::write_atomic(file, DEFAULT_TOML.as_bytes())?;
    if !quiet {
        eprintln!(
            "wrote {} (the seed paper's case; edit it and pass --config {})",
            file.display(),
            file.display()
        );
    }
    Ok(())
}
