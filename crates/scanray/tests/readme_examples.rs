//! Runs every `scanray ...` line of the README's "Try it" block with the built binary, so the
//! commands a new user copies keep working as written.
//!
//! Inputs named in a command are resolved against the repository root; outputs go to a
//! temporary directory. Each command must exit 0 and leave its `-o`/`--out` file behind.

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Splits a shell line into words, honouring single and double quotes (no escapes or
/// expansions: the README's commands need none).
fn shell_words(line: &str) -> Vec<String> {
    let mut words = Vec::new();
    let mut cur = String::new();
    let mut quote: Option<char> = None;
    let mut in_word = false;
    for c in line.chars() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => cur.push(c),
            None if c == '"' || c == '\'' => {
                quote = Some(c);
                in_word = true;
            }
            None if c.is_whitespace() => {
                if in_word {
                    words.push(std::mem::take(&mut cur));
                    in_word = false;
                }
            }
            None => {
                cur.push(c);
                in_word = true;
            }
        }
    }
    assert!(quote.is_none(), "unbalanced quote in README line: {line}");
    if in_word {
        words.push(cur);
    }
    words
}

/// The `scanray` lines of the first `sh` block after the "Try it" sentence.
fn try_it_commands(readme: &str) -> Vec<String> {
    let start = readme
        .find("Try it")
        .expect("README has a \"Try it\" paragraph");
    let rest = &readme[start..];
    let open = rest
        .find("```sh\n")
        .expect("a ```sh block after \"Try it\"")
        + 6;
    let close = rest[open..].find("```").expect("the block is closed") + open;
    rest[open..close]
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("scanray "))
        .map(String::from)
        .collect()
}

#[test]
fn readme_try_it_commands_run_as_written() {
    let root = repo_root();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let commands = try_it_commands(&readme);
    assert!(
        commands.len() >= 4,
        "expected the README's example commands, found {commands:?}"
    );
    let out_dir = std::env::temp_dir().join(format!("scanray-readme-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).unwrap();
    for line in &commands {
        let words = shell_words(line);
        let mut outputs = Vec::new();
        let args: Vec<String> = words[1..]
            .iter()
            .enumerate()
            .map(|(i, w)| {
                let prev = if i == 0 { "" } else { words[i].as_str() };
                if matches!(prev, "-o" | "--output" | "--out") {
                    outputs.push(out_dir.join(w));
                    out_dir.join(w).display().to_string()
                } else if !w.starts_with('-') && root.join(w).exists() {
                    root.join(w).display().to_string()
                } else {
                    w.clone()
                }
            })
            .collect();
        let out = Command::new(env!("CARGO_BIN_EXE_scanray"))
            .args(&args)
            .current_dir(&out_dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "README command failed: {line}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        for o in &outputs {
            assert!(o.is_file(), "{line}: no output file {}", o.display());
        }
    }
    std::fs::remove_dir_all(&out_dir).unwrap();
}

#[test]
fn shell_words_honours_quotes() {
    assert_eq!(
        shell_words(r#"scanray explain polygon "0,0 4,0 2,3" --rule evenodd"#),
        vec![
            "scanray",
            "explain",
            "polygon",
            "0,0 4,0 2,3",
            "--rule",
            "evenodd"
        ]
    );
}
