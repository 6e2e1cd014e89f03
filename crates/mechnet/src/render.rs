//! Renders diagnostics like a compiler: `error[code]: message`, `file:line:col`, the source
//! line and a caret under the span, then what to do.

use codespan_reporting::diagnostic::{Diagnostic as Report, Label};
use codespan_reporting::files::SimpleFile;
use codespan_reporting::term::{self, Config};
use mechnet_syntax::Diagnostic;

/// Renders diagnostics for the file `name` with contents `source` as plain text.
pub fn render_diagnostics(diagnostics: &[Diagnostic], name: &str, source: &str) -> String {
    let file = SimpleFile::new(name, source);
    let config = Config::default();
    let mut out = String::new();
    for d in diagnostics {
        let mut labels = Vec::new();
        for (i, l) in d.labels.iter().enumerate() {
            // Clamp to the source and to character boundaries, so no span can break rendering.
            let mut start = (l.span.start as usize).min(source.len());
            let mut end = (l.span.end as usize).clamp(start, source.len());
            while !source.is_char_boundary(start) {
                start -= 1;
            }
            while !source.is_char_boundary(end) {
                end += 1;
            }
            let label = if i == 0 { Label::primary((), start..end) } else { Label::secondary((), start..end) };
            labels.push(label.with_message(&l.message));
        }
        let mut report = Report::error().with_code(d.code.as_str()).with_message(&d.message).with_labels(labels);
        if d.labels.is_empty() {
            report = report.with_notes(vec![format!("in {name}")]);
        }
        if let Some(help) = &d.help {
            report = report.with_notes(vec![format!("help: {help}")]);
        }
        match term::emit_into_string(&config, &file, &report) {
            Ok(text) => out.push_str(&text),
            Err(_) => out.push_str(&format!("error[{}]: {}\n", d.code.as_str(), d.message)),
        }
    }
    out
}
