//! `cosim.plot` and `cosim.heatmap`: SVG figures below the output folder;
//! `cosim.view` and `cosim.animation`: recorded trials as a 3D page and a GIF.

use super::files::Output;
use super::runtime;
use super::system::known_options;
use super::trial::LuaTrial;
use crate::engine::Trial;
use crate::plot::{heat_map, line_plot, HeatMap, LinePlot, Series};
use crate::view::{self, Coordinate, Deflection, Pose, Shown, View};
use mlua::{Lua, Table, Value as LuaValue};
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
            write_view(&out, "cosim.view", &spec, &[], |v| view::html(v).map(String::into_bytes))
        })?,
    )?;
    let out = output.clone();
    cosim.set(
        "animation",
        lua.create_function(move |_, spec: Table| {
            let options = view::Animation {
                width: spec.get::<Option<u32>>("width")?.unwrap_or(480),
                height: spec.get::<Option<u32>>("height")?.unwrap_or(360),
                frames: spec.get::<Option<usize>>("frames")?.unwrap_or(60),
                delay: spec.get::<Option<u16>>("delay")?.unwrap_or(8),
            };
            write_view(&out, "cosim.animation", &spec, &["width", "height", "frames", "delay"], |v| {
                view::animation(v, &options)
            })
        })?,
    )?;
    Ok(())
}

const VIEW_OPTIONS: &[&str] =
    &["file", "title", "points", "deflection", "trials", "target", "exaggeration", "max_frames", "axis"];

/// A view's spec checked and read, drawn by `draw`, written to its file.
fn write_view(
    out: &Output,
    function: &str,
    spec: &Table,
    more_options: &[&str],
    draw: impl FnOnce(&View) -> fmi_import::Result<Vec<u8>>,
) -> mlua::Result<String> {
    let known: Vec<&str> = VIEW_OPTIONS.iter().chain(more_options).copied().collect();
    known_options(function, spec, &known)?;
    let file: String = spec.get::<Option<String>>("file")?.ok_or_else(|| runtime(format!("{function}: no file")))?;
    let trials = trials(function, spec)?;
    let view = view_of(function, spec, &trials)?;
    let bytes = draw(&view).map_err(|e| runtime(format!("{function}: {}", e.message)))?;
    out.write(&file, bytes)
}

/// The `trials` of a view: trials, or tables { trial = t, label = "..." }.
fn trials(function: &str, spec: &Table) -> mlua::Result<Vec<(String, Arc<Trial>)>> {
    let usage = || runtime(format!("{function}: trials = {{ trial, {{ trial = t, label = \"...\" }}, ... }}"));
    let list: Table = spec.get::<Option<Table>>("trials")?.ok_or_else(usage)?;
    list.sequence_values::<LuaValue>()
        .map(|entry| {
            let (data, label) = match entry? {
                LuaValue::UserData(data) => (data, None),
                LuaValue::Table(t) => match t.get::<LuaValue>("trial")? {
                    LuaValue::UserData(data) => (data, t.get::<Option<String>>("label")?),
                    _ => return Err(usage()),
                },
                _ => return Err(usage()),
            };
            let trial = data.borrow::<LuaTrial>().map_err(|_| usage())?;
            Ok((label.unwrap_or_else(|| format!("trial {}", trial.number)), Arc::clone(&trial.trial)))
        })
        .collect()
}

/// A view from its Lua table: `points` as { x, y, z } of numbers (fixed) or column
/// names; `deflection` with 1-based chain indices.
fn view_of<'a>(function: &str, spec: &Table, trials: &'a [(String, Arc<Trial>)]) -> mlua::Result<View<'a>> {
    let usage = || runtime(format!("{function}: points = {{ {{ x, y, z }}, ... }}, each a number or a column name"));
    let mut points = Vec::new();
    let list = spec.get::<Option<Table>>("points")?.ok_or_else(usage)?;
    for (k, point) in list.sequence_values::<LuaValue>().enumerate() {
        let LuaValue::Table(point) = point? else { return Err(usage()) };
        let coordinate = |axis: usize| -> mlua::Result<Coordinate> {
            match point.get::<LuaValue>(axis + 1)? {
                LuaValue::Number(x) => Ok(Coordinate::Fixed(x)),
                LuaValue::Integer(i) => Ok(Coordinate::Fixed(i as f64)),
                LuaValue::String(name) => Ok(Coordinate::Column(name.to_str()?.to_string())),
                other => Err(runtime(format!(
                    "{function}: points[{}][{}]: a number or a column name, not a {}",
                    k + 1,
                    axis + 1,
                    other.type_name()
                ))),
            }
        };
        points.push([coordinate(0)?, coordinate(1)?, coordinate(2)?]);
    }
    let index = |k: usize| {
        k.checked_sub(1).ok_or_else(|| runtime(format!("{function}: deflection's chain indices start at 1")))
    };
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
                .map(|p| {
                    <[f64; 3]>::try_from(p).map_err(|_| runtime(format!("{function}: target points are {{ x, y, z }}")))
                })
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
        axis: spec.get::<Option<bool>>("axis")?.unwrap_or(false),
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
