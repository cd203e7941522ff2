//! The runtime scenarios of an FMI 2.0 FMU, in the one table they are listed in:
//! every scenario with the checks it reports, each check with its id, the part of
//! FMI 2.0 it checks and whether it is policy beyond the standard. Most scenarios are
//! the versions' shared ones ([`super::common`], [`super::co_simulation`],
//! [`super::model_exchange`]); FMI 2.0's own raw probes live here: [`common`] (§2.1,
//! the exports and platform) and [`co_simulation`] (§4.2, the forbidden calls and bad
//! arguments).

mod co_simulation;
mod common;

use super::co_simulation::normal_run;
use super::common::{cycles, fmu_state, instantiation, interleaved, logging, nan_inputs, out_of_range, reset};
use super::model_exchange::{me_calling_sequence, me_normal_run};
use super::scenario::{Run, Scenario};
use super::Check;
use co_simulation::{calling_sequence, invalid_arguments};
use common::{exports, platform};
use fmi_import::Interface;

/// The exports check, first: it loads the binary (its constructors run), so it runs in
/// a child like the rest, never in the checker.
const EXPORTS: Check = Check::standard(
    super::scenario::EXPORTS,
    "FMI 2.0 §2.1, §3.2, §4.2 (the common functions and each declared interface's exported)",
);

pub const SCENARIOS: &[Scenario] = &[
    Scenario {
        name: "exports",
        checks: &[EXPORTS],
        several_instances: false,
        interface: None,
        run: Run::Archive(exports),
    },
    Scenario {
        name: "platform",
        checks: &[
            Check::standard("types_platform", "FMI 2.0 §2.1.4 (fmi2GetTypesPlatform = \"default\")"),
            Check::standard("version", "FMI 2.0 §2.1.4 (fmi2GetVersion = \"2.0\")"),
        ],
        several_instances: false,
        interface: None,
        run: Run::Subject(platform),
    },
    Scenario {
        name: "normal_run",
        checks: &[
            Check::standard("start_values", "FMI 2.0 §2.2.7 (start values hold after instantiation)"),
            Check::policy("finite_outputs", "policy: outputs are finite numbers"),
            Check::policy("outputs_in_range", "policy: outputs stay within their declared min and max"),
            // The Reference FMUs with a fixed internal solver step report their solver's
            // time, behind the communication point: policy, not the standard's letter.
            Check::policy(
                "last_successful_time",
                "policy: fmi2GetRealStatus(fmi2LastSuccessfulTime) is the end of the last doStep (FMI 2.0 §4.2.3)",
            ),
            Check::standard("normal_run", "FMI 2.0 §4.2.4 (instantiate, initialize, step, terminate)"),
        ],
        several_instances: false,
        interface: Some(Interface::CoSimulation),
        run: Run::Subject(normal_run),
    },
    Scenario {
        name: "reset",
        checks: &[Check::standard("reset", "FMI 2.0 §2.1.6 (fmi2Reset returns to the instantiated state)")],
        several_instances: true,
        interface: None,
        run: Run::Subject(reset),
    },
    Scenario {
        name: "interleaved",
        checks: &[Check::standard("independent_instances", "FMI 2.0 §2.1.5 (instances are independent)")],
        several_instances: true,
        interface: None,
        run: Run::Subject(interleaved),
    },
    Scenario {
        name: "instantiate_free_cycles",
        checks: &[Check::policy("no_leak", "policy: no memory growth over 1000 instantiate/free cycles")],
        several_instances: true,
        interface: None,
        run: Run::Subject(cycles),
    },
    Scenario {
        name: "fmu_state",
        checks: &[
            Check::standard("fmu_state", "FMI 2.0 §2.1.8 (get and set FMU state)"),
            Check::standard("serialized_state", "FMI 2.0 §2.1.8 (serialized state in a fresh instance)"),
            Check::standard("serialized_state_process", "FMI 2.0 §2.1.8 (serialized state in another process)"),
        ],
        several_instances: true,
        interface: None,
        run: Run::Subject(fmu_state),
    },
    Scenario {
        name: "calling_sequence",
        // FMI 2.0 leaves a call the state machine does not allow undefined (§4.2.4:
        // "the supported calling sequences"); only FMI 3.0 requires fmi3Error.
        checks: &[Check::policy(
            "calling_sequence",
            "policy: the calls FMI 2.0 §4.2.4's state machine does not allow return fmi2Error",
        )],
        several_instances: false,
        interface: Some(Interface::CoSimulation),
        run: Run::Subject(calling_sequence),
    },
    Scenario {
        name: "invalid_arguments",
        checks: &[
            Check::standard("invalid_value_reference", "FMI 2.0 §2.1.7 (an unknown value reference is an error)"),
            // §4.2.2 makes a positive step the master's duty and does not say what a
            // slave does with another one.
            Check::policy(
                "invalid_step",
                "policy: fmi2DoStep refuses a step size ≤ 0 and a point that does not continue (FMI 2.0 §4.2.2)",
            ),
        ],
        several_instances: false,
        interface: Some(Interface::CoSimulation),
        run: Run::Subject(invalid_arguments),
    },
    Scenario {
        name: "instantiation",
        checks: &[
            Check::standard("wrong_guid", "FMI 2.0 §2.1.5 (fmi2Instantiate checks the GUID)"),
            // §2.1.5 defines the argument, not what an FMU that lacks the interface does.
            Check::policy("wrong_fmu_type", "policy: fmi2Instantiate refuses an fmuType not offered (FMI 2.0 §2.1.5)"),
        ],
        several_instances: false,
        interface: None,
        run: Run::Subject(instantiation),
    },
    Scenario {
        name: "logging",
        checks: &[
            Check::standard("log_categories", "FMI 2.0 §2.1.5 (fmi2SetDebugLogging with declared categories)"),
            Check::policy("unknown_log_category", "policy: an undeclared log category is rejected"),
        ],
        several_instances: false,
        interface: None,
        run: Run::Subject(logging),
    },
    Scenario {
        name: "nan_inputs",
        checks: &[Check::policy("nan_inputs", "policy: NaN inputs are rejected")],
        several_instances: false,
        interface: None,
        run: Run::Subject(nan_inputs),
    },
    Scenario {
        name: "out_of_range",
        checks: &[Check::policy("out_of_range", "policy: parameters below min are rejected")],
        several_instances: false,
        interface: None,
        run: Run::Subject(out_of_range),
    },
    Scenario {
        name: "me_normal_run",
        checks: &[
            Check::standard(
                "me_state_vectors",
                "FMI 2.0 §3.2.2 (states, derivatives, nominals: nx = the Derivatives listed; indicators: nz = numberOfEventIndicators)",
            ),
            Check::standard("me_event_iteration", "FMI 2.0 §3.2.2 (fmi2NewDiscreteStates converges)"),
            Check::policy("me_finite", "policy: states, derivatives and event indicators are finite numbers"),
            Check::standard(
                "me_normal_run",
                "FMI 2.0 §3.2.3 (instantiate, initialize, event iteration, integrate, terminate)",
            ),
        ],
        several_instances: false,
        interface: Some(Interface::ModelExchange),
        run: Run::Subject(me_normal_run),
    },
    Scenario {
        name: "me_calling_sequence",
        // As for Co-Simulation: FMI 2.0 leaves calls outside the state machine undefined.
        checks: &[Check::policy(
            "me_calling_sequence",
            "policy: the calls FMI 2.0 §3.2.3's state machine does not allow return fmi2Error",
        )],
        several_instances: false,
        interface: Some(Interface::ModelExchange),
        run: Run::Subject(me_calling_sequence),
    },
];
