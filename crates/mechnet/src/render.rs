//! Renders diagnostics like a compiler: `error[code]: message`, `file:line:col`, the source
//! line and a caret under the span, then what to do.

use codespan_reporting::diagnostic::{Diagnostic as Report, Label};
use std::ops::Range;

use codespan_reporting::files::{self, Files, SimpleFile};
use codespan_reporting::term::{self, Config};
use mechnet_syntax::Diagnostic;

/// Renders diagnostics for the file `name` with contents `source` as plain text.
///
/// Control characters in the source and in messages are shown escaped (`\u{1b}`), so an
/// echoed line can neither drive the terminal nor hide the caret.
pub fn render_diagnostics(diagnostics: &[Diagnostic], name: &str, source: &str) -> String {
    render_in(diagnostics, &crate::Sources::single(name, source))
}

/// Renders diagnostics whose spans point into any file of `sources`, each with its file's
/// name, line and caret; one inside an imported file also shows the `import` that brought it.
pub fn render_in(diagnostics: &[Diagnostic], sources: &crate::Sources) -> String {
    let names: Vec<String> = sources.files.iter().map(|f| crate::escape_name(&f.path)).collect();
    // Lines too long to echo are cut around the spans shown on them, so such a file's text is
    // built per diagnostic, and once otherwise.
    let shared: Vec<Option<Printable>> = sources
        .files
        .iter()
        .map(|f| (!f.text.split('\n').any(|l| l.len() > MAX_ECHOED_LINE)).then(|| Printable::new(&f.text, &[])))
        .collect();
    let config = Config::default();
    let mut out = String::new();
    for d in diagnostics {
        // Labels by file; an imported file's primary label brings its import line along.
        let mut labels: Vec<(usize, Range<usize>, String, bool)> = Vec::new();
        for (i, l) in d.labels.iter().enumerate() {
            let Some(file) = sources.file_at(l.span.start).map(|f| index_of(sources, f)) else { continue };
            let (_, range) = sources.locate(l.span).expect("a file holds it");
            labels.push((file, range, escape_controls(&l.message), i == 0));
        }
        if let Some(&(file, ..)) = labels.first()
            && let Some(at) = sources.files[file].imported_at
            && let Some((importer, range)) = sources.locate(at)
        {
            let message = format!("`{}` is imported here", crate::escape_name(&sources.files[file].path));
            labels.push((index_of(sources, importer), range, escape_controls(&message), false));
        }
        let mut own: Vec<Option<Printable>> = (0..sources.files.len()).map(|_| None).collect();
        for (file, text) in sources.files.iter().enumerate() {
            if shared[file].is_none() && labels.iter().any(|l| l.0 == file) {
                let keep: Vec<usize> =
                    labels.iter().filter(|l| l.0 == file).flat_map(|l| [l.1.start, l.1.end]).collect();
                own[file] = Some(Printable::new(&text.text, &keep));
            }
        }
        let set = Set(sources
            .files
            .iter()
            .enumerate()
            .map(|(k, f)| {
                let shown = shared[k].as_ref().or(own[k].as_ref());
                shown.map(|shown| Escaped {
                    file: SimpleFile::new(names[k].as_str(), shown.text.as_str()),
                    source: &f.text,
                    shown,
                })
            })
            .collect());
        let mut shown_labels = Vec::new();
        for (file, range, message, primary) in labels {
            let Some(Some(escaped)) = set.0.get(file) else { continue };
            let (mut start, mut end) = (range.start, range.end);
            let source = escaped.source;
            // Clamp to character boundaries, so no span can break rendering.
            while !source.is_char_boundary(start) {
                start -= 1;
            }
            while !source.is_char_boundary(end) {
                end += 1;
            }
            let range = escaped.shown.offset(start)..escaped.shown.offset(end);
            let label = if primary { Label::primary(file, range) } else { Label::secondary(file, range) };
            shown_labels.push(label.with_message(message));
        }
        let report = if d.is_error() { Report::error() } else { Report::warning() };
        let mut report =
            report.with_code(d.code.as_str()).with_message(escape_controls(&d.message)).with_labels(shown_labels);
        if d.labels.is_empty() {
            report = report.with_notes(vec![format!("in {}", names.first().map_or("", String::as_str))]);
        }
        if let Some(help) = &d.help {
            report = report.with_notes(vec![format!("help: {}", escape_controls(help))]);
        }
        match term::emit_into_string(&config, &set, &report) {
            Ok(text) => out.push_str(&text),
            Err(_) => out.push_str(&format!(
                "{}[{}]: {}\n",
                d.severity.as_str(),
                d.code.as_str(),
                escape_controls(&d.message)
            )),
        }
    }
    out
}

