//! The open documents, each compiled as far as it goes whenever it or a file it imports
//! changes, and the diagnostics published for them.

use std::collections::{BTreeMap, HashMap};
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
}

impl Analysis {
    /// The URI and range of `span` (in the program's offsets).
    pub(crate) fn location(&self, span: Span) -> Option<Location> {
        let (file, range) = self.inspection.sources.locate(span)?;
        let index = self.inspection.sources.files.iter().position(|f| std::ptr::eq(f, file))?;
        let uri = uri_of(&file.path)?;
        Some(Location::new(uri, self.lines[index].range(&file.text, range)))
    }

    /// The root file's text.
    pub(crate) fn text(&self) -> &str {
        self.inspection.sources.files.first().map_or("", |f| f.text.as_str())
    }

    /// The program offset of `position` in the root file.
    pub(crate) fn offset(&self, position: Position) -> u32 {
        let Some(root) = self.inspection.sources.files.first() else {
            return 0;
        };
        root.base + self.lines[0].offset(&root.text, position) as u32
    }

    /// The range of bytes `range` of the root file.
    pub(crate) fn root_range(&self, range: std::ops::Range<usize>) -> Range {
        self.lines[0].range(self.text(), range)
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
    /// What was last published for each URI.
    published: HashMap<Url, Vec<lsp_types::Diagnostic>>,
}

impl World {
    /// No document open; files that are not open are read with `reader`.
    pub fn new(reader: Box<Reader>) -> World {
        World { documents: BTreeMap::new(), analyses: HashMap::new(), reader, published: HashMap::new() }
    }

    /// Opens `uri` with `text`, or replaces its text; every open document that reads it is
    /// compiled again.
    pub fn set(&mut self, uri: Url, text: String) {
        self.documents.insert(uri.clone(), Document { text });
        let path = path_of(&uri);
        let stale: Vec<Url> = (self.analyses.iter())
            .filter(|(other, a)| {
                **other != uri && a.inspection.sources.files.iter().any(|f| Path::new(&f.path) == path)
            })
            .map(|(other, _)| other.clone())
            .collect();
        for u in std::iter::once(uri).chain(stale) {
            self.analyse(&u);
        }
    }

    /// Closes `uri`.
    pub fn close(&mut self, uri: &Url) {
        self.documents.remove(uri);
        self.analyses.remove(uri);
    }

    /// The text of an open document.
    pub fn text(&self, uri: &Url) -> Option<&str> {
        self.documents.get(uri).map(|d| d.text.as_str())
    }

    pub(crate) fn analysis(&self, uri: &Url) -> Option<&Analysis> {
        self.analyses.get(uri)
    }

    fn analyse(&mut self, uri: &Url) {
        let Some(doc) = self.documents.get(uri) else {
            return;
        };
        let root = path_of(uri);
        let name = root.display().to_string();
        let open: HashMap<PathBuf, &str> = self.documents.iter().map(|(u, d)| (path_of(u), d.text.as_str())).collect();
        let reader = &self.reader;
        let mut read = |wanted: &str| match open.get(Path::new(wanted)) {
            Some(text) => Ok(Loaded::new(wanted, (*text).to_owned())),
            None => reader(&root, Path::new(wanted)),
        };
        let program = Program::load(&name, Loaded::new(&name, doc.text.clone()), &mut read);
        let inspection = mechnet::inspect(&program, &CompileOptions::default());
        let lines = inspection.sources.files.iter().map(|f| LineIndex::new(&f.text)).collect();
        self.analyses.insert(uri.clone(), Analysis { inspection, lines });
    }

    /// The diagnostics to publish that differ from what was published last: each open
    /// document's own, and those of the files it imports that are not open; a URI whose
    /// diagnostics are gone gets an empty list.
    pub fn diagnostics(&mut self) -> Vec<PublishDiagnosticsParams> {
        let mut now: HashMap<Url, Vec<lsp_types::Diagnostic>> = HashMap::new();
        for (root, analysis) in &self.analyses {
            now.entry(root.clone()).or_default();
            for d in &analysis.inspection.diagnostics {
                let (uri, diagnostic) = lsp_diagnostic(d, root, analysis);
                if uri == *root || !self.documents.contains_key(&uri) {
                    let list = now.entry(uri).or_default();
                    if !list.contains(&diagnostic) {
                        list.push(diagnostic);
                    }
                }
            }
        }
        let mut changed = Vec::new();
        for uri in self.published.keys() {
            if !now.contains_key(uri) {
                changed.push(PublishDiagnosticsParams::new(uri.clone(), Vec::new(), None));
            }
        }
        for (uri, list) in &now {
            if self.published.get(uri) != Some(list) {
                changed.push(PublishDiagnosticsParams::new(uri.clone(), list.clone(), None));
            }
        }
        self.published = now.into_iter().filter(|(_, l)| !l.is_empty()).collect();
        changed.sort_by(|a, b| a.uri.cmp(&b.uri));
        changed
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

/// A path's URI (`None` for a name that is no path, such as `<input>`).
pub(crate) fn uri_of(path: &str) -> Option<Url> {
    Url::from_file_path(path).ok()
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
