//! Importing FMI 2.0 and 3.0 FMUs, Co-Simulation and Model Exchange, any vendor's:
//! open the archive safely ([`archive`]), read modelDescription.xml into a typed model
//! and check the standard's rules ([`description`]), bind the binary with dlopen
//! ([`binary`] for 2.0, [`binary3`] for 3.0) and call it through one wrapper, whatever
//! the version, that turns status codes into errors ([`instance`]).

pub mod archive;
pub mod binary;
pub mod binary3;
pub mod description;
pub mod instance;
pub mod trace;
pub mod units;
pub mod xml;

use std::fmt;

/// An error as a value with its context: what went wrong, and where known the FMI
/// call that failed (instance, function, status, what the FMU logged), the
/// simulation time and the script's file:line. [`Display`](fmt::Display) renders
/// the message a user reads; a master reacts to the fields (a Discard, a Pending).
/// Boxed, so a `Result` stays one word on the hot path of every FMI call; the fields
/// read through it as `e.message`, `e.call`.
#[derive(Debug, Clone, PartialEq)]
pub struct Error(Box<Details>);

#[derive(Debug, Clone, PartialEq)]
pub struct Details {
    /// What went wrong, without the context below.
    pub message: String,
    pub call: Option<Call>,
    /// The communication point the error arose at.
    pub time: Option<f64>,
    /// The script's `file:line` that made the failing request.
    pub location: Option<String>,
}

/// An FMI call that did not return fmi2OK or fmi2Warning.
#[derive(Debug, Clone, PartialEq)]
pub struct Call {
    pub instance: String,
    pub function: &'static str,
    /// None: a code outside the standard's enumeration (in `code`).
    pub status: Option<fmi2::Fmi2Status>,
    pub code: std::os::raw::c_int,
    /// The messages the FMU logged during the call.
    pub logged: Vec<String>,
}

impl std::ops::Deref for Error {
    type Target = Details;
    fn deref(&self) -> &Details {
        &self.0
    }
}

impl Error {
    pub fn new(message: impl Into<String>) -> Error {
        Error(Box::new(Details { message: message.into(), call: None, time: None, location: None }))
    }

    /// A failed FMI call.
    pub fn of_call(message: impl Into<String>, call: Call) -> Error {
        Error(Box::new(Details { message: message.into(), call: Some(call), time: None, location: None }))
    }

    /// The status of the failed FMI call, if the error is one.
    pub fn status(&self) -> Option<fmi2::Fmi2Status> {
        self.call.as_ref().and_then(|c| c.status)
    }

    /// The same error, noted as arising at communication point `t` (the first time
    /// noted is kept: it is the innermost).
    pub fn at(mut self, t: f64) -> Error {
        self.0.time.get_or_insert(t);
        self
    }

    /// The same error, noted as requested from the script at `location`.
    pub fn from_script(mut self, location: impl Into<String>) -> Error {
        self.0.location.get_or_insert(location.into());
        self
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(location) = &self.location {
            write!(f, "{location}: ")?;
        }
        if let Some(call) = &self.call {
            write!(f, "{}: ", call.instance)?;
        }
        f.write_str(&self.message)?;
        if let Some(call) = self.call.as_ref().filter(|c| !c.logged.is_empty()) {
            write!(f, ": {}", call.logged.join("; "))?;
        }
        if let Some(t) = self.time {
            write!(f, " (at t = {t})")?;
        }
        Ok(())
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

/// Every FMU file this process opened, with its GUID, in the order first opened (for
/// records of what a run used).
pub fn opened_fmus() -> Vec<(std::path::PathBuf, String)> {
    OPENED.lock().map(|o| o.clone()).unwrap_or_default()
}

static OPENED: std::sync::Mutex<Vec<(std::path::PathBuf, String)>> = std::sync::Mutex::new(Vec::new());

/// The two interfaces an FMU may implement (FMI 3.0's Scheduled Execution is not run).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    CoSimulation,
    ModelExchange,
}

impl Interface {
    pub fn name(self) -> &'static str {
        match self {
            Interface::CoSimulation => "Co-Simulation",
            Interface::ModelExchange => "Model Exchange",
        }
    }

    pub fn fmu_type(self) -> fmi2::Fmi2Type {
        match self {
            Interface::CoSimulation => fmi2::FMI2_CO_SIMULATION,
            Interface::ModelExchange => fmi2::FMI2_MODEL_EXCHANGE,
        }
    }
}

/// An FMU's loaded library, by FMI version.
pub enum Library {
    Fmi2(std::sync::Arc<binary::Binary>),
    Fmi3(std::sync::Arc<binary3::Binary3>),
}

impl Library {
    /// The FMI 2.0 library; None for FMI 3.0.
    pub fn fmi2(&self) -> Option<&std::sync::Arc<binary::Binary>> {
        match self {
            Library::Fmi2(binary) => Some(binary),
            Library::Fmi3(_) => None,
        }
    }
}

/// An FMU ready to instantiate: extracted, described, its binary loaded.
pub struct Fmu {
    // Fields drop in order: the library is closed before its folder is removed.
    pub library: Library,
    pub description: description::ModelDescription,
    pub archive: archive::Extracted,
    /// The interface it was opened for.
    pub interface: Interface,
}

impl Fmu {
    /// Opens an .fmu: extracts it into a private folder (removed when the `Fmu` is
    /// dropped), parses and checks its modelDescription.xml, loads its linux64 binary.
    pub fn open(path: &std::path::Path) -> Result<Fmu> {
        Self::open_with(path, description::Validation::Strict).map(|(fmu, _)| fmu)
    }