fn index_of(sources: &crate::Sources, f: &crate::SourceFile) -> usize {
    sources.files.iter().position(|g| std::ptr::eq(g, f)).expect("a file of these sources")
}

/// The files a diagnostic is shown in, by index (`None` for a file it does not point into).
struct Set<'a>(Vec<Option<Escaped<'a>>>);

impl<'a> Files<'a> for Set<'a> {
    type FileId = usize;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: usize) -> Result<&'a str, files::Error> {
        Files::name(self.get(id)?, ())
    }

    fn source(&'a self, id: usize) -> Result<&'a str, files::Error> {
        Files::source(self.get(id)?, ())
    }

    fn line_index(&'a self, id: usize, byte_index: usize) -> Result<usize, files::Error> {
        self.get(id)?.line_index((), byte_index)
    }

    fn line_range(&'a self, id: usize, line_index: usize) -> Result<Range<usize>, files::Error> {
        self.get(id)?.line_range((), line_index)
    }

    fn column_number(&'a self, id: usize, line_index: usize, byte_index: usize) -> Result<usize, files::Error> {
        self.get(id)?.column_number((), line_index, byte_index)
    }
}

impl<'a> Set<'a> {
    fn get(&self, id: usize) -> Result<&Escaped<'a>, files::Error> {
        self.0.get(id).and_then(Option::as_ref).ok_or(files::Error::FileMissing)
    }
}

/// A diagnostic as `--json` reports it: where it points as 1-based lines and columns
/// (columns count characters), so that programs need not parse text or count bytes.
#[derive(Clone, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct LocatedDiagnostic {
    /// `"error"` or `"warning"`.
    pub severity: &'static str,
    /// The stable kebab-case code (docs/diagnostics.md).
    pub code: &'static str,
    /// What is wrong.
    pub message: String,
    /// The file it is about, when there is one.
    pub file: Option<String>,
    /// Where the primary span starts and ends; `null` for a diagnostic without one.
    pub line: Option<usize>,
    /// The column of the primary span's start.
    pub column: Option<usize>,
    /// The line of the primary span's end.
    pub end_line: Option<usize>,
    /// The column just past the primary span's end.
    pub end_column: Option<usize>,
    /// What to do about it.
    pub help: Option<String>,
}

impl LocatedDiagnostic {
    /// `d` located in `source`, the text of `file` (spans are byte offsets into it).
    pub fn new(d: &Diagnostic, file: Option<&str>, source: Option<&str>) -> LocatedDiagnostic {
        let at = |offset: u32| source.map(|s| line_and_column(s, offset as usize));
        let (start, end) = match d.span() {
            Some(span) => (at(span.start), at(span.end)),
            None => (None, None),
        };
        LocatedDiagnostic {
            severity: d.severity.as_str(),
            code: d.code.as_str(),
            message: d.message.clone(),
            file: file.map(str::to_owned),
            line: start.map(|p| p.0),
            column: start.map(|p| p.1),
            end_line: end.map(|p| p.0),
            end_column: end.map(|p| p.1),
            help: d.help.clone(),
        }
    }
}

impl LocatedDiagnostic {
    /// `d` located in whichever file of `sources` its primary span points into.
    pub fn in_sources(d: &Diagnostic, sources: &crate::Sources) -> LocatedDiagnostic {
        match d.span().and_then(|s| sources.file_at(s.start)) {
            Some(f) => {
                let shifted = Diagnostic {
                    labels: d
                        .labels
                        .iter()
                        .map(|l| mechnet_syntax::Label {
                            span: mechnet_syntax::Span {
                                start: l.span.start.saturating_sub(f.base),
                                end: l.span.end.saturating_sub(f.base),
                            },
                            message: l.message.clone(),
                        })
                        .collect(),
                    ..d.clone()
                };
                LocatedDiagnostic::new(&shifted, Some(&f.path), Some(&f.text))
            }
            None => LocatedDiagnostic::new(d, sources.files.first().map(|f| f.path.as_str()), None),
        }
    }
}

