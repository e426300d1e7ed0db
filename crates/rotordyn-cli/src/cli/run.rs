//! What every command stands on, below the command line's definition: the global options
//! ([`Global`]), what a command is ([`Run`]), the command line as a whole for a command that
//! checks others ([`App`]), and a request's fields named by a command's flags ([`flag`]).
//! It imports nothing of the commands, so each command's options live beside its run.

use anyhow::Result;
use clap::Args;
use rotordyn::request::limits::FieldError;
use rotordyn_io::context::Context;
use rotordyn_io::error::{field_error, ConfigError};
use rotordyn_io::plan::threads_or_all;
use rotordyn_io::validate::ucount;
use std::path::PathBuf;

/// `--format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Human-readable tables.
    Table,
    /// One JSON object.
    Json,
    /// CSV with a header row.
    Csv,
}

/// The options every command takes (before or after its name).
#[derive(Debug, Clone, clap::Args)]
pub struct Global {
    /// Configuration file (TOML), laid over the embedded default.
    #[arg(long, global = true, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Override one configuration value: `key.path=value` (TOML value syntax). Repeatable.
    #[arg(long = "set", global = true, value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Output folder for files (CSV, plots).
    #[arg(
        long,
        global = true,
        value_name = "DIR",
        default_value = "rotordyn-out"
    )]
    pub out: PathBuf,
    /// Format of what is printed on standard output.
    #[arg(long, global = true, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// No progress display or notes on standard error.
    #[arg(long, global = true)]
    pub quiet: bool,
    /// When another run is writing into --out: wait for it to end instead of refusing.
    #[arg(long, global = true)]
    pub wait: bool,
    /// Worker threads for parallel work (default: all cores).
    #[arg(long, global = true, value_name = "N", allow_negative_numbers = true,
          value_parser = ucount::<1, 1024>)]
    pub threads: Option<usize>,
}

impl Global {
    /// `--threads`, or all cores.
    pub fn threads(&self) -> usize {
        threads_or_all(self.threads)
    }

    /// The configuration of `--config` and `--set`, validated, and the system assembled
    /// ([`rotordyn_io::context::setup`]); regime warnings on standard error unless `--quiet`.
    pub fn setup(&self) -> Result<Context> {
        rotordyn_io::context::setup(self.config.as_deref(), &self.set, self.quiet)
    }
}

/// A command of the command line: its options (a `clap::Args` struct beside its run, holding
/// the engine's request) and what it does. A new command is its own module under `commands/`
/// with one type implementing this, and one line in the list of `commands/mod.rs`.
pub trait Run {
    /// The run's name in the output folder's manifest (`sweep`), or `None` for a command that
    /// keeps no folder of its own (`check`, or `study`, which keeps its folder itself).
    fn folder(&self) -> Option<&'static str> {
        None
    }

    /// Files of an earlier run in the folder that this run keeps (`--resume`'s checkpoint).
    fn keep(&self) -> &'static [&'static str] {
        &[]
    }

    /// Checks the options before anything runs (the engine's request and the command line's
    /// own relations); errors name the flags.
    fn check(&self) -> Result<(), ConfigError> {
        Ok(())
    }

    /// What a study's point checks after its configuration is loaded, before any point runs
    /// (the plans that need the system); errors name the flags.
    fn preflight(&self, _ctx: &Context) -> Result<()> {
        Ok(())
    }

    /// Runs the command with the global options `g`; `app` is the whole command line.
    fn run(&self, g: &Global, app: &App) -> Result<()>;
}

/// A command line parsed: the global options and the command (none: the default, `report`).
pub type Parsed = (Global, Option<Box<dyn Run>>);

/// The command line as a whole, for a command that checks others (a study checks every point
/// as the point's own command would before running any).
pub struct App {
    /// The definition of the command line: every command and flag.
    pub definition: fn() -> clap::Command,
    /// Parses a whole command line (`rotordyn …`).
    pub parse: fn(&[String]) -> Result<Parsed, clap::Error>,
}

/// The flag of a request's `field` among the options `A` of a command (`omega_from` is
/// `--from`), from the options' own definition; a field without a flag by its kebab-case form.
pub fn flag<A: Args>(field: &str) -> String {
    let cmd = A::augment_args(clap::Command::new("command"));
    let long = cmd
        .get_arguments()
        .find(|a| a.get_id() == field)
        .and_then(|a| a.get_long().map(str::to_string));
    format!("--{}", long.unwrap_or_else(|| field.replace('_', "-")))
}

/// A request's error among the options `A` of a command, each field shown by its flag.
pub fn flag_error<A: Args>(e: &FieldError) -> ConfigError {
    field_error(e, |f| flag::<A>(f))
}
