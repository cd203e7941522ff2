//! Trial memory: the previous trial's learned profiles τ_{i,k−1}(t) and δ̂_{i,k−1}(t),
//! indexed by trial time, and the file that carries them from one run to the next.
//!
//! The file is CSV with a commented header (format version, trial count, gains,
//! sample count) and a closing `# end` line, so a truncated file is recognised.
//! Format 2 added the PD-type learning gains γ_p; a format-1 file reads with γ_p = 0,
//! the law it was recorded with.
//! Numbers are written in their shortest round-trip form: reading a file back gives
//! exactly the values written. A file is written only if it can be read back, so a
//! file that still holds the bytes an instance wrote holds the memory it wrote: the
//! next trial's read then skips parsing (see [`Written`]).
//!
//! One instance at a time uses a file: [`Lock`] holds it from initialization to
//! terminate. Reading checks the header before the rest, so a file far larger than its
//! sample count is refused unread; writing goes aside to `<file>.partial`, created
//! exclusively (a planted symbolic link is never followed), then renamed.

use crate::law::JointGains;
use std::cell::Cell;
use std::fmt::Write as _;
use std::fs::{self, File, OpenOptions};
use std::io::{self, Read as _, Write as _};
use std::path::{Path, PathBuf};
use std::sync::Arc;

const MAGIC: &str = "# AILCController trial memory";
const FORMAT_VERSION: u32 = 2;

/// Profiles sampled at trial times (strictly increasing).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Profile {
    pub times: Vec<f64>,
    pub tau_ilc: [Vec<f64>; 3],
    pub delta_hat: [Vec<f64>; 3],
}

impl Profile {
    pub fn len(&self) -> usize {
        self.times.len()
    }

    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    /// Sample k as a file row: time, τ1..3, δ̂1..3.
    fn row(&self, k: usize) -> [f64; 7] {
        let (tau, delta) = (&self.tau_ilc, &self.delta_hat);
        [self.times[k], tau[0][k], tau[1][k], tau[2][k], delta[0][k], delta[1][k], delta[2][k]]
    }

    /// Room for `additional` more samples without reallocating.
    pub fn reserve(&mut self, additional: usize) {
        self.times.reserve(additional);
        self.tau_ilc.iter_mut().chain(self.delta_hat.iter_mut()).for_each(|v| v.reserve(additional));
    }

    pub fn push(&mut self, t: f64, tau_ilc: [f64; 3], delta_hat: [f64; 3]) {
        self.times.push(t);
        for i in 0..3 {
            self.tau_ilc[i].push(tau_ilc[i]);
            self.delta_hat[i].push(delta_hat[i]);
        }
    }

    /// The profiles at trial time t, linearly interpolated between samples. Past the
    /// last sample (or with no samples) the previous trial counts as zero memory.
    /// `cursor` remembers where the last call found its time: a trial moves forward a
    /// sample or so per step, so the search starts there (any value gives the same
    /// result).
    pub fn sample(&self, t: f64, cursor: &Cell<usize>) -> ([f64; 3], [f64; 3]) {
        let n = self.times.len();
        if n == 0 || t > self.times[n - 1] * (1.0 + 1e-12) + 1e-12 {
            return ([0.0; 3], [0.0; 3]);
        }
        // The first sample at or after t.
        let mut upper = cursor.get().min(n);
        if upper > 0 && self.times[upper - 1] >= t {
            upper = self.times.partition_point(|&s| s < t);
        } else if upper < n && self.times[upper] < t {
            upper += 1;
            if upper < n && self.times[upper] < t {
                upper += self.times[upper..].partition_point(|&s| s < t);
            }
        }
        cursor.set(upper);
        let at = |series: &[Vec<f64>; 3], w: f64, a: usize, b: usize| {
            [0, 1, 2].map(|i| series[i][a] + w * (series[i][b] - series[i][a]))
        };
        if upper == 0 || upper >= n {
            let k = upper.min(n - 1);
            return (at(&self.tau_ilc, 0.0, k, k), at(&self.delta_hat, 0.0, k, k));
        }
        let (a, b) = (upper - 1, upper);
        let w = (t - self.times[a]) / (self.times[b] - self.times[a]);
        (at(&self.tau_ilc, w, a, b), at(&self.delta_hat, w, a, b))
    }
}

