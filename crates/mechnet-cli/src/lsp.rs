//! `mechnet lsp`: the language server (`mechnet_lsp`) over standard input and output, reading
//! the files a document imports as every command does: inside its project, capped, UTF-8.

use std::path::Path;

use clap::Args;

use crate::context::{Context, Failure, read_text};
use crate::io;

#[derive(Args)]
pub(crate) struct LspArgs {
    /// Talk over standard input and output (the only transport; editors' clients pass it).
    #[arg(long)]
    stdio: bool,
}

pub(crate) fn lsp(cx: &Context, _args: &LspArgs) -> Result<String, Failure> {
    let explicit = cx.root.clone();
    let reader = Box::new(move |document: &Path, wanted: &Path| {
        // Nothing on disk: the server may read an unsaved buffer of that path instead.
        if std::fs::symlink_metadata(wanted).is_err() {
            return Err(mechnet::ReadError::NotFound);
        }
        let root = io::Root::of(document, explicit.as_deref()).map_err(mechnet::ReadError::Refused)?;
        read_text(wanted, &root)
    });
    mechnet_lsp::stdio(mechnet_lsp::World::new(reader))
        .map_err(|e| Failure::io(e.to_string(), "start `mechnet lsp` from an editor's language client"))?;
    Ok(String::new())
}
