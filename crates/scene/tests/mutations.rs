//! Random edits of a valid scene never panic, and every error is one located line.
//!
//! The invariant checked for any input text: `parse_scene` returns, and an `Err` displays as
//! `m.toml:LINE:COL: message` on one line, with LINE within the text.

use proptest::prelude::*;
use scanray_scene::parse_scene;
use scanray_scene::DEMO_TOML;
use std::path::Path;

/// Replacement tokens that stress the reader: bad numbers, wrong types, syntax.
const TOKENS: &[&str] = &[
    "nan",
    "-inf",
    "inf",
    "0",
    "-1",
    "1e400",
    "-0.0",
    "\"x\"",
    "[",
    "]",
    "[]",
    "[1, 2]",
    "[0, 0, 0]",
    "{}",
    "{ a = 1 }",
    "=",
    "\n",
    "[[objects]]\n",
    "[objects]\n",
    "true",
    "1979-05-27",
    "\"plane\"",
    "\"nomat\"",
    "9999999999999999999",
    "é",
    "#",
];

fn check(text: &str) {
    if let Err(e) = parse_scene(text, "m.toml", Path::new(".")) {
        let s = e.to_string();
        assert!(!s.contains('\n'), "multi-line error: {s:?}");
        let (line, col) = e.location.expect("parse errors are located");
        assert!(line >= 1 && col >= 1);
        assert!(
            line <= text.lines().count() + 1,
            "line {line} past the end: {s}"
        );
        assert!(s.starts_with(&format!("m.toml:{line}:{col}: ")));
    }
}

fn char_floor(text: &str, i: usize) -> usize {
    let mut i = i.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn token_edits_never_panic(edits in prop::collection::vec((any::<prop::sample::Index>(), 0usize..4, any::<prop::sample::Index>(), 0usize..12), 1..4)) {
        let mut text = DEMO_TOML.to_owned();
        for (at, kind, tok, len) in edits {
            let i = char_floor(&text, at.index(text.len() + 1));
            let j = char_floor(&text, i + len);
            let token = TOKENS[tok.index(TOKENS.len())];
            match kind {
                0 => text.replace_range(i..j, token),
                1 => text.insert_str(i, token),
                2 => text.replace_range(i..j, ""),
                _ => {
                    // Duplicate a line.
                    let start = text[..i].rfind('\n').map_or(0, |p| p + 1);
                    let end = text[i..].find('\n').map_or(text.len(), |p| i + p + 1);
                    let line = text[start..end].to_owned();
                    text.insert_str(start, &line);
                }
            }
        }
        check(&text);
    }

    #[test]
    fn byte_noise_never_panics(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        check(&String::from_utf8_lossy(&bytes));
    }
}
