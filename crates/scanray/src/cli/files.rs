//! What every subcommand checks before it does any work: its inputs are regular files (or
//! `-`, standard input, where the command allows it) read under a size limit, its output
//! has an extension the command writes, is not one of its inputs (the same file after
//! following links, hard links included) and, when it exists, is a regular file; and the
//! worker thread count is at least 1 and at most 4 × the machine's parallelism.
//!
//! Invariant: a refused input or output fails before anything is rendered, with one line
//! that names the path and the limit or rule (and the flag that changes a limit).

use super::CliError;
use std::io::Read;
use std::path::{Path, PathBuf};

/// Default largest scene file: 64 MiB.
pub const MAX_SCENE_BYTES: u64 = scanray_scene::MAX_SCENE_BYTES;
/// Default largest SVG file: 256 MiB.
pub const MAX_SVG_BYTES: u64 = 256 << 20;
/// Default largest mesh file (and each MTL file it names): 4 GiB.
pub const MAX_MESH_BYTES: u64 = scanray_mesh::MAX_MESH_BYTES;
/// Thread counts above this many times the machine's parallelism are clamped: more
/// threads than that only add stacks and scheduling, never speed.
pub const THREADS_PER_CORE: usize = 4;

/// Reads the input `path` (`what` names its role, `flag` the option that sets `max`).
/// `-` reads standard input when `stdin_ok`. Anything but a regular file is refused
/// before reading; the size is checked against `max` before reading and while reading.
pub fn read_input(
    path: &Path,
    what: &str,
    max: u64,
    flag: &str,
    stdin_ok: bool,
) -> Result<Vec<u8>, CliError> {
    let shown = path.display();
    let too_big = |n: String| {
        CliError(format!(
            "{shown}: the {what} is {n} bytes, over the limit of {max} bytes (raise it with {flag})"
        ))
    };
    let io = |e: std::io::Error| CliError(format!("{shown}: cannot read the {what}: {e}"));
    let mut bytes = Vec::new();
    if path == Path::new("-") && stdin_ok {
        std::io::stdin()
            .lock()
            .take(max.saturating_add(1))
            .read_to_end(&mut bytes)
            .map_err(io)?;
        if bytes.len() as u64 > max {
            return Err(too_big(format!("more than {max}")));
        }
        return Ok(bytes);
    }
    let f = std::fs::File::open(path).map_err(io)?;
    let meta = f.metadata().map_err(io)?;
    if !meta.is_file() {
        return Err(CliError(format!(
            "{shown}: the {what} must be a regular file (this is {})",
            kind(&meta)
        )));
    }
    if meta.len() > max {
        return Err(too_big(meta.len().to_string()));
    }
    bytes.reserve(meta.len() as usize);
    f.take(max.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > max {
        return Err(too_big(format!("more than {max}")));
    }
    Ok(bytes)
}

fn kind(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_fifo() {
            return "a pipe";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// True when `a` and `b` name the same existing file (after links; hard links too).
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata, pa: &Path, pb: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let _ = (pa, pb);
        a.dev() == b.dev() && a.ino() == b.ino()
    }
    #[cfg(not(unix))]
    {
        let _ = (a, b);
        matches!(
            (std::fs::canonicalize(pa), std::fs::canonicalize(pb)),
            (Ok(x), Ok(y)) if x == y
        )
    }
}

/// Checks the output `path` of a command that writes the extensions `exts` (lower case,
/// without the dot) from `inputs`, and returns the path to write: `path` itself, or the
/// file a symbolic link at `path` points to (the link is kept; its target is replaced).
pub fn check_output(path: &Path, exts: &[&str], inputs: &[&Path]) -> Result<PathBuf, CliError> {
    let shown = path.display();
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    if !ext.as_deref().is_some_and(|e| exts.contains(&e)) {
        let list: Vec<String> = exts.iter().map(|e| format!(".{e}")).collect();
        let list = match list.split_last() {
            Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
            _ => list.concat(),
        };
        return Err(CliError(format!(
            "{shown}: unknown output format (use {list})"
        )));
    }
    let target = match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            let dir = match path.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            if !dir.is_dir() {
                return Err(CliError(format!(
                    "{shown}: the output folder {} does not exist",
                    dir.display()
                )));
            }
            return Ok(path.to_path_buf());
        }
        Err(e) => return Err(CliError(format!("{shown}: {e}"))),
        Ok(_) => {
            let meta = std::fs::metadata(path).map_err(|e| {
                CliError(format!(
                    "{shown}: the output is a link that cannot be followed ({e})"
                ))
            })?;
            if !meta.is_file() {
                return Err(CliError(format!(
                    "{shown}: the output must be a regular file or a new name (this is {}); refusing to replace it",
                    kind(&meta)
                )));
            }
            check_not_input(path, inputs)?;
            std::fs::canonicalize(path).map_err(|e| CliError(format!("{shown}: {e}")))?
        }
    };
    Ok(target)
}

/// Fails when `output` is (after links) the same file as one of `inputs`. Inputs that do
/// not exist (or `-`) cannot be the output.
pub fn check_not_input<P: AsRef<Path>>(output: &Path, inputs: &[P]) -> Result<(), CliError> {
    let Ok(out) = std::fs::metadata(output) else {
        return Ok(());
    };
    for input in inputs {
        let input = input.as_ref();
        if let Ok(m) = std::fs::metadata(input) {
            if same_file(&out, &m, output, input) {
                return Err(CliError(format!(
                    "{}: the output is the input {}; refusing to overwrite it",
                    output.display(),
                    input.display()
                )));
            }
        }
    }
    Ok(())
}

/// The worker thread count for `--threads`: `None` stays `None` (all cores), 0 is an
/// error, and counts above [`THREADS_PER_CORE`] × the available parallelism are clamped
/// to it with a warning.
pub fn threads(requested: Option<usize>) -> Result<Option<usize>, CliError> {
    let Some(n) = requested else {
        return Ok(None);
    };
    if n == 0 {
        return Err(CliError("--threads must be at least 1".into()));
    }
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let max = cores.saturating_mul(THREADS_PER_CORE);
    if n > max {
        super::warn(&format!(
            "--threads {n} is more than {THREADS_PER_CORE} × the {cores} available cores; using {max}"
        ));
        return Ok(Some(max));
    }
    Ok(Some(n))
}