    /// Opens an .fmu; with [`description::Validation::Lenient`] the modelDescription's
    /// harmless problems come back as warnings instead of refusing the FMU (the archive
    /// rules and the binary's location are never waived).
    pub fn open_with(path: &std::path::Path, validation: description::Validation) -> Result<(Fmu, Vec<String>)> {
        Self::open_as(path, validation, Interface::CoSimulation)
    }

    /// Opens an FMU to be used through `interface`: the modelDescription must declare
    /// it, and the library named by its modelIdentifier must export its functions.
    pub fn open_as(
        path: &std::path::Path,
        validation: description::Validation,
        interface: Interface,
    ) -> Result<(Fmu, Vec<String>)> {
        Self::open_choosing(path, validation, |_| interface)
    }

    /// As `open_as`, the interface chosen from the modelDescription once it is read.
    pub fn open_choosing(
        path: &std::path::Path,
        validation: description::Validation,
        choose: impl FnOnce(&description::ModelDescription) -> Interface,
    ) -> Result<(Fmu, Vec<String>)> {
        let archive = archive::extract(path)?;
        let xml_path = archive.root().join("modelDescription.xml");
        let (description, warnings) = description::ModelDescription::read_with(&xml_path, validation)
            .map_err(|e| Error::new(format!("{}: {}", path.display(), e.message)))?;
        let warnings = warnings.into_iter().map(|w| format!("{}: {w}", path.display())).collect();
        let interface = choose(&description);
        let identifier = description.model_identifier(interface).ok_or_else(|| {
            let offered = match (&description.co_simulation, &description.model_exchange) {
                (Some(_), _) => "Co-Simulation only",
                (None, Some(_)) => "Model Exchange only",
                (None, None) if description.scheduled_execution => {
                    "Scheduled Execution only, which cosim does not run (clocked partitions activated by the master)"
                }
                (None, None) => "neither interface",
            };
            Error::new(format!(
                "{}: the FMU does not implement {}; it declares {offered}",
                path.display(),
                interface.name()
            ))
        })?;
        let platform = Self::platform(&description);
        let library = archive.root().join(format!("binaries/{platform}/{identifier}.so"));
        if !library.is_file() {
            return Err(Error::new(format!(
                "{}: binaries/{platform}/{identifier}.so is missing (the FMU has no binary for this platform)",
                path.display(),
            )));
        }
        let library = Self::load(&library, &description, interface)
            .map_err(|e| Error::new(format!("{}: {} declared, but {}", path.display(), interface.name(), e.message)))?;
        if let Ok(mut opened) = OPENED.lock() {
            let file = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
            if !opened.iter().any(|(p, _)| *p == file) {
                opened.push((file, description.guid.clone()));
            }
        }
        Ok((Fmu { library, description, archive, interface }, warnings))
    }

    /// The FMI 3.0 functions the binary does not export (none for FMI 2.0, whose
    /// binaries must export their interface's functions to load at all).
    pub fn missing_functions(&self) -> &[&'static str] {
        match &self.library {
            Library::Fmi2(_) => &[],
            Library::Fmi3(binary) => &binary.missing,
        }
    }

    /// The platform folder of 64-bit Linux in the description's FMI version.
    fn platform(description: &description::ModelDescription) -> &'static str {
        if description.is_fmi3() {
            "x86_64-linux"
        } else {
            "linux64"
        }
    }

    /// Loads the library of the description's version and checks it can instantiate
    /// for `interface`.
    fn load(
        path: &std::path::Path,
        description: &description::ModelDescription,
        interface: Interface,
    ) -> Result<Library> {
        if !description.is_fmi3() {
            let binary = binary::Binary::load(path)?;
            match interface {
                Interface::CoSimulation => binary.co_simulation().map(drop),
                Interface::ModelExchange => binary.model_exchange().map(drop),
            }?;
            return Ok(Library::Fmi2(std::sync::Arc::new(binary)));
        }
        let binary = binary3::Binary3::load(path)?;
        let instantiate = match interface {
            Interface::CoSimulation => "fmi3InstantiateCoSimulation",
            Interface::ModelExchange => "fmi3InstantiateModelExchange",
        };
        if binary.missing.contains(&instantiate) {
            return Err(Error::new(format!("{}: does not export {instantiate}", path.display())));
        }
        Ok(Library::Fmi3(std::sync::Arc::new(binary)))
    }

    /// Loads the binary again as a fresh copy (its own static data), for FMUs whose
    /// process-wide state a new instance does not clear. The library is copied to a
    /// new file first: the dynamic loader hands back the copy already loaded for a
    /// file it knows, and may never unload one. The old copy is closed once no
    /// instance uses it.
    pub fn load_fresh_copy(&mut self) -> Result<()> {
        static COPIES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = COPIES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let identifier = self.description.model_identifier(self.interface).unwrap_or_default();
        let platform = Self::platform(&self.description);
        let original = self.archive.root().join(format!("binaries/{platform}/{identifier}.so"));
        let copy = original.with_file_name(format!("copy{n}-{}", original.file_name().unwrap().to_string_lossy()));
        std::fs::copy(&original, &copy).map_err(|e| Error::new(format!("{}: {e}", copy.display())))?;
        self.library = Self::load(&copy, &self.description, self.interface)?;
        Ok(())
    }
}
