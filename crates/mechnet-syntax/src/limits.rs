//! Hard limits that keep any input, however malformed, from exhausting time, memory or stack.
//! Hitting one is reported as a [`crate::Code::Limit`] diagnostic.

/// Largest source accepted, in bytes.
pub const MAX_SOURCE_BYTES: usize = 16 * 1024 * 1024;
/// Longest line accepted, in bytes; a longer line is reported without being echoed.
pub const MAX_LINE_BYTES: usize = 4096;
/// Deepest nesting of parentheses and `parallel(…)`/`series(…)` in one expression.
pub const MAX_NESTING: usize = 512;
/// Most diagnostics reported for one file; parsing stops after this many.
pub const MAX_DIAGNOSTICS: usize = 100;
/// Most elements a network may have once the networks it names are expanded.
pub const MAX_ELEMENTS: usize = 100_000;
