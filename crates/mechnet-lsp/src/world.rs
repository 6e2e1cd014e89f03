//! The open documents, each compiled as far as it goes whenever it or a file it imports
//! changes, and the diagnostics published for them.

use std::collections::{BTreeMap, BTreeSet, HashMap, HashSet};
use std::path::{Path, PathBuf};

use lsp_types::{
    DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, Position, PublishDiagnosticsParams,
    Range, Url,
};
use mechnet::{CompileOptions, Inspection, Loaded, Program, ReadError, Severity, Span};

use crate::position::LineIndex;

/// Reads a file a document names (an import, a road's table) that is not open: the document's
/// own path first, then the file wanted. The command line confines it to the document's
/// project, as every command does.
pub type Reader = dyn Fn(&Path, &Path) -> Result<Loaded, ReadError>;

/// An open document.
struct Document {
    text: String,
}

/// What compiling one open document found, and where its files' lines start.
pub(crate) struct Analysis {
    pub(crate) inspection: Inspection,
    lines: Vec<LineIndex>,
    /// The URI of each file of the program that is open, as the client spells it (its
    /// percent-encoding, an unsaved buffer's scheme); the root's always.
    uris: HashMap<String, Url>,
    /// Every path the program read or tried to read, so that it is compiled again when one
    /// of them changes.
    reads: HashSet<PathBuf>,
}

impl Analysis {
    /// The URI of the program's file at `path`: the client's own for an open one.
    pub(crate) fn uri(&self, path: &str) -> Option<Url> {
        self.uris.get(path).cloned().or_else(|| Url::from_file_path(path).ok())
    }

    /// The URI and range of `span` (in the program's offsets).
    pub(crate) fn location(&self, span: Span) -> Option<Location> {
        let (file, range) = self.inspection.sources.locate(span)?;
        let index = self.inspection.sources.files.iter().position(|f| std::ptr::eq(f, file))?;
        Some(Location::new(self.uri(&file.path)?, self.lines[index].range(&file.text, range)))
    }

    /// The root file's URI.
    pub(crate) fn root_uri(&self) -> Option<Url> {
        self.uri(&self.inspection.sources.files.first()?.path)
    }

    /// The root file's text.
    pub(crate) fn text(&self) -> &str {
        self.inspection.sources.files.first().map_or("", |f| f.text.as_str())
    }

    /// The byte offset of `position` in the root file's text.
    pub(crate) fn local(&self, position: Position) -> usize {
        self.lines.first().map_or(0, |index| index.offset(self.text(), position))
    }

    /// The program offset of `position` in the root file: its offset in the text plus the
    /// file's base (0 for the root, which is read first).
    pub(crate) fn offset(&self, position: Position) -> u32 {
        let base = self.inspection.sources.files.first().map_or(0, |f| f.base);
        base + self.local(position) as u32
    }

    /// The range of bytes `range` of the root file.
    pub(crate) fn root_range(&self, range: std::ops::Range<usize>) -> Range {
        self.lines[0].range(self.text(), range)
    }

    /// The text of each file of the program with the `edits` that fall in it applied, by path
    /// (files no edit touches are left out).
    pub(crate) fn edited(&self, edits: &[(Location, String)]) -> HashMap<String, String> {
        let mut out = HashMap::new();
        for (i, file) in self.inspection.sources.files.iter().enumerate() {
            let Some(uri) = self.uri(&file.path) else {
                continue;
            };
            let mut here: Vec<(usize, usize, &str)> = (edits.iter())
                .filter(|(l, _)| l.uri == uri)
                .map(|(l, new)| {
                    let start = self.lines[i].offset(&file.text, l.range.start);
                    (start, self.lines[i].offset(&file.text, l.range.end).max(start), new.as_str())
                })
                .collect();
            if here.is_empty() {
                continue;
            }
            here.sort_unstable();
            let mut text = file.text.clone();
            for (start, end, new) in here.into_iter().rev() {
                text.replace_range(start..end, new);
            }
            out.insert(file.path.clone(), text);
        }
        out
    }

