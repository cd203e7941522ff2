//! Views of recorded trials as a chain of points in 3D: a self-contained HTML page
//! (three.js embedded, works offline from disk) and an animated GIF drawn without a
//! browser. What the points are is the caller's: the master knows columns, not arms.

mod animation;

pub use animation::{animation, Animation};

use crate::engine::Trial;
use fmi_import::{Error, Result};
use std::fmt::Write;

/// One coordinate of a chain point: a recorded column, or a constant (a fixed point).
#[derive(Clone, Debug)]
pub enum Coordinate {
    Column(String),
    Fixed(f64),
}

/// A bending segment of the chain whose points sit at arc positions along it and are
/// displaced by recorded deflections: shown exaggerated by the view's factor.
#[derive(Clone, Debug)]
pub struct Deflection {
    /// The chain point the segment starts from.
    pub root: usize,
    /// The chain points along the segment, and for each its arc position and the
    /// column of its deflection. The last is the one the readout calls the tip.
    pub stations: Vec<usize>,
    pub arc: Vec<f64>,
    pub columns: Vec<String>,
}

pub struct Shown<'a> {
    pub label: String,
    pub trial: &'a Trial,
}

/// A still pose drawn as a ghost (a target).
pub struct Pose {
    pub label: String,
    pub points: Vec<[f64; 3]>,
}

pub struct View<'a> {
    pub title: String,
    pub points: Vec<[Coordinate; 3]>,
    pub deflection: Option<Deflection>,
    pub trials: Vec<Shown<'a>>,
    pub target: Option<Pose>,
    /// The deflection factor the page opens with (1 = true scale).
    pub exaggeration: f64,
    /// At most this many frames per trial; a longer recording is decimated.
    pub max_frames: usize,
}

/// One trial's frames, decimated: time, the chain's points (frame-major), each
/// station's bending offset w·n (frame-major; the point with the deflection removed is
/// point − offset), the tip's deflection, and which rows of how many were kept.
pub(crate) struct Frames {
    pub label: String,
    pub time: Vec<f64>,
    pub points: Vec<[f64; 3]>,
    pub bending: Vec<[f64; 3]>,
    pub tip: Vec<f64>,
    pub every: usize,
    pub rows: usize,
}

impl Frames {
    /// Frame `i`'s points with the deflection scaled by `factor` (1 = as recorded).
    pub fn exaggerated(&self, i: usize, factor: f64, deflection: Option<&Deflection>) -> Vec<[f64; 3]> {
        let n = self.points.len() / self.time.len();
        let mut points = self.points[i * n..(i + 1) * n].to_vec();
        if let Some(d) = deflection {
            let s = d.stations.len();
            for (&station, offset) in d.stations.iter().zip(&self.bending[i * s..(i + 1) * s]) {
                for axis in 0..3 {
                    points[station][axis] += (factor - 1.0) * offset[axis];
                }
            }
        }
        points
    }
}

/// The stations' bending offsets w_k·n of one frame. The stations are
/// root + s_k·a + w_k·n (the segment's axis a and its bending direction n, both
/// unknown to the master), so n follows from the points by least squares over the
/// stations; with no deflection there is nothing to scale and the offsets are zero.
fn bending(points: &[[f64; 3]], d: &Deflection, w: &[f64]) -> Vec<[f64; 3]> {
    let root = points[d.root];
    let (mut ss, mut sw, mut ww) = (0.0, 0.0, 0.0);
    let (mut sq, mut wq) = ([0.0; 3], [0.0; 3]);
    for ((&station, &s), &wk) in d.stations.iter().zip(&d.arc).zip(w) {
        ss += s * s;
        sw += s * wk;
        ww += wk * wk;
        for axis in 0..3 {
            let q = points[station][axis] - root[axis];
            sq[axis] += s * q;
            wq[axis] += wk * q;
        }
    }
    let det = ss * ww - sw * sw;
    if !(ww > 0.0 && det > 1e-12 * ss * ww) {
        return vec![[0.0; 3]; w.len()];
    }
    let n: [f64; 3] = std::array::from_fn(|axis| (ss * wq[axis] - sw * sq[axis]) / det);
    w.iter().map(|wk| n.map(|c| wk * c)).collect()
}

