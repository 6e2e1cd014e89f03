//! The files of a program: the root file, the files it imports (and they import), and the
//! tables they name, all read through the caller's reader, so this crate does no I/O.
//!
//! Every file is parsed at its own range of byte offsets (file k's bytes at `base_k ..`), so
//! a span anywhere in the program names its file, and one namespace holds every declaration.

use std::path::{Component, Path, PathBuf};

use mechnet_syntax::{Code, Diagnostic, Span, ast};

use crate::Files;

/// Most files a program may read (imports and tables together).
pub const MAX_FILES: usize = 256;

/// One file of a program.
#[derive(Clone, Debug, PartialEq)]
pub struct SourceFile {
    /// Its path: the root's as given, an import's resolved against its importer's folder.
    pub path: String,
    /// Its text.
    pub text: String,
    /// The offset of its first byte in the program's spans.
    pub base: u32,
    /// The `import` line that first brought it in (`None` for the root).
    pub imported_at: Option<Span>,
}

/// Every file a program reads, each at its own range of span offsets.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sources {
    /// The files, the root first.
    pub files: Vec<SourceFile>,
}

impl Sources {
    /// One file, `text`, named `path`.
    pub fn single(path: &str, text: &str) -> Sources {
        let mut s = Sources::default();
        s.push(path, text.to_owned(), None);
        s
    }

    fn push(&mut self, path: &str, text: String, imported_at: Option<Span>) -> u32 {
        // One offset of gap after each file, so that an end-of-file span names its file.
        let base = self.files.last().map_or(0, |f| f.base + f.text.len() as u32 + 1);
        self.files.push(SourceFile { path: path.to_owned(), text, base, imported_at });
        base
    }

    /// The file holding offset `at`.
    pub fn file_at(&self, at: u32) -> Option<&SourceFile> {
        let i = self.files.partition_point(|f| f.base <= at);
        i.checked_sub(1).map(|i| &self.files[i])
    }

    /// The file holding `span`, and the span relative to that file's text.
    pub fn locate(&self, span: Span) -> Option<(&SourceFile, std::ops::Range<usize>)> {
        let f = self.file_at(span.start)?;
        let len = f.text.len();
        let start = ((span.start - f.base) as usize).min(len);
        let end = (span.end.saturating_sub(f.base) as usize).clamp(start, len);
        Some((f, start..end))
    }

    /// The source text of `span` (empty where it points nowhere).
    pub fn text(&self, span: Span) -> &str {
        self.locate(span).and_then(|(f, r)| f.text.get(r)).unwrap_or("")
    }

    /// The file, 1-based line and column (in characters) where `span` starts.
    pub fn position(&self, span: Span) -> Option<(&str, usize, usize)> {
        let (f, r) = self.locate(span)?;
        let (line, column) = crate::line_and_column(&f.text, r.start);
        Some((f.path.as_str(), line, column))
    }
}

/// A program read and parsed: its files, their declarations as one tree, and the text of
/// every table they name. Diagnostics of reading and parsing are kept for compilation.
#[derive(Clone, Debug, Default)]
pub struct Program {
    /// Every file read.
    pub sources: Sources,
    pub(crate) tree: ast::File,
    pub(crate) diagnostics: Vec<Diagnostic>,
    pub(crate) tables: Files,
}

impl Program {
    /// The program of `text` alone, named `<input>`: imports and tables are looked up in
    /// `files` by their path relative to it.
    pub fn from_text(text: &str, files: &Files) -> Program {
        Program::load("<input>", text.to_owned(), &mut |path| {
            files.get(path).cloned().ok_or_else(|| "no such file was given".to_owned())
        })
    }

    /// The program whose root file is `path` with text `text`; `read` gives the text of every
    /// other file it needs (imports, tables), by the path resolved against the folder of the
    /// file that names it, or why it cannot.
    pub fn load(path: &str, text: String, read: &mut dyn FnMut(&str) -> Result<String, String>) -> Program {
        let mut p = Program::default();
        p.add(path, text, None, read, &mut Vec::new());
        p
    }

    /// The names of the networks it declares, in order (without resolving anything).
    pub fn network_names(&self) -> Vec<String> {
        self.tree.items.iter().filter(|i| matches!(i, ast::Item::Network(_))).map(|i| i.name().name.clone()).collect()
    }

