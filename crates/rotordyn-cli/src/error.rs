//! The user's error: a bad configuration value, option or file (exit status 2). The ground
//! floor of the CLI: it imports nothing of the crate.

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
