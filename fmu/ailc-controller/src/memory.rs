//! Trial memory: the previous trial's learned profiles τ_{i,k−1}(t) and δ̂_{i,k−1}(t),
//! indexed by trial time, and the file that carries them from one run to the next.
//!
//! The file is CSV with a commented header (format version, trial count, gains,
//! sample count) and a closing `# end` line, so a truncated file is recognised.
//! Numbers are written in their shortest round-trip form: reading a file back gives
//! exactly the values written. A file is written only if it can be read back, so a
//! file that still holds the bytes an instance wrote holds the memory it wrote: the
//! next trial's read then skips parsing (see [`Written`]).

use crate::law::JointGains;
use std::cell::Cell;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;
use std::sync::Arc;

const MAGIC: &str = "# AILCController trial memory";
const FORMAT_VERSION: u32 = 1;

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

pub fn parse(text: &str) -> Result<Memory, String> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let mut next = |what: &str| lines.next().ok_or_else(|| format!("ends before {what} (truncated?)"));
    let (_, first) = next("the header")?;
    if first != MAGIC {
        return Err(format!("line 1 is not '{MAGIC}': not an AILCController memory file"));
    }
    let mut field = |key: &str| -> Result<(usize, String), String> {
        let (n, line) = next(key)?;
        let value = line
            .strip_prefix(&format!("# {key}: "))
            .ok_or_else(|| format!("line {n}: expected '# {key}: ...', found '{line}'"))?;
        Ok((n, value.to_string()))
    };
    let (n, version) = field("format")?;
    if version.trim() != FORMAT_VERSION.to_string() {
        return Err(format!("line {n}: format version {version}, this controller reads {FORMAT_VERSION}"));
    }
    let (n, trials) = field("trials")?;
    let trials: u32 = trials.trim().parse().map_err(|_| format!("line {n}: bad trial count '{trials}'"))?;
    let mut triple = |key: &str| -> Result<[f64; 3], String> {
        let (n, v) = field(key)?;
        let values: Vec<f64> = v
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|_| format!("line {n}: bad numbers in '{key}'"))?;
        values.try_into().map_err(|_| format!("line {n}: '{key}' needs three values"))
    };
    let (kp, kd, gamma, tau_bar) = (triple("kp")?, triple("kd")?, triple("gamma")?, triple("tau_bar")?);
    let (n, samples) = field("samples")?;
    let samples: usize = samples.trim().parse().map_err(|_| format!("line {n}: bad sample count '{samples}'"))?;
    let (n, columns) = next("the column names")?;
    if columns != "time,tau_ilc1,tau_ilc2,tau_ilc3,delta_hat1,delta_hat2,delta_hat3" {
        return Err(format!("line {n}: unexpected columns '{columns}'"));
    }
    let mut profile = Profile::default();
    for _ in 0..samples {
        let (n, row) = next("all samples")?;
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
    let (n, end) = next("'# end'")?;
    if end != "# end" {
        return Err(format!("line {n}: expected '# end' after {samples} samples"));
    }
    let gains = [0, 1, 2].map(|i| JointGains { kp: kp[i], kd: kd[i], gamma: gamma[i], tau_bar: tau_bar[i] });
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

/// Reads a memory file; a missing file is `None` (trial 1).
pub fn read(path: &Path) -> Result<Option<Memory>, String> {
    read_or_reuse(path, None)
}

/// As [`read`], but when the file holds the bytes of `last_written`, that memory is
/// returned without parsing.
pub fn read_or_reuse(path: &Path, last_written: Option<&Written>) -> Result<Option<Memory>, String> {
    match std::fs::read(path) {
        Ok(bytes) => {
            if let Some(written) = last_written.filter(|w| w.text == bytes) {
                return Ok(Some(written.memory.clone()));
            }
            std::str::from_utf8(&bytes)
                .map_err(|e| format!("not text ({e})"))
                .and_then(parse)
                .map(Some)
                .map_err(|e| format!("memory file {}: {e}", path.display()))
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("memory file {} cannot be read: {e}", path.display())),
    }
}

/// Replaces the file atomically: writes `<path>.partial`, syncs it, renames it over
/// the old file. On any failure the old file is untouched. A memory that could not be
/// read back (a non-finite value, times not increasing) is refused.
pub fn write(path: &Path, memory: Memory) -> Result<Arc<Written>, String> {
    let failed = |why: String| {
        format!("memory file {} cannot be written: {why}; the previous file is unchanged", path.display())
    };
    let p = &memory.profile;
    for k in 0..p.len() {
        check_sample(k.checked_sub(1).map(|j| p.times[j]), &p.row(k))
            .map_err(|e| failed(format!("sample {k} at t = {}: {e}", p.times[k])))?;
    }
    let text = format(&memory).into_bytes();
    let mut partial = path.as_os_str().to_owned();
    partial.push(".partial");
    let partial = std::path::PathBuf::from(partial);
    let attempt = || -> std::io::Result<()> {
        let mut file = std::fs::File::create(&partial)?;
        file.write_all(&text)?;
        file.sync_all()?;
        std::fs::rename(&partial, path)
    };
    attempt().map_err(|e| {
        let _ = std::fs::remove_file(&partial);
        failed(e.to_string())
    })?;
    Ok(Arc::new(Written { text, memory }))
}
