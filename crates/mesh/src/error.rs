//! Located loader errors: `file:line: message` (the line only where the format has lines).

use std::fmt;
use std::path::{Path, PathBuf};

/// A mesh loading error naming the file and, when known, the 1-based line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MeshError {
    /// The file being read.
    pub file: PathBuf,
    /// The 1-based line, for text formats.
    pub line: Option<usize>,
    /// What went wrong.
    pub message: String,
}

impl MeshError {
    /// Makes an error.
    pub fn new(file: &Path, line: Option<usize>, message: impl Into<String>) -> Self {
        Self {
            file: file.to_path_buf(),
            line,
            message: message.into(),
        }
    }
}

impl fmt::Display for MeshError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}", self.file.display(), l, self.message),
            None => write!(f, "{}: {}", self.file.display(), self.message),
        }
    }
}

impl std::error::Error for MeshError {}
