//! `scanray render [SCENE.toml] [-o OUT.(png|ppm|pfm)]`: ray-trace a scene file, or the
//! built-in demo scene when none is given.
//!
//! - The output defaults to `<scene stem>.png` in the current folder, or `scanray-demo.png`
//!   for the demo. Its format comes from the extension; it is checked before rendering.
//! - `--width`, `--height`, `--samples`, `--max-depth` override the scene's `[image]`, under
//!   the same limits as the file ([`scanray_scene::check_image`]).
//! - A progress bar is drawn on stderr only when stderr is a terminal and `--quiet` is not
//!   given. Unless `--quiet`, one final line on stderr gives the size, the render time, the
//!   rays cast and Mrays/s.
//! - The scene may be `-` (standard input; then `-o` is required and relative mesh paths are
//!   resolved against the current folder). It and the meshes it names must be regular files
//!   within `--max-scene-bytes` / `--max-mesh-bytes`; the output must not be any of them.
//! - `--threads` above 4 × the available cores is clamped, with a warning.
//! - The file is written atomically: a failed run leaves no output file.

use super::files::{self, check_output};
use super::image_io::{encode, Format};
use super::output::write_atomic;
use super::CliError;
use scanray_trace::{render, RenderOptions};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// Arguments of `scanray render`.
#[derive(Debug, Default, clap::Args)]
pub struct RenderArgs {
    /// The scene file (TOML). Without one, renders the built-in demo scene.
    pub scene: Option<PathBuf>,
    /// Output image: .png or .ppm (8-bit sRGB) or .pfm (linear float). Default:
    /// `<scene stem>.png`, or `scanray-demo.png` for the demo.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Image width in pixels (overrides the scene).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (overrides the scene).
    #[arg(long)]
    pub height: Option<u32>,
    /// Samples per pixel (overrides the scene).
    #[arg(long)]
    pub samples: Option<u32>,
    /// Reflection/refraction depth limit (overrides the scene).
    #[arg(long)]
    pub max_depth: Option<u32>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// No progress bar and no summary line.
    #[arg(short, long)]
    pub quiet: bool,
    /// The largest scene file to read, in bytes (default 64 MiB).
    #[arg(long, value_name = "BYTES")]
    pub max_scene_bytes: Option<u64>,
    /// The largest mesh (or MTL) file the scene may name, in bytes (default 4 GiB).
    #[arg(long, value_name = "BYTES")]
    pub max_mesh_bytes: Option<u64>,
}

/// Runs `scanray render`.
pub fn run(args: RenderArgs) -> Result<(), CliError> {
    let start = Instant::now();
    let output = match (&args.output, &args.scene) {
        (Some(o), _) => o.clone(),
        (None, Some(scene)) if scene == Path::new("-") => {
            return Err(CliError(
                "reading the scene from standard input (-) needs an output name (-o)".into(),
            ))
        }
        (None, Some(scene)) => {
            let stem = scene.file_stem().unwrap_or_default().to_string_lossy();
            PathBuf::from(format!("{stem}.png"))
        }
        (None, None) => PathBuf::from("scanray-demo.png"),
    };
    let inputs: Vec<&Path> = args.scene.iter().map(PathBuf::as_path).collect();
    let target = check_output(&output, &["png", "ppm", "pfm"], &inputs)?;
    let format = Format::from_path(&output)?;
    let threads = files::threads(args.threads)?;
    let limits = scanray_scene::LoadOptions {
        max_scene_bytes: args.max_scene_bytes.unwrap_or(files::MAX_SCENE_BYTES),
        max_mesh_bytes: args.max_mesh_bytes.unwrap_or(files::MAX_MESH_BYTES),
    };

    let (mut scene, warnings) = match &args.scene {
        Some(path) => {
            let bytes = files::read_input(
                path,
                "scene",
                limits.max_scene_bytes,
                "--max-scene-bytes",
                true,
            )?;
            let name = if path == Path::new("-") {
                "<stdin>".to_owned()
            } else {
                path.display().to_string()
            };
            let text = scanray_scene::scene_text(&bytes, &name)?;
            let base = match path.parent() {
                Some(d) if path != Path::new("-") => d,
                _ => Path::new(""),
            };
            let loaded = scanray_scene::parse_scene_with_options(text, &name, base, &limits)?;
            // Mesh files are inputs too; they are known only once the scene is read.
            files::check_not_input(&output, &loaded.files)?;
            (loaded.scene, loaded.warnings)
        }
        None => (scanray_scene::demo_scene()?, Vec::new()),
    };
    for w in &warnings {
        super::warn(w);
    }
    let im = &mut scene.image;
    im.width = args.width.unwrap_or(im.width);
    im.height = args.height.unwrap_or(im.height);
    im.samples = args.samples.unwrap_or(im.samples);
    im.max_depth = args.max_depth.unwrap_or(im.max_depth);
    scanray_scene::check_image(im).map_err(CliError)?;

    let bar = (!args.quiet && std::io::stderr().is_terminal()).then(|| {
        let bar = indicatif::ProgressBar::new(0);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{spinner} rendering [{bar:40}] {percent:>3}% {elapsed_precise} (eta {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar
    });
    let progress = bar.clone().map(|bar| {
        Arc::new(move |done: u64, total: u64| {
            bar.set_length(total);
            bar.set_position(done);
        }) as Arc<dyn Fn(u64, u64) + Send + Sync>
    });
    let opts = RenderOptions { threads, progress };

    let t0 = Instant::now();
    let result = render(&scene, &opts);
    let render_time = t0.elapsed().as_secs_f64();
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let image = result?;
    write_atomic(&target, &encode(&image, format)?)?;

    if !args.quiet {
        let rays = image.stats.rays;
        eprintln!(
            "{}: {}×{}, {} spp in {:.3} s ({:.3} s total), {:.2} Mrays, {:.2} Mrays/s",
            output.display(),
            image.width,
            image.height,
            scene.image.samples,
            render_time,
            start.elapsed().as_secs_f64(),
            rays as f64 / 1e6,
            rays as f64 / 1e6 / render_time.max(1e-9),
        );
    }
    Ok(())
}
