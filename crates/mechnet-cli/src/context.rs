//! What every subcommand shares: the global flags as one `Context`, reading a program within
//! the project root, compiling it, reporting warnings, writing output files, and the
//! `Failure` a run ends with.

use std::path::{Path, PathBuf};

use mechnet::CompileOptions;

use crate::io;

/// `--deny`: what to treat as errors.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Deny {
    Warnings,
}

/// The global flags, read once in `main` and passed to every subcommand.
pub(crate) struct Context {
    /// `--deny warnings`: warnings fail the run as errors.
    pub(crate) deny: Option<Deny>,
    /// `--root DIR`: the folder reads and writes must lie in, when given.
    pub(crate) root: Option<PathBuf>,
}

impl Context {
    /// Whether warnings are errors.
    pub(crate) fn deny_warnings(&self) -> bool {
        self.deny == Some(Deny::Warnings)
    }

    /// `--root`, when given.
    fn root(&self) -> Option<&Path> {
        self.root.as_deref()
    }

    /// Reads the source file at `path` and every file it imports or names (a relative path is
    /// relative to the folder of the file that names it), each capped and checked as UTF-8.
    pub(crate) fn load(&self, path: &Path) -> Result<mechnet::Program, Failure> {
        let root = io::Root::of(path, self.root()).map_err(|why| {
            Failure::io(format!("cannot find the project root of {}: {why}", shown(path)), "pass --root DIR")
        })?;
        let source = self.read_source(path, &root)?;
        // The path as it is, to resolve imports against; every report escapes it when shown.
        let name = if path == Path::new("-") { "<stdin>".to_owned() } else { path.display().to_string() };
        Ok(mechnet::Program::load(&name, source, &mut |p: &str| read_text(Path::new(p), &root)))
    }

    /// Reads a source file, refusing what is too large, not UTF-8 text, or outside `root`: a
    /// regular file must lie inside it; a stream given by name (a FIFO, `/dev/stdin`) is read as
    /// it is.
    fn read_source(&self, path: &Path, root: &io::Root) -> Result<mechnet::Loaded, Failure> {
        let help = format!(
            "mechnet reads UTF-8 network files of at most {} bytes",
            mechnet::stages::syntax::limits::MAX_SOURCE_BYTES
        );
        let cannot = |why: String| Failure::io(format!("cannot read {}: {why}", shown(path)), help.clone());
        if path == Path::new("-") {
            let bytes = io::read_stdin_capped(mechnet::stages::syntax::limits::MAX_SOURCE_BYTES).map_err(cannot)?;
            let text = utf8(bytes).map_err(cannot)?;
            return Ok(mechnet::Loaded::new("<stdin>", text));
        }
        // A stream given by name; a link to one committed in the project is confined as any file.
        let stream = std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
            && io::committed_link_escapes(path, self.root()).is_none();
        if !stream {
            return read_text(path, root).map_err(|e| cannot(e.to_string()));
        }
        let bytes = io::read_capped(path, mechnet::stages::syntax::limits::MAX_SOURCE_BYTES).map_err(cannot)?;
        Ok(mechnet::Loaded { identity: shown(path), text: utf8(bytes).map_err(cannot)? })
    }

    /// Compiles a program, printing its warnings.
    pub(crate) fn compile(
        &self,
        program: &mechnet::Program,
        options: CompileOptions,
    ) -> Result<mechnet::Module, Failure> {
        let module = mechnet::compile_program(program, &options).map_err(|d| Failure::at(d, &program.sources))?;
        self.warn(module.warnings(), &program.sources)?;
        Ok(module)
    }

    /// Prints warnings on standard error, or, with `--deny warnings`, fails with them as errors.
    pub(crate) fn warn(&self, warnings: &[mechnet::Diagnostic], sources: &mechnet::Sources) -> Result<(), Failure> {
        if warnings.is_empty() {
            return Ok(());
        }
        if self.deny_warnings() {
            return Err(Failure::at(warnings.iter().cloned().map(mechnet::Diagnostic::denied).collect(), sources));
        }
        io::write_stderr(&Errors::at(warnings.to_vec(), sources).text());
        Ok(())
    }

    /// Writes an output file a flag names, never over one of `inputs`.
    pub(crate) fn write_file(
        &self,
        flag: &str,
        path: &Path,
        contents: &[u8],
        inputs: &[PathBuf],
    ) -> Result<(), Failure> {
        io::write_output(path, contents, inputs, self.root()).map_err(|why| {
            Failure::io(format!("--{flag}: {why}"), "choose a path in a writable folder that is not an input")
        })
    }
}

/// A regular file the run reads (the source, an import, a table): inside `root`, within the
/// source size limit, UTF-8, known by its canonical path.
pub(crate) fn read_text(path: &Path, root: &io::Root) -> Result<mechnet::Loaded, mechnet::ReadError> {
    let canonical = root.admit(path).map_err(mechnet::ReadError::Refused)?;
    let bytes = io::read_capped(&canonical, mechnet::stages::syntax::limits::MAX_SOURCE_BYTES)
        .map_err(mechnet::ReadError::Refused)?;
    mechnet::Loaded::from_bytes(canonical.display().to_string(), bytes)
}

