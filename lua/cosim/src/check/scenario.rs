//! What a runtime scenario is, and the two versions' tables of them ([`super::fmi2`],
//! [`super::fmi3`]): a scenario's name is unique within its version's table.

use super::subject::Subject;
use super::{Check, Checked};
use fmi_import::Interface;
use std::path::Path;

/// How a scenario runs: on the archive alone, or on the loaded FMU.
pub enum Run {
    Archive(fn(&Path) -> Checked),
    Subject(fn(&Subject) -> Checked),
}

/// A runtime scenario: its name (the child's argument), what it reports, and how.
pub struct Scenario {
    pub name: &'static str,
    pub checks: &'static [Check],
    pub run: Run,
    /// It needs more than one instance in one process (skipped for an FMU that
    /// declares canBeInstantiatedOnlyOncePerProcess).
    pub several_instances: bool,
    /// The interface it drives (it runs when the FMU declares it), or None for a
    /// scenario of the common functions, which drives Co-Simulation if the FMU
    /// declares it, else Model Exchange.
    pub interface: Option<Interface>,
}

/// The id of each version's first check, the binary's exports: when it does not pass,
/// nothing else can run, but for an FMI 3.0 binary that loads and only lacks
/// functions (the importer binds those it has; the master runs such an FMU).
pub const EXPORTS: &str = "exports";

/// How the exports check's detail starts when functions are missing.
pub const MISSING: &str = "missing: ";

/// The FMI version whose table a scenario is from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    pub fn scenarios(self) -> &'static [Scenario] {
        match self {
            Version::Fmi2 => super::fmi2::SCENARIOS,
            Version::Fmi3 => super::fmi3::SCENARIOS,
        }
    }

    /// As the child's command line names it.
    pub fn number(self) -> &'static str {
        match self {
            Version::Fmi2 => "2",
            Version::Fmi3 => "3",
        }
    }

    pub fn parse(number: &str) -> Option<Version> {
        [Version::Fmi2, Version::Fmi3].into_iter().find(|v| v.number() == number)
    }

    pub fn scenario(self, name: &str) -> Option<&'static Scenario> {
        self.scenarios().iter().find(|s| s.name == name)
    }
}