    /// The span of `span`'s file and its bytes there, for telling occurrences in several
    /// programs apart: (path, start, end).
    fn place(&self, span: Span) -> Option<(String, usize, usize)> {
        let (file, range) = self.inspection.sources.locate(span)?;
        Some((file.path.clone(), range.start, range.end))
    }

    /// The program span of a place in one of its files.
    fn span_of(&self, (path, start, end): &(String, usize, usize)) -> Option<Span> {
        let file = self.inspection.sources.files.iter().find(|f| f.path == *path)?;
        Some(Span::new(file.base as usize + start, file.base as usize + end))
    }
}

/// The open documents and what each one's compilation found.
pub struct World {
    documents: BTreeMap<Url, Document>,
    analyses: HashMap<Url, Analysis>,
    reader: Box<Reader>,
    /// What was last published for each URI (none: nothing, or an empty list).
    published: HashMap<Url, Vec<lsp_types::Diagnostic>>,
    /// The open documents to compile again: changed, or reading a file that changed.
    dirty: BTreeSet<Url>,
    /// Failures of the compiler's own (a panic), to tell the user: each is a bug.
    bugs: Vec<String>,
}

impl World {
    /// No document open; files that are not open are read with `reader`.
    pub fn new(reader: Box<Reader>) -> World {
        World {
            documents: BTreeMap::new(),
            analyses: HashMap::new(),
            reader,
            published: HashMap::new(),
            dirty: BTreeSet::new(),
            bugs: Vec::new(),
        }
    }

    /// Opens `uri` with `text`, or replaces its text. Nothing is compiled until
    /// [`World::refresh`].
    pub fn set(&mut self, uri: Url, text: String) {
        self.documents.insert(uri.clone(), Document { text });
        self.changed(&uri);
        self.dirty.insert(uri);
    }

    /// Closes `uri`: the documents that import it read it from disk again.
    pub fn close(&mut self, uri: &Url) {
        self.documents.remove(uri);
        self.analyses.remove(uri);
        self.changed(uri);
    }

    /// The file of `uri` changed (in a buffer, or on disk: saved, or changed by another
    /// program): every open document that read it, or tried to, is compiled again.
    pub fn changed(&mut self, uri: &Url) {
        let path = path_of(uri);
        let readers = self.analyses.iter().filter(|(_, a)| a.reads.contains(&path)).map(|(u, _)| u.clone());
        self.dirty.extend(readers.collect::<Vec<Url>>());
    }

    /// Records a bug of mechnet's (a panic caught), to tell the user.
    pub(crate) fn note_bug(&mut self, what: String) {
        self.bugs.push(what);
    }

    /// What failed since the last call because of a bug in mechnet (a panic while compiling).
    pub fn take_bugs(&mut self) -> Vec<String> {
        std::mem::take(&mut self.bugs)
    }

    /// Whether a change awaits [`World::refresh`].
    pub fn is_stale(&self) -> bool {
        !self.dirty.is_empty()
    }

    /// Compiles again each open document that changed or read (or tried to read: an import
    /// that was missing may be open now) a file that changed, once for any number of changes
    /// since the last time.
    pub fn refresh(&mut self) {
        for uri in std::mem::take(&mut self.dirty) {
            if self.documents.contains_key(&uri) {
                self.analyse(&uri);
            }
        }
    }

    /// The text of an open document.
    pub(crate) fn text(&self, uri: &Url) -> Option<&str> {
        self.documents.get(uri).map(|d| d.text.as_str())
    }

    pub(crate) fn analysis(&self, uri: &Url) -> Option<&Analysis> {
        self.analyses.get(uri)
    }

