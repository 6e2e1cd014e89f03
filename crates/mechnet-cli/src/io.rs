//! Files and standard streams, guarded: reads stay inside the project root and are capped in
//! bytes and in time whatever the metadata says (devices, FIFOs), output files are replaced
//! atomically and never over an input or a special file, and a failed write to standard
//! output is an error, not a panic.

use std::io::{ErrorKind, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, mpsc};
use std::time::{Duration, Instant};

use mechnet::escape_name;

/// How long the reads of one run may wait for data altogether: a FIFO without a writer, or a
/// stalled device, is refused once this is spent rather than waited on forever.
pub const READ_TIMEOUT: Duration = Duration::from_secs(10);

/// What is left of [`READ_TIMEOUT`] for this run.
static WAIT_LEFT: Mutex<Duration> = Mutex::new(READ_TIMEOUT);

/// The folder a run may read from: every import and table, and every file a folder given to
/// `check` holds, must lie inside it once symbolic links are resolved.
pub struct Root {
    /// Canonical.
    dir: PathBuf,
}

/// Files whose presence marks a project's root folder.
const ROOT_MARKERS: [&str; 2] = [".git", "mechnet.toml"];

impl Root {
    /// The root of the file at `path`: `explicit` (`--root`) when given, else the nearest
    /// folder above it (as written, before links are resolved, so a linked folder does not
    /// move it) that holds `.git` or `mechnet.toml`, else the current folder when the file lies
    /// inside it and it is not `/`, else the file's own folder. Standard input (`-`) is in the
    /// current folder.
    pub fn of(path: &Path, explicit: Option<&Path>) -> Result<Root, String> {
        if let Some(root) = Root::marked(path, explicit)? {
            return Ok(root);
        }
        let current = current_dir()?;
        let folder = match lexical_folder(path, &current) {
            folder if folder == current => current.clone(),
            folder => folder.canonicalize().unwrap_or(folder),
        };
        let inside = folder.starts_with(&current) && current.parent().is_some();
        Ok(Root { dir: if inside { current } else { folder } })
    }

    /// `explicit`, or the nearest marked folder above `path`; `None` when it lies in no project.
    fn marked(path: &Path, explicit: Option<&Path>) -> Result<Option<Root>, String> {
        if let Some(dir) = explicit {
            let dir =
                dir.canonicalize().map_err(|e| format!("--root {}: {e}", escape_name(&dir.display().to_string())))?;
            return Ok(Some(Root { dir }));
        }
        let folder = lexical_folder(path, &current_dir()?);
        let marked = folder.ancestors().find(|d| ROOT_MARKERS.iter().any(|m| d.join(m).exists()));
        Ok(marked.map(|d| Root { dir: d.canonicalize().unwrap_or_else(|_| d.to_owned()) }))
    }

    /// The canonical path of the regular file at `path` if it lies inside the root and outside
    /// any `.git` folder, or why not (naming the path, never anything the file holds).
    pub fn admit(&self, path: &Path) -> Result<PathBuf, String> {
        let canonical = self.inside(path)?;
        let meta = std::fs::metadata(&canonical).map_err(|e| e.to_string())?;
        if meta.is_dir() {
            return Err("it is a directory".into());
        }
        if !meta.is_file() {
            return Err("it is not a regular file (a pipe, socket or device); imports and tables must be files".into());
        }
        Ok(canonical)
    }

    /// The canonical path of `path` if it lies inside the root and outside any `.git` folder.
    fn inside(&self, path: &Path) -> Result<PathBuf, String> {
        let canonical = path.canonicalize().map_err(|e| e.to_string())?;
        let Ok(inside) = canonical.strip_prefix(&self.dir) else {
            return Err(format!(
                "it lies outside the project root {}; mechnet reads only files inside the root (the nearest folder above the checked file holding .git or mechnet.toml, else the current folder), and `--root DIR` widens it",
                escape_name(&self.dir.display().to_string())
            ));
        };
        if inside.components().any(|c| c.as_os_str().to_string_lossy().eq_ignore_ascii_case(".git")) {
            return Err("it lies inside a .git folder, which mechnet never reads".into());
        }
        Ok(canonical)
    }
}

