//! The runtime scenarios of an FMI 3.0 FMU, in the one table they are listed in, as
//! FMI 2.0's are in [`super::fmi2`]: the versions' shared scenarios under FMI 3.0's
//! sections, and FMI 3.0's own raw probes: [`common`] (the 75 exports,
//! fmi3GetVersion) and [`co_simulation`] (the forbidden calls and illegal arguments,
//! which FMI 3.0 requires refused where FMI 2.0 left them undefined, so standard
//! checks here where FMI 2.0's are policy).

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

pub const SCENARIOS: &[Scenario] = &[
    Scenario {
        name: "exports",
        checks: &[Check::standard(
            super::scenario::EXPORTS,
            "FMI 3.0 §2.5 (all 75 functions of fmi3Functions.h, even those of interfaces and capabilities not offered)",
        )],
        several_instances: false,
        interface: None,
        run: Run::Archive(exports),
    },
    Scenario {
        name: "platform",
        checks: &[Check::standard("version", "FMI 3.0 §2.2.5 (fmi3GetVersion = \"3.0\")")],
        several_instances: false,
        interface: None,
        run: Run::Subject(platform),
    },
    Scenario {
        name: "normal_run",
        checks: &[
            Check::standard("start_values", "FMI 3.0 §2.3.2, §2.3.3 (start values hold after instantiation)"),
            Check::policy("finite_outputs", "policy: outputs are finite numbers"),
            Check::policy("outputs_in_range", "policy: outputs stay within their declared min and max"),
            Check::policy(
                "last_successful_time",
                "policy: fmi3DoStep's lastSuccessfulTime is the end of a step that did not return early (FMI 3.0 §4.2.1)",
            ),
            Check::standard("normal_run", "FMI 3.0 §4.2 (instantiate, initialize, step, terminate)"),
        ],
        several_instances: false,
        interface: Some(Interface::CoSimulation),
        run: Run::Subject(normal_run),
    },
    Scenario {
        name: "reset",
        checks: &[Check::standard("reset", "FMI 3.0 §2.3.1 (fmi3Reset returns to the instantiated state)")],
        several_instances: true,
        interface: None,
        run: Run::Subject(reset),
    },
    Scenario {
        name: "interleaved",
        checks: &[Check::standard("independent_instances", "FMI 3.0 §2.2.4 (other instances are not affected)")],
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
            Check::standard("fmu_state", "FMI 3.0 §2.3.1 (fmi3GetFMUState, fmi3SetFMUState)"),
            Check::standard("serialized_state", "FMI 3.0 §2.3.1 (a serialized state in a fresh instance)"),
            Check::standard("serialized_state_process", "FMI 3.0 §2.3.1 (a serialized state in another process)"),
        ],
        several_instances: true,
        interface: None,
        run: Run::Subject(fmu_state),
    },
    Scenario {
        name: "calling_sequence",
        checks: &[Check::standard(
            "calling_sequence",
            "FMI 3.0 §2.2.4, §2.3, §4.2 (a call the state machine does not allow returns fmi3Error)",
        )],
        several_instances: false,
        interface: Some(Interface::CoSimulation),
        run: Run::Subject(calling_sequence),
    },
    Scenario {
        name: "invalid_arguments",
        checks: &[
            Check::standard(
                "invalid_value_reference",
                "FMI 3.0 §2.2.4 (an unknown value reference is an illegal argument: fmi3Error)",
            ),
            Check::standard("n_values", "FMI 3.0 §2.2.4, §2.2.6 (nValues that does not match the variables: fmi3Error)"),
            Check::standard(
                "invalid_step",
                "FMI 3.0 §2.2.4, §4.2.1 (fmi3DoStep refuses a step size ≤ 0 and a first point other than startTime)",
            ),
        ],
        several_instances: false,
        interface: Some(Interface::CoSimulation),
        run: Run::Subject(invalid_arguments),
    },
    Scenario {
        name: "instantiation",
        checks: &[
            Check::standard("wrong_guid", "FMI 3.0 §2.3.1 (fmi3Instantiate* checks the instantiationToken)"),
            Check::policy("wrong_fmu_type", "policy: the instantiate function of an interface not offered returns NULL"),
        ],
        several_instances: false,
        interface: None,
        run: Run::Subject(instantiation),
    },
    Scenario {
        name: "logging",
        checks: &[
            Check::standard("log_categories", "FMI 3.0 §2.3.1 (fmi3SetDebugLogging with declared categories)"),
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
                "FMI 3.0 §3.2 (states, derivatives, nominals and event indicators of the sizes \
                 fmi3GetNumberOf* and the ModelStructure give)",
            ),
            Check::standard("me_event_iteration", "FMI 3.0 §3.2 (fmi3UpdateDiscreteStates converges)"),
            Check::policy("me_finite", "policy: states, derivatives and event indicators are finite numbers"),
            Check::standard(
                "me_normal_run",
                "FMI 3.0 §3.2 (instantiate, initialize, event iteration, integrate, terminate)",
            ),
        ],
        several_instances: false,
        interface: Some(Interface::ModelExchange),
        run: Run::Subject(me_normal_run),
    },
    Scenario {
        name: "me_calling_sequence",
        checks: &[Check::standard(
            "me_calling_sequence",
            "FMI 3.0 §2.2.4, §2.3, §3.2 (a call the state machine does not allow returns fmi3Error)",
        )],
        several_instances: false,
        interface: Some(Interface::ModelExchange),
        run: Run::Subject(me_calling_sequence),
    },
];
