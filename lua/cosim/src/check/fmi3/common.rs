//! FMI 3.0's own probes of the functions every FMU has: the 75 exports (§2.5: every
//! function of fmi3Functions.h, whatever the FMU supports) and fmi3GetVersion (§2.2.5).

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
    let extracted = fmi_import::archive::extract(path)?;
    let (md, _) = ModelDescription::read_with(&extracted.root().join("modelDescription.xml"), Validation::Lenient)?;
    let mut identifiers: Vec<&str> = [Interface::CoSimulation, Interface::ModelExchange]
        .into_iter()
        .filter_map(|i| md.model_identifier(i))
        .collect();
    identifiers.dedup();
    let mut missing_in = Vec::new();
    for identifier in identifiers {
        let library = extracted.root().join(format!("binaries/x86_64-linux/{identifier}.so"));
        match Binary::missing_functions(&library, &fmi3::FUNCTION_NAMES) {
            Ok(missing) if missing.is_empty() => {}
            Ok(missing) => missing_in.push(format!("{identifier}: {} of 75: {}", missing.len(), missing.join(", "))),
            Err(e) => return exports_unloadable(e),
        }
    }
    match missing_in.is_empty() {
        true => report("exports", Outcome::Pass, "all 75 functions of fmi3Functions.h"),
        false => report("exports", Outcome::Fail, &format!("{MISSING}{}", missing_in.join("; "))),
    }
    Ok(())
}

pub(super) fn platform(s: &Subject) -> Checked {
    let fmi_import::Library::Fmi3(binary) = &s.fmu.library else {
        return Err(fmi_import::Error::new("not an FMI 3.0 FMU"));
    };
    let version = match binary.functions().fmi3GetVersion {
        // SAFETY: fmi3GetVersion takes no arguments and returns a static string.
        Some(f) => c_str(binary.call("fmi3GetVersion", |_| unsafe { f() })),
        None => "(not exported)".to_string(),
    };
    // "3.0", or a later minor version of 3 (fmi3Version is "3.0" for 3.0.x).
    let ok = version.strip_prefix("3.").is_some_and(|minor| minor.parse::<u32>().is_ok());
    verdict("version", ok, &version);
    Ok(())
}
