//! `mechnet check`: every file given compiled and its checks run, reported as test runners
//! report (text), as JSON, as JUnit XML and as GitHub workflow commands.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;
use mechnet::{CheckReport, CompileOptions, Diagnostic, LocatedDiagnostic, Override, Program, escape_name};
use rayon::prelude::*;

use crate::context::{Context, Errors, Failure};
use crate::flags::parse_override;
use crate::io;

/// How `check` reports besides its text.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum CheckFormat {
    /// As test runners print.
    Text,
    /// GitHub workflow commands too.
    Github,
}

#[derive(Args)]
pub(crate) struct CheckArgs {
    /// Files, or folders searched for `.mnet` files.
    #[arg(required = true, value_name = "PATH")]
    paths: Vec<PathBuf>,
    /// Print a JSON report instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Also write a JUnit XML report to this file.
    #[arg(long, value_name = "FILE.xml")]
    junit: Option<PathBuf>,
    /// `github`: print GitHub workflow commands (`::error file=…,line=…::…`) for each failure.
    #[arg(long, value_enum, default_value_t = CheckFormat::Text)]
    format: CheckFormat,
    /// Set a parameter in every file, e.g. `--set k=25kN/m`.
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_override)]
    overrides: Vec<Override>,
}

/// Runs `mechnet check`: exit 1 when a check fails, 2 when a file does not compile.
pub(crate) fn check(cx: &Context, args: &CheckArgs) -> Result<String, Failure> {
    let files = files(&args.paths).map_err(|why| Failure::io(why, "give files or folders that can be read"))?;
    if files.is_empty() {
        let given: Vec<String> = args.paths.iter().map(|p| p.display().to_string()).collect();
        return Err(Failure::request(
            format!("no .mnet file in {}", given.join(", ")),
            "give a network file, or a folder that holds some",
        ));
    }
    let outcomes = run(cx, &files, &args.overrides);
    let workflow = args.format == CheckFormat::Github;
    io::write_stderr(&diagnostics_text(&outcomes));
    if let Some(path) = &args.junit {
        let read = outcomes.iter().filter_map(|o| o.program.as_ref()).flat_map(|p| p.identities()).map(PathBuf::from);
        let inputs: Vec<PathBuf> = files.iter().cloned().chain(read).collect();
        cx.write_file("junit", path, junit(&outcomes).as_bytes(), &inputs)?;
    }
    let out = match (args.json, workflow) {
        (true, g) => {
            if g {
                io::write_stderr(&github(&outcomes));
            }
            json(&outcomes)
        }
        (false, true) => github(&outcomes) + &text(&outcomes),
        (false, false) => text(&outcomes),
    };
    let (_, failed) = counts(&outcomes);
    if outcomes.iter().any(|o| !o.errors.is_empty()) {
        // The diagnostics were printed above.
        return Err(Failure::BadInputAfter(out, Errors::none()));
    }
    if failed > 0 { Err(Failure::CheckFailed(out)) } else { Ok(out) }
}

/// How deep `mechnet check DIR` looks for `.mnet` files.
const MAX_DEPTH: usize = 32;

/// One file's outcome.
struct FileOutcome {
    /// As given or found.
    path: String,
    /// What was read (absent when the file itself could not be read).
    program: Option<Arc<Program>>,
    /// Errors that kept it from compiling (empty when it compiled).
    errors: Vec<Diagnostic>,
    /// Warnings of a file that compiled.
    warnings: Vec<Diagnostic>,
    /// Its checks' outcomes.
    checks: Vec<CheckReport>,
}

impl FileOutcome {
    fn compiled(&self) -> bool {
        self.errors.is_empty()
    }

    fn located(&self, d: &Diagnostic) -> LocatedDiagnostic {
        match &self.program {
            Some(p) => LocatedDiagnostic::in_sources(d, &p.sources),
            None => LocatedDiagnostic::new(d, Some(&self.path), None),
        }
    }
}

/// The `.mnet` files named by `paths`: a file as it is, a folder's files at any depth, each
/// folder's entries in sorted order. A file found under `.` is named without the `./`, as
/// the repository names it (GitHub's annotations need the path from the root).
fn files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, String> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            walk(p, 0, &mut out)?;
        } else {
            out.push(p.clone());
        }
    }
    Ok(out.into_iter().map(|p| p.strip_prefix(".").map(Path::to_path_buf).unwrap_or(p)).collect())
}

