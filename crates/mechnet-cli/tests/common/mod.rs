//! What the command-line tests share: the workspace root and the binary run from it.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

/// The workspace root, where the README's commands run.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `mechnet`, run from the workspace root.
pub fn mechnet() -> Command {
    let mut c = Command::cargo_bin("mechnet").unwrap();
    c.current_dir(root());
    c
}
