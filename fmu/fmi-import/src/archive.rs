//! Extracting an .fmu (a zip archive) into a private temporary folder, refusing what
//! a hostile or broken archive could do: entries that would land outside the folder
//! (absolute paths, `..`, symbolic links), entries named twice with different contents,
//! encrypted entries, and zip bombs (a budget for the whole extraction).

use crate::{Error, Result};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Largest uncompressed size of one entry.
const MAX_ENTRY_BYTES: u64 = 2 << 30;
/// The budget for the whole extraction: 64 MiB, or 100 times the archive's size if
/// that is more, at most 4 GiB; the environment variable COSIM_MAX_FMU_BYTES sets
/// another. Real FMUs expand 3 to 20 times (a repetitive modelDescription more, but it
/// is small); a bomb expands a thousand times and more, in many entries or one.
const BUDGET_FLOOR: u64 = 64 << 20;
const BUDGET_RATIO: u64 = 100;
const BUDGET_CEILING: u64 = 4 << 30;

fn budget(archive_bytes: u64) -> u64 {
    match std::env::var("COSIM_MAX_FMU_BYTES").ok().and_then(|v| v.parse::<u64>().ok()) {
        Some(bytes) => bytes,
        None => (archive_bytes.saturating_mul(BUDGET_RATIO)).clamp(BUDGET_FLOOR, BUDGET_CEILING),
    }
}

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

/// The number of entries the archive's end-of-central-directory record lists; None
/// for a zip64 archive (which lists it elsewhere) or when the record is not found.
fn listed_entries(file: &std::fs::File) -> Option<Vec<(Vec<u8>, u32, u32)>> {
    use std::io::{Seek, SeekFrom};
    let mut file = file;
    let length = file.metadata().ok()?.len();
    let tail = length.min(22 + 65_535);
    file.seek(SeekFrom::Start(length - tail)).ok()?;
    let mut bytes = Vec::new();
    file.take(tail).read_to_end(&mut bytes).ok()?;
    let record = (0..=bytes.len().checked_sub(22)?).rev().find(|&k| bytes[k..k + 4] == [0x50, 0x4b, 0x05, 0x06])?;
    let u16_at = |b: &[u8], k: usize| u16::from_le_bytes([b[k], b[k + 1]]);
    let u32_at = |b: &[u8], k: usize| u32::from_le_bytes([b[k], b[k + 1], b[k + 2], b[k + 3]]);
    let total = u16_at(&bytes, record + 10);
    let (size, offset) = (u32_at(&bytes, record + 12), u32_at(&bytes, record + 16));
    if total == 0xFFFF || size == u32::MAX || offset == u32::MAX || u64::from(offset) + u64::from(size) > length {
        return None; // Zip64: the zip reader's own checks apply.
    }
    file.seek(SeekFrom::Start(u64::from(offset))).ok()?;
    let mut directory = Vec::new();
    file.take(u64::from(size)).read_to_end(&mut directory).ok()?;
    file.seek(SeekFrom::Start(0)).ok()?;
    // Each central directory header: signature, fields, then name, extra, comment.
    let mut entries = Vec::with_capacity(usize::from(total));
    let mut k = 0;
    while entries.len() < usize::from(total) {
        let header = directory.get(k..k + 46)?;
        if u32_at(header, 0) != 0x0201_4b50 {
            return None;
        }
        let (crc, uncompressed) = (u32_at(header, 16), u32_at(header, 24));
        let (name, extra, comment) =
            (usize::from(u16_at(header, 28)), usize::from(u16_at(header, 30)), usize::from(u16_at(header, 32)));
        entries.push((directory.get(k + 46..k + 46 + name)?.to_vec(), crc, uncompressed));
        k += 46 + name + extra + comment;
    }
    Some(entries)
}

/// An entry named twice is refused unless every copy has the same size and CRC: then
/// whichever one a tool reads, it reads the same bytes (the Reference FMUs' own build
/// packs Roberts' extra/ folder twice).
fn duplicate_problem(entries: &[(Vec<u8>, u32, u32)], distinct: usize) -> Option<String> {
    if entries.len() == distinct {
        return None;
    }
    let mut first = std::collections::HashMap::new();
    for (name, crc, size) in entries {
        if let Some(&(c, s)) = first.get(name.as_slice()) {
            if (c, s) != (*crc, *size) {
                return Some(format!(
                    "names the entry '{}' twice with different contents: its directory lists {} entries, {distinct} of them distinct",
                    String::from_utf8_lossy(name),
                    entries.len()
                ));
            }
        } else {
            first.insert(name.as_slice(), (*crc, *size));
        }
    }
    None
}

pub fn extract(path: &Path) -> Result<Extracted> {
    let fail = |what: String| Error::new(format!("{}: {what}", path.display()));
    let file = std::fs::File::open(path).map_err(|e| fail(format!("cannot open: {e}")))?;
    let archive_bytes = file.metadata().map_err(|e| fail(format!("cannot open: {e}")))?.len();
    let budget = budget(archive_bytes);
    let listed = listed_entries(&file);
    let mut zip = zip::ZipArchive::new(file).map_err(|e| fail(format!("not a valid zip archive: {e}")))?;
    // The zip reader keeps one entry per name (the last): which one a tool reads
    // would depend on the tool, unless they are the same.
    if let Some(problem) = listed.and_then(|entries| duplicate_problem(&entries, zip.len())) {
        return Err(fail(problem));
    }
    let extracted = Extracted::new(private_folder()?);
    let mut total: u64 = 0;
    let mut seen = std::collections::HashSet::new();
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
        // Names that differ only in spelling ("a/./b" and "a/b") land on one file.
        if !seen.insert(relative.clone()) {
            return Err(entry_error("lands on the same file as another entry"));
        }
        let target = extracted.root.join(relative);
        if entry.is_dir() {
            std::fs::create_dir_all(&target).map_err(|e| entry_error(&format!("cannot be created: {e}")))?;
            continue;
        }
        let declared = entry.size();
        if declared > MAX_ENTRY_BYTES {
            return Err(entry_error(&format!("is too large ({declared} bytes uncompressed)")));
        }
        if total + declared > budget {
            return Err(entry_error(&format!(
                "takes the extraction past {budget} bytes, the budget for a {archive_bytes}-byte archive \
                 (a zip bomb? COSIM_MAX_FMU_BYTES sets another budget)"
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
