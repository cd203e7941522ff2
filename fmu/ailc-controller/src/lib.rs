//! AILCController: the adaptive iterative learning controller of Zhang et al. (2022)
//! as an FMI 2.0 Co-Simulation FMU. `law` is the control law (eqs. 10–18), `memory`
//! the trial memory and its file, `fmu` the variable table and FMI binding.

pub mod fmu;
pub mod law;
pub mod memory;

pub use fmu::Controller;

/// Model-specific part of the FMU's documentation/index.html.
pub const DOCUMENTATION: &str = include_str!("../doc/intro.html");

fmi_export::export_fmi2!(fmu::Controller);
fmi_export::export_fmi3!(fmu::Controller);
