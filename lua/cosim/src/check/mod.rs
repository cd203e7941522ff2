//! `cosim check FMU`: a runtime compliance checker for any FMI 2.0 or 3.0 FMU, Co-Simulation
//! and Model Exchange.
//!
//! Static checks (archive, modelDescription, the binary's presence) run here, in this
//! process; every runtime scenario runs in a child process ([`protocol`]), from the
//! table of the FMU's version ([`fmi2`], [`fmi3`]; most scenarios are shared by both:
//! [`common`], [`co_simulation`], [`model_exchange`], driving a [`subject::Subject`]), so a crash, abort, hang or exit becomes a failure naming the
//! signal and the last FMI call, and never takes the checker down. Each finding
//! names the part of the standard it checks; findings that are policy beyond the
//! standard are marked and can be switched off with `--no-policy`. [`report`] writes
//! them as text, JSON or JUnit XML.

mod channel;
mod co_simulation;
mod common;
mod fmi2;
mod fmi3;
mod model_exchange;
mod protocol;
pub mod report;
mod scenario;
mod subject;

pub use common::restore_child;
pub use protocol::child;
use scenario::Version;

use fmi_import::archive;
use fmi_import::description::{ModelDescription, Validation};
use std::path::Path;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Pass,
    Fail,
    Skip,
}

impl Outcome {
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Pass => "PASS",
            Outcome::Fail => "FAIL",
            Outcome::Skip => "SKIP",
        }
    }

    pub fn parse(name: &str) -> Option<Outcome> {
        [Outcome::Pass, Outcome::Fail, Outcome::Skip].into_iter().find(|o| o.name() == name)
    }
}

/// One check: its id, the part of the standard it checks, and whether it is policy
/// beyond the standard.
#[derive(Debug, Clone, Copy)]
pub struct Check {
    pub id: &'static str,
    pub section: &'static str,
    pub policy: bool,
}

impl Check {
    /// A check of the standard's rules.
    pub const fn standard(id: &'static str, section: &'static str) -> Check {
        Check { id, section, policy: false }
    }

    /// A check of policy beyond the standard.
    pub const fn policy(id: &'static str, section: &'static str) -> Check {
        Check { id, section, policy: true }
    }

    pub fn finding(&self, outcome: Outcome, detail: impl Into<String>) -> Finding {
        Finding {
            id: self.id.into(),
            section: self.section.into(),
            outcome,
            policy: self.policy,
            detail: detail.into(),
            seconds: None,
        }
    }
}

/// What a runtime scenario returns: an error is a failure of the scenario as a whole.
type Checked = fmi_import::Result<()>;

#[derive(Debug, Clone)]
pub struct Finding {
    pub id: String,
    pub section: String,
    pub outcome: Outcome,
    pub policy: bool,
    pub detail: String,
    /// For a runtime check: how long its scenario took, s.
    pub seconds: Option<f64>,
}

pub struct Options {
    pub policy: bool,
}

const ARCHIVE: Check = Check::standard("archive", "FMI 2.0 §2.3, FMI 3.0 §2.5 (FMU distribution, zip)");
const MODEL_DESCRIPTION: Check =
    Check::standard("model_description", "FMI 2.0 §2.2, FMI 3.0 §2.4 (modelDescription.xml rules)");
const MODEL_STRUCTURE: Check =
    Check::standard("model_structure", "FMI 2.0 §2.2.8, FMI 3.0 §2.4.8 (InitialUnknowns), §2.2.7 (names)");
const MODEL_CONSISTENCY: Check = Check::standard(
    "model_consistency",
    "FMI 2.0 §2.2.7, §2.2.8, FMI 3.0 §2.4.7, §2.4.8 (alias sets, start in range, unique names, ModelStructure order, DefaultExperiment)",
);
const INITIAL_DEPENDENCIES: Check =
    Check::policy("initial_dependencies", "FMI 2.0 §2.2.8, FMI 3.0 §2.4.8 (InitialUnknowns dependencies)");
const CO_SIMULATION: Check =
    Check::standard("co_simulation", "FMI 2.0 §2.2.1, FMI 3.0 §2.4.1 (a CoSimulation or ModelExchange element)");
const BINARY: Check = Check::standard("binary", "FMI 2.0 §2.3 (binaries/linux64/<modelIdentifier>.so)");
const BINARY3: Check = Check::standard("binary", "FMI 3.0 §2.5.1.4 (binaries/x86_64-linux/<modelIdentifier>.so)");
/// An FMI 3.0 FMU that offers Scheduled Execution only: its runtime is not checked.
const SCHEDULED_EXECUTION: Check =
    Check::standard("runtime", "FMI 3.0 §5 (Scheduled Execution, which cosim check does not drive)");

/// Runs every check on one FMU.
pub fn check(path: &Path, options: &Options) -> Vec<Finding> {
    let mut findings = Vec::new();
    let declared = static_checks(path, &mut findings);
    switch_off(&mut findings, options);
    if let Some((declared, version)) = declared {
        for scenario in version.scenarios() {
            if scenario.interface.is_some_and(|i| !declared.contains(&i)) {
                continue;
            }
            // A scenario that would report only switched-off checks is not started.
            if !options.policy && scenario.checks.iter().all(|c| c.policy) {
                findings.extend(scenario.checks.iter().map(not_run));
                continue;
            }
            let mut found = protocol::run_scenario(path, version, scenario, options.policy);
            switch_off(&mut found, options);
            // Policy checks whose probes were not made.
            let unreported: Vec<Finding> = scenario
                .checks
                .iter()
                .filter(|c| !found.iter().any(|f| f.id == c.id) && c.policy && !options.policy)
                .map(not_run)
                .collect();
            found.extend(unreported);
            // A binary that cannot be loaded, or (FMI 2.0, whose importer binds them all)
            // lacks functions, leaves nothing to run: one failure, not one per scenario.
            let unloadable = found.iter().any(|f| {
                f.id == scenario::EXPORTS
                    && f.outcome != Outcome::Pass
                    && (version == Version::Fmi2 || !f.detail.starts_with(scenario::MISSING))
            });
            findings.extend(found);
            if unloadable {
                break;
            }
        }
    }
    findings
}