/// What a memory file holds.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Memory {
    /// Trials recorded so far (the profile is the last one's).
    pub trials: u32,
    pub gains: [JointGains; 3],
    pub profile: Profile,
}

fn join(values: impl Iterator<Item = f64>) -> String {
    values.map(|v| format!("{v:?}")).collect::<Vec<_>>().join(" ")
}

pub fn format(memory: &Memory) -> String {
    let g = &memory.gains;
    let p = &memory.profile;
    let mut out = String::with_capacity(64 * p.len() + 512);
    let _ = writeln!(out, "{MAGIC}");
    let _ = writeln!(out, "# format: {FORMAT_VERSION}");
    let _ = writeln!(out, "# trials: {}", memory.trials);
    let _ = writeln!(out, "# kp: {}", join(g.iter().map(|j| j.kp)));
    let _ = writeln!(out, "# kd: {}", join(g.iter().map(|j| j.kd)));
    let _ = writeln!(out, "# gamma: {}", join(g.iter().map(|j| j.gamma)));
    let _ = writeln!(out, "# tau_bar: {}", join(g.iter().map(|j| j.tau_bar)));
    let _ = writeln!(out, "# gamma_p: {}", join(g.iter().map(|j| j.gamma_p)));
    let _ = writeln!(out, "# samples: {}", p.len());
    out.push_str("time,tau_ilc1,tau_ilc2,tau_ilc3,delta_hat1,delta_hat2,delta_hat3\n");
    // Shortest round-trip decimals by Żmij: std's formatting made writing the memory
    // a third of a closed-loop trial's time (40 001 rows of 7 numbers per 10 s trial),
    // and Żmij takes two thirds of Ryū's time for the same digits.
    let mut number = zmij::Buffer::new();
    for k in 0..p.len() {
        for (i, value) in p.row(k).into_iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            out.push_str(number.format(value));
        }
        out.push('\n');
    }
    out.push_str("# end\n");
    out
}

/// The lines of a memory file, numbered from 1.
struct Lines<'a> {
    lines: std::str::Lines<'a>,
    number: usize,
    /// Whether a line was asked for past the last one.
    ran_out: bool,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Self {
        Lines { lines: text.lines(), number: 0, ran_out: false }
    }

    fn next(&mut self, what: &str) -> Result<(usize, &'a str), String> {
        let Some(line) = self.lines.next() else {
            self.ran_out = true;
            return Err(format!("ends before {what} (truncated?)"));
        };
        self.number += 1;
        Ok((self.number, line))
    }

    /// The value of a `# key: value` line.
    fn field(&mut self, key: &str) -> Result<(usize, &'a str), String> {
        let (n, line) = self.next(key)?;
        let value = line
            .strip_prefix(&format!("# {key}: "))
            .ok_or_else(|| format!("line {n}: expected '# {key}: ...', found '{line}'"))?;
        Ok((n, value))
    }
}

/// What the header says, up to and including the column names.
struct Header {
    trials: u32,
    gains: [JointGains; 3],
    samples: usize,
}

fn not_a_memory_file() -> String {
    format!("line 1 is not '{MAGIC}': not an AILCController memory file")
}

