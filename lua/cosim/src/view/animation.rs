//! A view as an animated GIF, for pages that cannot run a viewer (a README): the
//! chain's points projected orthographically along the page's default camera
//! direction, in its colours, drawn by tiny-skia and encoded by the gif crate. The first trial is
//! ghosted under the last, the target pose under both. Deterministic: the same view
//! gives the same bytes.

use super::{Frames, View, BACKGROUND, EYE, FIXED, FLOOR, GHOST, SHOWN, TARGET};
use fmi_import::{Error, Result};
use tiny_skia::{Color, LineCap, Paint, PathBuilder, Pixmap, Stroke, Transform};

pub struct Animation {
    pub width: u32,
    pub height: u32,
    /// Frames over the last trial's time span, evenly spaced.
    pub frames: usize,
    /// Time per frame, in hundredths of a second (GIF's unit).
    pub delay: u16,
}

const GRID: [u8; 3] = [0xdc, 0xdc, 0xdc];

/// Frames are drawn one at a time; this bounds width × height × frames (a few MB per
/// frame at most, and the GIF itself).
const MAX_SIDE: u32 = 4096;
const MAX_FRAMES: usize = 5000;
/// The palette learns from this many frames spread over the animation.
const PALETTE_FRAMES: usize = 12;

/// Orthographic projection onto the screen: right and up vectors of the camera.
struct Projection {
    right: [f64; 3],
    up: [f64; 3],
    scale: f64,
    offset: [f64; 2],
    height: f64,
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn normalized(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    a.map(|x| x / n)
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

impl Projection {
    /// Fits `points` into width × height with a margin.
    fn fitting(points: &[[f64; 3]], width: u32, height: u32) -> Projection {
        let forward = normalized(EYE.map(|x| -x));
        let right = normalized(cross(forward, [0.0, 0.0, 1.0]));
        let up = cross(right, forward);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for &p in points {
            let uv = [dot(p, right), dot(p, up)];
            for a in 0..2 {
                lo[a] = lo[a].min(uv[a]);
                hi[a] = hi[a].max(uv[a]);
            }
        }
        let margin = 0.08;
        let span = [(hi[0] - lo[0]).max(1e-9), (hi[1] - lo[1]).max(1e-9)];
        let scale =
            ((1.0 - 2.0 * margin) * f64::from(width) / span[0]).min((1.0 - 2.0 * margin) * f64::from(height) / span[1]);
        // Centred.
        let offset = [
            f64::from(width) / 2.0 - scale * (lo[0] + hi[0]) / 2.0,
            f64::from(height) / 2.0 - scale * (lo[1] + hi[1]) / 2.0,
        ];
        Projection { right, up, scale, offset, height: f64::from(height) }
    }

    fn screen(&self, p: [f64; 3]) -> (f32, f32) {
        let x = self.offset[0] + self.scale * dot(p, self.right);
        let y = self.height - (self.offset[1] + self.scale * dot(p, self.up));
        (x as f32, y as f32)
    }
}

fn paint(rgb: [u8; 3], alpha: u8) -> Paint<'static> {
    let mut paint = Paint::default();
    paint.set_color_rgba8(rgb[0], rgb[1], rgb[2], alpha);
    paint.anti_alias = true;
    paint
}

fn line(pixmap: &mut Pixmap, projection: &Projection, a: [f64; 3], b: [f64; 3], width: f32, paint: &Paint) {
    let (a, b) = (projection.screen(a), projection.screen(b));
    let mut path = PathBuilder::new();
    path.move_to(a.0, a.1);
    path.line_to(b.0, b.1);
    if let Some(path) = path.finish() {
        let stroke = Stroke { width, line_cap: LineCap::Round, ..Stroke::default() };
        pixmap.stroke_path(&path, paint, &stroke, Transform::identity(), None);
    }
}

/// How a chain is drawn: links, then (opaque chains) the joints.
struct Style {
    rgb: [u8; 3],
    alpha: u8,
    width: f32,
}

fn chain(pixmap: &mut Pixmap, projection: &Projection, points: &[[f64; 3]], style: &Style, joints: &[usize]) {
    let &Style { rgb, alpha, width } = style;
    let paint = paint(rgb, alpha);
    // One path for the whole chain, so a translucent chain does not darken its joints.
    let mut path = PathBuilder::new();
    for (k, &p) in points.iter().enumerate() {
        let (x, y) = projection.screen(p);
        if k == 0 {
            path.move_to(x, y);
        } else {
            path.line_to(x, y);
        }
    }
    if let Some(path) = path.finish() {
        let stroke =
            Stroke { width, line_cap: LineCap::Round, line_join: tiny_skia::LineJoin::Round, ..Stroke::default() };
        pixmap.stroke_path(&path, &paint, &stroke, Transform::identity(), None);
    }
    if alpha == 255 {
        let joint = self::paint(rgb.map(|c| c / 2), 255);
        for &k in joints {
            let (x, y) = projection.screen(points[k]);
            if let Some(circle) = PathBuilder::from_circle(x, y, 0.6 * width) {
                pixmap.fill_path(&circle, &joint, tiny_skia::FillRule::Winding, Transform::identity(), None);
            }
        }
    }
}

/// The animation's GIF bytes.
pub fn animation(view: &View, options: &Animation) -> Result<Vec<u8>> {
    let (w, h) = (options.width, options.height);
    if !(2..=MAX_FRAMES).contains(&options.frames) || !(16..=MAX_SIDE).contains(&w) || !(16..=MAX_SIDE).contains(&h) {
        return Err(Error::new(format!(
            "needs 2 to {MAX_FRAMES} frames of 16 to {MAX_SIDE} pixels a side, got {} of {w} × {h}",
            options.frames
        )));
    }
    let trials = view.frames()?;
    let shown = trials.last().expect("view.check: at least one trial");
    let ghost = (trials.len() > 1).then(|| &trials[0]);
    let deflection = view.deflection.as_ref();
    let factor = view.exaggeration;

    let (t0, t1) = (shown.time[0], shown.time[shown.time.len() - 1]);
    let times: Vec<f64> =
        (0..options.frames).map(|j| t0 + (t1 - t0) * j as f64 / (options.frames - 1) as f64).collect();
    let pose = |f: &Frames, t: f64| f.exaggerated(f.nearest(t), factor, deflection);

    // Fit everything any frame draws, the floor's corners (and the origin) included.
    let mut extent: Vec<[f64; 3]> = vec![[0.0; 3]];
    for &t in &times {
        extent.extend(pose(shown, t));
        if let Some(g) = ghost {
            extent.extend(pose(g, t));
        }
    }
    if let Some(target) = &view.target {
        extent.extend(&target.points);
    }
    let (floor, corners) = floor_of(&extent);
    extent.extend(&corners);
    let projection = Projection::fitting(&extent, w, h);

    // The still part: background, floor grid, the axis, the target.
    let mut still = Pixmap::new(w, h).ok_or_else(|| Error::new("no pixmap"))?;
    still.fill(Color::from_rgba8(BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 255));
    let grid = paint(GRID, 255);
    for k in 0..=8 {
        let s = k as f64 / 8.0;
        let lerp = |a: [f64; 3], b: [f64; 3]| [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), floor];
        line(&mut still, &projection, lerp(corners[0], corners[1]), lerp(corners[3], corners[2]), 1.0, &grid);
        line(&mut still, &projection, lerp(corners[0], corners[3]), lerp(corners[1], corners[2]), 1.0, &grid);
    }
    let width = (0.018 * f64::from(w.min(h))).max(3.0) as f32;
    if view.axis {
        line(&mut still, &projection, [0.0, 0.0, floor], [0.0, 0.0, 0.0], 1.6 * width, &paint(FIXED, 255));
    }
    // Joints where the chain is not a bending segment's inner station (as viewer.js).
    let inner: Vec<usize> = deflection.map_or(Vec::new(), |d| d.stations[..d.stations.len() - 1].to_vec());
    let joints: Vec<usize> = (0..view.points.len()).filter(|k| !inner.contains(k)).collect();
    if let Some(target) = &view.target {
        chain(&mut still, &projection, &target.points, &Style { rgb: TARGET, alpha: 110, width }, &joints);
    }
    let picture = |t: f64| {
        let mut pixmap = still.clone();
        if let Some(g) = ghost {
            chain(&mut pixmap, &projection, &pose(g, t), &Style { rgb: GHOST, alpha: 120, width }, &joints);
        }
        chain(&mut pixmap, &projection, &pose(shown, t), &Style { rgb: SHOWN, alpha: 255, width }, &joints);
        pixmap
    };
    let size = (u16::try_from(w).expect("at most MAX_SIDE"), u16::try_from(h).expect("at most MAX_SIDE"));
    encode(&times, picture, size, options.delay).map_err(|e| Error::new(format!("GIF: {e}")))
}

