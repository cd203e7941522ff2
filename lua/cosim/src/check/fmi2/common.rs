//! FMI 2.0's own probes of the functions every FMU has (§2.1): the exports of each
//! declared interface, fmi2GetTypesPlatform and fmi2GetVersion.

use crate::check::channel::{report, verdict};
use crate::check::common::{c_str, exports_unloadable};
use crate::check::scenario::MISSING;
use crate::check::subject::Subject;
use crate::check::{Checked, Outcome};
use fmi_import::binary::Binary;
use fmi_import::description::{ModelDescription, Validation};
use fmi_import::Interface;
use std::path::Path;

pub(super) fn exports(path: &Path) -> Checked {
    use fmi_import::binary::{COMMON_FUNCTION_NAMES, CO_SIMULATION_FUNCTION_NAMES, MODEL_EXCHANGE_FUNCTION_NAMES};
    let extracted = fmi_import::archive::extract(path)?;
    let (md, _) = ModelDescription::read_with(&extracted.root().join("modelDescription.xml"), Validation::Lenient)?;
    // Each declared interface's library must export the common functions and its own.
    let mut missing_in = Vec::new();
    let mut count = 0;
    for (interface, own) in [
        (Interface::CoSimulation, CO_SIMULATION_FUNCTION_NAMES),
        (Interface::ModelExchange, MODEL_EXCHANGE_FUNCTION_NAMES),
    ] {
        let Some(identifier) = md.model_identifier(interface) else { continue };
        let names: Vec<&'static str> = COMMON_FUNCTION_NAMES.iter().chain(own).copied().collect();
        count += own.len();
        let library = extracted.root().join(format!("binaries/linux64/{identifier}.so"));
        match Binary::missing_functions(&library, &names) {
            Ok(missing) if missing.is_empty() => {}
            Ok(missing) => missing_in.push(format!("{} ({}): {}", identifier, interface.name(), missing.join(", "))),
            Err(e) => return exports_unloadable(e),
        }
    }
    match missing_in.is_empty() {
        true => report(
            "exports",
            Outcome::Pass,
            &format!("all {} functions of the declared interfaces", COMMON_FUNCTION_NAMES.len() + count),
        ),
        false => report("exports", Outcome::Fail, &format!("{MISSING}{}", missing_in.join("; "))),
    }
    Ok(())
}

pub(super) fn platform(s: &Subject) -> Checked {
    let binary = s.fmu.library.fmi2().ok_or_else(|| fmi_import::Error::new("not an FMI 2.0 FMU"))?;
    // SAFETY: a live component of this binary; the arguments are locals of the C types the function takes.
    let platform = c_str(binary.call("fmi2GetTypesPlatform", |f| unsafe { (f.fmi2GetTypesPlatform)() }));
    // SAFETY: a live component of this binary; the arguments are locals of the C types the function takes.
    let version = c_str(binary.call("fmi2GetVersion", |f| unsafe { (f.fmi2GetVersion)() }));
    verdict("types_platform", platform == "default", &platform);
    verdict("version", version == "2.0", &version);
    Ok(())
}
