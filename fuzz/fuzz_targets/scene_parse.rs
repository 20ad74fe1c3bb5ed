//! Fuzz the scene-file parser: any text must parse or fail with one located line, never
//! panic. Seed the corpus with `examples/scenes/*.toml`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = scanray_scene::parse_scene(text, "f.toml", Path::new(".")) {
        let shown = e.to_string();
        assert!(!shown.contains('\n'), "multi-line error: {shown:?}");
        let (line, col) = e.location.expect("parse errors carry a location");
        assert!(
            line >= 1 && col >= 1 && line <= text.lines().count() + 1,
            "{shown}"
        );
    }
});