/// A switched-off check that was not run at all.
fn not_run(check: &Check) -> Finding {
    Finding { seconds: Some(0.0), ..check.finding(Outcome::Skip, "not run: policy checks off") }
}

/// With policy checks off, the policy findings of what ran are skipped, saying what
/// they found.
fn switch_off(findings: &mut [Finding], options: &Options) {
    if !options.policy {
        for f in findings.iter_mut().filter(|f| f.policy) {
            f.outcome = Outcome::Skip;
            f.detail = format!("policy check switched off ({})", f.detail);
        }
    }
}

/// The archive, the modelDescription and the binary's presence (no FMU code runs in
/// the checker): the interfaces the FMU declares and its version, or None when a
/// failure leaves nothing to run (then the list ends).
fn static_checks(path: &Path, findings: &mut Vec<Finding>) -> Option<(Vec<fmi_import::Interface>, Version)> {
    let extracted = match archive::extract(path) {
        Ok(e) => {
            findings.push(ARCHIVE.finding(Outcome::Pass, "extracts safely"));
            e
        }
        Err(e) => {
            findings.push(ARCHIVE.finding(Outcome::Fail, e.to_string()));
            return None;
        }
    };
    // Every problem is listed, as fmpy validate does; harmless ones leave the FMU
    // runnable, so the later checks still run.
    let md = match ModelDescription::read_with(&extracted.root().join("modelDescription.xml"), Validation::Lenient) {
        Ok((md, problems)) if problems.is_empty() => {
            findings.push(MODEL_DESCRIPTION.finding(Outcome::Pass, format!("{} variables", md.variables.len())));
            md
        }
        Ok((md, problems)) => {
            findings.push(MODEL_DESCRIPTION.finding(Outcome::Fail, problems.join("; ")));
            md
        }
        Err(e) => {
            findings.push(MODEL_DESCRIPTION.finding(Outcome::Fail, e.to_string()));
            return None;
        }
    };
    let lint = md.lint();
    findings.push(if lint.is_empty() {
        MODEL_STRUCTURE.finding(Outcome::Pass, "InitialUnknowns complete, names clean")
    } else {
        MODEL_STRUCTURE.finding(Outcome::Fail, lint.join("; "))
    });
    // Without the attribute an initial unknown depends on every known (2.2.8): legal,
    // but a master must then assume each initial output depends on every input.
    let undeclared: Vec<&str> = md
        .initial_unknowns
        .iter()
        .filter(|u| u.dependencies.is_none())
        .map(|u| md.variables.get(u.index.wrapping_sub(1)).map_or("?", |v| v.name.as_str()))
        .collect();
    findings.push(if undeclared.is_empty() {
        INITIAL_DEPENDENCIES
            .finding(Outcome::Pass, format!("{} initial unknowns declare theirs", md.initial_unknowns.len()))
    } else {
        INITIAL_DEPENDENCIES.finding(
            Outcome::Fail,
            format!(
                "{} of {} InitialUnknowns without dependencies ({}): every output then depends on every input at \
                 initialization; masters may see false loops",
                undeclared.len(),
                md.initial_unknowns.len(),
                undeclared.join(", ")
            ),
        )
    });
    let inconsistent = md.consistency();
    findings.push(if inconsistent.is_empty() {
        MODEL_CONSISTENCY.finding(Outcome::Pass, "alias sets, ranges, names, ModelStructure order, DefaultExperiment")
    } else {
        MODEL_CONSISTENCY.finding(Outcome::Fail, inconsistent.join("; "))
    });
    use fmi_import::Interface;
    let identifiers: Vec<(Interface, String)> = [Interface::CoSimulation, Interface::ModelExchange]
        .into_iter()
        .filter_map(|i| md.model_identifier(i).map(|id| (i, id.to_string())))
        .collect();
    if identifiers.is_empty() && md.scheduled_execution {
        findings.push(SCHEDULED_EXECUTION.finding(Outcome::Skip, "not run: the FMU offers Scheduled Execution only"));
        return None;
    }
    if identifiers.is_empty() {
        findings
            .push(CO_SIMULATION.finding(Outcome::Fail, "neither a CoSimulation nor a ModelExchange element (§2.2.1)"));
        return None;
    }
    let (platform, binary) = if md.is_fmi3() { ("x86_64-linux", BINARY3) } else { ("linux64", BINARY) };
    let missing: Vec<String> = identifiers
        .iter()
        .filter(|(_, id)| !extracted.root().join(format!("binaries/{platform}/{id}.so")).is_file())
        .map(|(i, id)| format!("binaries/{platform}/{id}.so ({}) is missing", i.name()))
        .collect();
    if !missing.is_empty() {
        findings.push(binary.finding(Outcome::Fail, missing.join("; ")));
        return None;
    }
    findings.push(binary.finding(Outcome::Pass, "present"));
    let version = if md.is_fmi3() { Version::Fmi3 } else { Version::Fmi2 };
    Some((identifiers.into_iter().map(|(interface, _)| interface).collect(), version))
}
