//! Runs the binary under resource limits and checks how it failed.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Address-space limit for every run: 2 GiB.
pub const MEMORY_LIMIT: u64 = 2 << 30;
/// CPU seconds for every run.
pub const CPU_SECONDS: u64 = 60;
/// Wall-clock seconds after which a run counts as hung and is killed (generous: the
/// machine is shared; a correct run takes well under a second).
pub const WALL_SECONDS: u64 = 120;

/// What a run did.
#[derive(Debug)]
pub struct Outcome {
    /// The exit code (`None` when killed by a signal).
    pub code: Option<i32>,
    /// Standard error, lossily decoded.
    pub stderr: String,
    /// Standard error's raw bytes.
    pub stderr_bytes: Vec<u8>,
}

impl Outcome {
    /// Asserts exit status 1 with exactly one line, `scanray: error: ...` containing
    /// every needle, and no control character but the final newline.
    pub fn error(&self, needles: &[&str]) -> &Self {
        assert_eq!(self.code, Some(1), "expected status 1: {}", self.stderr);
        assert_eq!(
            self.stderr.lines().count(),
            1,
            "one line: {:?}",
            self.stderr
        );
        assert!(
            self.stderr.starts_with("scanray: error: "),
            "{:?}",
            self.stderr
        );
        for n in needles {
            assert!(
                self.stderr.contains(n),
                "missing {n:?} in {:?}",
                self.stderr
            );
        }
        self.clean()
    }

    /// Asserts exit status 0 and that some stderr line is a warning containing `needle`.
    pub fn ok_with_warning(&self, needle: &str) -> &Self {
        assert_eq!(self.code, Some(0), "expected success: {}", self.stderr);
        assert!(
            self.stderr
                .lines()
                .any(|l| l.starts_with("scanray: warning: ") && l.contains(needle)),
            "no warning with {needle:?} in {:?}",
            self.stderr
        );
        self.clean()
    }

    /// Asserts that stderr holds no control byte other than newlines.
    pub fn clean(&self) -> &Self {
        assert!(
            !self
                .stderr_bytes
                .iter()
                .any(|&b| (b < 0x20 && b != b'\n') || b == 0x7f),
            "raw control bytes in {:?}",
            self.stderr
        );
        self
    }
}

/// A fresh empty folder for one case.
pub fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("hostile-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The names in `dir`, sorted (links included, not followed).
pub fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Asserts that `dir` holds exactly `names`.
pub fn only(dir: &Path, names: &[&str]) {
    let mut want: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    want.sort();
    assert_eq!(files_in(dir), want, "files left in {}", dir.display());
}

fn limited() -> Command {
    let bin = env!("CARGO_BIN_EXE_scanray");
    if Path::new("/usr/bin/prlimit").exists() || Path::new("/bin/prlimit").exists() {
        let mut c = Command::new("prlimit");
        c.arg(format!("--as={MEMORY_LIMIT}"))
            .arg(format!("--cpu={CPU_SECONDS}"))
            .arg("--")
            .arg(bin);
        c
    } else {
        let mut c = Command::new("sh");
        c.arg("-c")
            .arg(format!(
                "ulimit -v {}; ulimit -t {CPU_SECONDS}; exec \"$0\" \"$@\"",
                MEMORY_LIMIT / 1024
            ))
            .arg(bin);
        c
    }
}

/// Runs `scanray ARGS` in `dir` under the limits, with `stdin` as standard input.
pub fn run_with_stdin(dir: &Path, args: &[&str], stdin: &[u8]) -> Outcome {
    let mut child = limited()
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn scanray");
    let mut input = child.stdin.take().unwrap();
    let data = stdin.to_vec();
    let writer = std::thread::spawn(move || {
        // The child may exit before reading everything (a refused input): ignore EPIPE.
        let _ = input.write_all(&data);
    });
    let mut err = child.stderr.take().unwrap();
    let reader = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = std::io::Read::read_to_end(&mut err, &mut v);
        v
    });
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(WALL_SECONDS) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("scanray {args:?} did not exit within {WALL_SECONDS} s");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let _ = writer.join();
    let stderr_bytes = reader.join().unwrap();
    Outcome {
        code: status.code(),
        stderr: String::from_utf8_lossy(&stderr_bytes).into_owned(),
        stderr_bytes,
    }
}

/// Runs `scanray ARGS` in `dir` under the limits, with empty standard input.
pub fn run(dir: &Path, args: &[&str]) -> Outcome {
    run_with_stdin(dir, args, b"")
}

/// A small valid scene: a red floor under a black sky, 8 × 6 pixels.
pub const SCENE: &str = r#"[camera]
eye = [0, 1, 4]
look_at = [0, 0, 0]
up = [0, 1, 0]
fov = 60

[image]
width = 8
height = 6

[materials.red]
color = [1, 0, 0]

[[lights]]
type = "point"
position = [0, 5, 5]
color = [1, 1, 1]

[[objects]]
type = "plane"
normal = [0, 1, 0]
point = [0, 0, 0]
material = "red"
"#;

/// A small valid SVG: a 4 × 4 red square on an 8 × 8 canvas.
pub const SVG: &str = r##"<svg xmlns="http://www.w3.org/2000/svg" width="8" height="8"><rect x="2" y="2" width="4" height="4" fill="#f00"/></svg>"##;

/// One triangle in the z = 0 plane.
pub const OBJ: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

/// An `.npy` v1.0 file with `header` (the dict text) and `data` after it.
pub fn npy(header: &str, data: &[u8]) -> Vec<u8> {
    let mut h = header.to_owned();
    let pad = (64 - (10 + h.len() + 1) % 64) % 64;
    h.push_str(&" ".repeat(pad));
    h.push('\n');
    let mut b = b"\x93NUMPY\x01\x00".to_vec();
    b.extend_from_slice(&(h.len() as u16).to_le_bytes());
    b.extend_from_slice(h.as_bytes());
    b.extend_from_slice(data);
    b
}

/// N×6 float32 rays as an `.npy` file.
pub fn rays_npy(rays: &[[f32; 6]]) -> Vec<u8> {
    let data: Vec<u8> = rays
        .iter()
        .flatten()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    npy(
        &format!(
            "{{'descr': '<f4', 'fortran_order': False, 'shape': ({}, 6), }}",
            rays.len()
        ),
        &data,
    )
}

/// Writes `bytes` to `dir/name`.
pub fn put(dir: &Path, name: &str, bytes: impl AsRef<[u8]>) {
    std::fs::write(dir.join(name), bytes).unwrap();
}

/// Makes `dir/name` a symbolic link to `target` (Unix only; elsewhere the caller skips).
#[cfg(unix)]
pub fn link(dir: &Path, name: &str, target: impl AsRef<Path>) {
    std::os::unix::fs::symlink(target, dir.join(name)).unwrap();
}
