//! `cosim`: a Lua-scripted FMI 2.0 co-simulation master for any Co-Simulation FMU.
//! [`engine`] steps FMUs (importing them with `fmi2-import`); [`script`] exposes it
//! to Lua.

pub mod engine;
pub mod script;
