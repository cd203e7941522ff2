//! Figures as SVG, written without a font or graphics stack (the viewer renders
//! the text): line plots on linear or logarithmic axes, and heat maps.

use std::fmt::Write;

pub struct Series {
    pub name: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Dashed lines for references.
    pub dashed: bool,
}

pub struct LinePlot {
    pub title: String,
    pub xlabel: String,
    pub ylabel: String,
    pub log_y: bool,
    pub series: Vec<Series>,
}

pub struct HeatMap {
    pub title: String,
    pub xlabel: String,
    pub ylabel: String,
    pub colorbar_label: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// z[i][j] at (x[j], y[i]).
    pub z: Vec<Vec<f64>>,
}

const W: f64 = 720.0;
const H: f64 = 440.0;
const LEFT: f64 = 80.0;
const RIGHT: f64 = 160.0;
const TOP: f64 = 40.0;
const BOTTOM: f64 = 60.0;
const COLORS: [&str; 8] = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"];

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// About five round tick values covering [lo, hi].
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = (hi - lo).max(1e-300);
    let raw = span / 5.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step =
        [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * magnitude).find(|s| span / s <= 6.0).unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

fn label(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() >= 1e4 || v.abs() < 1e-3 {
        format!("{v:.1e}")
    } else {
        let s = format!("{v:.4}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    }
}

fn frame(out: &mut String, title: &str, xlabel: &str, ylabel: &str) {
    let _ = write!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{W}\" height=\"{H}\" viewBox=\"0 0 {W} {H}\" font-family=\"sans-serif\" font-size=\"12\">\n\
         <rect width=\"{W}\" height=\"{H}\" fill=\"white\"/>\n\
         <text x=\"{}\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">{}</text>\n\
         <text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>\n\
         <text transform=\"translate(18 {}) rotate(-90)\" text-anchor=\"middle\">{}</text>\n",
        (LEFT + W - RIGHT) / 2.0,
        escape(title),
        (LEFT + W - RIGHT) / 2.0,
        H - 14.0,
        escape(xlabel),
        (TOP + H - BOTTOM) / 2.0,
        escape(ylabel)
    );
}

struct Axes {
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    log_y: bool,
}

impl Axes {
    fn px(&self, x: f64) -> f64 {
        LEFT + (x - self.x0) / (self.x1 - self.x0) * (W - LEFT - RIGHT)
    }
    fn py(&self, y: f64) -> f64 {
        let (y, y0, y1) =
            if self.log_y { (y.log10(), self.y0.log10(), self.y1.log10()) } else { (y, self.y0, self.y1) };
        H - BOTTOM - (y - y0) / (y1 - y0) * (H - TOP - BOTTOM)
    }

    fn draw(&self, out: &mut String) {
        let (l, r, t, b) = (LEFT, W - RIGHT, TOP, H - BOTTOM);
        let _ = writeln!(
            out,
            "<rect x=\"{l}\" y=\"{t}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>",
            r - l,
            b - t
        );
        for x in ticks(self.x0, self.x1) {
            let px = self.px(x);
            let _ = writeln!(out, "<line x1=\"{px:.1}\" y1=\"{b}\" x2=\"{px:.1}\" y2=\"{t}\" stroke=\"#ddd\"/><text x=\"{px:.1}\" y=\"{}\" text-anchor=\"middle\">{}</text>", b + 16.0, label(x));
        }
        let yticks: Vec<f64> = if self.log_y {
            let (a, z) = (self.y0.log10().ceil() as i32, self.y1.log10().floor() as i32);
            (a..=z).map(|e| 10f64.powi(e)).collect()
        } else {
            ticks(self.y0, self.y1)
        };
        for y in yticks {
            let py = self.py(y);
            let _ = writeln!(out, "<line x1=\"{l}\" y1=\"{py:.1}\" x2=\"{r}\" y2=\"{py:.1}\" stroke=\"#ddd\"/><text x=\"{}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>", l - 6.0, py + 4.0, label(y));
        }
    }
}

fn range(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite() && (!log || *v > 0.0)) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return if log { (0.1, 1.0) } else { (0.0, 1.0) };
    }
    if log {
        (10f64.powf(lo.log10().floor()), 10f64.powf(hi.log10().ceil().max(lo.log10().floor() + 1.0)))
    } else if hi - lo < 1e-300 {
        (lo - 1.0, hi + 1.0)
    } else {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

pub fn line_plot(p: &LinePlot) -> String {
    let mut out = String::new();
    frame(&mut out, &p.title, &p.xlabel, &p.ylabel);
    let (x0, x1) = range(p.series.iter().flat_map(|s| s.x.iter().copied()), false);
    let (x0, x1) = {
        let lo = p.series.iter().flat_map(|s| s.x.first().copied()).fold(f64::INFINITY, f64::min);
        let hi = p.series.iter().flat_map(|s| s.x.last().copied()).fold(f64::NEG_INFINITY, f64::max);
        if lo.is_finite() && hi > lo {
            (lo, hi)
        } else {
            (x0, x1)
        }
    };
    let (y0, y1) = range(p.series.iter().flat_map(|s| s.y.iter().copied()), p.log_y);
    let axes = Axes { x0, x1, y0, y1, log_y: p.log_y };
    axes.draw(&mut out);
    for (k, s) in p.series.iter().enumerate() {
        let color = COLORS[k % COLORS.len()];
        // Thin long series to at most ~2000 points per line; SVG viewers stay fast.
        let stride = (s.x.len() / 2000).max(1);
        let mut d = String::new();
        let mut pen_down = false;
        for i in (0..s.x.len()).step_by(stride) {
            let (x, y) = (s.x[i], s.y[i]);
            if !y.is_finite() || (p.log_y && y <= 0.0) {
                pen_down = false;
                continue;
            }
            let _ = write!(d, "{}{:.1},{:.1} ", if pen_down { "L" } else { "M" }, axes.px(x), axes.py(y));
            pen_down = true;
        }
        let dash = if s.dashed { " stroke-dasharray=\"6 4\"" } else { "" };
        let _ = writeln!(out, "<path d=\"{d}\" fill=\"none\" stroke=\"{color}\" stroke-width=\"1.5\"{dash}/>");
        let ly = TOP + 16.0 + 18.0 * k as f64;
        let lx = W - RIGHT + 12.0;
        let _ = writeln!(
            out,
            "<line x1=\"{lx}\" y1=\"{ly}\" x2=\"{}\" y2=\"{ly}\" stroke=\"{color}\" stroke-width=\"2\"{dash}/><text x=\"{}\" y=\"{}\">{}</text>",
            lx + 24.0,
            lx + 30.0,
            ly + 4.0,
            escape(&s.name)
        );
    }
    out.push_str("</svg>\n");
    out
}

/// Diverging blue–white–red, symmetric about zero.
fn color(v: f64, limit: f64) -> String {
    let s = (v / limit).clamp(-1.0, 1.0);
    let (r, g, b) = if s >= 0.0 {
        (255.0, 255.0 * (1.0 - s), 255.0 * (1.0 - s))
    } else {
        (255.0 * (1.0 + s), 255.0 * (1.0 + s), 255.0)
    };
    format!("#{:02x}{:02x}{:02x}", r as u8, g as u8, b as u8)
}

pub fn heat_map(m: &HeatMap) -> String {
    let mut out = String::new();
    frame(&mut out, &m.title, &m.xlabel, &m.ylabel);
    let limit = m.z.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs())).max(1e-300);
    let (x0, x1) = (m.x[0], *m.x.last().unwrap());
    let (y0, y1) = (m.y[0], *m.y.last().unwrap());
    let axes = Axes { x0, x1, y0, y1, log_y: false };
    // At most ~600 columns: one rect per (time bin, position).
    let stride = (m.x.len() / 600).max(1);
    let cell_h = (H - TOP - BOTTOM) / m.y.len() as f64;
    for (i, row) in m.z.iter().enumerate() {
        let top = H - BOTTOM - (i + 1) as f64 * cell_h;
        for j in (0..m.x.len()).step_by(stride) {
            let left = axes.px(m.x[j]);
            let right = axes.px(m.x[(j + stride).min(m.x.len() - 1)]);
            let _ = write!(
                out,
                "<rect x=\"{left:.1}\" y=\"{top:.1}\" width=\"{:.2}\" height=\"{:.2}\" fill=\"{}\"/>",
                (right - left).max(0.5),
                cell_h + 0.2,
                color(row[j], limit)
            );
        }
        out.push('\n');
    }
    axes.draw(&mut out);
    let (bx, top, bottom) = (W - RIGHT + 30.0, TOP, H - BOTTOM);
    for k in 0..50 {
        let v = limit * (1.0 - 2.0 * k as f64 / 49.0);
        let y = top + (bottom - top) * k as f64 / 50.0;
        let _ = write!(
            out,
            "<rect x=\"{bx}\" y=\"{y:.1}\" width=\"18\" height=\"{:.1}\" fill=\"{}\"/>",
            (bottom - top) / 50.0 + 0.5,
            color(v, limit)
        );
    }
    let _ = writeln!(
        out,
        "\n<text x=\"{}\" y=\"{}\">{}</text><text x=\"{}\" y=\"{}\">{}</text><text x=\"{}\" y=\"{}\">{}</text>",
        bx + 24.0,
        top + 10.0,
        label(limit),
        bx + 24.0,
        bottom,
        label(-limit),
        bx - 6.0,
        top - 8.0,
        escape(&m.colorbar_label)
    );
    out.push_str("</svg>\n");
    out
}
