//! The mechnet language front end: source text → [`ast::File`] plus every [`Diagnostic`] found.
//!
//! Architecture invariant: parsing never fails and never panics. [`parse`] always returns a
//! (possibly partial) tree together with the errors it recovered from, and it stops with a
//! diagnostic — not a crash — when an input exceeds one of the [`limits`].

pub mod ast;
mod diagnostic;
pub mod format;
pub mod limits;
mod parser;
mod span;

pub use diagnostic::{Code, Diagnostic, Label, Severity, escape_name};
pub use format::format;
pub use parser::{Parsed, parse, parse_at, parse_quantity};
pub use span::Span;

/// Words that begin a top-level item; a line starting with one of them is where the parser
/// resumes after an error.
pub const ITEM_KEYWORDS: &[&str] =
    &["param", "network", "vehicle", "road", "optimize", "search", "sweep", "check", "import"];