impl View<'_> {
    pub(crate) fn check(&self) -> Result<()> {
        let fail = |why: String| Err(Error::new(format!("view: {why}")));
        if self.points.len() < 2 {
            return fail(format!("a chain needs at least 2 points, got {}", self.points.len()));
        }
        if self.trials.is_empty() {
            return fail("no trials to show".into());
        }
        if !(self.exaggeration.is_finite() && self.exaggeration >= 0.0) {
            return fail(format!("exaggeration must be a number >= 0, got {}", self.exaggeration));
        }
        if self.max_frames < 2 {
            return fail(format!("max_frames must be at least 2, got {}", self.max_frames));
        }
        if let Some(d) = &self.deflection {
            let n = d.stations.len();
            if n == 0 || d.arc.len() != n || d.columns.len() != n {
                return fail("deflection needs as many stations, arc positions and columns, at least one".into());
            }
            if d.root >= self.points.len() || d.stations.iter().any(|&k| k >= self.points.len() || k == d.root) {
                return fail("deflection's root and stations must be chain points other than the root".into());
            }
        }
        if let Some(pose) = &self.target {
            if pose.points.len() != self.points.len() {
                return fail(format!(
                    "the target pose has {} points, the chain {}",
                    pose.points.len(),
                    self.points.len()
                ));
            }
            if pose.points.iter().flatten().any(|x| !x.is_finite()) {
                return fail("the target pose has a coordinate that is not finite".into());
            }
        }
        Ok(())
    }

    /// Each trial's frames: at most `max_frames` rows, evenly spaced, the last kept.
    pub(crate) fn frames(&self) -> Result<Vec<Frames>> {
        self.check()?;
        self.trials.iter().map(|shown| self.trial_frames(shown)).collect()
    }

    fn trial_frames(&self, shown: &Shown) -> Result<Frames> {
        let column = |name: &str| {
            shown.trial.column(name).ok_or_else(|| {
                Error::new(format!("view: '{name}' was not recorded in {} (or is not numeric)", shown.label))
            })
        };
        let time = column("time")?;
        let rows = time.len();
        if rows == 0 {
            return Err(Error::new(format!("view: {} has no rows", shown.label)));
        }
        let every = (rows - 1).div_ceil(self.max_frames - 1).max(1);
        let mut kept: Vec<usize> = (0..rows).step_by(every).collect();
        if kept.last() != Some(&(rows - 1)) {
            kept.push(rows - 1);
        }
        let coordinates: Vec<[Result<Option<&[f64]>>; 3]> = self
            .points
            .iter()
            .map(|p| {
                p.clone().map(|c| match c {
                    Coordinate::Column(name) => column(&name).map(Some),
                    Coordinate::Fixed(_) => Ok(None),
                })
            })
            .collect();
        let mut columns = Vec::with_capacity(coordinates.len());
        for p in coordinates {
            let [x, y, z] = p;
            columns.push([x?, y?, z?]);
        }
        let deflection_columns: Vec<&[f64]> = match &self.deflection {
            Some(d) => d.columns.iter().map(|c| column(c)).collect::<Result<_>>()?,
            None => Vec::new(),
        };
        let mut points = Vec::with_capacity(kept.len() * self.points.len());
        let mut offsets = Vec::with_capacity(kept.len() * deflection_columns.len());
        let mut tip = Vec::with_capacity(kept.len());
        for &row in &kept {
            let first = points.len();
            for (point, recorded) in self.points.iter().zip(&columns) {
                let mut xyz = [0.0; 3];
                for axis in 0..3 {
                    xyz[axis] = match (&point[axis], recorded[axis]) {
                        (Coordinate::Fixed(x), _) => *x,
                        (Coordinate::Column(_), Some(values)) => values[row],
                        (Coordinate::Column(_), None) => unreachable!("a column was looked up"),
                    };
                }
                if xyz.iter().any(|x| !x.is_finite()) {
                    return Err(Error::new(format!(
                        "view: {} has a point that is not finite at t = {}",
                        shown.label, time[row]
                    )));
                }
                points.push(xyz);
            }
            if let Some(d) = &self.deflection {
                let w: Vec<f64> = deflection_columns.iter().map(|c| c[row]).collect();
                if w.iter().any(|x| !x.is_finite()) {
                    return Err(Error::new(format!(
                        "view: {} has a deflection that is not finite at t = {}",
                        shown.label, time[row]
                    )));
                }
                offsets.extend(bending(&points[first..], d, &w));
                tip.push(w[w.len() - 1]);
            }
        }
        Ok(Frames {
            label: shown.label.clone(),
            time: kept.iter().map(|&r| time[r]).collect(),
            points,
            bending: offsets,
            tip,
            every,
            rows,
        })
    }
}

