//! RigidFlexManipulator3D: the plant of Zhang et al. (2022) as an FMI 2.0
//! Co-Simulation and Model Exchange FMU. `physics` holds the model and knows nothing of FMI; `fmu`
//! holds the variable table and binds the model to the export layer.

pub mod fmu;
pub mod physics;

pub use fmu::Plant;

/// Model-specific part of the FMU's documentation/index.html.
pub const DOCUMENTATION: &str = include_str!("../doc/intro.html");

fmi_export::export_fmi2!(fmu::Plant, ModelExchange);
fmi_export::export_fmi3!(fmu::Plant, ModelExchange);