    fn analyse(&mut self, uri: &Url) {
        let compiled = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            let (program, name, reads) = self.load(uri, &HashMap::new())?;
            Some((mechnet::inspect(&program, &CompileOptions::default()), name, reads))
        }));
        let (inspection, name, reads) = match compiled {
            Ok(Some(compiled)) => compiled,
            Ok(None) => return,
            Err(panic) => {
                self.analyses.remove(uri);
                self.bugs.push(format!("compiling {uri}: {}", crate::server::panic_message(&panic)));
                return;
            }
        };
        let lines = inspection.sources.files.iter().map(|f| LineIndex::new(&f.text)).collect();
        let open: HashMap<PathBuf, &Url> = self.documents.keys().map(|u| (path_of(u), u)).collect();
        let mut uris: HashMap<String, Url> = (inspection.sources.files.iter())
            .filter_map(|f| Some((f.path.clone(), (*open.get(Path::new(&f.path))?).clone())))
            .collect();
        uris.insert(name, uri.clone());
        self.analyses.insert(uri.clone(), Analysis { inspection, lines, uris, reads });
    }

    /// The program of the open document `uri` compiled with `texts` in place of the text of
    /// the files at those paths (the edits of a rename, to check them), or `None` when it is
    /// not open.
    pub(crate) fn inspect_edited(&self, uri: &Url, texts: &HashMap<String, String>) -> Option<Inspection> {
        let (program, ..) = self.load(uri, texts)?;
        Some(mechnet::inspect(&program, &CompileOptions::default()))
    }

    /// The program of the open document `uri` read (with `texts` in place of some files'),
    /// the name of its root, and every path it read or tried to.
    fn load(&self, uri: &Url, texts: &HashMap<String, String>) -> Option<(Program, String, HashSet<PathBuf>)> {
        let doc = self.documents.get(uri)?;
        let root = path_of(uri);
        // The root is known by its canonical path, as every file it imports is, so that an
        // import of it through another spelling is the same file; a buffer that is no file
        // (never saved) is the client's own text, by its word.
        let (name, identity) = match uri.to_file_path() {
            Ok(path) => {
                let canonical = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
                (path.display().to_string(), canonical.display().to_string())
            }
            Err(()) => (uri.to_string(), format!("<{uri}>")),
        };
        let reads = std::cell::RefCell::new(HashSet::new());
        let open: HashMap<PathBuf, &str> = self.documents.iter().map(|(u, d)| (path_of(u), d.text.as_str())).collect();
        let reader = &self.reader;
        // Every file is admitted by the reader, as the command line admits it (inside the
        // project); an open one is then read from its buffer, and so is one not saved yet.
        let mut read = |wanted: &str| {
            reads.borrow_mut().insert(PathBuf::from(wanted));
            let buffer = (texts.get(wanted).map(String::as_str))
                .or_else(|| open.get(Path::new(wanted)).copied())
                .map(str::to_owned);
            match (reader(&root, Path::new(wanted)), buffer) {
                (Ok(disk), Some(text)) => Ok(Loaded { identity: disk.identity, text }),
                (Err(ReadError::NotFound), Some(text)) => Ok(Loaded::new(wanted, text)),
                (read, _) => read,
            }
        };
        let text = texts.get(&name).cloned().unwrap_or_else(|| doc.text.clone());
        let program = Program::load(&name, Loaded { identity, text }, &mut read);
        Some((program, name, reads.into_inner()))
    }

    /// The diagnostics to publish that differ from what was published last, after compiling
    /// what changed: every open document's, each in the file it points at (an imported file's
    /// too); a URI whose diagnostics are gone gets an empty list.
    pub fn diagnostics(&mut self) -> Vec<PublishDiagnosticsParams> {
        self.refresh();
        // Every program is current, so what two of them say of one file is the same thing:
        // each diagnostic is published once.
        let mut now: HashMap<Url, Vec<lsp_types::Diagnostic>> = HashMap::new();
        for (root, analysis) in &self.analyses {
            now.entry(root.clone()).or_default();
            for d in &analysis.inspection.diagnostics {
                let (uri, diagnostic) = lsp_diagnostic(d, root, analysis);
                let list = now.entry(uri).or_default();
                if !list.contains(&diagnostic) {
                    list.push(diagnostic);
                }
            }
        }
        let mut changed = Vec::new();
        for (uri, old) in &self.published {
            if !old.is_empty() && !now.contains_key(uri) {
                changed.push(PublishDiagnosticsParams::new(uri.clone(), Vec::new(), None));
            }
        }
        for (uri, list) in &now {
            let old = self.published.get(uri);
            if old.map_or(!list.is_empty(), |old| old != list) || old.is_none() && self.documents.contains_key(uri) {
                changed.push(PublishDiagnosticsParams::new(uri.clone(), list.clone(), None));
            }
        }
        self.published = now;
        changed.sort_by(|a, b| a.uri.cmp(&b.uri));
        changed
    }

    /// Every open document's program that holds the file of `declaration` (a span of
    /// `from`'s program), `from`'s first.
    pub(crate) fn programs_with<'a>(&'a self, from: &'a Analysis, declaration: Span) -> Vec<&'a Analysis> {
        let Some(place) = from.place(declaration) else {
            return Vec::new();
        };
        let others = self.analyses.values().filter(|a| !std::ptr::eq(*a, from));
        std::iter::once(from).chain(others).filter(|a| a.span_of(&place).is_some()).collect()
    }

    /// Every occurrence of the name declared at `declaration` (a span of `from`'s program) in
    /// every open document's program, each once.
    pub(crate) fn occurrences(&self, from: &Analysis, declaration: Span) -> Vec<Location> {
        let Some(place) = from.place(declaration) else {
            return Vec::new();
        };
        let mut seen = std::collections::HashSet::new();
        let mut out = Vec::new();
        let others = self.analyses.values().filter(|a| !std::ptr::eq(*a, from));
        for analysis in std::iter::once(from).chain(others) {
            let Some(there) = analysis.span_of(&place) else {
                continue;
            };
            for span in analysis.inspection.occurrences(there) {
                if let (Some(p), Some(location)) = (analysis.place(span), analysis.location(span))
                    && seen.insert(p)
                {
                    out.push(location);
                }
            }
        }
        out
    }
}