fn walk(dir: &Path, depth: usize, out: &mut Vec<PathBuf>) -> Result<(), String> {
    if depth > MAX_DEPTH {
        return Err(format!(
            "{} is nested more than {MAX_DEPTH} folders deep",
            escape_name(&dir.display().to_string())
        ));
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("cannot read the folder {}: {e}", escape_name(&dir.display().to_string())))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    for e in entries {
        // A symbolic link to a folder is not followed, so a link loop cannot recurse forever.
        let is_link = e.symlink_metadata().is_ok_and(|m| m.file_type().is_symlink());
        if e.is_dir() && !is_link {
            walk(&e, depth + 1, out)?;
        } else if e.extension().is_some_and(|x| x == "mnet") && e.is_file() {
            out.push(e);
        }
    }
    Ok(())
}

/// Compiles each file and runs its checks, files in parallel. A file given twice (or under two
/// spellings) is checked once; each check runs once, in the file that declares it: a check of
/// an imported file that is itself checked belongs to that file's report, and one of an
/// imported file that is not is run by the first file given that imports it, and reported
/// under its own path.
fn run(cx: &Context, files: &[PathBuf], overrides: &[Override]) -> Vec<FileOutcome> {
    // Read every file first, so that who runs an imported file's checks is known, and fixed
    // by the order of the files given.
    let loaded: Vec<(String, Result<Program, Vec<Diagnostic>>)> =
        files.par_iter().map(|f| (f.display().to_string(), cx.load(f).map_err(Failure::diagnostics))).collect();
    let mut checked: HashSet<String> = HashSet::new();
    let loaded: Vec<_> = loaded
        .into_iter()
        .filter(|(_, p)| p.as_ref().map_or(true, |p| checked.insert(p.sources.files[0].identity.clone())))
        .collect();
    let mut owner: HashMap<String, usize> = HashMap::new();
    for (index, (_, program)) in loaded.iter().enumerate() {
        for f in program.iter().flat_map(|p| &p.sources.files[1..]) {
            if !checked.contains(&f.identity) {
                owner.entry(f.identity.clone()).or_insert(index);
            }
        }
    }
    let runs: Vec<Vec<FileOutcome>> = loaded
        .into_par_iter()
        .enumerate()
        .map(|(index, (path, program))| match program {
            Err(errors) => vec![FileOutcome { path, program: None, errors, warnings: Vec::new(), checks: Vec::new() }],
            Ok(program) => run_file(cx, path, program, overrides, &|file| owner.get(file) == Some(&index)),
        })
        .collect();
    runs.into_iter().flatten().collect()
}

/// Compiles one program and runs the checks its root file declares, and those of the imported
/// files `runs_imported` accepts (by identity), each of those reported under its own path.
fn run_file(
    cx: &Context,
    path: String,
    program: Program,
    overrides: &[Override],
    runs_imported: &dyn Fn(&str) -> bool,
) -> Vec<FileOutcome> {
    let options = CompileOptions { overrides: overrides.to_vec(), ..Default::default() };
    // Shared by the reports of its files, never copied (a program may be megabytes).
    let program = Arc::new(program);
    let module = match mechnet::compile_program(&program, &options) {
        Err(errors) => {
            return vec![FileOutcome {
                path,
                program: Some(program),
                errors,
                warnings: Vec::new(),
                checks: Vec::new(),
            }];
        }
        Ok(module) => module,
    };
    let (errors, warnings) = if cx.deny_warnings() {
        (module.warnings().iter().cloned().map(Diagnostic::denied).collect(), Vec::new())
    } else {
        (Vec::new(), module.warnings().to_vec())
    };
    if !errors.is_empty() {
        return vec![FileOutcome { path, program: Some(program), errors, warnings, checks: Vec::new() }];
    }
    // The file (by index in the program's sources) that declares a check.
    let declared_in = |span: mechnet::Span| {
        program
            .sources
            .file_at(span.start)
            .map_or(0, |f| program.sources.files.iter().position(|g| std::ptr::eq(g, f)).expect("one of them"))
    };
    let keep = |c: &mechnet::Check| {
        let file = declared_in(c.span);
        file == 0 || runs_imported(&program.sources.files[file].identity)
    };
    let mut by_file: Vec<Vec<CheckReport>> = vec![Vec::new(); program.sources.files.len()];
    for c in module.check_where(&keep) {
        by_file[declared_in(c.span)].push(c);
    }
    let mut outcomes = Vec::new();
    for (file, checks) in by_file.into_iter().enumerate() {
        if file == 0 {
            outcomes.push(FileOutcome {
                path: path.clone(),
                program: None,
                errors: Vec::new(),
                warnings: warnings.clone(),
                checks,
            });
        } else if !checks.is_empty() {
            let path = program.sources.files[file].path.clone();
            outcomes.push(FileOutcome { path, program: None, errors: Vec::new(), warnings: Vec::new(), checks });
        }
    }
    for o in &mut outcomes {
        o.program = Some(Arc::clone(&program));
    }
    outcomes
}