fn header(lines: &mut Lines) -> Result<Header, String> {
    let (_, first) = lines.next("the header")?;
    if first != MAGIC {
        return Err(not_a_memory_file());
    }
    let (n, version) = lines.field("format")?;
    let version: u32 = match version.trim().parse() {
        Ok(v @ 1..=FORMAT_VERSION) => v,
        _ => return Err(format!("line {n}: format version {version}, this controller reads 1 to {FORMAT_VERSION}")),
    };
    let (n, trials) = lines.field("trials")?;
    let trials: u32 = trials.trim().parse().map_err(|_| format!("line {n}: bad trial count '{trials}'"))?;
    let mut triple = |key: &str| -> Result<[f64; 3], String> {
        let (n, v) = lines.field(key)?;
        let values: Vec<f64> = v
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|_| format!("line {n}: bad numbers in '{key}'"))?;
        values.try_into().map_err(|_| format!("line {n}: '{key}' needs three values"))
    };
    let (kp, kd, gamma, tau_bar) = (triple("kp")?, triple("kd")?, triple("gamma")?, triple("tau_bar")?);
    let gamma_p = if version >= 2 { triple("gamma_p")? } else { [0.0; 3] };
    let (n, samples) = lines.field("samples")?;
    let samples: usize = samples.trim().parse().map_err(|_| format!("line {n}: bad sample count '{samples}'"))?;
    let (n, columns) = lines.next("the column names")?;
    if columns != "time,tau_ilc1,tau_ilc2,tau_ilc3,delta_hat1,delta_hat2,delta_hat3" {
        return Err(format!("line {n}: unexpected columns '{columns}'"));
    }
    let gains = [0, 1, 2].map(|i| JointGains {
        kp: kp[i],
        kd: kd[i],
        gamma: gamma[i],
        tau_bar: tau_bar[i],
        gamma_p: gamma_p[i],
    });
    Ok(Header { trials, gains, samples })
}

pub fn parse(text: &str) -> Result<Memory, String> {
    let mut lines = Lines::new(text);
    let Header { trials, gains, samples } = header(&mut lines)?;
    let mut profile = Profile::default();
    for _ in 0..samples {
        let (n, row) = lines.next("all samples")?;
        let mut v = [0.0; 7];
        let mut fields = row.split(',');
        for x in v.iter_mut() {
            *x = fields
                .next()
                .and_then(|f| f.parse().ok())
                .ok_or_else(|| format!("line {n}: not a row of 7 numbers: '{row}'"))?;
        }
        if fields.next().is_some() {
            return Err(format!("line {n}: more than 7 numbers"));
        }
        check_sample(profile.times.last().copied(), &v).map_err(|e| format!("line {n}: {e}"))?;
        profile.push(v[0], [v[1], v[2], v[3]], [v[4], v[5], v[6]]);
    }
    let (n, end) = lines.next("'# end'")?;
    if end != "# end" {
        return Err(format!("line {n}: expected '# end' after {samples} samples"));
    }
    Ok(Memory { trials, gains, profile })
}

/// The rule every stored sample obeys, checked when reading and before writing: seven
/// finite numbers, the time after the previous sample's.
fn check_sample(previous_time: Option<f64>, row: &[f64; 7]) -> Result<(), String> {
    if row.iter().any(|x| !x.is_finite()) {
        return Err("expected 7 finite numbers".into());
    }
    match previous_time {
        Some(last) if row[0] <= last => Err(format!("time {} does not increase", row[0])),
        _ => Ok(()),
    }
}

/// A memory as written and the exact bytes of its file. Parsing is a function of the
/// bytes alone, so a file that holds these bytes (wherever it is) holds this memory.
#[derive(Debug)]
pub struct Written {
    text: Vec<u8>,
    memory: Memory,
}

/// Bytes read for the header before its sample count bounds the file's size.
const HEADER_BYTES: u64 = 64 * 1024;
/// Bytes a sample line may take, generously: one written here takes at most
/// 7 × 24 + 7 = 175.
const SAMPLE_LINE_BYTES: u64 = 1024;

/// `<path><suffix>`: the files kept beside a memory file.
fn beside(path: &Path, suffix: &str) -> PathBuf {
    let mut name = path.as_os_str().to_owned();
    name.push(suffix);
    PathBuf::from(name)
}

