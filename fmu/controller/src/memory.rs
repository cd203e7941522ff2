//! Trial memory: the previous trial's learned profiles τ_{i,k−1}(t) and δ̂_{i,k−1}(t),
//! indexed by trial time, and the file that carries them from one run to the next.
//!
//! The file is CSV with a commented header (format version, trial count, gains,
//! sample count) and a closing `# end` line, so a truncated file is recognised.
//! Numbers are written in Rust's shortest round-trip form: reading a file back gives
//! exactly the values written.

use crate::law::JointGains;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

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

    pub fn push(&mut self, t: f64, tau_ilc: [f64; 3], delta_hat: [f64; 3]) {
        self.times.push(t);
        for i in 0..3 {
            self.tau_ilc[i].push(tau_ilc[i]);
            self.delta_hat[i].push(delta_hat[i]);
        }
    }

    /// The profiles at trial time t, linearly interpolated between samples. Past the
    /// last sample (or with no samples) the previous trial counts as zero memory.
    pub fn sample(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let n = self.times.len();
        if n == 0 || t > self.times[n - 1] * (1.0 + 1e-12) + 1e-12 {
            return ([0.0; 3], [0.0; 3]);
        }
        let upper = self.times.partition_point(|&s| s < t);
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
    // Shortest round-trip decimals by Ryū: std's formatting made writing the memory
    // a third of a closed-loop trial's time (40 001 rows of 7 numbers per 10 s trial).
    let mut number = ryu::Buffer::new();
    for k in 0..p.len() {
        let row = [p.times[k], p.tau_ilc[0][k], p.tau_ilc[1][k], p.tau_ilc[2][k]];
        let row = row.into_iter().chain([p.delta_hat[0][k], p.delta_hat[1][k], p.delta_hat[2][k]]);
        for (i, value) in row.enumerate() {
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
        let v: Vec<f64> = row
            .split(',')
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|_| format!("line {n}: not a row of numbers: '{row}'"))?;
        if v.len() != 7 || v.iter().any(|x| !x.is_finite()) {
            return Err(format!("line {n}: expected 7 finite numbers"));
        }
        if profile.times.last().is_some_and(|&last| v[0] <= last) {
            return Err(format!("line {n}: time {} does not increase", v[0]));
        }
        profile.push(v[0], [v[1], v[2], v[3]], [v[4], v[5], v[6]]);
    }
    let (n, end) = next("'# end'")?;
    if end != "# end" {
        return Err(format!("line {n}: expected '# end' after {samples} samples"));
    }
    let gains = [0, 1, 2].map(|i| JointGains { kp: kp[i], kd: kd[i], gamma: gamma[i], tau_bar: tau_bar[i] });
    Ok(Memory { trials, gains, profile })
}

/// Reads a memory file; a missing file is `None` (trial 1).
pub fn read(path: &Path) -> Result<Option<Memory>, String> {
    match std::fs::read_to_string(path) {
        Ok(text) => parse(&text).map(Some).map_err(|e| format!("memory file {}: {e}", path.display())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("memory file {} cannot be read: {e}", path.display())),
    }
}

/// Replaces the file atomically: writes `<path>.partial`, syncs it, renames it over
/// the old file. On any failure the old file is untouched.
pub fn write(path: &Path, memory: &Memory) -> Result<(), String> {
    let mut partial = path.as_os_str().to_owned();
    partial.push(".partial");
    let partial = std::path::PathBuf::from(partial);
    let attempt = || -> std::io::Result<()> {
        let mut file = std::fs::File::create(&partial)?;
        file.write_all(format(memory).as_bytes())?;
        file.sync_all()?;
        std::fs::rename(&partial, path)
    };
    attempt().map_err(|e| {
        let _ = std::fs::remove_file(&partial);
        format!("memory file {} cannot be written: {e}; the previous file is unchanged", path.display())
    })
}
