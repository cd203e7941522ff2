//! `cosim`: a Lua-scripted FMI 2.0 co-simulation master for any Co-Simulation FMU.
//! [`engine`] steps units (FMUs imported with `fmi-import`) and knows no Lua;
//! [`script`] is the Lua API over it; [`check`] is the compliance checker; [`plot`]
//! draws figures; [`results`] writes result tables as CSV and Parquet; [`task`] is the task contract of `cosim run`; `main.rs` is the command line.

pub mod check;
pub mod engine;
pub mod plot;
pub mod results;
pub mod script;
pub mod ssp;
pub mod task;
pub mod view;
