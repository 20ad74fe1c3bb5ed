//! Fuzz the PLY reader (`scanray_mesh::parse_ply`): any bytes, ASCII or binary, load or
//! fail with one line naming the file, never panic (overflow checks on), and do work and
//! allocate memory bounded by the input's length whatever counts the header declares
//! (libFuzzer's timeout and RSS limit catch a loop or allocation driven by a count). A
//! loaded mesh meets the crate's invariants.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let file = Path::new("f.ply");
    match scanray_mesh::parse_ply(data, file) {
        Ok(mesh) => {
            mesh.validate(file).expect("a loaded mesh is valid");
            // Every triangle needs at least one index byte (binary) in the file.
            assert!(mesh.indices.len() <= data.len());
            if mesh.indices.is_empty() {
                assert!(mesh.warnings.iter().any(|w| w.contains("no faces")));
            }
        }
        Err(e) => {
            let shown = e.to_string();
            assert!(shown.starts_with("f.ply"), "{shown}");
            assert!(!shown.contains('\n'), "multi-line error: {shown:?}");
        }
    }
});
