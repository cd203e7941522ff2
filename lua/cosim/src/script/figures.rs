//! `cosim.plot` and `cosim.heatmap`: SVG figures below the output folder;
//! `cosim.view` and `cosim.animation`: recorded trials as a 3D page and a GIF.

use super::files::Output;
use super::runtime;
use super::system::known_options;
use super::trial::LuaTrial;
use crate::engine::Trial;
use crate::plot::{heat_map, line_plot, HeatMap, LinePlot, Series};
use crate::view::{self, Coordinate, Deflection, Pose, Shown, View};
use mlua::{AnyUserData, Lua, Table, Value as LuaValue};
use std::sync::Arc;

pub fn register(lua: &Lua, cosim: &Table, output: &Output) -> mlua::Result<()> {
    let out = output.clone();
    cosim.set(
        "plot",
        lua.create_function(move |_, spec: Table| out.write(&spec.get::<String>("file")?, line_plot(&plot(&spec)?)))?,
    )?;
    let out = output.clone();
    cosim.set(
        "heatmap",
        lua.create_function(move |_, spec: Table| out.write(&spec.get::<String>("file")?, heat_map(&heatmap(&spec)?)))?,
    )?;
    let out = output.clone();
    cosim.set(
        "view",
        lua.create_function(move |_, spec: Table| {
            known_options("cosim.view", &spec, VIEW_OPTIONS)?;
            let trials = trials(&spec)?;
            let page = view::html(&view_of(&spec, &trials)?).map_err(|e| runtime(e.message.clone()))?;
            out.write(&spec.get::<String>("file")?, page)
        })?,
    )?;
    let out = output.clone();
    cosim.set(
        "animation",
        lua.create_function(move |_, spec: Table| {
            let mut known = VIEW_OPTIONS.to_vec();
            known.extend(["width", "height", "frames", "delay"]);
            known_options("cosim.animation", &spec, &known)?;
            let trials = trials(&spec)?;
            let options = view::Animation {
                width: spec.get::<Option<u32>>("width")?.unwrap_or(480),
                height: spec.get::<Option<u32>>("height")?.unwrap_or(360),
                frames: spec.get::<Option<usize>>("frames")?.unwrap_or(60),
                delay: spec.get::<Option<u16>>("delay")?.unwrap_or(8),
            };
            let gif = view::animation(&view_of(&spec, &trials)?, &options).map_err(|e| runtime(e.message.clone()))?;
            out.write(&spec.get::<String>("file")?, gif)
        })?,
    )?;
    Ok(())
}

const VIEW_OPTIONS: &[&str] =
    &["file", "title", "points", "deflection", "trials", "target", "exaggeration", "max_frames"];

/// The `trials` of a view: trials, or tables { trial = t, label = "..." }.
fn trials(spec: &Table) -> mlua::Result<Vec<(String, Arc<Trial>)>> {
    let list: Table = spec.get("trials").map_err(|_| runtime("a view needs trials = { trial, ... }"))?;
    list.sequence_values::<LuaValue>()
        .map(|entry| {
            let (data, label) = match entry? {
                LuaValue::UserData(data) => (data, None),
                LuaValue::Table(t) => (t.get::<AnyUserData>("trial")?, t.get::<Option<String>>("label")?),
                other => return Err(runtime(format!("trials: expected a trial, got a {}", other.type_name()))),
            };
            let trial = data.borrow::<LuaTrial>()?;
            Ok((label.unwrap_or_else(|| format!("trial {}", trial.number)), Arc::clone(&trial.trial)))
        })
        .collect()
}

/// A view from its Lua table: `points` as { x, y, z } of numbers (fixed) or column
/// names; `deflection` with 1-based chain indices.
fn view_of<'a>(spec: &Table, trials: &'a [(String, Arc<Trial>)]) -> mlua::Result<View<'a>> {
    let mut points = Vec::new();
    for (k, point) in spec.get::<Table>("points")?.sequence_values::<Table>().enumerate() {
        let point = point?;
        let coordinate = |axis: usize| -> mlua::Result<Coordinate> {
            match point.get::<LuaValue>(axis + 1)? {
                LuaValue::Number(x) => Ok(Coordinate::Fixed(x)),
                LuaValue::Integer(i) => Ok(Coordinate::Fixed(i as f64)),
                LuaValue::String(name) => Ok(Coordinate::Column(name.to_str()?.to_string())),
                other => Err(runtime(format!(
                    "points[{}][{}]: a number or a column name, not a {}",
                    k + 1,
                    axis + 1,
                    other.type_name()
                ))),
            }
        };
        points.push([coordinate(0)?, coordinate(1)?, coordinate(2)?]);
    }
    let index = |k: usize| k.checked_sub(1).ok_or_else(|| runtime("deflection: chain indices start at 1"));
    let deflection = match spec.get::<Option<Table>>("deflection")? {
        None => None,
        Some(d) => Some(Deflection {
            root: index(d.get("root")?)?,
            stations: d.get::<Vec<usize>>("stations")?.into_iter().map(index).collect::<mlua::Result<_>>()?,
            arc: d.get("arc")?,
            columns: d.get("columns")?,
        }),
    };
    let target = match spec.get::<Option<Table>>("target")? {
        None => None,
        Some(t) => Some(Pose {
            label: t.get::<Option<String>>("label")?.unwrap_or_else(|| "target".into()),
            points: t
                .get::<Vec<Vec<f64>>>("points")?
                .into_iter()
                .map(|p| <[f64; 3]>::try_from(p).map_err(|_| runtime("target points are { x, y, z }")))
                .collect::<mlua::Result<_>>()?,
        }),
    };
    Ok(View {
        title: text(spec, "title")?,
        points,
        deflection,
        trials: trials.iter().map(|(label, trial)| Shown { label: label.clone(), trial }).collect(),
        target,
        exaggeration: spec.get::<Option<f64>>("exaggeration")?.unwrap_or(1.0),
        max_frames: spec.get::<Option<usize>>("max_frames")?.unwrap_or(2000),
    })
}

fn plot(spec: &Table) -> mlua::Result<LinePlot> {
    let mut series = Vec::new();
    for s in spec.get::<Table>("series")?.sequence_values::<Table>() {
        let s = s?;
        series.push(Series {
            name: text(&s, "name")?,
            x: s.get("x")?,
            y: s.get("y")?,
            dashed: s.get::<Option<bool>>("dashed")?.unwrap_or(false),
        });
    }
    Ok(LinePlot {
        title: text(spec, "title")?,
        xlabel: text(spec, "xlabel")?,
        ylabel: text(spec, "ylabel")?,
        log_y: spec.get::<Option<bool>>("log")?.unwrap_or(false),
        series,
    })
}

fn heatmap(spec: &Table) -> mlua::Result<HeatMap> {
    let x: Vec<f64> = spec.get("x")?;
    let y: Vec<f64> = spec.get("y")?;
    let z: Vec<Vec<f64>> = spec.get("z")?;
    if x.is_empty() || y.is_empty() || z.len() != y.len() || z.iter().any(|row| row.len() != x.len()) {
        return Err(runtime("heatmap: z needs one row of #x values per y"));
    }
    Ok(HeatMap {
        title: text(spec, "title")?,
        xlabel: text(spec, "xlabel")?,
        ylabel: text(spec, "ylabel")?,
        colorbar_label: text(spec, "label")?,
        x,
        y,
        z,
    })
}

/// An optional text field of a figure's table, "" when absent.
fn text(table: &Table, key: &str) -> mlua::Result<String> {
    Ok(table.get::<Option<String>>(key)?.unwrap_or_default())
}