/// The frames as one GIF with one palette: the first whole, each later one as the
/// rectangle where it differs from the one before (kept under it). Drawn one at a
/// time; the palette learns from a few frames spread over all of them.
fn encode(
    times: &[f64],
    picture: impl Fn(f64) -> Pixmap,
    (width, height): (u16, u16),
    delay: u16,
) -> std::result::Result<Vec<u8>, gif::EncodingError> {
    // Opaque everywhere (the background is), so premultiplied RGBA is plain RGBA.
    let step = times.len().div_ceil(PALETTE_FRAMES);
    let sample: Vec<u8> = times.iter().step_by(step).flat_map(|&t| picture(t).data().to_vec()).collect();
    let quantizer = color_quant::NeuQuant::new(10, 256, &sample);
    let mut bytes = Vec::new();
    {
        let mut encoder = gif::Encoder::new(&mut bytes, width, height, &quantizer.color_map_rgb())?;
        encoder.set_repeat(gif::Repeat::Infinite)?;
        let (w, h) = (usize::from(width), usize::from(height));
        let mut before: Option<Vec<u8>> = None;
        for &t in times {
            let frame: Vec<u8> = picture(t).data().chunks_exact(4).map(|px| quantizer.index_of(px) as u8).collect();
            // The changed rectangle (the whole first frame; one pixel if nothing changed).
            let (mut x0, mut y0, mut x1, mut y1) = (0, 0, w - 1, h - 1);
            if let Some(before) = &before {
                (x0, y0, x1, y1) = (w, h, 0, 0);
                for i in (0..w * h).filter(|&i| frame[i] != before[i]) {
                    let (x, y) = (i % w, i / w);
                    (x0, y0, x1, y1) = (x0.min(x), y0.min(y), x1.max(x), y1.max(y));
                }
                if x0 > x1 {
                    (x0, y0, x1, y1) = (0, 0, 0, 0);
                }
            }
            let part = gif::Frame {
                left: x0 as u16,
                top: y0 as u16,
                width: (x1 - x0 + 1) as u16,
                height: (y1 - y0 + 1) as u16,
                buffer: (y0..=y1)
                    .flat_map(|y| frame[y * w + x0..=y * w + x1].iter().copied())
                    .collect::<Vec<u8>>()
                    .into(),
                delay,
                dispose: gif::DisposalMethod::Keep,
                ..gif::Frame::default()
            };
            encoder.write_frame(&part)?;
            before = Some(frame);
        }
    }
    Ok(bytes)
}

/// A floor below everything, and its corners around the points' footprint.
fn floor_of(points: &[[f64; 3]]) -> (f64, [[f64; 3]; 4]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in points {
        for a in 0..3 {
            lo[a] = lo[a].min(p[a]);
            hi[a] = hi[a].max(p[a]);
        }
    }
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(hi[2] - lo[2]).max(0.1);
    let floor = lo[2].min(0.0) - FLOOR * size;
    let (cx, cy, half) = ((lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, 0.6 * size);
    let corners = [
        [cx - half, cy - half, floor],
        [cx + half, cy - half, floor],
        [cx + half, cy + half, floor],
        [cx - half, cy + half, floor],
    ];
    (floor, corners)
}
