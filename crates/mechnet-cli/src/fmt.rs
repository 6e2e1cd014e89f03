//! `mechnet fmt`: files rewritten in the canonical layout (`mechnet_syntax::format`), or,
//! with `--check`, named when they would change.

use std::path::{Path, PathBuf};

use clap::Args;

use crate::context::{Context, Failure, shown, utf8};
use crate::io;

#[derive(Args)]
pub(crate) struct FmtArgs {
    /// Files to format; a folder: every `.mnet` file under it; `-`: standard input to
    /// standard output.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Change nothing: name each file that is not formatted, and exit 1 if any is not.
    #[arg(long)]
    check: bool,
}

pub(crate) fn fmt(_cx: &Context, args: &FmtArgs) -> Result<String, Failure> {
    let limit = mechnet::stages::syntax::limits::MAX_SOURCE_BYTES;
    if args.files.iter().any(|f| f.as_os_str() == "-") {
        if args.files.len() > 1 {
            return Err(Failure::request("`-` formats standard input alone", "give `-` or files, not both"));
        }
        let text = io::read_stdin_capped(limit)
            .and_then(utf8)
            .map_err(|why| Failure::io(format!("cannot read standard input: {why}"), "give UTF-8 `.mnet` text"))?;
        let formatted = mechnet::stages::syntax::format(&text);
        return if args.check && formatted != text {
            Err(Failure::CheckFailed("<stdin>: not formatted\n".into()))
        } else if args.check {
            Ok(String::new())
        } else {
            Ok(formatted)
        };
    }
    let mut paths = Vec::new();
    for f in &args.files {
        collect(f, &mut paths)
            .map_err(|why| Failure::io(format!("cannot read {}: {why}", shown(f)), "give `.mnet` files or folders"))?;
    }
    let mut changed = Vec::new();
    for path in &paths {
        let text = io::read_capped(path, limit)
            .and_then(utf8)
            .map_err(|why| Failure::io(format!("cannot read {}: {why}", shown(path)), "give readable UTF-8 files"))?;
        let formatted = mechnet::stages::syntax::format(&text);
        if formatted == text {
            continue;
        }
        changed.push(path);
        if !args.check {
            replace(path, &formatted).map_err(|why| {
                Failure::io(format!("cannot write {}: {why}", shown(path)), "check the file's permissions")
            })?;
        }
    }
    let lines: String = changed
        .iter()
        .map(|p| format!("{}: {}\n", shown(p), if args.check { "not formatted" } else { "formatted" }))
        .collect();
    if args.check && !changed.is_empty() { Err(Failure::CheckFailed(lines)) } else { Ok(lines) }
}

/// `path` itself, or every `.mnet` file under the folder `path`, sorted.
fn collect(path: &Path, out: &mut Vec<PathBuf>) -> Result<(), String> {
    let meta = std::fs::metadata(path).map_err(|e| e.to_string())?;
    if !meta.is_dir() {
        out.push(path.to_owned());
        return Ok(());
    }
    let mut entries: Vec<PathBuf> =
        std::fs::read_dir(path).map_err(|e| e.to_string())?.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for entry in entries {
        if entry.is_dir() {
            collect(&entry, out)?;
        } else if entry.extension().is_some_and(|e| e == "mnet") {
            out.push(entry);
        }
    }
    Ok(())
}

/// Writes `text` over `path` by a temporary file beside it and a rename, so that an
/// interrupted run leaves the old file or the new one, never half of one.
fn replace(path: &Path, text: &str) -> Result<(), String> {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let temporary = path.with_file_name(format!(".{name}.mechnet-fmt.{}", std::process::id()));
    std::fs::write(&temporary, text).map_err(|e| e.to_string())?;
    std::fs::rename(&temporary, path).map_err(|e| {
        let _ = std::fs::remove_file(&temporary);
        e.to_string()
    })
}