/// `{"schema": "mechnet/1", "diagnostics": [...]}`: what `--json` prints when a run fails.
#[derive(Clone, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct DiagnosticsReport {
    /// [`crate::JSON_SCHEMA`].
    pub schema: &'static str,
    /// Every error, in the order reported.
    pub diagnostics: Vec<LocatedDiagnostic>,
}

impl DiagnosticsReport {
    /// The diagnostics located in the files of `sources`.
    pub fn in_sources(diagnostics: &[Diagnostic], sources: &crate::Sources) -> DiagnosticsReport {
        let diagnostics = diagnostics.iter().map(|d| LocatedDiagnostic::in_sources(d, sources)).collect();
        DiagnosticsReport { schema: crate::JSON_SCHEMA, diagnostics }
    }

    /// The diagnostics located in `source`, the text of `file`.
    pub fn new(diagnostics: &[Diagnostic], file: Option<&str>, source: Option<&str>) -> DiagnosticsReport {
        let diagnostics = diagnostics.iter().map(|d| LocatedDiagnostic::new(d, file, source)).collect();
        DiagnosticsReport { schema: crate::JSON_SCHEMA, diagnostics }
    }
}

/// The 1-based line and column (in characters) of a byte offset, clamped into the text and
/// back to a character boundary.
pub fn line_and_column(source: &str, offset: usize) -> (usize, usize) {
    let mut at = offset.min(source.len());
    while !source.is_char_boundary(at) {
        at -= 1;
    }
    let before = &source[..at];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (before.matches('\n').count() + 1, before[line_start..].chars().count() + 1)
}

/// Whether `c` would be echoed as something other than itself: a C0 or C1 control character
/// other than a tab or a line break (a CR is one only when it does not end a line).
fn is_hidden(c: char, next: Option<char>) -> bool {
    match c {
        '\t' | '\n' => false,
        '\r' => next != Some('\n'),
        _ => c.is_control(),
    }
}

/// Lines longer than this (in bytes) are echoed cut: their start, and a window around each
/// span on them, with `…` for what is left out.
const MAX_ECHOED_LINE: usize = 200;

/// Bytes kept either side of a span on a cut line, and at the start of the line.
const ECHO_WINDOW: usize = 40;

/// The source as echoed: each hidden character written as its escape, over-long lines cut
/// to windows, and how offsets move between the two.
struct Printable {
    text: String,
    /// (offset in the source just past a change, bytes added there in all up to it; negative
    /// when text was cut).
    shifts: Vec<(usize, isize)>,
    /// Source ranges left out (each shown as `…`): an offset inside one is shown at its `…`.
    cuts: Vec<Range<usize>>,
    /// The source's length.
    source_len: usize,
}

impl Printable {
    /// `keep`: source offsets to keep visible on lines that are cut.
    fn new(source: &str, keep: &[usize]) -> Printable {
        let mut p = Printable {
            text: String::with_capacity(source.len().min(1 << 20)),
            shifts: Vec::new(),
            cuts: Vec::new(),
            source_len: source.len(),
        };
        let mut line_start = 0;
        for line in source.split_inclusive('\n') {
            let line_end = line_start + line.len();
            if line.len() > MAX_ECHOED_LINE {
                p.cut_line(source, line_start..line_end, keep);
            } else {
                p.push_escaped(&source[line_start..line_end], line_start);
            }
            line_start = line_end;
        }
        p
    }

    fn added(&self) -> isize {
        self.shifts.last().map_or(0, |&(_, a)| a)
    }

