//! Files and standard streams, guarded: reads are capped in bytes and in time whatever the
//! metadata says (devices, FIFOs), output files are replaced atomically and never over an
//! input, and a failed write to standard output is an error, not a panic.

use std::io::{ErrorKind, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

/// How long a read may wait for data: a FIFO without a writer, or a stalled device, is refused
/// after this rather than waited on forever.
pub const READ_TIMEOUT: Duration = Duration::from_secs(10);

/// At most `limit` bytes of the file at `path`, or why not. The open and the read run on a
/// helper thread, so a read that blocks (a FIFO with no writer) ends in an error after
/// [`READ_TIMEOUT`]; the cap counts bytes read, so `/dev/zero` ends too.
pub fn read_capped(path: &Path, limit: usize) -> Result<Vec<u8>, String> {
    let (send, receive) = mpsc::channel();
    let owned = path.to_owned();
    std::thread::spawn(move || {
        // The receiver may have given up waiting; nothing is left to tell then.
        let _ = send.send(read_at_most(&owned, limit));
    });
    match receive.recv_timeout(READ_TIMEOUT) {
        Ok(result) => result,
        Err(_) => Err(format!(
            "reading it did not finish within {} s; is it a pipe or device that nothing writes to?",
            READ_TIMEOUT.as_secs()
        )),
    }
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

/// Writes `contents` to `path` by way of a temporary file in the same folder and a rename, so
/// a failed write leaves the old file whole; refuses a path that is one of `inputs`.
pub fn write_output(path: &Path, contents: &[u8], inputs: &[PathBuf]) -> Result<(), String> {
    let shown = path.display();
    let target = comparable(path);
    if inputs.iter().any(|input| comparable(input) == target) {
        return Err(format!("{shown} is an input of this run; choose another file to write"));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().ok_or_else(|| format!("{shown} names no file"))?;
    let temporary = dir.join(format!(".{}.{}.tmp", name.to_string_lossy(), std::process::id()));
    let written = std::fs::File::create(&temporary).and_then(|mut f| {
        f.write_all(contents)?;
        f.sync_all()
    });
    match written.and_then(|()| std::fs::rename(&temporary, path)) {
        Ok(()) => Ok(()),
        Err(e) => {
            // The temporary file is ours and incomplete; the old output is untouched.
            let _ = std::fs::remove_file(&temporary);
            Err(format!("cannot write {shown}: {e}"))
        }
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