/// Why a symbolic link at `path` may not be followed: it lies inside a project (a folder
/// holding `.git` or `mechnet.toml`, or `--root`), where anyone who commits may have put it,
/// and leads outside that project or into `.git`. A link elsewhere (`/dev/stdout`) is the
/// caller's own and followed.
pub fn committed_link_escapes(path: &Path, explicit: Option<&Path>) -> Option<String> {
    if !path.symlink_metadata().is_ok_and(|m| m.file_type().is_symlink()) {
        return None;
    }
    let root = Root::marked(path, explicit).ok()??;
    match root.inside(path) {
        Ok(_) => None,
        // A dangling link inside the project points nowhere anyone may write through.
        Err(why) => Some(format!("it is a symbolic link inside the project, and the file it names: {why}")),
    }
}

/// The folder of `path`, absolute, with `.` and `..` taken out as written.
fn lexical_folder(path: &Path, current: &Path) -> PathBuf {
    if path == Path::new("-") {
        return current.to_owned();
    }
    let absolute = current.join(path);
    mechnet::lexically_normal(absolute.parent().unwrap_or(current))
}

fn current_dir() -> Result<PathBuf, String> {
    std::env::current_dir().and_then(|d| d.canonicalize()).map_err(|e| format!("the current folder: {e}"))
}

/// At most `limit` bytes of the file at `path`, or why not; the cap counts bytes read, so
/// `/dev/zero` ends too. A regular file is read here; anything else (a FIFO, a device) on a
/// helper thread, so a read that blocks ends in an error once the run's [`READ_TIMEOUT`] is
/// spent, and none is started after that.
pub fn read_capped(path: &Path, limit: usize) -> Result<Vec<u8>, String> {
    if std::fs::metadata(path).is_ok_and(|m| m.is_file()) {
        return read_at_most(path, limit);
    }
    let timed_out = || {
        format!(
            "reading it did not finish within the {} s a run may wait for its streams; is it a pipe or device that nothing writes to?",
            READ_TIMEOUT.as_secs()
        )
    };
    // Streams may be read on several threads (`check`); each waits for what is left of the
    // run's budget, and spends what it waited.
    let left = *WAIT_LEFT.lock().unwrap_or_else(|e| e.into_inner());
    if left.is_zero() {
        return Err(timed_out());
    }
    let (send, receive) = mpsc::channel();
    let owned = path.to_owned();
    std::thread::spawn(move || {
        // The receiver may have given up waiting; nothing is left to tell then.
        let _ = send.send(read_at_most(&owned, limit));
    });
    let clock = Instant::now();
    let received = receive.recv_timeout(left);
    let waited = clock.elapsed();
    {
        let mut left = WAIT_LEFT.lock().unwrap_or_else(|e| e.into_inner());
        *left = left.saturating_sub(waited);
    }
    received.unwrap_or_else(|_| Err(timed_out()))
}

fn read_at_most(path: &Path, limit: usize) -> Result<Vec<u8>, String> {
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err("it is a directory".into());
    }
    let mut bytes = Vec::new();
    file.take(limit as u64 + 1).read_to_end(&mut bytes).map_err(|e| e.to_string())?;
    if bytes.len() > limit {
        return Err(format!("it is longer than {limit} bytes, the most mechnet reads"));
    }
    Ok(bytes)
}

