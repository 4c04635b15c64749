//! Atomic file output, shared by the program (`paper`, `simulate`), the figure writer and
//! the simulator's VTU, PVD and checkpoint files.
//!
//! [`write_atomic`] and [`write_atomic_with`] write a temporary file `.NAME.PID-N.tmp` in the
//! target's directory (so the rename stays on one file system and is atomic on POSIX),
//! flush it to disk (`fsync`), rename it over the target and then flush the directory. On
//! any error the temporary is removed: a reader sees either the old file or the complete
//! new one, never a half-written file. Every error names the target path:
//! `cannot write PATH: CAUSE`.
//!
//! [`write_csv`] writes a table through [`write_atomic`], with numbers that read back
//! exactly.

mod csv;

pub use csv::{csv_number, write_csv};

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Writes `contents` to `path` atomically. The error names `path`.
pub fn write_atomic(path: impl AsRef<Path>, contents: &[u8]) -> io::Result<()> {
    write_atomic_with(path, |w| w.write_all(contents))
}

/// Writes to `path` atomically what `fill` writes into the (buffered) writer it is given.
///
/// An error from `fill` aborts the write: the temporary is removed and the target left as
/// it was. The error names `path`.
pub fn write_atomic_with<F>(path: impl AsRef<Path>, fill: F) -> io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let path = path.as_ref();
    let tmp = temporary_path(path)?;
    let result = (|| -> io::Result<()> {
        let file = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        let file = w.into_inner().map_err(io::IntoInnerError::into_error)?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = fs::remove_file(&tmp);
        return Err(named(path, e));
    }
    sync_directory(path);
    Ok(())
}

/// `cannot write PATH: CAUSE`, keeping the kind of `e`.
pub(crate) fn named(path: &Path, e: io::Error) -> io::Error {
    io::Error::new(e.kind(), format!("cannot write {}: {e}", path.display()))
}

/// Flushes the directory entry of the rename to disk (best effort: some file systems do
/// not allow opening a directory, and the data itself is already synced).
fn sync_directory(path: &Path) {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}

fn temporary_path(path: &Path) -> io::Result<PathBuf> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let Some(name) = path.file_name() else {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "cannot write {}: the path does not name a file",
                path.display()
            ),
        ));
    };
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp_name = format!(".{}.{}-{n}.tmp", name.to_string_lossy(), std::process::id());
    Ok(path.with_file_name(tmp_name))
}

#[cfg(test)]
mod tests;
