//! `scanray draw` (being built; see ARCHITECTURE.md).

use super::CliError;

/// Arguments of `scanray draw`.
#[derive(Debug, clap::Args)]
pub struct DrawArgs {}

/// Runs `scanray draw`.
pub fn run(_args: DrawArgs) -> Result<(), CliError> {
    Err(CliError("'scanray draw' is not built yet".into()))
}
