//! Hostile and pathological input, end to end: the `scanray` binary runs under an
//! address-space limit (`prlimit --as`, else `ulimit -v`) and a CPU-time limit, and is
//! killed if it has not exited within a generous wall-clock bound. Each case asserts the
//! exit status, the one-line message (no raw control characters) and the files left in
//! its scratch folder (a refused run leaves no output).
//!
//! Big inputs (15 000-deep SVG nesting, 50 000 `<a>` in a `<title>`) are generated here.

mod fills;
mod harness;
mod images;
mod inputs;
mod meshes;
mod messages;
mod outputs;
mod rays;
mod svg;
mod threads;
