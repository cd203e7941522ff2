//! The plant's physics, free of FMI: the model of `shared/docs/model.md` and its
//! time integration.

pub mod arm;
pub mod gauss;
pub mod modes;
pub mod ode;
pub mod plant;
pub mod trig;