fn require_regular(path: &Path, metadata: &std::fs::Metadata) -> Result<(), String> {
    if metadata.is_file() {
        return Ok(());
    }
    let what = if metadata.is_dir() { "a folder" } else { "a device, pipe or socket" };
    Err(format!("memory file {} is not a regular file ({what})", path.display()))
}

/// A memory file must be a regular file, or missing (trial 1). Checked before anything
/// is opened or created beside it: a folder, a device that never ends (/dev/zero) or a
/// pipe that waits for a writer is refused at once.
pub fn check_file(path: &Path) -> Result<(), String> {
    match fs::metadata(path) {
        Ok(metadata) => require_regular(path, &metadata),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(format!("memory file {} cannot be read: {e}", path.display())),
    }
}

/// Reads a memory file; a missing file is `None` (trial 1).
pub fn read(path: &Path) -> Result<Option<Memory>, String> {
    read_or_reuse(path, None)
}

/// As [`read`], but when the file holds the bytes of `last_written`, that memory is
/// returned without parsing.
///
/// The header is read first, from at most [`HEADER_BYTES`]; a file larger than its
/// sample count allows ([`SAMPLE_LINE_BYTES`] per sample) is refused unread.
pub fn read_or_reuse(path: &Path, last_written: Option<&Written>) -> Result<Option<Memory>, String> {
    let cannot = |e: io::Error| format!("memory file {} cannot be read: {e}", path.display());
    let bad = |e: String| format!("memory file {}: {e}", path.display());
    check_file(path)?;
    let mut file = match File::open(path) {
        Ok(file) => file,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(cannot(e)),
    };
    let metadata = file.metadata().map_err(cannot)?;
    require_regular(path, &metadata)?;
    let size = metadata.len();
    let mut bytes = Vec::new();
    (&mut file).take(HEADER_BYTES).read_to_end(&mut bytes).map_err(cannot)?;
    let whole = (bytes.len() as u64) < HEADER_BYTES;
    if !whole {
        let rest = bytes.strip_prefix(MAGIC.as_bytes());
        if !rest.is_some_and(|rest| rest.starts_with(b"\n") || rest.starts_with(b"\r\n")) {
            return Err(bad(not_a_memory_file()));
        }
        // The header from the complete lines read so far.
        let lines_end = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        let text = std::str::from_utf8(&bytes[..lines_end]).map_err(|e| bad(format!("not text ({e})")))?;
        let mut lines = Lines::new(text);
        let samples = match header(&mut lines) {
            Ok(header) => header.samples,
            Err(_) if lines.ran_out => {
                return Err(bad(format!("no complete header in its first {HEADER_BYTES} bytes")));
            }
            Err(e) => return Err(bad(e)),
        };
        let bound = HEADER_BYTES.saturating_add((samples as u64).saturating_mul(SAMPLE_LINE_BYTES));
        if size > bound {
            return Err(bad(format!(
                "{size} bytes, more than a file of {samples} samples takes (at most {bound} bytes): not read"
            )));
        }
        let rest = usize::try_from(size + 1).unwrap_or(usize::MAX).saturating_sub(bytes.len());
        bytes.try_reserve_exact(rest).map_err(|e| bad(format!("{size} bytes do not fit in memory ({e})")))?;
        (&mut file).take(bound + 1 - bytes.len() as u64).read_to_end(&mut bytes).map_err(cannot)?;
        if bytes.len() as u64 > bound {
            return Err(bad(format!("grew past {bound} bytes, more than {samples} samples take, while it was read")));
        }
    }
    if let Some(written) = last_written.filter(|w| w.text == bytes) {
        return Ok(Some(written.memory.clone()));
    }
    std::str::from_utf8(&bytes).map_err(|e| format!("not text ({e})")).and_then(parse).map(Some).map_err(bad)
}