/// Bytes as text, or where the first byte that is not UTF-8 lies (never what the file holds).
pub(crate) fn utf8(bytes: Vec<u8>) -> Result<String, String> {
    mechnet::Loaded::from_bytes(String::new(), bytes).map(|l| l.text).map_err(|e| e.to_string())
}

/// How a file is named in messages: standard input (`-`) as `<stdin>`.
pub(crate) fn shown(path: &Path) -> String {
    if path == Path::new("-") { "<stdin>".to_owned() } else { mechnet::escape_name(&path.display().to_string()) }
}

/// The files a run reads: the source and the files it imports and names, which no output
/// may replace (every output flag of every command is checked against them).
pub(crate) fn inputs(path: &Path, program: &mechnet::Program) -> Vec<PathBuf> {
    std::iter::once(path.to_owned()).chain(program.identities().into_iter().skip(1).map(PathBuf::from)).collect()
}

/// Fails when a `--network NAME` names no network the program declares, saying which it has.
pub(crate) fn check_network_names(program: &mechnet::Program, file: &Path, wanted: &[String]) -> Result<(), Failure> {
    let declared = program.network_names();
    match wanted.iter().find(|w| !declared.contains(w)) {
        None => Ok(()),
        Some(wanted) => {
            let names: Vec<String> = declared.iter().map(|n| format!("`{n}`")).collect();
            Err(Failure::request(
                format!("--network {wanted}: no network named `{wanted}` in {}", shown(file)),
                format!("its networks are {}", names.join(", ")),
            ))
        }
    }
}

/// A diagnostic about the program, as bad input.
pub(crate) fn rendered(d: mechnet::Diagnostic, program: &mechnet::Program) -> Failure {
    Failure::at(vec![d], &program.sources)
}

/// How a run ends.
pub(crate) enum Failure {
    /// Bad input.
    BadInput(Errors),
    /// The run worked but a check failed: the report to print.
    CheckFailed(String),
    /// Part of the run failed on bad input: the report of the rest (which lists the errors
    /// too), then the errors.
    BadInputAfter(String, Errors),
}

impl Failure {
    /// The diagnostics it carries (a report's errors, when it has a report).
    pub(crate) fn diagnostics(self) -> Vec<mechnet::Diagnostic> {
        match self {
            Failure::BadInput(e) | Failure::BadInputAfter(_, e) => e.diagnostics,
            Failure::CheckFailed(_) => Vec::new(),
        }
    }

    /// Bad input of the command line itself (a flag's value), not located in a file.
    pub(crate) fn request(message: impl Into<String>, help: impl Into<String>) -> Failure {
        Failure::BadInput(Errors::unlocated(mechnet::Code::BadRequest, message, help))
    }

    /// A file that cannot be read or written.
    pub(crate) fn io(message: impl Into<String>, help: impl Into<String>) -> Failure {
        Failure::BadInput(Errors::unlocated(mechnet::Code::Io, message, help))
    }

    /// Diagnostics located in the files of `sources`.
    pub(crate) fn at(diagnostics: Vec<mechnet::Diagnostic>, sources: &mechnet::Sources) -> Failure {
        Failure::BadInput(Errors::at(diagnostics, sources))
    }
}

/// The errors of a run, and the files their spans point into when they point anywhere.
pub(crate) struct Errors {
    diagnostics: Vec<mechnet::Diagnostic>,
    sources: Option<mechnet::Sources>,
}

impl Errors {
    /// None: for a run whose diagnostics were printed already.
    pub(crate) fn none() -> Errors {
        Errors { diagnostics: Vec::new(), sources: None }
    }

    fn unlocated(code: mechnet::Code, message: impl Into<String>, help: impl Into<String>) -> Errors {
        let d = mechnet::Diagnostic::unlocated(code, message).with_help(help);
        Errors { diagnostics: vec![d], sources: None }
    }

    /// Diagnostics located in the files of `sources`.
    pub(crate) fn at(diagnostics: Vec<mechnet::Diagnostic>, sources: &mechnet::Sources) -> Errors {
        Errors { diagnostics, sources: Some(sources.clone()) }
    }

    /// As a terminal shows them: located ones with the source line and a caret.
    pub(crate) fn text(&self) -> String {
        match &self.sources {
            Some(sources) => mechnet::render_in(&self.diagnostics, sources),
            None => self.diagnostics.iter().map(|d| format!("{d}\n")).collect(),
        }
    }

    /// `{"schema": "mechnet/1", "diagnostics": [...]}`, what `--json` prints on standard
    /// output when a run fails on bad input.
    pub(crate) fn json(&self) -> String {
        let doc = match &self.sources {
            Some(sources) => mechnet::DiagnosticsReport::in_sources(&self.diagnostics, sources),
            None => mechnet::DiagnosticsReport::new(&self.diagnostics, None, None),
        };
        serde_json::to_string_pretty(&doc).expect("diagnostics serialise") + "\n"
    }
}
