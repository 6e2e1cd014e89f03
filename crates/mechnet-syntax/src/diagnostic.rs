//! The one diagnostic type every stage reports in.

use serde::Serialize;

use crate::Span;

/// What kind of problem a diagnostic reports; each is documented in `docs/diagnostics.md`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Code {
    /// The text does not follow the grammar.
    Syntax,
    /// A name is used but never declared.
    UndefinedName,
    /// A name is declared twice.
    DuplicateName,
    /// A name refers to the wrong kind of thing (a network where a parameter is needed, …).
    WrongKind,
    /// A unit that mechnet does not know.
    UnknownUnit,
    /// A quantity of the wrong physical dimension.
    WrongDimension,
    /// A number that is malformed, out of range, or negative where it must not be.
    BadValue,
    /// A parameter's value lies outside its declared bounds, or the bounds are reversed.
    OutOfBounds,
    /// A graph network without two distinct declared terminals, or a terminal no element touches.
    MissingTerminal,
    /// A vehicle without a required field (a mass, a stiffness, a strut).
    MissingField,
    /// A node or element that cannot carry force: dangling, a self-loop, or cut off from the terminals.
    DisconnectedNode,
    /// The two terminals are not connected, so the admittance is zero.
    DisconnectedTerminals,
    /// Networks that name each other in a cycle.
    ReferenceCycle,
    /// An input exceeds one of mechnet's limits.
    Limit,
    /// A `--set` override that names no parameter or cannot be applied.
    BadOverride,
    /// A file the source names (a logged road) that cannot be read, or an output that cannot
    /// be written.
    Io,
    /// A run's request names something the file does not declare, or asks for what cannot be
    /// run (a command-line choice of vehicle, road, response, step or horizon).
    BadRequest,
    /// f64 cannot evaluate a model faithfully (values so large or small, or so far apart,
    /// that the result would be wrong): refused rather than printed.
    Numeric,
    /// A stationary measure (J1, J3, a white-road RMS) of a vehicle that is not
    /// asymptotically stable, so the measure is unbounded.
    NotStable,
    /// A file that declares nothing (empty, or only comments).
    Empty,
    /// A warning: a value that is legal but implausible for a vehicle (a stiffness of
    /// 24 N/m, a time step longer than the fastest mode allows).
    Implausible,
}

/// Whether a diagnostic stops the run.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug, Default, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// The input is wrong: nothing is computed from it.
    #[default]
    Error,
    /// Probably a mistake, but the run goes on (`--deny warnings` makes it an error).
    Warning,
}

impl Severity {
    /// `error` or `warning`, as printed.
    pub fn as_str(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
        }
    }
}

impl Code {
    /// The stable kebab-case name shown in brackets, e.g. `error[undefined-name]`.
    pub fn as_str(self) -> &'static str {
        match self {
            Code::Syntax => "syntax",
            Code::UndefinedName => "undefined-name",
            Code::DuplicateName => "duplicate-name",
            Code::WrongKind => "wrong-kind",
            Code::UnknownUnit => "unknown-unit",
            Code::WrongDimension => "wrong-dimension",
            Code::BadValue => "bad-value",
            Code::OutOfBounds => "out-of-bounds",
            Code::MissingTerminal => "missing-terminal",
            Code::MissingField => "missing-field",
            Code::DisconnectedNode => "disconnected-node",
            Code::DisconnectedTerminals => "disconnected-terminals",
            Code::ReferenceCycle => "reference-cycle",
            Code::Limit => "limit",
            Code::BadOverride => "bad-override",
            Code::Io => "io",
            Code::BadRequest => "bad-request",
            Code::Numeric => "numeric",
            Code::NotStable => "not-stable",
            Code::Empty => "empty",
            Code::Implausible => "implausible",
        }
    }
}

/// `error[code]: message`, then the help on its own line: the diagnostic without its source.
impl std::fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}[{}]: {}", self.severity.as_str(), self.code.as_str(), self.message)?;
        if let Some(help) = &self.help {
            write!(f, "\n  = help: {help}")?;
        }
        Ok(())
    }
}

/// A span of source with a message, shown as a caret line under the source.
#[derive(Clone, PartialEq, Eq, Debug, Serialize, schemars::JsonSchema)]
pub struct Label {
    /// Where.
    pub span: Span,
    /// What is wrong there (may be empty).
    pub message: String,
}

/// One error or warning, with where it is and what to do about it.
#[derive(Clone, PartialEq, Eq, Debug, Serialize, schemars::JsonSchema)]
pub struct Diagnostic {
    /// Whether it stops the run.
    pub severity: Severity,
    /// The kind of problem.
    pub code: Code,
    /// One sentence saying what is wrong.
    pub message: String,
    /// The primary location first, then related ones; empty when no source location applies
    /// (an over-long line, a command-line override).
    pub labels: Vec<Label>,
    /// What to do about it.
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic whose primary label is `span` with `label`.
    pub fn new(code: Code, message: impl Into<String>, span: Span, label: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            labels: vec![Label { span, message: label.into() }],
            help: None,
        }
    }

    /// A diagnostic with no source location.
    pub fn unlocated(code: Code, message: impl Into<String>) -> Diagnostic {
        Diagnostic { severity: Severity::Error, code, message: message.into(), labels: Vec::new(), help: None }
    }

    /// The same diagnostic as a warning.
    pub fn warning(mut self) -> Diagnostic {
        self.severity = Severity::Warning;
        self
    }

    /// The same diagnostic as an error (what `--deny warnings` does to a warning).
    pub fn denied(mut self) -> Diagnostic {
        self.severity = Severity::Error;
        self
    }

    /// Whether it is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// Adds a related location.
    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.labels.push(Label { span, message: message.into() });
        self
    }

    /// Adds the sentence saying what to do.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// The primary span, if any.
    pub fn span(&self) -> Option<Span> {
        self.labels.first().map(|l| l.span)
    }
}

/// A diagnostic is an error value, so library callers can propagate it with `?`.
impl std::error::Error for Diagnostic {}

/// A file name as it may be shown in a terminal or a log: every control character (a line
/// break or an ESC among them) written as an escape, so a name cannot start a line of its own.
pub fn escape_name(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    for c in name.chars() {
        if c.is_control() || matches!(c, '\u{2028}' | '\u{2029}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}') {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    out
}
