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
/// Most products modulo a prime the exact Q(s) of one netlist that is not series-parallel
/// may take, estimated before any is done: about two minutes on two cores (3·10⁸ a second
/// were measured): a 60 × 60 grid of springs takes 2.0 s, a 20 × 20 grid of mixed elements
/// 7.9 s.
pub const MAX_MODULAR_OPERATIONS: f64 = 4e10;
/// Most elements all of a file's networks may hold together, named networks counted once
/// (each is shared, not copied): what reducing them all costs.
pub const MAX_FILE_ELEMENTS: usize = 1_000_000;

/// Keeps the first [`MAX_DIAGNOSTICS`] of `diagnostics` and, when some were dropped, ends them
/// with one `limit` diagnostic saying so: the cap every stage's diagnostics share.
pub fn cap_diagnostics(diagnostics: &mut Vec<crate::Diagnostic>) {
    if diagnostics.len() > MAX_DIAGNOSTICS {
        let dropped = diagnostics.len() - MAX_DIAGNOSTICS;
        diagnostics.truncate(MAX_DIAGNOSTICS);
        diagnostics.push(too_many_diagnostics(Some(dropped)));
    }
}

/// The diagnostic that ends a capped list: `dropped` of them left out, when known.
pub(crate) fn too_many_diagnostics(dropped: Option<usize>) -> crate::Diagnostic {
    let more = dropped.map_or(String::new(), |n| format!(" ({n} more not shown)"));
    crate::Diagnostic::unlocated(
        crate::Code::Limit,
        format!("too many errors; stopped after the first {MAX_DIAGNOSTICS}{more}"),
    )
    .with_help("fix the errors above and run again; is this a network file?")
}
