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
    /// Draw the vertical axis x = y = 0 from the floor up to the origin (a fixed base).
    pub axis: bool,
}

/// What the page and the GIF share: the camera's direction from the scene's centre
/// (Z up), the floor's depth below everything as a fraction of the scene's size, and
/// the colours of the trial shown, the ghosted one, the target and fixed parts.
pub(crate) const EYE: [f64; 3] = [0.75, -1.1, 0.55];
pub(crate) const FLOOR: f64 = 0.2;
pub(crate) const SHOWN: [u8; 3] = [0xd1, 0x49, 0x5b];
pub(crate) const GHOST: [u8; 3] = [0x2e, 0x86, 0xab];
pub(crate) const TARGET: [u8; 3] = [0x3b, 0xb2, 0x73];
pub(crate) const FIXED: [u8; 3] = [0x88, 0x88, 0x88];
pub(crate) const BACKGROUND: [u8; 3] = [0xf5, 0xf5, 0xf2];

/// One trial's frames, decimated: time, the chain's points (frame-major), each
/// station's bending offset w·n (frame-major; the point with the deflection removed is
/// point − offset), the tip's deflection, and how many rows the recording had.
pub(crate) struct Frames {
    pub label: String,
    pub time: Vec<f64>,
    pub points: Vec<[f64; 3]>,
    pub bending: Vec<[f64; 3]>,
    pub tip: Vec<f64>,
    pub rows: usize,
}

impl Frames {
    /// Frame `i`'s points with the deflection scaled by `factor` (1 = as recorded).
    /// viewer.js's framePoints does the same in the page.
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

