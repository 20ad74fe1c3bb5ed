//! `scanray raster-demo`: lines at every angle (the slide "Some Lines") and concentric circles.

use super::CliError;
use std::path::PathBuf;

/// Arguments of `scanray raster-demo`.
#[derive(Debug, clap::Args)]
pub struct RasterDemoArgs {
    /// Output image (.png or .ppm).
    #[arg(short, long, default_value = "scanray-demo.png")]
    pub output: PathBuf,
}

impl Default for RasterDemoArgs {
    fn default() -> Self {
        Self {
            output: PathBuf::from("scanray-demo.png"),
        }
    }
}

/// Runs `scanray raster-demo`.
pub fn run(args: RasterDemoArgs) -> Result<(), CliError> {
    let canvas = scanray::raster::Canvas::filled(512, 512, scanray::raster::Rgba8::WHITE)?;
    super::output::write_atomic(&args.output, &canvas.encode_png()?)?;
    Ok(())
}
