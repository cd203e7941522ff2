//! Extracting an .fmu (a zip archive) into a private temporary folder, refusing what
//! a hostile or broken archive could do: entries that would land outside the folder
//! (absolute paths, `..`, symbolic links), encrypted entries, and zip bombs.

use crate::{Error, Result};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Largest uncompressed size of one entry and of the whole archive.
const MAX_ENTRY_BYTES: u64 = 2 << 30;
const MAX_TOTAL_BYTES: u64 = 4 << 30;
/// Largest compression ratio accepted for entries above 1 MiB: real binaries and XML
/// compress by 3–20×, bombs by 1000× and more.
const MAX_RATIO: u64 = 200;

/// An extracted archive; the folder is removed when this is dropped.
#[derive(Debug)]
pub struct Extracted {
    root: PathBuf,
}

impl Extracted {
    fn new(root: PathBuf) -> Extracted {
        if let Ok(mut live) = LIVE.lock() {
            live.push(root.clone());
        }
        Extracted { root }
    }

    pub fn root(&self) -> &Path {
        &self.root
    }
}

impl Drop for Extracted {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.root);
        if let Ok(mut live) = LIVE.lock() {
            live.retain(|r| *r != self.root);
        }
    }
}

/// The extraction folders that exist now, for removal when the process is stopped.
static LIVE: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());

/// Removes every extraction folder when the process gets SIGINT or SIGTERM, then
/// ends it by that signal. Call it first in `main`, before any thread starts: the
/// signals are blocked in this thread (and so in every thread started after) and
/// taken by one thread that waits for them.
pub fn remove_folders_on_stop_signals() {
    // SAFETY: plain libc calls on a local signal set.
    unsafe {
        let mut signals: libc::sigset_t = std::mem::zeroed();
        libc::sigemptyset(&mut signals);
        libc::sigaddset(&mut signals, libc::SIGINT);
        libc::sigaddset(&mut signals, libc::SIGTERM);
        if libc::pthread_sigmask(libc::SIG_BLOCK, &signals, std::ptr::null_mut()) != 0 {
            return;
        }
        std::thread::spawn(move || {
            let mut signal = 0;
            if libc::sigwait(&signals, &mut signal) != 0 {
                return;
            }
            let folders = LIVE.lock().map(|live| live.clone()).unwrap_or_default();
            for folder in folders {
                let _ = std::fs::remove_dir_all(folder);
            }
            // End the process by the same signal, as if it had not been caught.
            libc::signal(signal, libc::SIG_DFL);
            let mut only: libc::sigset_t = std::mem::zeroed();
            libc::sigemptyset(&mut only);
            libc::sigaddset(&mut only, signal);
            libc::pthread_sigmask(libc::SIG_UNBLOCK, &only, std::ptr::null_mut());
            libc::raise(signal);
        });
    }
}

/// A fresh folder only this process can read (0700), unique per call.
fn private_folder() -> Result<PathBuf> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    use std::os::unix::fs::DirBuilderExt;
    for _ in 0..100 {
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        let name = format!("fmu-{}-{nanos:x}-{}", std::process::id(), COUNTER.fetch_add(1, Ordering::Relaxed));
        let path = std::env::temp_dir().join(name);
        match std::fs::DirBuilder::new().mode(0o700).create(&path) {
            Ok(()) => return Ok(path),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(Error::new(format!("cannot create a temporary folder: {e}"))),
        }
    }
    Err(Error::new("cannot create a unique temporary folder"))
}

pub fn extract(path: &Path) -> Result<Extracted> {
    let fail = |what: String| Error::new(format!("{}: {what}", path.display()));
    let file = std::fs::File::open(path).map_err(|e| fail(format!("cannot open: {e}")))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| fail(format!("not a valid zip archive: {e}")))?;
    let extracted = Extracted::new(private_folder()?);
    let mut total: u64 = 0;
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| fail(format!("entry {i} cannot be read: {e}")))?;
        let name = entry.name().to_string();
        let entry_error = |what: &str| fail(format!("entry '{name}' {what}"));
        if entry.encrypted() {
            return Err(entry_error("is encrypted; FMUs must not be"));
        }
        if entry.is_symlink() {
            return Err(entry_error("is a symbolic link, which could point outside the FMU folder"));
        }
        let relative = entry
            .enclosed_name()
            .filter(|_| !name.starts_with('/') && !name.contains('\\'))
            .ok_or_else(|| entry_error("would be extracted outside the FMU folder"))?;
        let target = extracted.root.join(relative);
        if entry.is_dir() {
            std::fs::create_dir_all(&target).map_err(|e| entry_error(&format!("cannot be created: {e}")))?;
            continue;
        }
        let declared = entry.size();
        if declared > MAX_ENTRY_BYTES || total + declared > MAX_TOTAL_BYTES {
            return Err(entry_error(&format!("is too large ({declared} bytes uncompressed)")));
        }
        if declared > 1 << 20 && declared / entry.compressed_size().max(1) > MAX_RATIO {
            return Err(entry_error(&format!(
                "expands {}× ({} to {declared} bytes): a zip bomb",
                declared / entry.compressed_size().max(1),
                entry.compressed_size()
            )));
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(|e| entry_error(&format!("cannot be created: {e}")))?;
        }
        let mut out = std::fs::File::create(&target).map_err(|e| entry_error(&format!("cannot be created: {e}")))?;
        // The header's size can lie: never copy more than it declared.
        let copied = std::io::copy(&mut (&mut entry).take(declared + 1), &mut out)
            .map_err(|e| entry_error(&format!("cannot be extracted: {e}")))?;
        if copied > declared {
            return Err(entry_error("holds more data than its header declares"));
        }
        total += copied;
    }
    Ok(extracted)
}