/// Writes `contents` to `path`, refusing a path that is one of `inputs` however either is
/// spelt. `-` is standard output. A regular file (or a symbolic link to one: the file it points
/// to) is replaced by way of a temporary file with a random name, created anew in the same
/// folder, and a rename, so a failed write leaves the old file whole; a device or a FIFO is
/// written in place, never replaced.
///
/// A symbolic link committed inside the project is followed only to a file inside it (and not
/// inside `.git`): a pull request cannot aim a report at a file of the runner's.
pub fn write_output(path: &Path, contents: &[u8], inputs: &[PathBuf], root: Option<&Path>) -> Result<(), String> {
    let shown = escape_name(&path.display().to_string());
    if path == Path::new("-") {
        let mut out = std::io::stdout().lock();
        return out.write_all(contents).and_then(|()| out.flush()).map_err(|e| format!("cannot write {shown}: {e}"));
    }
    let target = comparable(path);
    if inputs.iter().any(|input| comparable(input) == target) {
        return Err(format!("{shown} is an input of this run; choose another file to write"));
    }
    if let Some(why) = committed_link_escapes(path, root) {
        return Err(format!("{shown}: {why}; remove the link or choose another path"));
    }
    if let Ok(meta) = std::fs::metadata(path)
        && !meta.is_file()
    {
        if meta.is_dir() {
            return Err(format!("{shown} is a directory"));
        }
        // A device, a FIFO or a socket: written as it is.
        return std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .and_then(|mut f| f.write_all(contents).and_then(|()| f.flush()))
            .map_err(|e| format!("cannot write {shown}: {e}"));
    }
    // A symbolic link to a regular file keeps pointing at it: the file it names is replaced.
    let path = if path.symlink_metadata().is_ok_and(|m| m.file_type().is_symlink()) { target.as_path() } else { path };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().ok_or_else(|| format!("{shown} names no file"))?;
    // The replaced file's permissions are kept; a new file gets the usual rw-r--r--, not the
    // temporary file's owner-only mode.
    #[cfg(unix)]
    let permissions = std::fs::metadata(path).map(|m| m.permissions()).unwrap_or_else(|_| {
        use std::os::unix::fs::PermissionsExt;
        std::fs::Permissions::from_mode(0o644)
    });
    let written = tempfile::Builder::new()
        .prefix(&format!(".{}.", name.to_string_lossy()))
        .suffix(".tmp")
        .tempfile_in(dir)
        .and_then(|mut f| {
            f.write_all(contents)?;
            #[cfg(unix)]
            f.as_file().set_permissions(permissions)?;
            f.as_file().sync_all()?;
            Ok(f)
        });
    // On failure the temporary file, ours and incomplete, is removed; the old output is whole.
    match written.and_then(|f| f.persist(path).map_err(|e| e.error)) {
        Ok(_) => Ok(()),
        Err(e) => Err(format!("cannot write {shown}: {e}")),
    }
}

/// A path in a form two spellings of one file share: canonical where the file (or its folder)
/// exists.
fn comparable(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    match (path.parent(), path.file_name()) {
        (Some(dir), Some(name)) => {
            let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
            dir.canonicalize().map_or_else(|_| path.to_owned(), |d| d.join(name))
        }
        _ => path.to_owned(),
    }
}

/// What became of a write to standard output.
pub enum Written {
    /// Everything was written.
    Done,
    /// The reader went away (a closed pipe, as under `| head`): end quietly, as Unix tools do.
    Closed,
    /// Any other failure, with its message.
    Failed(String),
}

/// Writes `text` to standard output and flushes it.
pub fn write_stdout(text: &str) -> Written {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Written::Done,
        Err(e) if e.kind() == ErrorKind::BrokenPipe => Written::Closed,
        Err(e) => Written::Failed(format!("error[io]: cannot write to standard output: {e}\n")),
    }
}

/// Writes `text` to standard error; there is nowhere left to report a failure of that.
pub fn write_stderr(text: &str) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_all(text.as_bytes()).and_then(|()| err.flush());
}

/// At most `limit` bytes of standard input (the source file given as `-`). Unlike a file,
/// standard input is waited on: a terminal or a pipe writes when it is ready.
pub fn read_stdin_capped(limit: usize) -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    std::io::stdin().lock().take(limit as u64 + 1).read_to_end(&mut bytes).map_err(|e| e.to_string())?;
    if bytes.len() > limit {
        return Err(format!("it is longer than {limit} bytes, the most mechnet reads"));
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_planted_link_at_a_guessable_temporary_name_is_never_followed() {
        let dir = std::env::temp_dir().join(format!("mechnet-io-planted-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let victim = dir.join("victim.txt");
        std::fs::write(&victim, "precious").unwrap();
        // The name the temporary file once had: `.NAME.PID.tmp`.
        let guess = dir.join(format!(".out.xml.{}.tmp", std::process::id()));
        std::os::unix::fs::symlink(&victim, &guess).unwrap();
        write_output(&dir.join("out.xml"), b"report", &[], None).unwrap();
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
        assert_eq!(std::fs::read_to_string(dir.join("out.xml")).unwrap(), "report");
        assert!(std::fs::symlink_metadata(&guess).unwrap().file_type().is_symlink());
    }
}
