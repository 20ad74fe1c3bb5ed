//! Fuzz the OBJ reader (`scanray_mesh::parse_obj`, no MTL files read): any bytes load or
//! fail with one line naming the file, never panic (overflow checks on). A loaded mesh
//! meets the crate's invariants (finite positions, indices in range, one material per
//! face) and a mesh without faces carries a warning.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let file = Path::new("f.obj");
    match scanray_mesh::parse_obj(data, file) {
        Ok(mesh) => {
            mesh.validate(file).expect("a loaded mesh is valid");
            assert!(mesh.positions.iter().flatten().all(|c| c.is_finite()));
            assert_eq!(mesh.face_material.len(), mesh.indices.len());
            if mesh.indices.is_empty() {
                assert!(mesh.warnings.iter().any(|w| w.contains("no faces")));
            }
        }
        Err(e) => {
            let shown = e.to_string();
            assert!(shown.starts_with("f.obj"), "{shown}");
            assert!(!shown.contains('\n'), "multi-line error: {shown:?}");
        }
    }
});
