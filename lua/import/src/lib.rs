//! Importing FMI 2.0 Co-Simulation FMUs, any vendor's: open the archive safely
//! ([`archive`]), read modelDescription.xml into a typed model and check the
//! standard's rules ([`description`]), bind the binary with dlopen ([`binary`]) and
//! call it through a wrapper that turns status codes into errors ([`instance`]).

pub mod archive;
pub mod binary;
pub mod description;
pub mod instance;

use std::fmt;

/// An error with the context a user needs: which file, entry, line, instance or
/// function.
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    pub message: String,
}

impl Error {
    pub fn new(message: impl Into<String>) -> Error {
        Error { message: message.into() }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

/// An FMU ready to instantiate: extracted, described, its binary loaded.
pub struct Fmu {
    // Fields drop in order: the library is closed before its folder is removed.
    pub binary: std::sync::Arc<binary::Binary>,
    pub description: description::ModelDescription,
    pub archive: archive::Extracted,
}

impl Fmu {
    /// Opens an .fmu: extracts it into a private folder (removed when the `Fmu` is
    /// dropped), parses and checks its modelDescription.xml, loads its linux64 binary.
    pub fn open(path: &std::path::Path) -> Result<Fmu> {
        let archive = archive::extract(path)?;
        let xml_path = archive.root().join("modelDescription.xml");
        let description = description::ModelDescription::read(&xml_path)
            .map_err(|e| Error::new(format!("{}: {}", path.display(), e.message)))?;
        let cs = description
            .co_simulation
            .as_ref()
            .ok_or_else(|| Error::new(format!("{}: the FMU does not implement Co-Simulation", path.display())))?;
        let library = archive.root().join(format!("binaries/linux64/{}.so", cs.model_identifier));
        if !library.is_file() {
            return Err(Error::new(format!(
                "{}: binaries/linux64/{}.so is missing (the FMU has no binary for this platform)",
                path.display(),
                cs.model_identifier
            )));
        }
        let binary = std::sync::Arc::new(binary::Binary::load(&library)?);
        Ok(Fmu { binary, description, archive })
    }
}