    /// Appends `text`, which starts at source offset `at`, escaping hidden characters.
    fn push_escaped(&mut self, text: &str, at: usize) {
        let mut chars = text.char_indices().peekable();
        while let Some((i, c)) = chars.next() {
            if is_hidden(c, chars.peek().map(|&(_, n)| n)) {
                let escaped = c.escape_unicode().to_string();
                let added = self.added() + (escaped.len() - c.len_utf8()) as isize;
                self.text.push_str(&escaped);
                self.shifts.push((at + i + c.len_utf8(), added));
            } else {
                self.text.push(c);
            }
        }
    }

    /// Appends the over-long line `range` of `source`: its first bytes and windows around the
    /// offsets in `keep` that fall on it, with `…` for each gap.
    fn cut_line(&mut self, source: &str, range: Range<usize>, keep: &[usize]) {
        let floor = |mut i: usize| {
            while !source.is_char_boundary(i) {
                i -= 1;
            }
            i
        };
        // The line without its line break, which is kept as it is.
        let line = &source[range.clone()];
        let body_end = range.start + line.trim_end_matches(['\n', '\r']).len();
        let line_head = range.start..(range.start + ECHO_WINDOW).min(body_end);
        let around = keep
            .iter()
            .filter(|&&k| range.contains(&k))
            .map(|&k| k.saturating_sub(ECHO_WINDOW).max(range.start)..(k + ECHO_WINDOW).min(body_end));
        let mut windows: Vec<Range<usize>> = std::iter::once(line_head).chain(around).collect();
        windows.sort_by_key(|w| w.start);
        let mut at = range.start;
        for w in windows {
            let (start, end) = (floor(w.start.max(at)), floor(w.end));
            if start > at {
                self.cut(at..start);
            }
            if end > start.max(at) {
                let from = start.max(at);
                self.push_escaped(&source[from..end], from);
                at = end;
            }
        }
        if body_end > at {
            self.cut(at..body_end);
        }
        self.push_escaped(&source[body_end..range.end], body_end);
    }

    /// Leaves `range` out, showing `…` (3 bytes) in its place.
    fn cut(&mut self, range: Range<usize>) {
        self.text.push('…');
        let added = self.added() + '…'.len_utf8() as isize - range.len() as isize;
        self.shifts.push((range.end, added));
        self.cuts.push(range);
    }

    /// Where a source offset (on a character boundary) lies in the shown text.
    fn offset(&self, at: usize) -> usize {
        if let Some(cut) = self.cuts.iter().find(|c| c.start < at && at < c.end) {
            return self.offset(cut.start);
        }
        let before = self.shifts.partition_point(|&(end, _)| end <= at);
        (at as isize + before.checked_sub(1).map_or(0, |i| self.shifts[i].1)) as usize
    }

    /// Where an offset in the shown text lies in the source (an offset inside an escape
    /// maps to the escaped character).
    fn source_offset(&self, at: usize) -> usize {
        let mut lo = 0;
        let mut hi = self.source_len;
        // The shown offset grows with the source offset: bisect for the last one not past `at`.
        while lo < hi {
            let mid = (lo + hi).div_ceil(2);
            if self.offset(mid) <= at { lo = mid } else { hi = mid - 1 }
        }
        lo
    }
}

/// The escaped text as codespan sees it, with locations (`file:line:column`) counted in the
/// source as written.
struct Escaped<'a> {
    file: SimpleFile<&'a str, &'a str>,
    source: &'a str,
    shown: &'a Printable,
}

impl<'a> Files<'a> for Escaped<'a> {
    type FileId = ();
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: ()) -> Result<&'a str, files::Error> {
        Files::name(&self.file, id)
    }

    fn source(&'a self, id: ()) -> Result<&'a str, files::Error> {
        Files::source(&self.file, id)
    }

    fn line_index(&'a self, id: (), byte_index: usize) -> Result<usize, files::Error> {
        self.file.line_index(id, byte_index)
    }

    fn line_range(&'a self, id: (), line_index: usize) -> Result<Range<usize>, files::Error> {
        self.file.line_range(id, line_index)
    }

    fn column_number(&'a self, id: (), line_index: usize, byte_index: usize) -> Result<usize, files::Error> {
        let line = self.file.line_range(id, line_index)?;
        let (start, at) = (self.shown.source_offset(line.start), self.shown.source_offset(byte_index));
        let line_text = self.source.get(start..at.max(start)).unwrap_or("");
        Ok(line_text.chars().count() + 1)
    }
}

