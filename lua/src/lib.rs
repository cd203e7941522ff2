//! `cosim`: a Lua-scripted FMI 2.0 co-simulation master for any Co-Simulation FMU.
//! [`engine`] steps FMUs (importing them with `fmi2-import`); [`script`] exposes it
//! to Lua; [`plot`] draws figures; [`check`] is the compliance checker.

pub mod check;
pub mod engine;
pub mod plot;
pub mod script;
pub mod signal;
