//! Writes `docs/paper-reproduction.md` and `docs/figures/*.svg`: the paper's tables and
//! figures recomputed by mechnet.
//!
//! `cargo run --release -p mechnet-tests --example paper_reproduction`

#[path = "paper/reproduction.rs"]
mod reproduction;

use std::path::Path;

fn main() -> std::io::Result<()> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = reproduction::reproduce(root);
    let figures = root.join("docs/figures");
    std::fs::create_dir_all(&figures)?;
    for (name, svg) in &out.figures {
        std::fs::write(figures.join(name), svg)?;
    }
    std::fs::write(root.join("docs/paper-reproduction.md"), &out.markdown)?;
    println!("wrote docs/paper-reproduction.md and {} figures in docs/figures/", out.figures.len());
    Ok(())
}
