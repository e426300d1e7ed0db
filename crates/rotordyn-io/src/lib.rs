//! rotordyn's files and their contents, shared by the command-line tool (`rotordyn-cli`) and
//! the Python bindings (`rotordyn-py`): the configuration (the embedded default, a TOML file
//! laid over it, `key=value` overrides, one validation), the analyses' options planned from
//! the engine's requests ([`rotordyn::request`]) and the configuration ([`plan`]), the tables
//! and JSON summaries of every result ([`artefacts`], [`summary`], [`table`]), the plots, and
//! the output folder (atomic files, streamed CSVs, the manifest, the lock, checkpoints).
//!
//! Nothing here parses a command line: a front end translates its flags or keyword arguments
//! into the engine's requests and names the fields in its own words (a `name` function).

pub mod artefacts;
pub mod checkpoint;
pub mod config;
pub mod context;
pub mod digest;
pub mod error;
pub mod folder;
pub mod output;
pub mod plan;
pub mod plot;
pub mod progress;
pub mod summary;
pub mod table;
pub mod validate;
pub mod wording;
