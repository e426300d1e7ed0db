//! The user's error: a bad configuration value, option or file (exit status 2 of the CLI, a
//! `ConfigError` in Python). The ground floor of the crate: it imports nothing of it.

use rotordyn::request::limits::FieldError;
use std::fmt;

/// A user's configuration error: exit code 2.
#[derive(Debug)]
pub struct ConfigError(pub String);

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ConfigError {}

/// A request's error as the user's error, each field shown as `name` shows it.
pub fn field_error(e: &FieldError, name: impl Fn(&str) -> String) -> ConfigError {
    ConfigError(e.render(name))
}