/// Exclusive use of a memory file, from initialization to terminate: an advisory lock
/// (flock) on `<file>.lock`, which exists only while it is held. Two instances, in one
/// process or two, cannot both hold it: the second is told the file is in use. Dropping
/// the lock removes `<file>.lock` and releases it.
#[derive(Debug)]
pub struct Lock {
    memory: PathBuf,
    path: PathBuf,
    partial: PathBuf,
    file: File,
    /// Why the file system gave no lock, if it did not (then use is not exclusive).
    unlocked: Option<String>,
}

/// Attempts at taking a lock whose file other holders keep removing.
const LOCK_ATTEMPTS: usize = 100;

impl Lock {
    /// Takes the lock of the memory file `memory`, without waiting: an error names the
    /// file when another instance or process holds it, or when its folder does not
    /// exist or cannot be written.
    pub fn acquire(memory: &Path) -> Result<Lock, String> {
        let path = beside(memory, ".lock");
        let shown = (memory.display(), path.display());
        for _ in 0..LOCK_ATTEMPTS {
            let file = match OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(file) => file,
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists => match open_existing(&path) {
                    Ok(Some(file)) => file,
                    Ok(None) => continue, // removed meanwhile
                    Err(e) => return Err(format!("memory file {}: its lock {} {e}", shown.0, shown.1)),
                },
                Err(e) => {
                    return Err(format!(
                        "memory file {} cannot be written: its lock {} cannot be created: {e}; the folder \
                         must exist and be writable",
                        shown.0, shown.1
                    ))
                }
            };
            let unlocked = match try_lock(&file) {
                Ok(true) => None,
                Ok(false) => {
                    return Err(format!(
                        "memory file {} is in use by another controller instance or process (it holds the lock \
                         {}); instances that run at once need a memory file each",
                        shown.0, shown.1
                    ))
                }
                Err(e) => Some(e.to_string()),
            };
            // A holder that released the lock removed its file: if that was the one
            // opened here, this lock guards nothing, and the next attempt makes a new one.
            if same_file(&file, &path) {
                let partial = beside(memory, ".partial");
                return Ok(Lock { memory: memory.to_path_buf(), path, partial, file, unlocked });
            }
        }
        Err(format!("memory file {}: its lock {} keeps being replaced", shown.0, shown.1))
    }

    /// The memory file this lock is for.
    pub fn memory(&self) -> &Path {
        &self.memory
    }

    /// A warning when the file system does not lock: use by two at once is then not
    /// detected.
    pub fn warning(&self) -> Option<String> {
        self.unlocked.as_ref().map(|why| {
            format!(
                "memory file {}: its lock {} cannot be taken ({why}); another instance or process using this \
                 file at the same time would not be detected",
                self.memory.display(),
                self.path.display()
            )
        })
    }

    /// Whether fmi2Terminate will be able to replace the memory file: the aside file
    /// can be created in its folder (it is removed again).
    pub fn check_writable(&self) -> Result<(), String> {
        let failed = |e: io::Error| {
            format!(
                "memory file {} cannot be written at fmi2Terminate: {}: {e}",
                self.memory.display(),
                self.partial.display()
            )
        };
        drop(self.create_aside().map_err(failed)?);
        fs::remove_file(&self.partial).map_err(failed)
    }

    /// Creates `<file>.partial` afresh. One there already was left by a writer that did
    /// not finish (no one else writes while the lock is held): a file or a symbolic link
    /// is removed (the link itself, never what it points to); anything else is an
    /// error. Creating with O_CREAT | O_EXCL never follows a symbolic link, so one
    /// planted meanwhile makes this fail instead of writing through it.
    fn create_aside(&self) -> io::Result<File> {
        if let Ok(metadata) = fs::symlink_metadata(&self.partial) {
            let kind = metadata.file_type();
            if kind.is_file() || kind.is_symlink() {
                match fs::remove_file(&self.partial) {
                    Err(e) if e.kind() != io::ErrorKind::NotFound => return Err(e),
                    _ => {}
                }
            }
        }
        OpenOptions::new().write(true).create_new(true).open(&self.partial)
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        // Still held (the file is closed after this): no one else can have replaced it.
        if same_file(&self.file, &self.path) {
            let _ = fs::remove_file(&self.path);
        }
    }
}

