//! `rotordyn init [FILE]`: write the commented default configuration.

use crate::cli::run::{App, Global, Run};
use anyhow::Result;
use rotordyn_io::config::DEFAULT_TOML;
use rotordyn_io::error::ConfigError;
use std::path::{Path, PathBuf};

/// Options of `rotordyn init`.
#[derive(Debug, clap::Args)]
pub struct InitArgs {
    /// Destination (default: rotordyn.toml); an existing file is kept unless --force.
    #[arg(default_value = "rotordyn.toml")]
    pub file: PathBuf,
    /// Overwrite an existing file.
    #[arg(long)]
    pub force: bool,
}

impl Run for InitArgs {
    fn run(&self, g: &Global, _: &App) -> Result<()> {
        run(&self.file, self.force, g.quiet)
    }
}

fn run(file: &Path, force: bool, quiet: bool) -> Result<()> {
    if file.exists() && !force {
        return Err(ConfigError(format!(
            "{}: exists already; pass --force to overwrite it",
            file.display()
        ))
        .into());
    }
    rotordyn_io::output::write_atomic(file, DEFAULT_TOML.as_bytes())?;
    if !quiet {
        eprintln!(
            "wrote {} (the seed paper's case; edit it and pass --config {})",
            file.display(),
            file.display()
        );
    }
    Ok(())
}
