//! `scanray rays` (being built; see ARCHITECTURE.md).

use super::CliError;

/// Arguments of `scanray rays`.
#[derive(Debug, clap::Args)]
pub struct RaysArgs {}

/// Runs `scanray rays`.
pub fn run(_args: RaysArgs) -> Result<(), CliError> {
    Err(CliError("'scanray rays' is not built yet".into()))
}