/// `text` with hidden characters escaped.
fn escape_controls(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if is_hidden(c, chars.peek().copied()) {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use mechnet_syntax::{Code, Span};

    #[test]
    fn lines_and_columns_count_characters_from_one() {
        let source = "ab\nµx\n";
        assert_eq!(line_and_column(source, 0), (1, 1));
        assert_eq!(line_and_column(source, 3), (2, 1));
        // `x` follows a two-byte character: byte 5, column 2; inside `µ` is clamped back.
        assert_eq!(line_and_column(source, 5), (2, 2));
        assert_eq!(line_and_column(source, 4), (2, 1));
        assert_eq!(line_and_column(source, 99), (3, 1));
        let d =
            Diagnostic::new(Code::UndefinedName, "no `x`", Span { start: 5, end: 6 }, "here").with_help("declare it");
        let j = LocatedDiagnostic::new(&d, Some("f.mnet"), Some(source));
        assert_eq!((j.line, j.column, j.end_line, j.end_column), (Some(2), Some(2), Some(2), Some(3)));
        assert_eq!((j.code, j.severity, j.help.as_deref()), ("undefined-name", "error", Some("declare it")));
    }

    #[test]
    fn an_over_long_line_is_echoed_cut_around_its_span_with_the_caret_under_it() {
        let line = format!("network a = {} | spring(q) | {}", "spring(k) | ".repeat(100), "spring(k) | ".repeat(100));
        let source = format!("param k = 1\n{line}\nnetwork b = spring(k)\n");
        let q = source.find('q').unwrap();
        let d = Diagnostic::new(Code::UndefinedName, "no `q`", Span::new(q, q + 1), "here");
        let text = render_diagnostics(&[d], "f.mnet", &source);
        let column = q - source.find('\n').unwrap();
        assert!(text.contains(&format!("f.mnet:2:{column}")), "{text}");
        assert!(text.lines().all(|l| l.chars().count() < 3 * MAX_ECHOED_LINE), "{text}");
        let lines: Vec<&str> = text.lines().collect();
        let echoed = lines.iter().position(|l| l.contains("spring(q)")).expect("the span is echoed");
        assert!(lines[echoed].contains('…'), "{text}");
        let at = lines[echoed].char_indices().find(|&(_, c)| c == 'q').unwrap().0;
        let caret = lines[echoed + 1].find('^').unwrap();
        assert_eq!(lines[echoed][..at].chars().count(), lines[echoed + 1][..caret].chars().count(), "{text}");
        // Short lines are untouched.
        let short = "network b = spring(q)\n";
        let d = Diagnostic::new(Code::UndefinedName, "no `q`", Span::new(19, 20), "here");
        assert!(!render_diagnostics(&[d], "f.mnet", short).contains('…'));
    }

    #[test]
    fn control_characters_are_escaped_and_the_caret_stays_under_its_text() {
        let source = "network a = spring(\u{1b}]0;owned\u{7}\u{1b}[31mk)\r\nnetwork b = spring(\u{0}q)\n";
        let q = source.find('q').unwrap() as u32;
        let d = Diagnostic::new(Code::UndefinedName, "no `q`\u{1b}[2J", Span { start: q, end: q + 1 }, "here");
        let text = render_diagnostics(&[d], "in\u{7}.mnet", source);
        assert!(!text.chars().any(|c| is_hidden(c, None) && c != '\r'), "{text:?}");
        assert!(text.contains("no `q`\\u{1b}[2J"), "{text}");
        // Columns count characters as written: `q` is the 21st of its line.
        assert!(text.contains("in\\u{7}.mnet:2:21"), "{text}");
        // The caret sits under `q`, past the escaped NUL.
        let lines: Vec<&str> = text.lines().collect();
        let echoed = lines.iter().position(|l| l.contains("spring(\\u{0}q)")).expect("line echoed");
        let column = lines[echoed].find('q').unwrap();
        assert_eq!(lines[echoed + 1].find('^'), Some(column), "{text}");
    }
}