    /// The frame nearest time `t` (the earlier one on a tie); viewer.js's frameAt too.
    pub fn nearest(&self, t: f64) -> usize {
        let k = self.time.partition_point(|&x| x < t);
        match k {
            0 => 0,
            k if k == self.time.len() => k - 1,
            k if (self.time[k] - t).abs() < (t - self.time[k - 1]).abs() => k,
            k => k - 1,
        }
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

/// The rows kept of `rows`: all of them, or `max` evenly spaced, the first and the last.
fn kept_rows(rows: usize, max: usize) -> Vec<usize> {
    if rows <= max {
        return (0..rows).collect();
    }
    (0..max).map(|j| ((j * (rows - 1)) as f64 / (max - 1) as f64).round() as usize).collect()
}

/// No two of `xs` equal.
fn distinct<T: PartialEq>(xs: &[T]) -> bool {
    xs.iter().enumerate().all(|(i, a)| xs[..i].iter().all(|b| a != b))
}

/// Where one coordinate comes from, once looked up.
enum Source<'t> {
    Column(&'t [f64]),
    Fixed(f64),
}

impl View<'_> {
    pub(crate) fn check(&self) -> Result<()> {
        // The Lua function that called names itself in front of these messages.
        let fail = |why: String| Err(Error::new(why));
        if self.points.len() < 2 {
            return fail(format!("a chain needs at least 2 points, got {}", self.points.len()));
        }
        for (k, point) in self.points.iter().enumerate() {
            for (axis, c) in point.iter().enumerate() {
                if let Coordinate::Fixed(x) = c {
                    if !x.is_finite() {
                        return fail(format!("points[{}][{}] is {x}, not a finite number", k + 1, axis + 1));
                    }
                }
            }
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
            // One station cannot tell the bending direction from the segment's axis.
            if n < 2 || d.arc.len() != n || d.columns.len() != n {
                return fail("deflection needs as many stations, arc positions and columns, at least 2".into());
            }
            if d.arc.iter().any(|s| !s.is_finite()) || !distinct(&d.arc) {
                return fail("deflection's arc positions must be finite and distinct".into());
            }
            let inside = |k: usize| k < self.points.len() && k != d.root;
            if d.root >= self.points.len() || !d.stations.iter().all(|&k| inside(k)) || !distinct(&d.stations) {
                return fail(
                    "deflection's root and its distinct stations must be chain points, the root none of them".into(),
                );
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
            shown
                .trial
                .column(name)
                .ok_or_else(|| Error::new(format!("'{name}' was not recorded in {} (or is not numeric)", shown.label)))
        };
        let time = column("time")?;
        let rows = time.len();
        if rows == 0 {
            return Err(Error::new(format!("{} has no rows", shown.label)));
        }
        let sources = self
            .points
            .iter()
            .map(|point| {
                let source = |c: &Coordinate| match c {
                    Coordinate::Column(name) => column(name).map(Source::Column),
                    Coordinate::Fixed(x) => Ok(Source::Fixed(*x)),
                };
                Ok([source(&point[0])?, source(&point[1])?, source(&point[2])?])
            })
            .collect::<Result<Vec<_>>>()?;
        let deflection_columns: Vec<&[f64]> = match &self.deflection {
            Some(d) => d.columns.iter().map(|c| column(c)).collect::<Result<_>>()?,
            None => Vec::new(),
        };
        let not_finite = |what: &str, row: usize| {
            Error::new(format!("{} has {what} that is not finite at t = {}", shown.label, time[row]))
        };
        let kept = kept_rows(rows, self.max_frames);
        let mut points = Vec::with_capacity(kept.len() * self.points.len());
        let mut offsets = Vec::with_capacity(kept.len() * deflection_columns.len());
        let mut tip = Vec::with_capacity(kept.len());
        for &row in &kept {
            let first = points.len();
            for source in &sources {
                let xyz = source.each_ref().map(|s| match s {
                    Source::Column(values) => values[row],
                    Source::Fixed(x) => *x,
                });
                if xyz.iter().any(|x| !x.is_finite()) {
                    return Err(not_finite("a point", row));
                }
                points.push(xyz);
            }
            if let Some(d) = &self.deflection {
                let w: Vec<f64> = deflection_columns.iter().map(|c| c[row]).collect();
                if w.iter().any(|x| !x.is_finite()) {
                    return Err(not_finite("a deflection", row));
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
            rows,
        })
    }
}

const THREE: &str = include_str!("../../assets/three/three.bundle.min.js");
const THREE_LICENSE: &str = include_str!("../../assets/three/LICENSE");
const VIEWER: &str = include_str!("viewer.js");
const STYLE: &str = include_str!("viewer.css");

fn color(rgb: [u8; 3]) -> String {
    format!("{}", u32::from_be_bytes([0, rgb[0], rgb[1], rgb[2]]))
}

/// The page: one file, the library, the data and the viewer inline.
pub fn html(view: &View) -> Result<String> {
    let frames = view.frames()?;
    let mut data = String::new();
    let _ = write!(
        data,
        r#"{{"chainLength":{},"exaggeration":{},"axis":{},"look":{{"eye":[{}],"floor":{},"colors":{{"shown":{},"ghost":{},"target":{},"fixed":{},"background":{}}}}}"#,
        view.points.len(),
        view.exaggeration,
        view.axis,
        EYE.map(number).join(","),
        FLOOR,
        color(SHOWN),
        color(GHOST),
        color(TARGET),
        color(FIXED),
        color(BACKGROUND),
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
        let _ = write!(data, r#"{{"label":{},"rows":{},"time":["#, json_text(&f.label), f.rows);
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

/// A finite number as JSON without trailing zeros: 7 decimals (0.1 µm in metres), or 4
/// significant digits below 1e-3 (deflections keep their precision).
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

/// A JSON string that is safe inside a <script> element: no `<`, `>` or `&` at all, so
/// no `</script>` or `<!--` can end or confuse the element whatever a label says.
fn json_text(text: &str) -> String {
    serde_json::Value::String(text.to_string())
        .to_string()
        .replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn column(name: &str) -> Coordinate {
        Coordinate::Column(name.into())
    }

    /// A bending segment from the origin along a = (1, 0, 0), bent along n = (0, 0.6,
    /// 0.8) by w = 0.01·s² at s = 0.2, 0.4, 0.6, over three rows.
    fn bent() -> (Trial, Vec<[Coordinate; 3]>, Deflection) {
        let mut trial = Trial { time: vec![0.0, 0.5, 1.0], ..Trial::default() };
        let mut points = vec![[Coordinate::Fixed(0.0), Coordinate::Fixed(0.0), Coordinate::Fixed(0.0)]];
        let arc = [0.2, 0.4, 0.6];
        for (k, s) in arc.iter().enumerate() {
            let w: Vec<f64> = trial.time.iter().map(|t| t * 0.01 * s * s).collect();
            // Per axis: the segment's axis a and its bending direction n.
            for (axis, (a, n)) in ["x", "y", "z"].iter().zip([(1.0, 0.0), (0.0, 0.6), (0.0, 0.8)]) {
                trial.names.push(format!("{axis}{k}"));
                trial.columns.push(w.iter().map(|w| a * s + n * w).collect());
            }
            trial.names.push(format!("w{k}"));
            trial.columns.push(w);
            points.push([column(&format!("x{k}")), column(&format!("y{k}")), column(&format!("z{k}"))]);
        }
        trial.kinds = vec![crate::engine::trial::Kind::Real; trial.names.len()];
        trial.texts = vec![Vec::new(); trial.names.len()];
        let deflection = Deflection {
            root: 0,
            stations: vec![1, 2, 3],
            arc: arc.to_vec(),
            columns: vec!["w0".into(), "w1".into(), "w2".into()],
        };
        (trial, points, deflection)
    }

    fn view<'a>(trial: &'a Trial, points: Vec<[Coordinate; 3]>, deflection: Option<Deflection>) -> View<'a> {
        View {
            title: "t".into(),
            points,
            deflection,
            trials: vec![Shown { label: "trial 1".into(), trial }],
            target: None,
            exaggeration: 1.0,
            max_frames: 2000,
            axis: false,
        }
    }

    #[test]
    fn the_bending_offsets_are_the_recorded_deflections_along_their_direction() {
        let (trial, points, deflection) = bent();
        let frames = view(&trial, points, Some(deflection.clone())).frames().unwrap();
        let f = &frames[0];
        for (i, t) in f.time.iter().enumerate() {
            for (k, s) in deflection.arc.iter().enumerate() {
                let w = t * 0.01 * s * s;
                let offset = f.bending[3 * i + k];
                for (got, want) in offset.iter().zip([0.0, 0.6 * w, 0.8 * w]) {
                    assert!((got - want).abs() < 1e-15, "frame {i} station {k}: {offset:?}, w = {w}");
                }
            }
        }
        // ×3: each station moves twice its offset; the root stays.
        let tripled = f.exaggerated(2, 3.0, Some(&deflection));
        assert_eq!(tripled[0], [0.0; 3]);
        let w = 0.01 * 0.36;
        assert!((tripled[3][2] - 3.0 * 0.8 * w).abs() < 1e-15 && (tripled[3][0] - 0.6).abs() < 1e-15);
    }

    #[test]
    fn a_long_recording_keeps_at_most_max_frames_evenly_with_the_first_and_last_rows() {
        assert_eq!(kept_rows(1, 2000), [0]);
        assert_eq!(kept_rows(2000, 2000).len(), 2000);
        let kept = kept_rows(2001, 2000);
        assert_eq!((kept.len(), kept[0], kept[1999]), (2000, 0, 2000));
        let kept = kept_rows(40001, 2000);
        assert_eq!((kept.len(), kept[0], kept[1999]), (2000, 0, 40000));
        let gaps: Vec<usize> = kept.windows(2).map(|w| w[1] - w[0]).collect();
        assert!(gaps.iter().all(|&g| g == 20 || g == 21), "even gaps: {:?}", &gaps[..5]);
        assert_eq!(kept_rows(5, 2), [0, 4]);
    }

    #[test]
    fn bad_views_are_refused_with_what_is_wrong() {
        let (trial, points, deflection) = bent();
        let refusal = |v: View| v.frames().err().expect("refused").message.clone();
        let one_station =
            Deflection { stations: vec![1], arc: vec![0.2], columns: vec!["w0".into()], ..deflection.clone() };
        assert!(refusal(view(&trial, points.clone(), Some(one_station))).contains("at least 2"));
        let twice = Deflection { stations: vec![1, 1, 3], ..deflection.clone() };
        assert!(refusal(view(&trial, points.clone(), Some(twice))).contains("distinct stations"));
        let nan_arc = Deflection { arc: vec![0.2, f64::NAN, 0.6], ..deflection.clone() };
        assert!(refusal(view(&trial, points.clone(), Some(nan_arc))).contains("finite and distinct"));
        let mut nan_point = points.clone();
        nan_point[0][1] = Coordinate::Fixed(f64::INFINITY);
        assert!(refusal(view(&trial, nan_point, None)).contains("points[1][2] is inf"));
        let mut unrecorded = points.clone();
        unrecorded[1][0] = column("nowhere");
        assert!(refusal(view(&trial, unrecorded, None)).contains("'nowhere' was not recorded in trial 1"));
        assert!(refusal(view(&trial, points[..1].to_vec(), None)).contains("at least 2 points"));
    }

    #[test]
    fn no_label_can_end_the_data_element() {
        let (trial, points, _) = bent();
        let mut v = view(&trial, points, None);
        v.trials[0].label = "</script><!--<script>&".into();
        v.title = "<b>&".into();
        let page = html(&v).unwrap();
        let data = &page[page.find("id=\"view-data\"").unwrap()..];
        let data = &data[..data.find("</script>").unwrap()];
        assert!(!data[data.find('>').unwrap() + 1..].contains(['<', '>', '&']), "{data}");
        assert!(page.contains("<title>&lt;b&gt;&amp;</title>"));
        let json: serde_json::Value = serde_json::from_str(&data[data.find('>').unwrap() + 1..]).unwrap();
        assert_eq!(json["trials"][0]["label"], "</script><!--<script>&");
    }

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