    /// Paths of every file read: sources and tables.
    pub fn paths(&self) -> Vec<String> {
        self.sources.files.iter().map(|f| f.path.clone()).chain(self.tables.keys().cloned()).collect()
    }

    fn add(
        &mut self,
        path: &str,
        text: String,
        imported_at: Option<Span>,
        read: &mut dyn FnMut(&str) -> Result<String, String>,
        stack: &mut Vec<String>,
    ) {
        let base = self.sources.push(path, text, imported_at);
        let index = self.sources.files.len() - 1;
        let parsed = mechnet_syntax::parse_at(&self.sources.files[index].text, base as usize);
        self.diagnostics.extend(parsed.diagnostics);
        let mut tree = parsed.tree;
        let folder = folder_of(path);
        // Tables, by their path resolved against this file's folder.
        for item in &mut tree.items {
            if let ast::Item::Road(r) = item
                && let Some((table, span)) = &mut r.path
            {
                let resolved = resolve(&folder, table);
                if !self.tables.contains_key(&resolved) {
                    match read(&resolved) {
                        Ok(text) => {
                            self.tables.insert(resolved.clone(), text);
                        }
                        Err(why) => self.diagnostics.push(unreadable(table, &resolved, *span, &why)),
                    }
                }
                *table = resolved;
            }
        }
        stack.push(path.to_owned());
        for import in &tree.imports {
            let resolved = resolve(&folder, &import.path);
            if let Some(at) = stack.iter().position(|p| *p == resolved) {
                let cycle: Vec<&str> = stack[at..].iter().map(String::as_str).chain([resolved.as_str()]).collect();
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::ReferenceCycle,
                        format!("a cycle of imports: {}", cycle.join(" → ")),
                        import.path_span,
                        "imports a file that imports this one",
                    )
                    .with_help("move what both files need into a third file that both import"),
                );
                continue;
            }
            if self.sources.files.iter().any(|f| f.path == resolved) {
                continue; // imported along another path: one file
            }
            if self.sources.files.len() >= MAX_FILES {
                self.diagnostics.push(
                    Diagnostic::new(
                        Code::Limit,
                        format!("a program reads at most {MAX_FILES} files"),
                        import.path_span,
                        "one file too many",
                    )
                    .with_help("import fewer files"),
                );
                break;
            }
            match read(&resolved) {
                Ok(text) => self.add(&resolved, text, Some(import.span), read, stack),
                Err(why) => self.diagnostics.push(unreadable(&import.path, &resolved, import.path_span, &why)),
            }
        }
        stack.pop();
        // An imported file's declarations come before its importer's, as if written there.
        self.tree.items.extend(tree.items);
        self.tree.broken.extend(tree.broken);
        self.tree.imports.extend(tree.imports);
    }
}

fn unreadable(written: &str, resolved: &str, span: Span, why: &str) -> Diagnostic {
    Diagnostic::new(Code::Io, format!("cannot read `{written}` ({resolved}): {why}"), span, "this file").with_help(
        format!(
            "a relative path is relative to the folder of the file that names it; mechnet reads UTF-8 files of at most {} bytes",
            mechnet_syntax::limits::MAX_SOURCE_BYTES
        ),
    )
}

/// The folder of a file's path (empty for the current folder, or for `<stdin>`).
fn folder_of(path: &str) -> PathBuf {
    if path.starts_with('<') {
        return PathBuf::new();
    }
    Path::new(path).parent().map(Path::to_path_buf).unwrap_or_default()
}

/// `path` against `folder`, with `.` and `..` taken out where they can be (lexically: one
/// file has one spelling however it is reached).
fn resolve(folder: &Path, path: &str) -> String {
    let joined = folder.join(path);
    let mut out: Vec<Component> = Vec::new();
    for c in joined.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    let p: PathBuf = out.iter().collect();
    p.to_string_lossy().into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_resolve_against_the_importer_lexically() {
        assert_eq!(resolve(Path::new("networks/candidates"), "../car.mnet"), "networks/car.mnet");
        assert_eq!(resolve(Path::new(""), "./a/../b.mnet"), "b.mnet");
        assert_eq!(resolve(Path::new("a"), "../../b.mnet"), "../b.mnet");
        assert_eq!(resolve(Path::new("x"), "/abs/c.mnet"), "/abs/c.mnet");
    }
}