/// (passed, failed) checks over every file.
fn counts(outcomes: &[FileOutcome]) -> (usize, usize) {
    let all = outcomes.iter().flat_map(|o| &o.checks);
    let passed = all.clone().filter(|c| c.passed).count();
    (passed, all.count() - passed)
}

/// The diagnostics of every file, rendered for a terminal.
fn diagnostics_text(outcomes: &[FileOutcome]) -> String {
    let mut out = String::new();
    for o in outcomes {
        let shown: Vec<Diagnostic> = o.errors.iter().chain(&o.warnings).cloned().collect();
        if shown.is_empty() {
            continue;
        }
        match &o.program {
            Some(p) => out.push_str(&mechnet::render_in(&shown, &p.sources)),
            None => out.extend(shown.iter().map(|d| format!("{d}\n"))),
        }
    }
    out
}

/// As test runners print it.
fn text(outcomes: &[FileOutcome]) -> String {
    let mut out = String::new();
    for o in outcomes {
        if !o.compiled() {
            let n = o.errors.iter().filter(|d| d.is_error()).count();
            let path = escape_name(&o.path);
            out.push_str(&format!("{path} ... does not compile ({n} error{})\n", if n == 1 { "" } else { "s" }));
            continue;
        }
        if o.checks.is_empty() {
            out.push_str(&format!("{} ... compiled, no checks\n", escape_name(&o.path)));
            continue;
        }
        out.push_str(&format!("{}\n", escape_name(&o.path)));
        for c in &o.checks {
            out.push_str(&format!("check {} ... {}\n", c.name, if c.passed { "ok" } else { "FAILED" }));
            for a in c.assertions.iter().filter(|a| !a.passed) {
                out.push_str(&format!("    line {}: {}\n", a.line, a.message));
            }
        }
    }
    let (passed, failed) = counts(outcomes);
    out.push_str(&format!("{passed} passed, {failed} failed\n"));
    out
}

/// `{"schema": "mechnet/1", "passed", "failed", "files": [...]}`.
fn json(outcomes: &[FileOutcome]) -> String {
    let (passed, failed) = counts(outcomes);
    let files = outcomes
        .iter()
        .map(|o| mechnet::CheckFileReport {
            path: o.path.clone(),
            compiled: o.compiled(),
            diagnostics: o.errors.iter().chain(&o.warnings).map(|d| o.located(d)).collect(),
            checks: o.checks.clone(),
        })
        .collect();
    let report = mechnet::CheckRunReport { schema: mechnet::JSON_SCHEMA, passed, failed, files };
    serde_json::to_string_pretty(&report).expect("reports serialise") + "\n"
}

