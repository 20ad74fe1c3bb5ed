//! `scanray render` (being built; see ARCHITECTURE.md).

use super::CliError;

/// Arguments of `scanray render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {}

/// Runs `scanray render`.
pub fn run(_args: RenderArgs) -> Result<(), CliError> {
    Err(CliError("'scanray render' is not built yet".into()))
}