/// Opens an existing lock file (without creating, truncating or writing it); `None` if
/// it is gone. Anything but a regular file is refused.
fn open_existing(path: &Path) -> Result<Option<File>, String> {
    match fs::symlink_metadata(path) {
        Ok(metadata) if metadata.file_type().is_file() => {}
        Ok(_) => return Err("exists and is not a regular file".into()),
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(format!("cannot be read ({e})")),
    }
    match File::open(path) {
        Ok(file) => Ok(Some(file)),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("cannot be opened ({e})")),
    }
}

/// Whether `path` (itself, not a link's target) is the open `file`.
#[cfg(unix)]
fn same_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), fs::symlink_metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_file(_: &File, path: &Path) -> bool {
    fs::symlink_metadata(path).is_ok_and(|m| m.is_file())
}

/// An exclusive flock without waiting: false when another open file holds it.
#[cfg(unix)]
fn try_lock(file: &File) -> io::Result<bool> {
    use std::os::raw::c_int;
    use std::os::unix::io::AsRawFd;
    extern "C" {
        fn flock(fd: c_int, operation: c_int) -> c_int;
    }
    // The same values on Linux, macOS and the BSDs.
    const LOCK_EX: c_int = 2;
    const LOCK_NB: c_int = 4;
    loop {
        // SAFETY: flock only reads its arguments; the descriptor is open for the call.
        if unsafe { flock(file.as_raw_fd(), LOCK_EX | LOCK_NB) } == 0 {
            return Ok(true);
        }
        let e = io::Error::last_os_error();
        match e.kind() {
            io::ErrorKind::WouldBlock => return Ok(false),
            io::ErrorKind::Interrupted => continue,
            _ => return Err(e),
        }
    }
}

#[cfg(not(unix))]
fn try_lock(_: &File) -> io::Result<bool> {
    Err(io::Error::new(io::ErrorKind::Unsupported, "no advisory locks on this platform"))
}

/// Replaces the file atomically: takes its lock, then as [`write_locked`].
pub fn write(path: &Path, memory: Memory) -> Result<Arc<Written>, String> {
    write_locked(&Lock::acquire(path)?, memory)
}

/// Replaces the lock's memory file atomically: creates `<path>.partial` afresh (see
/// [`Lock::create_aside`]), writes and syncs it, renames it over the old file. On any
/// failure the old file is untouched by this writer. A memory that could not be read
/// back (a non-finite value, times not increasing) is refused.
pub fn write_locked(lock: &Lock, memory: Memory) -> Result<Arc<Written>, String> {
    let path = lock.memory();
    // Only while the lock is held does no one else replace the file either.
    let kept =
        if lock.unlocked.is_none() { "the previous file is unchanged" } else { "this instance did not replace it" };
    let failed = |why: String| format!("memory file {} cannot be written: {why}; {kept}", path.display());
    let p = &memory.profile;
    for k in 0..p.len() {
        check_sample(k.checked_sub(1).map(|j| p.times[j]), &p.row(k))
            .map_err(|e| failed(format!("sample {k} at t = {}: {e}", p.times[k])))?;
    }
    let text = format(&memory).into_bytes();
    let mut created = false;
    let mut attempt = || -> io::Result<()> {
        let mut file = lock.create_aside()?;
        created = true;
        file.write_all(&text)?;
        file.sync_all()?;
        drop(file);
        fs::rename(&lock.partial, path)
    };
    if let Err(e) = attempt() {
        if created {
            let _ = fs::remove_file(&lock.partial);
        }
        return Err(failed(format!("{}: {e}", lock.partial.display())));
    }
    // The rename itself on disk, best effort: the file is replaced either way.
    let folder = path.parent().filter(|f| !f.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if let Ok(folder) = File::open(folder) {
        let _ = folder.sync_all();
    }
    Ok(Arc::new(Written { text, memory }))
}