/// JUnit XML: a `testsuite` per file, a `testcase` per check (a `failure` for each failed
/// one), and for a file that does not compile one `testcase` named `compile` with an `error`.
fn junit(outcomes: &[FileOutcome]) -> String {
    let mut suites = String::new();
    let (mut tests, mut failures, mut errors, mut total_time) = (0, 0, 0, 0.0);
    for o in outcomes {
        let time: f64 = o.checks.iter().map(|c| c.seconds).sum();
        total_time += time;
        if !o.compiled() {
            tests += 1;
            errors += 1;
            let message = o.errors.first().map_or_else(String::new, |d| d.message.clone());
            let detail: String = o
                .errors
                .iter()
                .map(|d| {
                    let l = o.located(d);
                    format!("{}:{}:{}: {}\n", l.file.unwrap_or_default(), l.line.unwrap_or(0), l.column.unwrap_or(0), d)
                })
                .collect();
            suites.push_str(&format!(
                "  <testsuite name=\"{p}\" tests=\"1\" failures=\"0\" errors=\"1\" time=\"0\">\n    <testcase name=\"compile\" classname=\"{p}\" time=\"0\">\n      <error message=\"{m}\" type=\"does-not-compile\">{d}</error>\n    </testcase>\n  </testsuite>\n",
                p = xml(&o.path),
                m = xml(&message),
                d = xml(&detail)
            ));
            continue;
        }
        let failed = o.checks.iter().filter(|c| !c.passed).count();
        tests += o.checks.len();
        failures += failed;
        suites.push_str(&format!(
            "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failed}\" errors=\"0\" time=\"{time:.6}\">\n",
            xml(&o.path),
            o.checks.len()
        ));
        for c in &o.checks {
            suites.push_str(&format!(
                "    <testcase name=\"{}\" classname=\"{}\" time=\"{:.6}\"",
                xml(&c.name),
                xml(&o.path),
                c.seconds
            ));
            if c.passed {
                suites.push_str("/>\n");
                continue;
            }
            let failing: Vec<String> =
                c.assertions.iter().filter(|a| !a.passed).map(|a| format!("line {}: {}", a.line, a.message)).collect();
            suites.push_str(&format!(
                ">\n      <failure message=\"{}\" type=\"assertion\">{}</failure>\n    </testcase>\n",
                xml(&failing[0]),
                xml(&failing.join("\n"))
            ));
        }
        suites.push_str("  </testsuite>\n");
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"mechnet check\" tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\" time=\"{total_time:.6}\">\n{suites}</testsuites>\n"
    )
}

/// `text` escaped for XML 1.0 text and attributes; characters XML cannot hold are written as
/// their Unicode escapes.
fn xml(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\t' | '\r' => out.push_str(&format!("&#{};", c as u32)),
            c if (c as u32) < 0x20 || c == '\u{fffe}' || c == '\u{ffff}' => out.extend(c.escape_unicode()),
            c => out.push(c),
        }
    }
    out
}

/// GitHub workflow commands: `::error file=…,line=…,col=…,title=…::message`, one for each
/// failing assertion and each diagnostic, so each shows on its line of the change.
fn github(outcomes: &[FileOutcome]) -> String {
    let mut out = String::new();
    let mut line = |kind: &str, file: &str, at: Option<(usize, usize)>, title: &str, message: &str| {
        let mut props = format!("file={}", property(file));
        if let Some((l, c)) = at {
            props.push_str(&format!(",line={l},col={c}"));
        }
        out.push_str(&format!("::{kind} {props},title={}::{}\n", property(title), data(message)));
    };
    for o in outcomes {
        for d in o.errors.iter().chain(&o.warnings) {
            let l = o.located(d);
            let kind = if d.is_error() { "error" } else { "warning" };
            let at = l.line.zip(l.column);
            let title = format!("mechnet {}", d.code.as_str());
            let message = match &d.help {
                Some(help) => format!("{}\nhelp: {help}", d.message),
                None => d.message.clone(),
            };
            line(kind, l.file.as_deref().unwrap_or(&o.path), at, &title, &message);
        }
        for c in &o.checks {
            for a in c.assertions.iter().filter(|a| !a.passed) {
                let (file, column) = match o.program.as_ref().and_then(|p| p.sources.position(a.span)) {
                    Some((file, _, column)) => (file.to_owned(), column),
                    None => (o.path.clone(), 1),
                };
                line("error", &file, Some((a.line, column)), &format!("check {}", c.name), &a.message);
            }
        }
    }
    out
}

/// A workflow command's data, escaped as GitHub's runner reads it; other control characters
/// (an ESC) are written as their Unicode escapes.
fn data(text: &str) -> String {
    let escaped = text.replace('%', "%25").replace('\r', "%0D").replace('\n', "%0A");
    let mut out = String::with_capacity(escaped.len());
    for c in escaped.chars() {
        if c.is_control() { out.extend(c.escape_unicode()) } else { out.push(c) }
    }
    out
}

/// A workflow command's property value, escaped.
fn property(text: &str) -> String {
    data(text).replace(':', "%3A").replace(',', "%2C")
}
