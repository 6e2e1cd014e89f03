//! `docs/paper-reproduction.md` is what the reproduction computes today: regenerated and
//! compared, so a change to the model or the optimisers that moves a number shows here.

#[path = "../examples/paper/reproduction.rs"]
mod reproduction;

use std::path::Path;

#[test]
fn the_committed_reproduction_is_current() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = reproduction::reproduce(root);
    let committed = std::fs::read_to_string(root.join("docs/paper-reproduction.md")).unwrap();
    assert!(out.markdown.contains(reproduction::COMMAND));
    if committed != out.markdown {
        let line = committed.lines().zip(out.markdown.lines()).position(|(a, b)| a != b);
        panic!(
            "docs/paper-reproduction.md is stale (first difference at line {line:?}); run `{}`",
            reproduction::COMMAND
        );
    }
    for (name, svg) in &out.figures {
        assert!(svg.starts_with("<svg") && svg.contains("</svg>"), "{name}");
        assert!(root.join("docs/figures").join(name).exists(), "docs/figures/{name} is missing");
    }
}