const THREE: &str = include_str!("../../assets/three/three.bundle.min.js");
const THREE_LICENSE: &str = include_str!("../../assets/three/LICENSE");
const VIEWER: &str = include_str!("viewer.js");
const STYLE: &str = include_str!("viewer.css");

/// The page: one file, the library, the data and the viewer inline.
pub fn html(view: &View) -> Result<String> {
    let frames = view.frames()?;
    let mut data = String::new();
    let _ = write!(
        data,
        r#"{{"title":{},"exaggeration":{},"points":{},"maxFrames":{}"#,
        json_text(&view.title),
        view.exaggeration,
        view.points.len(),
        view.max_frames
    );
    match &view.deflection {
        Some(d) => {
            data.push_str(r#","deflection":{"stations":["#);
            join(&mut data, d.stations.iter().map(|k| k.to_string()));
            data.push_str("]}");
        }
        None => data.push_str(r#","deflection":null"#),
    }
    match &view.target {
        Some(pose) => {
            let _ = write!(data, r#","target":{{"label":{},"points":["#, json_text(&pose.label));
            join(&mut data, pose.points.iter().flatten().map(|x| number(*x)));
            data.push_str("]}");
        }
        None => data.push_str(r#","target":null"#),
    }
    data.push_str(r#","trials":["#);
    for (k, f) in frames.iter().enumerate() {
        if k > 0 {
            data.push(',');
        }
        let _ = write!(data, r#"{{"label":{},"every":{},"rows":{},"time":["#, json_text(&f.label), f.every, f.rows);
        join(&mut data, f.time.iter().map(|t| number(*t)));
        data.push_str(r#"],"points":["#);
        join(&mut data, f.points.iter().flatten().map(|x| number(*x)));
        data.push_str(r#"],"bending":["#);
        join(&mut data, f.bending.iter().flatten().map(|x| number(*x)));
        data.push_str(r#"],"tip":["#);
        join(&mut data, f.tip.iter().map(|w| number(*w)));
        data.push_str("]}");
    }
    data.push_str("]}");

    let title = escape_html(&view.title);
    let license = THREE_LICENSE.replace("*/", "* /");
    Ok(format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n\
         <style>\n{STYLE}</style>\n</head>\n<body>\n{BODY}\
         <script id=\"view-data\" type=\"application/json\">{data}</script>\n\
         <script>\n/* three.js 0.187.0 with OrbitControls (lua/cosim/assets/three).\n{license}*/\n{THREE}\n</script>\n\
         <script>\n{VIEWER}</script>\n</body>\n</html>\n",
        data = data.replace("</", "<\\/"),
    ))
}

const BODY: &str = r#"<div id="view"></div>
<div id="panel">
<button id="play" type="button">play</button>
<input id="time" type="range" min="0" max="0" step="1" value="0" aria-label="time">
<label>speed <select id="speed"><option>0.1</option><option>0.25</option><option>0.5</option><option selected>1</option><option>2</option><option>4</option></select></label>
<label>trial <select id="trial"></select></label>
<label>ghost <select id="ghost"></select></label>
<label><input id="target" type="checkbox" checked> target</label>
<label>deflection × <input id="exaggeration" type="number" min="0" step="any"></label>
</div>
<div id="readout"></div>
<div id="legend"></div>
"#;

/// A finite number as JSON, to 0.1 µm for positions and metres (9 significant digits
/// for others), without trailing zeros.
fn number(x: f64) -> String {
    if !x.is_finite() {
        return "null".into();
    }
    let text = if x != 0.0 && x.abs() < 1e-3 { format!("{x:.3e}") } else { format!("{x:.7}") };
    match text.split_once('e') {
        Some((mantissa, exponent)) => format!("{}e{exponent}", trim(mantissa)),
        None => trim(&text).to_string(),
    }
}

fn trim(text: &str) -> &str {
    if text.contains('.') {
        let t = text.trim_end_matches('0');
        t.strip_suffix('.').unwrap_or(t)
    } else {
        text
    }
}

fn join(out: &mut String, items: impl Iterator<Item = String>) {
    for (k, item) in items.enumerate() {
        if k > 0 {
            out.push(',');
        }
        out.push_str(&item);
    }
}

fn json_text(text: &str) -> String {
    serde_json::Value::String(text.to_string()).to_string()
}

fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_exact_to_their_precision() {
        assert_eq!(number(0.0), "0");
        assert_eq!(number(0.1), "0.1");
        assert_eq!(number(-0.55), "-0.55");
        assert_eq!(number(10.0), "10");
        assert_eq!(number(1.23456e-5), "1.235e-5");
        assert_eq!(number(f64::NAN), "null");
    }
}