/// A document's path: its file's for a `file:` URI, else the URI itself (a document that is
/// not saved names no folder to import from).
pub(crate) fn path_of(uri: &Url) -> PathBuf {
    uri.to_file_path().unwrap_or_else(|()| PathBuf::from(uri.as_str()))
}

/// A compiler diagnostic as the protocol's, with the URI it belongs to: its primary label's
/// file (the root, at its start, for one with no location).
fn lsp_diagnostic(d: &mechnet::Diagnostic, root: &Url, analysis: &Analysis) -> (Url, lsp_types::Diagnostic) {
    let primary = d.labels.first().and_then(|l| analysis.location(l.span));
    let location = primary.unwrap_or_else(|| Location::new(root.clone(), Range::default()));
    let mut related: Vec<DiagnosticRelatedInformation> = (d.labels.iter().skip(1))
        .filter_map(|l| {
            Some(DiagnosticRelatedInformation { location: analysis.location(l.span)?, message: l.message.clone() })
        })
        .collect();
    if let Some(help) = &d.help {
        related.push(DiagnosticRelatedInformation { location: location.clone(), message: format!("help: {help}") });
    }
    let message = match d.labels.first() {
        Some(l) if !l.message.is_empty() => format!("{}: {}", d.message, l.message),
        _ => d.message.clone(),
    };
    let diagnostic = lsp_types::Diagnostic {
        range: location.range,
        severity: Some(match d.severity {
            Severity::Error => DiagnosticSeverity::ERROR,
            Severity::Warning => DiagnosticSeverity::WARNING,
        }),
        code: Some(NumberOrString::String(d.code.as_str().to_owned())),
        source: Some("mechnet".to_owned()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        ..Default::default()
    };
    (location.uri, diagnostic)
}
