//! The continuous state vector a model's table declares: the variables its state
//! derivatives name (`Kind::Real`'s `derivative`), in the order of those derivatives in
//! the table, which is also the order of ModelStructure's derivatives in every version.

use crate::{Model, Variable};

/// The state derivatives of the table, in its order: the order of the state vector.
pub fn derivatives<M: Model>() -> impl Iterator<Item = (usize, &'static Variable<M>)> {
    M::variables().iter().enumerate().filter(|(_, v)| v.derivative_of().is_some())
}

/// The number of continuous states.
pub fn count<M: Model>() -> usize {
    derivatives::<M>().count()
}

/// The state variables, in the order of the state vector.
pub fn states<M: Model>() -> impl Iterator<Item = &'static Variable<M>> {
    derivatives::<M>().map(|(_, d)| {
        let name = d.derivative_of().expect("a derivative");
        M::variables().iter().find(|v| v.name == name).expect("a derivative names a variable of the table")
    })
}
